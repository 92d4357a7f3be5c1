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
    node_.assign(elements, Node{std::numeric_limits<double>::infinity(), none, none, none});
    head_.assign(bins + 1, none);
    mask_ = static_cast<std::int64_t>(bins) - 1;
    overflow_ = static_cast<std::int32_t>(bins);
    in_bins_ = 0;
    set_width(bin_width, now);
  }

  void insert(std::int32_t i, double t) {
    node_[i].key = t;
    link(i, list_for(t));
  }
  void remove(std::int32_t i) {
    if (node_[i].list != none) unlink(i);
  }
  void update(std::int32_t i, double t) {
    remove(i);
    insert(i, t);
  }
  double key(std::int32_t i) const { return node_[i].key; }
  // Element order[k] becomes element k (inverse[order[k]] = k); the bins and their lists stay as
  // they are, so the order of the pops does not change.
  void relabel(const std::vector<std::int32_t>& order, const std::vector<std::int32_t>& inverse) {
    const auto renamed = [&](std::int32_t i) { return i == none ? i : inverse[static_cast<std::size_t>(i)]; };
    std::vector<Node> relabelled(node_.size());
    for (std::size_t k = 0; k < relabelled.size(); ++k) {
      relabelled[k] = node_[static_cast<std::size_t>(order[k])];
      relabelled[k].next = renamed(relabelled[k].next);
      relabelled[k].prev = renamed(relabelled[k].prev);
    }
    node_.swap(relabelled);
    for (std::int32_t& h : head_) h = renamed(h);
  }

  // Removes and returns the element with the smallest key, or `none` when nothing is queued
  // at a finite time.
  std::int32_t pop_min() {
    for (;;) {
      if (in_bins_ == 0 && !refill_from_overflow()) return none;
      const std::int32_t b = static_cast<std::int32_t>(current_ & mask_);
      std::int32_t best = head_[b];
      if (best != none) {
        for (std::int32_t j = node_[best].next; j != none; j = node_[j].next)
          if (node_[j].key < node_[best].key) best = j;
        unlink(best);
        now_ = node_[best].key;
        ++pops_this_year_;
        return best;
      }
      ++current_;
      if ((current_ & mask_) == 0) new_year();
    }
  }

  double bin_width() const { return width_; }
  std::size_t bins() const { return static_cast<std::size_t>(mask_ + 1); }
  std::size_t memory_bytes() const { return node_.capacity() * sizeof(Node) + head_.capacity() * sizeof(std::int32_t); }

 private:
  // An element's key and links in one record: a pop or an update touches one cache line per element.
  struct Node {
    double key;
    std::int32_t next, prev, list;  // list: its bin, the overflow list, or none
  };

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
    Node& e = node_[i];
    e.list = list;
    e.prev = none;
    e.next = head_[list];
    if (e.next != none) node_[e.next].prev = i;
    head_[list] = i;
    if (list != overflow_) ++in_bins_;
  }
  void unlink(std::int32_t i) {
    Node& e = node_[i];
    const std::int32_t list = e.list;
    if (e.prev != none)
      node_[e.prev].next = e.next;
    else
      head_[list] = e.next;
    if (e.next != none) node_[e.next].prev = e.prev;
    e.list = none;
    if (list != overflow_) --in_bins_;
  }
  void redistribute_overflow() {
    std::int32_t i = head_[overflow_];
    while (i != none) {
      const std::int32_t following = node_[i].next;
      const std::int32_t target = list_for(node_[i].key);
      if (target != overflow_) {
        unlink(i);
        link(i, target);
      }
      i = following;
    }
  }
  // Aims at about two pops per bin (fewer wastes time on empty bins, more on list scans): the
  // year's pops over the `passed` bins they came from, outside 0.5-8, set a new width, at most
  // `most` x wider. Returns whether it did.
  bool retune(std::int64_t passed, double most) {
    const double per_bin =
        static_cast<double>(pops_this_year_) / static_cast<double>(std::max<std::int64_t>(passed, 1));
    pops_this_year_ = 0;
    if (per_bin <= 8.0 && per_bin >= 0.5) return false;
    set_width(width_ * std::min(most, 2.0 / per_bin), now_);
    return true;
  }
  void new_year() {
    year_start_ = current_;
    if (!retune(mask_ + 1, 128.0)) redistribute_overflow();
  }
  // Jumps over empty years straight to the earliest overflow event. A year emptied before its end
  // says the bins may be too narrow for the event rate (a cooling gas): it is retuned over the bins
  // up to that event, or narrow bins would stay, each year a walk of the whole overflow list. The
  // widening is at most 2 x there: a mere gap in the events also empties a year, and a width far
  // too wide would stand until the end of its own, far longer, year.
  bool refill_from_overflow() {
    double earliest = std::numeric_limits<double>::infinity();
    for (std::int32_t i = head_[overflow_]; i != none; i = node_[i].next)
      if (node_[i].key < earliest) earliest = node_[i].key;
    if (!std::isfinite(earliest)) return false;
    if (earliest * inv_width_ > 1e15)
      set_width(earliest * 1e-6, now_);  // keep bin indices far from overflow
    else
      retune(absolute_bin(earliest) - year_start_, 2.0);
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
      for (std::int32_t i = h; i != none; i = node_[i].next) queued.push_back(i);
    for (std::int32_t i : queued) unlink(i);
    for (std::int32_t i : queued) link(i, list_for(node_[i].key));
  }

  std::vector<Node> node_;
  std::vector<std::int32_t> head_;
  std::int64_t mask_ = 0, current_ = 0, year_start_ = 0;
  std::int32_t overflow_ = 0;
  std::size_t in_bins_ = 0, pops_this_year_ = 0;
  double width_ = 1.0, inv_width_ = 1.0, now_ = 0.0;
};

}  // namespace roughgas::edmd
