// Closed forms against the reference table of the theory notes (§1, q = 0.4) and Haff's limit.
#include <gtest/gtest.h>

#include "kinetic_theory/homogeneous_cooling.hpp"
#include "tests/test_support.hpp"

namespace kt = roughgas::kinetic_theory;

struct Row {
  double e, beta, q, r, lambda;
};

class ReferenceTable : public ::testing::TestWithParam<Row> {};

TEST_P(ReferenceTable, RatioAndSlowEigenvalue) {
  const Row row = GetParam();
  const auto k = kt::cooling_coefficients(row.e, row.beta, row.q);
  EXPECT_NEAR(kt::homogeneous_ratio(k), row.r, 5e-5);
  EXPECT_NEAR(kt::slow_eigenvalue(k), row.lambda, 5e-6);
  // lambda_- = A - B r (theory notes §1).
  EXPECT_NEAR(kt::slow_eigenvalue(k), k.A - k.B * kt::homogeneous_ratio(k), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    TheoryNotes, ReferenceTable,
    ::testing::Values(Row{0.8, -0.5, 0.4, 1.4471, 0.13787}, Row{0.8, 0.0, 0.4, 0.8460, 0.16929},
                      Row{0.8, 0.5, 0.4, 1.0429, 0.13865}, Row{0.8, 1.0, 0.4, 1.2445, 0.04010},
                      Row{0.9, 0.0, 0.4, 0.5738, 0.14067}, Row{1.0, 0.0, 0.4, 0.4000, 0.10204},
                      Row{0.8, 0.0, 2.0 / 3.0, 1.3874, 0.16675}),
    [](const ::testing::TestParamInfo<Row>& info) {
      return roughgas::testing::case_name({{"e", info.param.e}, {"beta", info.param.beta}, {"q", info.param.q}});
    });

TEST(HaffTime, SmoothLimitIsHaff1983) {
  const double e = 0.8, omega0 = 3.0;
  const auto k = kt::cooling_coefficients(e, -1.0, 0.4);
  EXPECT_NEAR(kt::haff_time(omega0, k), 6.0 / ((1 - e * e) * omega0), 1e-12);
  EXPECT_TRUE(std::isinf(kt::homogeneous_ratio(k)));
}

TEST(HaffTime, OmegaTauColumnOfTheTable) {
  EXPECT_NEAR(kt::haff_time(1.0, kt::cooling_coefficients(0.8, 0.0, 0.4)), 8.861, 5e-4);
  EXPECT_NEAR(kt::haff_time(1.0, kt::cooling_coefficients(0.8, 1.0, 0.4)), 37.41, 5e-3);
}

TEST(ContactValue, CarnahanStarling) {
  EXPECT_DOUBLE_EQ(kt::contact_value(0.0), 1.0);
  EXPECT_NEAR(kt::contact_value(0.0355), 1.095, 5e-4);  // theory notes §7 table
  EXPECT_NEAR(kt::contact_value(0.0549), 1.152, 5e-4);
}
