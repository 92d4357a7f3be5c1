#pragma once
// Intervals of allowed numbers, with the words a message states them in ("[0, 1]", "> 0 and
// finite"): what a scenario key (core/scenario_reader.hpp) or a checkpoint's dataset
// (core/checkpoint.hpp) may hold.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string>

namespace roughgas::scenario_reader {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::string fmt_number(double x) { return fmt::format("{}", x); }

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  // Written so that NaN is outside every range.
  bool contains(double x) const {
    const bool above_lo = lo_open ? x > lo : x >= lo;
    const bool below_hi = hi_open ? x < hi : x <= hi;
    return above_lo && below_hi;
  }
  std::string describe() const {
    if (std::isfinite(lo) && std::isfinite(hi))
      return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', fmt_number(lo), fmt_number(hi), hi_open ? ')' : ']');
    if (std::isfinite(lo))
      return fmt::format("{} {}{}", lo_open ? ">" : ">=", fmt_number(lo), hi_open ? " and finite" : "");
    if (std::isfinite(hi)) return fmt::format("{} {}", hi_open ? "<" : "<=", fmt_number(hi));
    return lo_open && hi_open ? "any finite number" : "any number";
  }
};

inline Range closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Range positive() { return {0.0, kInf, true, false}; }
inline Range non_negative() { return {0.0, kInf, false, false}; }
inline Range finite() { return {-kInf, kInf, true, true}; }
inline Range finite_non_negative() { return {0.0, kInf, false, true}; }

}  // namespace roughgas::scenario_reader
