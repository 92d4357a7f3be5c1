// The calendar queue against a sorted reference under random inserts, updates and pops.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "edmd/calendar_queue.hpp"

using roughgas::edmd::CalendarQueue;

TEST(CalendarQueue, PopsInTimeOrderUnderUpdatesAndRemovals) {
  for (double width : {1e-4, 1e-2, 1.0, 100.0}) {  // bins far too narrow or too wide must still be correct
    std::mt19937_64 rng(42);
    std::exponential_distribution<double> wait(1.0);
    const int n = 500;
    CalendarQueue q;
    q.reset(n, 0.0, width);
    std::set<std::pair<double, int>> reference;
    std::vector<double> key(n);
    double now = 0.0;
    for (int i = 0; i < n; ++i) {
      key[i] = now + wait(rng);
      q.insert(i, key[i]);
      reference.insert({key[i], i});
    }
    for (int step = 0; step < 20000; ++step) {
      const int i = q.pop_min();
      ASSERT_GE(i, 0);
      ASSERT_EQ(q.key(i), reference.begin()->first) << "width " << width << " step " << step;
      reference.erase({key[i], i});
      now = key[i];
      // Reschedule the popped element and, sometimes, move another one (an invalidation).
      key[i] = now + wait(rng) * (step % 7 == 0 ? 50.0 : 1.0);
      q.insert(i, key[i]);
      reference.insert({key[i], i});
      const int j = static_cast<int>(rng() % n);
      if (j != i && step % 3 == 0) {
        reference.erase({key[j], j});
        key[j] = now + wait(rng);
        q.update(j, key[j]);
        reference.insert({key[j], j});
      }
    }
  }
}

TEST(CalendarQueue, EmptyAndInfiniteKeys) {
  CalendarQueue q;
  q.reset(3, 0.0, 1.0);
  EXPECT_EQ(q.pop_min(), CalendarQueue::none);
  q.insert(0, std::numeric_limits<double>::infinity());
  q.insert(1, 5.0e6);  // far beyond the first year: found through the overflow list
  EXPECT_EQ(q.pop_min(), 1);
  EXPECT_EQ(q.pop_min(), CalendarQueue::none);
  q.insert(2, 5.0e6);  // an event due "now" after the clock moved on is still returned
  EXPECT_EQ(q.pop_min(), 2);
}

// Relabelling the elements keeps the order of the pops, ties included: at every step a queue
// relabelled now and then pops the relabelled element of its twin's pop.
TEST(CalendarQueue, RelabelKeepsThePopOrderTiesIncluded) {
  const int n = 400;
  std::mt19937_64 rng(7);
  CalendarQueue plain, relabelled;
  plain.reset(n, 0.0, 0.5);
  relabelled.reset(n, 0.0, 0.5);
  const auto grid_time = [&](int steps) { return 0.25 * static_cast<double>(rng() % steps); };  // many equal keys
  for (int i = 0; i < n; ++i) {
    const double t = grid_time(400);
    plain.insert(i, t);
    relabelled.insert(i, t);
  }
  std::vector<std::int32_t> label(n);  // the relabelled queue's name for each of the plain one's elements
  std::iota(label.begin(), label.end(), 0);
  int ties = 0;
  double last = -1.0;
  for (int step = 0; step < 20000; ++step) {
    if (step % 1000 == 0) {
      std::vector<std::int32_t> order(label), inverse(n);
      std::shuffle(order.begin(), order.end(), rng);
      for (int k = 0; k < n; ++k) inverse[static_cast<std::size_t>(order[k])] = k;
      relabelled.relabel(order, inverse);
      for (std::int32_t& l : label) l = inverse[static_cast<std::size_t>(l)];
    }
    const std::int32_t i = plain.pop_min();
    ASSERT_EQ(relabelled.pop_min(), label[static_cast<std::size_t>(i)]) << "step " << step;
    ties += plain.key(i) == last;
    last = plain.key(i);
    const double t = plain.key(i) + grid_time(40);
    plain.insert(i, t);
    relabelled.insert(label[static_cast<std::size_t>(i)], t);
  }
  EXPECT_GT(ties, 1000);  // the ties the order must keep
}

// A slowing event rate (a cooling gas: its rate, as sqrt(T), 100 x slower over 50 events per
// element) must widen the bins to keep about two pops per bin, and the pops stay in time order.
TEST(CalendarQueue, BinsWidenAsTheEventRateFalls) {
  const int n = 1000;
  std::mt19937_64 rng(3);
  std::exponential_distribution<double> wait(1.0);
  CalendarQueue q;
  q.reset(n, 0.0, 2.0 / n);  // two pops per bin at the start's rate of n per unit time
  for (int i = 0; i < n; ++i) q.insert(i, wait(rng));
  double scale = 1.0, last = 0.0;
  for (int step = 0; step < 50000; ++step) {
    const int i = q.pop_min();
    ASSERT_GE(q.key(i), last);
    last = q.key(i);
    scale *= 1.0000922;
    q.insert(i, last + scale * wait(rng));
  }
  // Rate n / scale per unit time at the end: two pops per bin is a width of 2 scale / n.
  EXPECT_GT(scale, 99.0);
  EXPECT_GT(q.bin_width(), 0.1 * 2.0 * scale / n);
  EXPECT_LT(q.bin_width(), 10.0 * 2.0 * scale / n);
}
