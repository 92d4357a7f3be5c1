// Homogeneous cooling in a periodic box at low density against kinetic theory: Haff's law
// with the theory's tau, and the ratio T_r/T_t of the homogeneous cooling state (theory notes
// §1-2; for intermediate beta the reference is the DSMC value the notes tabulate).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "edmd/engine.hpp"
#include "kinetic_theory/homogeneous_cooling.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
namespace kt = roughgas::kinetic_theory;

struct CoolingCase {
  double e, beta;
  double ratio_reference;  // T_r/T_t the run should settle at
  double ratio_tolerance;  // relative
  double tau_tolerance;    // relative
  int particles;
};

class HomogeneousCooling : public ::testing::TestWithParam<CoolingCase> {};

TEST_P(HomogeneousCooling, FollowsHaffWithTheTheoryTauAndRatio) {
  const CoolingCase c = GetParam();
  // At phi = 0.02 and N = 8000 the box is about 11 mean free paths wide, below the 18 at which
  // the shear (vortex) instability sets in (theory notes §5f): the gas stays homogeneous.
  const double phi = 0.02, q = 0.4;
  const auto k = kt::cooling_coefficients(c.e, c.beta, q);
  const double r_theory = kt::homogeneous_ratio(k);
  const bool smooth = c.beta == -1.0;
  // Start in the Maxwellian HCS ratio so the transient is short.
  Scenario s = roughgas::testing::scenario_from(
      roughgas::testing::periodic_gas(c.particles, phi, c.e, c.beta, smooth ? 1.0 : r_theory, 1.0));
  const double n = s.particles.count / s.box.size.prod();
  const double temperature0 = 2.0 / 3.0 * s.initial.translational_energy;
  const double omega0 =
      kt::collision_frequency(n, s.particles.diameter, kt::contact_value(phi), temperature0, s.particles.mass);
  const double tau = kt::haff_time(omega0, k);
  s.run.duration = 2.0 * tau;  // T_t falls ninefold
  // Kinetic theory is for instantaneous collisions: switch the TC model off, which with the
  // default Hertz time would make about 2 omega t_c (here 2%) of the collisions elastic.
  s.edmd.collapse_time = 0.0;
  const Series series = edmd::run(s, 0);

  // Haff: sqrt(T_t0/T_t) = 1 + t/tau, a straight line in t.
  std::vector<double> t, y;
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    if (series.time[i] < 0.1 * tau) continue;  // skip the short transient
    t.push_back(series.time[i]);
    y.push_back(std::sqrt(series.translational_energy.front() / series.translational_energy[i]));
  }
  const auto line = roughgas::testing::fit_line(t, y);
  const double tau_measured = 1.0 / line.slope;
  std::printf("e = %.2f beta = %+.2f: tau theory %.5f s, EDMD %.5f s (%+.2f%%)\n", c.e, c.beta, tau, tau_measured,
              100 * (tau_measured / tau - 1));
  EXPECT_NEAR(tau_measured / tau, 1.0, c.tau_tolerance) << "tau theory " << tau << " s, EDMD " << tau_measured << " s";

  if (!smooth) {
    // Late-time ratio, averaged over the last quarter of the run.
    double ratio = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < series.time.size(); ++i)
      if (series.time[i] >= 1.5 * tau) {
        ratio += series.rotational_energy[i] / series.translational_energy[i];
        ++count;
      }
    ratio /= count;
    std::printf("e = %.2f beta = %+.2f: T_r/T_t EDMD %.4f, reference %.4f (%+.2f%%), Maxwellian theory %.4f\n", c.e,
                c.beta, ratio, c.ratio_reference, 100 * (ratio / c.ratio_reference - 1), r_theory);
    EXPECT_NEAR(ratio / c.ratio_reference, 1.0, c.ratio_tolerance) << "T_r/T_t = " << ratio;
  } else {
    EXPECT_DOUBLE_EQ(series.rotational_energy.back(), series.rotational_energy.front());
  }
}

// Tolerances from theory notes §1: ED vs theory within about 1% at beta = +-1; for beta = 0
// the Maxwellian ODE is 4% high in T_t, and its r (0.846, 0.574) exceeds DSMC's (0.798, 0.549).
INSTANTIATE_TEST_SUITE_P(TheoryNotesTable, HomogeneousCooling,
                         ::testing::Values(CoolingCase{0.8, -1.0, 0.0, 0.0, 0.015, 8000},     // Haff's smooth spheres
                                           CoolingCase{0.8, 1.0, 1.2445, 0.01, 0.015, 8000},  // perfectly rough
                                           CoolingCase{0.8, 0.0, 0.798, 0.04, 0.05, 8000},
                                           CoolingCase{0.9, 0.0, 0.549, 0.04, 0.05, 8000},
                                           CoolingCase{0.8, 0.5, 1.021, 0.04, 0.05, 8000}),
                         [](const ::testing::TestParamInfo<CoolingCase>& info) {
                           return roughgas::testing::case_name({{"e", info.param.e}, {"beta", info.param.beta}});
                         });
