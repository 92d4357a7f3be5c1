#pragma once
// Calendar queue holding exactly one pending event per particle (Paul, J. Comput. Phys. 221,
// 615 (2007)): time is cut into bins of equal width, a "year" of `bins` consecutive bins is
// held in an array of unsorted intrusive lists, and later events wait in an overflow list
// that is redistributed once per year. With about two events per bin, insert, remove and
// pop-min cost O(1) on average; the width adapts as a cooling gas slows down.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace roughgas::edmd {

class CalendarQueue {
 public:
  static constexpr std::int32_t none = -1;

  void reset(std::size_t elements, double now, double bin_width, std::size_t min_bins = 64) {
    std::size_t bins = min_bins;
    while (bins < 2 * elements) bins *= 2;
    key_.assign(elements, std::numeric_limits<double>::infinity());
    next_.assign(elements, none);
    prev_.assign(elements, none);
    list_.assign(elements, none);
    head_.assign(bins + 1, none);
    mask_ = static_cast<std::int64_t>(bins) - 1;
    overflow_ = static_cast<std::int32_t>(bins);
    in_bins_ = 0;
    set_width(bin_width, now);
  }

  void insert(std::int32_t i, double t) {
    key_[i] = t;
    link(i, list_for(t));
  }
  void remove(std::int32_t i) {
    if (list_[i] != none) unlink(i);
  }
  void update(std::int32_t i, double t) {
    remove(i);
    insert(i, t);
  }
  double key(std::int32_t i) const { return key_[i]; }

  // Removes and returns the element with the smallest key, or `none` when nothing is queued
  // at a finite time.
  std::int32_t pop_min() {
    for (;;) {
      if (in_bins_ == 0 && !refill_from_overflow()) return none;
      const std::int32_t b = static_cast<std::int32_t>(current_ & mask_);
      std::int32_t best = head_[b];
      if (best != none) {
        for (std::int32_t j = next_[best]; j != none; j = next_[j])
          if (key_[j] < key_[best]) best = j;
        unlink(best);
        now_ = key_[best];
        ++pops_this_year_;
        return best;
      }
      ++current_;
      if ((current_ & mask_) == 0) new_year();
    }
  }

  double bin_width() const { return width_; }
  std::size_t bins() const { return static_cast<std::size_t>(mask_ + 1); }
  std::size_t memory_bytes() const {
    return key_.capacity() * sizeof(double) +
           (next_.capacity() + prev_.capacity() + list_.capacity() + head_.capacity()) * sizeof(std::int32_t);
  }

 private:
  std::int64_t absolute_bin(double t) const {
    const double x = t * inv_width_;
    return x < 4e18 ? static_cast<std::int64_t>(std::floor(x)) : std::numeric_limits<std::int64_t>::max();
  }
  std::int32_t list_for(double t) const {
    std::int64_t k = absolute_bin(t);
    if (k < current_) k = current_;  // rounding can place an event due now a hair in the past
    return k < year_start_ + mask_ + 1 ? static_cast<std::int32_t>(k & mask_) : overflow_;
  }
  void link(std::int32_t i, std::int32_t list) {
    list_[i] = list;
    prev_[i] = none;
    next_[i] = head_[list];
    if (next_[i] != none) prev_[next_[i]] = i;
    head_[list] = i;
    if (list != overflow_) ++in_bins_;
  }
  void unlink(std::int32_t i) {
    const std::int32_t list = list_[i];
    if (prev_[i] != none)
      next_[prev_[i]] = next_[i];
    else
      head_[list] = next_[i];
    if (next_[i] != none) prev_[next_[i]] = prev_[i];
    list_[i] = none;
    if (list != overflow_) --in_bins_;
  }
  void redistribute_overflow() {
    std::int32_t i = head_[overflow_];
    while (i != none) {
      const std::int32_t following = next_[i];
      const std::int32_t target = list_for(key_[i]);
      if (target != overflow_) {
        unlink(i);
        link(i, target);
      }
      i = following;
    }
  }
  void new_year() {
    year_start_ = current_;
    // Aim at about two pops per bin: fewer wastes time on empty bins, more on list scans.
    const double per_bin = static_cast<double>(pops_this_year_) / static_cast<double>(mask_ + 1);
    pops_this_year_ = 0;
    if (per_bin > 8.0 || per_bin < 0.5) {
      set_width(width_ * 2.0 / std::max(per_bin, 1.0 / 64.0), now_);
      return;
    }
    redistribute_overflow();
  }
  // Jumps over empty years straight to the earliest overflow event.
  bool refill_from_overflow() {
    double earliest = std::numeric_limits<double>::infinity();
    for (std::int32_t i = head_[overflow_]; i != none; i = next_[i])
      if (key_[i] < earliest) earliest = key_[i];
    if (!std::isfinite(earliest)) return false;
    if (earliest * inv_width_ > 1e15) set_width(earliest * 1e-6, now_);  // keep bin indices far from overflow
    current_ = std::max(current_, absolute_bin(earliest));
    year_start_ = current_ & ~mask_;
    redistribute_overflow();
    return in_bins_ > 0;
  }
  void set_width(double width, double now) {
    width_ = width;
    inv_width_ = 1.0 / width;
    now_ = now;
    current_ = absolute_bin(now);
    year_start_ = current_ & ~mask_;
    pops_this_year_ = 0;
    std::vector<std::int32_t> queued;
    for (std::int32_t h : head_)
      for (std::int32_t i = h; i != none; i = next_[i]) queued.push_back(i);
    for (std::int32_t i : queued) unlink(i);
    for (std::int32_t i : queued) link(i, list_for(key_[i]));
  }

  std::vector<double> key_;
  std::vector<std::int32_t> next_, prev_, list_, head_;
  std::int64_t mask_ = 0, current_ = 0, year_start_ = 0;
  std::int32_t overflow_ = 0;
  std::size_t in_bins_ = 0, pops_this_year_ = 0;
  double width_ = 1.0, inv_width_ = 1.0, now_ = 0.0;
};

}  // namespace roughgas::edmd
