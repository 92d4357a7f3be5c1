// The calendar queue against a sorted reference under random inserts, updates and pops.
#include <gtest/gtest.h>

#include <map>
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
