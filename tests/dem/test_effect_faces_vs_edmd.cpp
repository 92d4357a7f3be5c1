// Every effect with an EDMD face against the DEM with the same effect on the drop57 box: the
// energies of runs from the same initial states agree within the standard error of their
// differences. Frictionless spheres, so that the
// soft contact's tangential restitution (which emerges from its spring) is the rigid one's
// beta = -1 and the effect alone tells the models apart. Label effect_faces (CI).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "compare/comparison.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;

namespace {

struct FaceCase {
  const char* name;
  std::vector<std::string> overrides;
};

class EffectFace : public ::testing::TestWithParam<FaceCase> {};

TEST_P(EffectFace, EdmdMatchesTheDemWithinTheEnsembleErrors) {
  std::vector<std::string> overrides = {"contact.friction_coefficient=0",
                                        "contact.tangential=\"constant\"",
                                        "contact.tangential_restitution=-1",
                                        "wall.friction_coefficient=0",
                                        "wall.tangential=\"constant\"",
                                        "wall.tangential_restitution=-1",
                                        "run.duration=6",
                                        "run.samples=13",
                                        "run.spacing=\"linear\"",
                                        "output.histogram_times=[]",
                                        "output.snapshots=0"};
  for (const auto& o : GetParam().overrides) overrides.push_back(o);
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml", overrides);
  // The same initial states in both models (realization r of each): the difference of a pair of
  // runs is free of the spread of the initial states, and its scatter over the pairs is the test's
  // noise.
  const int pairs = 10;
  const compare::ModelResult dem = compare::run_model(s, Model::dem, pairs, nullptr, false);
  const compare::ModelResult edmd = compare::run_model(s, Model::edmd, pairs, nullptr, false);
  for (const char* observable : {"translational_energy", "rotational_energy"}) {
    const auto& a = dem.mean.at(observable);
    for (std::size_t k = 2; k < a.size(); k += 2) {
      double sum = 0.0, sum2 = 0.0;
      for (int r = 0; r < pairs; ++r) {
        const double d = edmd.runs[r].at(observable)[k] - dem.runs[r].at(observable)[k];
        sum += d;
        sum2 += d * d;
      }
      const double mean = sum / pairs;
      const double standard_error = std::sqrt(std::max(0.0, sum2 / pairs - mean * mean) / (pairs - 1));
      // 3 standard errors, and 1e-3 of the value for the DEM's time stepping where a difference
      // has no noise (the spins of smooth spheres under a drag decay alike in every run).
      EXPECT_LT(std::abs(mean), 3.0 * standard_error + 1e-3 * std::abs(a[k]))
          << observable << " at t = " << dem.time[k] << " s: DEM " << a[k] << ", EDMD - DEM " << mean << " +- "
          << standard_error;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Drop57, EffectFace,
    ::testing::Values(FaceCase{"none", {}}, FaceCase{"air_drag_linear", {"effects.air_drag_linear.viscosity=0.02"}},
                      FaceCase{"air_drag_quadratic", {"effects.air_drag_quadratic.air_density=100"}},
                      FaceCase{"steady_acceleration", {"effects.residual_acceleration.acceleration=0.05"}},
                      FaceCase{"jitter",
                               {"effects.residual_acceleration.acceleration=0.5",
                                "effects.residual_acceleration.correlation_time=0.05"}},
                      FaceCase{"rolling_resistance", {"effects.rolling_resistance.coefficient=0.05"}},
                      FaceCase{"torsional_friction", {"effects.torsional_friction.coefficient=0.5"}}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
