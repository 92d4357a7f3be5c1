// The moments of a tabulated beta(chi) (core/soft_tangential.hpp) against closed forms, and the
// curves' sharing.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/soft_tangential.hpp"

using namespace roughgas;

namespace {

// Walton's rule beta = min(beta_0, -1 + 1/chi) in closed form: sticking (1 + beta = b0) below
// s = r/b0 and gross sliding (1 + beta = r/s) above, over the density s exp(-s^2/2):
// g1 = b0 F(S) + r [S exp(-S^2/2) + sqrt(pi/2) erfc(S/sqrt 2)], g2 = b0^2 F(S) + r^2 exp(-S^2/2),
// S = r/b0, F(S) = int_0^S s^3 exp(-s^2/2) ds = 2 - (2 + S^2) exp(-S^2/2).
SoftTangentialRestitution::Moments walton(double beta0, double r) {
  const double b0 = 1 + beta0, s = r / b0, tail = std::exp(-0.5 * s * s);
  const double stick = -2.0 * std::expm1(-0.5 * s * s) - s * s * tail;
  return {b0 * stick + r * (s * tail + std::sqrt(0.5 * std::numbers::pi) * std::erfc(s / std::numbers::sqrt2)),
          b0 * b0 * stick + r * r * tail};
}

// Two knots at the same beta_0, the second at the sliding limit chi = 1/(1 + beta_0): the table
// is Walton's rule exactly, so its moments must match the closed form from sliding (r << 1)
// through micro-slip to sticking (r >> 1). Measured: 5e-6 on the table's nodes (its quadrature
// in s), 1.1e-3 between them (linear interpolation in ln r, where g2 = r^2 curves most).
TEST(SoftTangential, TwoKnotsAreWaltonsRuleInClosedForm) {
  for (double beta0 : {-0.5, 0.08, 0.6}) {
    const SoftTangentialRestitution curve({0.01, 1.0 / (1.0 + beta0)}, {beta0, beta0});
    for (double r = 1e-5; r < 1e5; r *= 1.137) {
      const SoftTangentialRestitution::Moments m = curve.moments(r), exact = walton(beta0, r);
      EXPECT_NEAR(m.first, exact.first, 2e-3 * exact.first) << beta0 << " " << r;
      EXPECT_NEAR(m.second, exact.second, 2e-3 * exact.second) << beta0 << " " << r;
    }
  }
}

// Beyond the table's range of r the moments are the sliding and sticking limits.
TEST(SoftTangential, LimitsOfSlidingAndSticking) {
  const double beta0 = 0.08;
  const SoftTangentialRestitution curve({0.01, 1.0 / (1.0 + beta0)}, {beta0, beta0});
  EXPECT_NEAR(curve.moments(1e-8).first, 1e-8 * std::sqrt(0.5 * std::numbers::pi), 1e-20);
  EXPECT_NEAR(curve.moments(1e8).first, 2.0 * (1 + beta0), 1e-12);
  EXPECT_NEAR(curve.moments(1e8).second, 2.0 * (1 + beta0) * (1 + beta0), 1e-12);
}

// The same values give the same object (so the theory's tables, found by its address, are
// reused); other values another, with its own moments.
TEST(SoftTangential, EqualValuesShareOneCurve) {
  const std::vector<double> chi = {0.01, 0.5, 2.0}, beta = {-0.3, 0.2, -0.5};
  const auto a = SoftTangentialRestitution::shared(chi, beta), b = SoftTangentialRestitution::shared(chi, beta);
  EXPECT_EQ(a.get(), b.get());
  const auto c = SoftTangentialRestitution::shared(chi, {-0.3, 0.25, -0.5});
  EXPECT_NE(a.get(), c.get());
  EXPECT_NE(a->moments(1.0).first, c->moments(1.0).first);
  const SoftTangentialRestitution fresh(chi, beta);
  EXPECT_EQ(a->moments(0.7).first, fresh.moments(0.7).first);
  EXPECT_EQ(a->flux_moments(0.7).second, fresh.flux_moments(0.7).second);
}

}  // namespace
