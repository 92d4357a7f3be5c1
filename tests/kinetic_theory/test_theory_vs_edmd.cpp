// Kinetic theory against the exact event-driven simulation of the same scenario: homogeneous
// cooling in a dilute periodic box, and the paper's walled drop-tower box.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "edmd/engine.hpp"
#include "kinetic_theory/box_model.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::haff_line;

namespace {

double late_ratio(const Series& s, double from) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < s.time.size(); ++i)
    if (s.time[i] >= from) {
      sum += s.rotational_energy[i] / s.translational_energy[i];
      ++n;
    }
  return sum / n;
}

}  // namespace

struct PeriodicCase {
  double e, beta;
  double mu;               // < 0: constant beta
  double ratio_tolerance;  // relative, EDMD against theory (theory notes §1: 1% at beta = +-1)
};

class TheoryVsEdmdPeriodic : public ::testing::TestWithParam<PeriodicCase> {};

// phi = 0.02, N = 8000 (the notes ask phi <= 0.05, N >= 5000; this box stays below the shear
// instability), TC model off, started at the theory's homogeneous ratio, run to 2 tau.
TEST_P(TheoryVsEdmdPeriodic, HaffTimeAndRatio) {
  const PeriodicCase c = GetParam();
  std::vector<std::string> set;
  if (c.mu >= 0) set = {"contact.tangential=\"coulomb\"", "contact.friction_coefficient=" + std::to_string(c.mu)};
  Scenario s =
      roughgas::testing::scenario_from(roughgas::testing::periodic_gas(8000, 0.02, c.e, c.beta, 1.0, 1.0), set);
  s.edmd.collapse_time = 0.0;
  const kinetic_theory::HomogeneousCooling h = kinetic_theory::BoxModel(s).homogeneous_cooling();
  const bool smooth = c.beta == -1.0;
  if (!smooth) s.initial.rotational_energy = h.ratio * s.initial.translational_energy;
  s.run.duration = 2.0 * h.haff_time;
  const Series theory = kinetic_theory::run(s);
  const Series edmd = edmd::run(s, 0);
  const double tau_theory = haff_line(theory.time, theory.translational_energy, 0.1 * h.haff_time, s.run.duration).tau;
  const double tau_edmd = haff_line(edmd.time, edmd.translational_energy, 0.1 * h.haff_time, s.run.duration).tau;
  std::printf("e = %.2f beta = %+.2f mu = %5.2f: tau theory %.5f s, EDMD %.5f s (%+.2f%%)", c.e, c.beta, c.mu,
              tau_theory, tau_edmd, 100 * (tau_edmd / tau_theory - 1));
  EXPECT_NEAR(tau_edmd / tau_theory, 1.0, 0.03);
  if (!smooth) {
    const double r_theory = late_ratio(theory, 1.5 * h.haff_time), r_edmd = late_ratio(edmd, 1.5 * h.haff_time);
    std::printf("; T_r/T_t theory %.4f, EDMD %.4f (%+.2f%%)", r_theory, r_edmd, 100 * (r_edmd / r_theory - 1));
    EXPECT_NEAR(r_edmd / r_theory, 1.0, c.ratio_tolerance);
  }
  std::printf("\n");
}

// Ratio tolerances: 1.5% at beta = 1; for intermediate beta the Maxwellian theory is known to
// sit above DSMC (theory notes §1: 0.846 vs 0.798 at e = 0.8, beta = 0, i.e. 6%; 0.574 vs 0.549
// at e = 0.9; 1.043 vs 1.021 at beta = 0.5; Walton e = 0.8, mu = 0.5: 1.003 vs 0.99-1.00 in DSMC,
// 0.970 in this EDMD).
INSTANTIATE_TEST_SUITE_P(Pairs, TheoryVsEdmdPeriodic,
                         ::testing::Values(PeriodicCase{0.8, -1.0, -1.0, 0.0}, PeriodicCase{0.8, 1.0, -1.0, 0.015},
                                           PeriodicCase{0.9, 0.0, -1.0, 0.06}, PeriodicCase{0.8, 0.5, -1.0, 0.04},
                                           PeriodicCase{0.8, 0.4, 0.5, 0.04}, PeriodicCase{0.9, 0.4, 0.2, 0.06}),
                         [](const ::testing::TestParamInfo<PeriodicCase>& info) {
                           return info.param.mu >= 0
                                      ? roughgas::testing::case_name(
                                            {{"e", info.param.e}, {"beta", info.param.beta}, {"mu", info.param.mu}})
                                      : roughgas::testing::case_name({{"e", info.param.e}, {"beta", info.param.beta}});
                         });

// The paper's box (30 x 30 x 40 cm, walls of the spheres' material but e_wall = 0.9), Walton
// friction: theory against an ensemble of 16 EDMD runs. The differences are reported in the
// README; the assertions bound them.
class TheoryVsEdmdBox : public ::testing::TestWithParam<const char*> {};

TEST_P(TheoryVsEdmdBox, CollisionRatioAndHaffTime) {
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/" + GetParam() + ".toml",
                                   {"output.collision_log=false"});
  const Series theory = kinetic_theory::run(s);
  const int realizations = 16;
  std::vector<double> e_t(theory.time.size(), 0.0), e_r(theory.time.size(), 0.0);
  double pp = 0, wall = 0;
  for (int k = 0; k < realizations; ++k) {
    const Series r = edmd::run(s, k);
    for (std::size_t i = 0; i < r.time.size(); ++i) {
      e_t[i] += r.translational_energy[i] / realizations;
      e_r[i] += r.rotational_energy[i] / realizations;
    }
    pp += r.collisions_particle.back() / realizations;
    wall += r.collisions_wall.back() / realizations;
  }
  const double window = 4.7;  // s of microgravity in the drop tower
  const double tau_theory = haff_line(theory.time, theory.translational_energy, 0.0, window).tau;
  const double tau_edmd = haff_line(theory.time, e_t, 0.0, window).tau;
  const double ratio_theory = theory.collisions_particle.back() / theory.collisions_wall.back();
  const double ratio_edmd = pp / wall;
  const double rot_theory = theory.rotational_energy.back() / theory.translational_energy.back();
  const double rot_edmd = e_r.back() / e_t.back();
  std::printf(
      "%s: tau theory %.3f s, EDMD %.3f s (%+.1f%%); N_pp/N_wall theory %.3f, EDMD %.3f (%+.1f%%); "
      "E_R/E_T at %.0f s theory %.3f, EDMD %.3f\n",
      GetParam(), tau_theory, tau_edmd, 100 * (tau_edmd / tau_theory - 1), ratio_theory, ratio_edmd,
      100 * (ratio_edmd / ratio_theory - 1), s.run.duration, rot_theory, rot_edmd);
  EXPECT_NEAR(ratio_edmd / ratio_theory, 1.0, 0.05);
  EXPECT_NEAR(tau_edmd / tau_theory, 1.0, 0.08);
}

INSTANTIATE_TEST_SUITE_P(DropTower, TheoryVsEdmdBox, ::testing::Values("drop57", "drop88"),
                         [](const ::testing::TestParamInfo<const char*>& info) { return std::string(info.param); });
