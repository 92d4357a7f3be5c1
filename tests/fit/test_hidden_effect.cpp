// The acceptance test of `roughgas fit` (docs/user/fit.md "Hidden-effect test"): measured-like data from
// DEM ensembles (compare/synthetic.hpp) with one effect of the library switched on but not
// declared, and a control with none. The fit, with the DEM as its inner model, must select the
// hidden effect (and nothing for the control), and the error after must be at most half the
// error before.
//
// Each case's strength is its stated detection threshold times a factor, 1 by default; the
// environment sets other cases: ROUGHGAS_HIDDEN_FACTOR (>= 1) and ROUGHGAS_HIDDEN_SEED (added
// to each case's seed), so any strength above the threshold and any seed can be checked;
// ROUGHGAS_HIDDEN_PROGRESS=1 prints the fit's progress (as roughgas fit does) to stderr.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fit/report.hpp"
#include "compare/synthetic.hpp"

using namespace roughgas;
using namespace roughgas::compare;
using namespace roughgas::fit;

namespace {

struct HiddenCase {
  std::string effect;  // empty: the control
  // The effect's settings at `factor` times the detection threshold.
  std::function<std::vector<std::pair<std::string, double>>(double factor)> settings;
  std::uint64_t seed;
  // Realizations averaged into the data (the scenario's 8 unless given): under g-jitter the
  // gas's coherent flow is one random number per realization, so 8 leave the truth itself at
  // rms 0.115 against the data (32 other realizations at the true values), near the halving bound.
  int data_realizations = 0;
  // The record, where the scenario's 6 s is too short for the effect's signature (data and fit).
  std::vector<std::string> run_settings = {};
  // The particle model of the data and of the fit's ensembles, and the ensembles' size (by
  // default four times the data's, twice for 16 realizations: their noise then adds a quarter (a
  // half) of the data's variance to the comparison).
  Model model = Model::dem;
  int fit_realizations = 32;
};

double env_number(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::stod(v) : fallback;
}

std::string case_name(const ::testing::TestParamInfo<HiddenCase>& info) {
  return info.param.effect.empty() ? "control" : info.param.effect;
}

// ctest shows the case by its effect rather than the parameter's bytes.
void PrintTo(const HiddenCase& c, std::ostream* os) { *os << (c.effect.empty() ? "control" : c.effect); }

class HiddenEffect : public ::testing::TestWithParam<HiddenCase> {};

TEST_P(HiddenEffect, FitSelectsItAndHalvesTheError) {
  const HiddenCase& c = GetParam();
  const double factor = env_number("ROUGHGAS_HIDDEN_FACTOR", 1.0);
  ASSERT_GT(factor, 0.0) << "ROUGHGAS_HIDDEN_FACTOR must be positive (below 1 is below the detection threshold)";
  const auto seed = c.seed + static_cast<std::uint64_t>(env_number("ROUGHGAS_HIDDEN_SEED", 0));
  const std::string config = std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml";

  std::vector<std::string> overrides = c.run_settings;
  overrides.push_back(fmt::format("initial.seed={}", seed));
  if (!c.effect.empty())
    for (const auto& [key, value] : c.settings(factor))
      overrides.push_back(fmt::format("effects.{}.{}={:.10g}", c.effect, key, value));
  const Scenario truth = load_scenario(config, overrides);
  SyntheticOptions so;
  so.model = c.model;
  so.realizations = c.data_realizations > 0 ? c.data_realizations : truth.run.realizations;
  const MeasuredData data = synthesize(truth, so);
  for (const auto& [name, column] : data.columns) ASSERT_EQ(column.size(), data.time().size()) << name;
  EXPECT_EQ(data.source.find(c.effect.empty() ? "effects" : c.effect), std::string::npos)
      << "the file must not declare the effect";

  // roughgas fit --model dem --set run.realizations=32 --set theory.dem_contact_face=true does the
  // same by hand (--model edmd --set run.realizations=1024 for the viscoelastic spheres).
  FitOptions o;
  o.model = c.model;
  o.progress = std::getenv("ROUGHGAS_HIDDEN_PROGRESS") != nullptr;
  std::vector<std::string> fit_overrides = c.run_settings;
  fit_overrides.push_back(fmt::format("run.realizations={}", c.fit_realizations));
  // The theory the fit corrects by DEM ensembles carries the DEM contact's own beta(chi): Walton's
  // rule with the scenario's beta_0 = 0.08 matches the DEM at mu = 0.5 only, and couples spin
  // more as mu grows where the DEM's contact (sticking at beta = -0.28) couples it less, so the
  // corrected theory's proposals swung between mu = 5 and mu = 0.3 (docs/user/fit.md "Hidden-effect test").
  // The EDMD's collision rule is that Walton rule itself.
  if (c.model == Model::dem) fit_overrides.push_back("theory.dem_contact_face=true");
  const Diagnosis d = diagnose(fit_scenario(data, load_scenario(config, fit_overrides)), data, o);
  std::string table;
  for (std::size_t i = 0; i < d.candidates.size(); ++i)
    table += fmt::format("  {} BIC {:.1f} rms {:.3f}\n", d.candidate_effects[i], d.candidates[i].bic,
                         d.candidates[i].rms_relative_error);
  const std::string report =
      fmt::format("{} (factor {}, seed {}): baseline BIC {:.1f} rms {:.3f}; selected [{}]; after {:.3f}\n{}",
                  c.effect.empty() ? "control" : c.effect, factor, seed, d.baseline.bic, d.baseline.rms_relative_error,
                  fmt::join(d.selected_effects, ", "), d.final_fit.rms_relative_error, table);
  std::printf("%s", report.c_str());
  if (c.effect.empty()) {
    EXPECT_TRUE(d.selected_effects.empty()) << report;
  } else {
    ASSERT_EQ(d.selected_effects, std::vector<std::string>{c.effect}) << report;
    EXPECT_LE(d.final_fit.rms_relative_error, 0.5 * d.baseline.rms_relative_error) << report;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Library, HiddenEffect,
    ::testing::Values(
        HiddenCase{"", {}, 101},
        HiddenCase{"air_drag_linear",
                   [](double f) {
                     return std::vector<std::pair<std::string, double>>{{"viscosity", 5e-3 * f}};
                   },
                   102},
        // 600 kg/m3 at C_D = 0.5: Newton drag ranks first by far on seeds 103 and 153. At 300 kg/m3
        // it passed on seed 103 only by Stokes drag entering first and
        // being eliminated beside it, and on seed 153 rolling resistance ranked first (README
        // "Hidden-effect test").
        HiddenCase{"air_drag_quadratic",
                   [](double f) {
                     return std::vector<std::pair<std::string, double>>{{"air_density", 600.0 * f}};
                   },
                   103},
        HiddenCase{"rolling_resistance",
                   [](double f) {
                     return std::vector<std::pair<std::string, double>>{{"coefficient", 0.2 * f}};
                   },
                   104},
        // Viscoelastic spheres, by the EDMD (eps(g_n) per impact, Brilliantov et al. 1996): its
        // ensembles run in seconds, so the data average 256 realizations and the fit's ensembles
        // 1024. The effect's signature is small beside the noise of one realization of 57 spheres:
        // a constant-e fit misses the data by 0.012-0.033 (the DEM's 16 realizations left the
        // truth itself near the halving bound). A window, not a threshold: below 1.5e-4 s the
        // spheres are nearly elastic over the record (at 1e-4 s seeds 105, 155 and 205 pass at
        // the bound, 0.012 -> 0.006, 0.014 -> 0.007, 0.015 -> 0.007; at 5e-5 s none, 0.009 -> 0.006
        // on 105); from 1.5e-4 s to 1.2e-3 s (factor 4) all three pass (at 3e-4 s, the strength
        // here, 0.021 -> 0.008, 0.007, 0.006; at 1.2e-3 s, with the correction's smoothing of
        // raised degree, 0.042 -> 0.008, 0.035 -> 0.008, 0.036 -> 0.006), though the impacts overdamp
        // there and e(g) flattens (docs/user/fit.md "Viscoelastic spheres: a window"). 12 s, 49 points; 2-4 min.
        HiddenCase{"velocity_dependent_restitution",
                   [](double f) {
                     return std::vector<std::pair<std::string, double>>{{"dissipation_time", 3e-4 * f}};
                   },
                   105,
                   256,
                   {"run.duration=12", "run.samples=49"},
                   Model::edmd,
                   1024},
        // Walls smoother and more elastic than the spheres: friction mu_w = 0.5 / (1 + 16 f). Found
        // because the walls' candidate starts where its grid puts it (a start inset from the
        // range alone sits at mu_w = 1e3, a thousandth of it). At mu_w = 0.5 / (1 + 8) seed 156 ranks the walls first
        // but does not halve the error: the baseline misses by about the noise (0.063); at this strength seeds 106 and
        // 156 pass.
        HiddenCase{"wall_dissipation",
                   [](double f) {
                     return std::vector<std::pair<std::string, double>>{
                         {"normal_restitution", 0.95}, {"friction_coefficient", 0.5 / (1.0 + 16.0 * f)}};
                   },
                   106},
        // g-jitter of a parabolic flight: rms 0.6 f m/s^2 (0.06 f g), correlation time 0.05 s.
        HiddenCase{
            "residual_acceleration",
            [](double f) {
              return std::vector<std::pair<std::string, double>>{{"acceleration", 0.6 * f}, {"correlation_time", 0.05}};
            },
            107, 16}),
    case_name);

// An effect the fit is not offered: DEM data with Newton drag at the Newton case's strength, fitted
// with candidates that leave out every sink on translation and spin (both drags and rolling
// resistance). No other effect may stand in for it, and the fit must say that nothing it was
// offered explains the data (diagnosis.json's unexplained_residual). A 4-s record and ensembles
// of 8 keep the DEM's cost down (the baseline misses by chi2/dof 374, far above 3): the baseline bends to e near 0.1
// and every trial is a full DEM ensemble.
TEST(UnofferedEffect, IsAnUnexplainedResidualNotAWrongEffect) {
  const std::string config = std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml";
  const auto seed = 103 + static_cast<std::uint64_t>(env_number("ROUGHGAS_HIDDEN_SEED", 0));
  const std::vector<std::string> record = {"run.duration=4", "run.samples=17"};
  std::vector<std::string> truth_settings = record;
  truth_settings.push_back(fmt::format("initial.seed={}", seed));
  truth_settings.push_back("effects.air_drag_quadratic.air_density=600");
  const Scenario truth = load_scenario(config, truth_settings);
  SyntheticOptions so;
  so.model = Model::dem;
  so.realizations = truth.run.realizations;
  const MeasuredData data = synthesize(truth, so);
  FitOptions o;
  o.model = Model::dem;
  o.candidates = {"velocity_dependent_restitution", "wall_dissipation", "residual_acceleration"};
  o.max_effects = 1;  // the first that lowers the BIC must already be found partial
  o.progress = std::getenv("ROUGHGAS_HIDDEN_PROGRESS") != nullptr;
  std::vector<std::string> fit_settings = record;
  fit_settings.push_back("run.realizations=8");
  fit_settings.push_back("theory.dem_contact_face=true");
  const Diagnosis d = diagnose(fit_scenario(data, load_scenario(config, fit_settings)), data, o);
  const std::string report = fmt::format(
      "baseline chi2/dof {:.2f} rms {:.3f}; selected [{}]; final chi2/dof {:.2f}\n{}", d.baseline.chi2_per_dof,
      d.baseline.rms_relative_error, fmt::join(d.selected_effects, ", "), d.final_fit.chi2_per_dof, warnings_text(d));
  std::printf("%s", report.c_str());
  EXPECT_TRUE(d.selected_effects.empty()) << report;
  ASSERT_TRUE(d.unexplained.has_value()) << report;
  EXPECT_GT(d.unexplained->chi2_per_dof, kUnexplainedChi2) << report;
}

}  // namespace
