// Every effect with an EDMD face against the DEM with the same effect on the drop57 box: the
// ensembles' energies agree within their standard errors. Frictionless spheres, so that the
// soft contact's tangential restitution (which emerges from its spring) is the rigid one's
// beta = -1 and the effect alone tells the models apart. Label effect_faces (CI).
#include <gtest/gtest.h>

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
  const compare::ModelResult dem = compare::run_model(s, Model::dem, 8, nullptr, false);
  const compare::ModelResult edmd = compare::run_model(s, Model::edmd, 32, nullptr, false);
  for (const char* observable : {"translational_energy", "rotational_energy"}) {
    const auto& a = dem.mean.at(observable);
    const auto& b = edmd.mean.at(observable);
    const auto& sa = dem.standard_error.at(observable);
    const auto& sb = edmd.standard_error.at(observable);
    for (std::size_t k = 2; k < a.size(); k += 2) {
      // 3 standard errors, and 1e-3 of the value for the DEM's time stepping where an energy
      // has no noise (the spins of smooth spheres under a drag decay alike in every run).
      EXPECT_LT(std::abs(b[k] - a[k]), 3.0 * std::hypot(sa[k], sb[k]) + 1e-3 * std::abs(a[k]))
          << observable << " at t = " << dem.time[k] << " s: DEM " << a[k] << " +- " << sa[k] << ", EDMD " << b[k]
          << " +- " << sb[k];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Drop57, EffectFace,
    ::testing::Values(FaceCase{"none", {}}, FaceCase{"air_drag_linear", {"effects.air_drag_linear.viscosity=0.02"}},
                      FaceCase{"steady_acceleration", {"effects.residual_acceleration.acceleration=0.05"}},
                      FaceCase{"jitter",
                               {"effects.residual_acceleration.acceleration=0.5",
                                "effects.residual_acceleration.correlation_time=0.05"}},
                      FaceCase{"rolling_resistance", {"effects.rolling_resistance.coefficient=0.05"}},
                      FaceCase{"torsional_friction", {"effects.torsional_friction.coefficient=0.5"}}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
