// The permanently driven steady state (compare/steady_state.hpp) of data/scenarios/driven57.toml:
// the drive's power against the dissipation the engines measure on their own (a conservation law
// of the steady state: what the walls put in, the collisions take out), the anisotropy along the
// drive axis, and the density profile's normalization and mirror symmetry under the antiphase drive.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "compare/comparison.hpp"
#include "compare/steady_state.hpp"
#include "core/model.hpp"
#include "edmd/engine.hpp"

using namespace roughgas;
using namespace roughgas::compare;

namespace {

Scenario driven57(const std::vector<std::string>& overrides = {}) {
  return load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/driven57.toml", overrides);
}

// In a steady state the window's energy changes by no more than its fluctuations: input equals
// dissipation within 3 standard errors of the realizations' paired difference, plus `tolerance`
// of the input for what a model's bookkeeping leaves out.
void expect_balance(const SteadyState& s, double tolerance, const char* model) {
  std::printf("%s driven57 steady state: drive %.4e +- %.1e W, dissipation %.4e +- %.1e W, difference %.2e +- %.1e W\n",
              model, s.drive_power.mean, s.drive_power.standard_error, s.dissipation_rate.mean,
              s.dissipation_rate.standard_error, s.imbalance.mean, s.imbalance.standard_error);
  ASSERT_GT(s.drive_power.mean, 0.0);
  EXPECT_LT(std::abs(s.imbalance.mean), 3.0 * s.imbalance.standard_error + tolerance * s.drive_power.mean);
  // The balance is not the trivial one: the window's input is many times the gas's energy.
  EXPECT_GT(s.drive_power.mean * (s.window_end - s.window_start), 5.0 * s.translational_energy.mean);
}

// EDMD: 16 realizations over the 5-10 s window. Its ledger is exact (each collision's loss summed,
// tests/edmd/test_driven_walls.cpp), so the tolerance covers what is left of the approach to the
// steady state alone: the theory's relaxation (about 1 s) leaves e^-5 of the initial 1.6 mJ offset
// at 5 s, 0.2 % of the window's input; 1 % allowed.
TEST(SteadyState, EdmdDrivePowerIsTheDissipationRate) {
  const Scenario s = driven57({"run.realizations=16"});
  const ModelResult r = run_model(s, Model::edmd, 16, nullptr, false, true);
  ASSERT_TRUE(r.steady_state);
  expect_balance(*r.steady_state, 0.01, "EDMD");
}

// DEM: 6 realizations of 6 s, the window 3-6 s, at the coarser time step of
// tests/dem/test_driven_walls.cpp. Its dissipation is the contacts' work on the relative motion
// less the elastic energy they hold, integrated with the time step: the walls' work alone closes
// to 1 % there, which the tolerance allows again.
TEST(SteadyState, DemDrivePowerIsTheDissipationRate) {
  const Scenario s = driven57({"run.duration=6", "run.samples=121", "output.snapshots=7", "compare.steady_start=3",
                               "dem.time_step_safety=0.04", "output.collision_log=false"});
  const ModelResult r = run_model(s, Model::dem, 6, nullptr, false, true);
  ASSERT_TRUE(r.steady_state);
  expect_balance(*r.steady_state, 0.01, "DEM");
}

// EDMD, 16 realizations: the drive axis is hotter than the others by many standard errors; the
// profile's mean is 1 (every centre within the walls' reach); under the antiphase drive, which
// moves both walls inward together, the profile is its own mirror image: the realizations' mean
// differences between mirrored bins have chi^2 below the 0.1 % point of chi^2 with 10 degrees of
// freedom, 29.59.
TEST(SteadyState, EdmdIsHotterAlongTheDriveAndMirrorSymmetricInDensity) {
  const Scenario s = driven57();
  const int realizations = 16;
  std::vector<Series> runs;
  for (int k = 0; k < realizations; ++k) runs.push_back(edmd::run(s, k));
  const SteadyState ensemble = measure_steady_state(s, runs);
  std::printf("EDMD driven57: T_x/T_other %.3f +- %.3f, E_R/E_T %.3f +- %.3f\n", ensemble.anisotropy.mean,
              ensemble.anisotropy.standard_error, ensemble.ratio.mean, ensemble.ratio.standard_error);
  EXPECT_GT(ensemble.anisotropy.mean - 1.0, 5.0 * ensemble.anisotropy.standard_error);
  double mean = 0.0;
  for (double p : ensemble.profile) mean += p / kProfileBins;
  EXPECT_NEAR(mean, 1.0, 1e-12);
  constexpr int pairs = kProfileBins / 2;
  std::vector<std::vector<double>> difference(pairs);
  for (const Series& run : runs) {
    const SteadyState one = measure_steady_state(s, {run});
    for (int b = 0; b < pairs; ++b) difference[b].push_back(one.profile[b] - one.profile[kProfileBins - 1 - b]);
  }
  double chi2 = 0.0;
  for (const auto& d : difference) {
    double sum = 0.0, squares = 0.0;
    for (double x : d) sum += x;
    const double m = sum / realizations;
    for (double x : d) squares += (x - m) * (x - m);
    chi2 += m * m / (squares / (realizations * (realizations - 1.0)));
  }
  std::printf("mirror asymmetry of the density profile: chi^2 = %.2f over %d pairs of bins\n", chi2, pairs);
  EXPECT_LT(chi2, 29.59);
  // The profile is not flat: the hot gas at the driven walls is thin there.
  EXPECT_LT(ensemble.profile.front() + 5.0 * ensemble.profile_standard_error.front(), 1.0);
}

}  // namespace

// A series without the engines' energy ledger (LAMMPS's run read back): the window's averages of
// its energies, and no drive power or dissipation rate (NaN, "-" in the report).
TEST(SteadyState, SeriesWithoutLedgerHasEnergiesButNoPower) {
  const Scenario s = driven57({"run.duration=1", "run.samples=3", "compare.steady_start=0.5"});
  Series r;
  r.time = {0.0, 0.5, 1.0};
  r.translational_energy = {1e-3, 2e-3, 2e-3};
  r.rotational_energy = {5e-4, 5e-4, 5e-4};
  r.translational_energy_components.assign(3, Eigen::Vector3d(1e-3, 5e-4, 5e-4) * (4.0 / 3.0));
  const SteadyState st = measure_steady_state(s, {r, r});
  EXPECT_DOUBLE_EQ(st.translational_energy.mean, 2e-3);
  EXPECT_DOUBLE_EQ(st.ratio.mean, 0.25);
  EXPECT_DOUBLE_EQ(st.anisotropy.mean, 2.0);
  EXPECT_TRUE(std::isnan(st.drive_power.mean));
  EXPECT_TRUE(std::isnan(st.dissipation_rate.mean));
}
