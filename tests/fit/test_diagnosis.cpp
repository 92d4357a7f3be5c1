// The fit-diagnose machinery on data whose generating model is known. (The acceptance test of the
// loop issue uses particle simulations; this one checks the statistics on the theory itself.)
#include <gtest/gtest.h>

#include <algorithm>
#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "fit/candidates.hpp"
#include "fit/correction.hpp"
#include "fit/gauss_newton.hpp"
#include "fit/report.hpp"
#include "fit/space_mapping.hpp"
#include "compare/synthetic.hpp"
#include "core/error.hpp"
#include "dem/impact.hpp"
#include "kinetic_theory/box_model.hpp"

using namespace roughgas;
using namespace roughgas::compare;
using namespace roughgas::fit;

namespace {

// These tests check the fit's statistics on data of the theory itself.
FitOptions theory_fit() {
  FitOptions o;
  o.model = Model::theory;
  return o;
}

Scenario box_scenario() {
  Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml");
  s.contact.tangential = s.wall.tangential = TangentialModel::constant;  // fast closed-form rates
  s.contact.tangential_restitution = s.wall.tangential_restitution = 0.2;
  s.wall = s.contact;
  s.data.file.clear();
  return s;
}

MeasuredData synthetic(const Scenario& truth, std::uint64_t seed, double noise = 0.02) {
  MeasuredData d = measured_data_header(truth, fmt::format("kinetic theory with {} % Gaussian noise", 100 * noise));
  std::vector<double> t;
  for (int k = 0; k <= 18; ++k) t.push_back(0.25 * k);
  const Series s = kinetic_theory::run(dem::with_dem_contact_face(truth), t);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  d.columns["time"] = t;
  for (auto [name, values] :
       {std::pair{"translational_energy", &s.translational_energy}, {"rotational_energy", &s.rotational_energy}}) {
    for (double v : *values) {
      d.columns[name].push_back(v * (1 + noise * g(rng)));
      d.columns[std::string(name) + "_sigma"].push_back(noise * v);
    }
  }
  return d;
}

}  // namespace

TEST(Diagnosis, FindsAHiddenRollingResistanceAndNothingInTheControl) {
  FitOptions o = theory_fit();
  o.candidates = {"rolling_resistance", "air_drag_linear", "wall_dissipation"};
  o.max_effects = 1;
  Scenario truth = box_scenario();
  truth.effects.push_back({"rolling_resistance", {{"coefficient", 0.05}}});
  const MeasuredData with_effect = synthetic(truth, 1);
  const Diagnosis d = diagnose(fit_scenario(with_effect, box_scenario()), with_effect, o);
  std::string table = fmt::format("baseline BIC {:.1f}\n", d.baseline.bic);
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    table += fmt::format("{} BIC {:.1f}:", d.candidate_effects[i], d.candidates[i].bic);
    for (const auto& p : d.candidates[i].fitted) table += fmt::format(" {}={:.4g}+-{:.2g}", p.key, p.value, p.sigma);
    table += "\n";
  }
  ASSERT_EQ(d.selected_effects, std::vector<std::string>{"rolling_resistance"}) << table;
  EXPECT_LT(d.final_fit.rms_relative_error, 0.5 * d.baseline.rms_relative_error);
  bool structured = false;
  for (const auto& s : d.baseline.structure) structured |= s.systematic;
  EXPECT_TRUE(structured) << "the baseline residual must show the missing effect";
  const double fitted = d.final_fit.fitted.back().value;
  EXPECT_EQ(d.final_fit.fitted.back().key, "effects.rolling_resistance.coefficient");
  EXPECT_NEAR(fitted, 0.05, 4 * d.final_fit.fitted.back().sigma + 0.005);

  const MeasuredData control = synthetic(box_scenario(), 2);
  const Diagnosis c = diagnose(fit_scenario(control, box_scenario()), control, o);
  EXPECT_TRUE(c.selected_effects.empty());
  EXPECT_NEAR(c.baseline.chi2_per_dof, 1.0, 0.6);  // 2 % noise, 2 % sigmas
}

// With [theory] dem_contact_face the fit's theory carries the DEM contact's beta(chi) (the DEM's
// surrogate in roughgas fit --model dem): data of that theory give back their e and mu. At this
// box's mu = 0.5 Walton's matched beta_0 = 0.08 stands in for it; their spin transfer differs in
// shape (the DEM contact sticks at beta = -0.28 and peaks at +0.27 in micro-slip).
TEST(Diagnosis, TheoryFitCarriesTheDemContactFace) {
  const Scenario truth = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml",
                                       {"theory.dem_contact_face=true"});
  const MeasuredData data = synthetic(truth, 3);
  Scenario start = fit_scenario(data, truth);
  start.contact.normal_restitution = 0.9;
  start.contact.friction_coefficient = 0.2;
  const FitResult r = fit_effects(start, data, {}, theory_fit());
  std::string table = fmt::format("chi2/dof {:.2f}:", r.chi2_per_dof);
  for (const auto& p : r.fitted) table += fmt::format(" {}={:.4g}+-{:.2g}", p.key, p.value, p.sigma);
  ASSERT_EQ(r.fitted[0].key, "contact.normal_restitution");
  ASSERT_EQ(r.fitted[1].key, "contact.friction_coefficient");
  EXPECT_NEAR(r.fitted[0].value, 0.8, 3 * r.fitted[0].sigma) << table;
  EXPECT_NEAR(r.fitted[1].value, 0.5, 3 * r.fitted[1].sigma) << table;
  EXPECT_NEAR(r.chi2_per_dof, 1.0, 0.6) << table;  // 2 % noise, 2 % sigmas
}

// A count's sigma is its column where the file has one (roughgas synthesize writes the ensemble's
// standard error), else Poisson over the N spheres: the residual in sigmas times that sigma is
// model - data.
TEST(Diagnosis, CollisionCountsAreWeightedByTheirSigmaColumnOrPoissonOverN) {
  const Scenario truth = box_scenario();
  MeasuredData data = synthetic(truth, 5);
  const Series s = kinetic_theory::run(dem::with_dem_contact_face(truth), data.time());
  for (double n : s.collisions_wall) data.columns["collisions_wall"].push_back(1.1 * n);
  const auto check = [&](const std::function<double(double)>& sigma_of) {
    const FitResult r = fit_effects(fit_scenario(data, truth), data, {}, theory_fit());
    const std::vector<double>& counts = data["collisions_wall"];
    for (std::size_t i = 0; i < counts.size(); ++i)
      EXPECT_NEAR(r.residual.at("collisions_wall")[i] * sigma_of(counts[i]),
                  r.prediction.at("collisions_wall")[i] - counts[i], 1e-9 * (1 + counts[i]));
  };
  check([&](double n) { return std::sqrt((n + 1) / data.particles); });
  data.columns["collisions_wall_sigma"] = std::vector<double>(data.time().size(), 0.05);
  check([](double) { return 0.05; });
}

// The baseline's second start moves e and mu, and the tangential restitution only where it is a
// fitted parameter: Walton's sticking beta_0 stays unless --free names it, and naming it is an
// error where the inner model does not read it.
TEST(Diagnosis, SecondContactStartMovesTheStickingRestitutionOnlyWhereItIsFitted) {
  Scenario coulomb = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml");
  ASSERT_EQ(coulomb.contact.tangential, TangentialModel::coulomb);
  FitOptions edmd;
  edmd.model = Model::edmd;
  const Scenario other = second_contact_start(coulomb, edmd);
  EXPECT_EQ(other.contact.normal_restitution, 0.95);      // from the declared 0.8
  EXPECT_EQ(other.contact.friction_coefficient, 0.15);    // from 0.5
  EXPECT_EQ(other.contact.tangential_restitution, 0.08);  // the declared beta_0
  EXPECT_EQ(holding_sticking_restitution(coulomb, edmd).fixed.at("contact.tangential_restitution"), 0.08);
  FitOptions freed = edmd;
  freed.freed.insert("contact.tangential_restitution");
  EXPECT_EQ(second_contact_start(coulomb, freed).contact.tangential_restitution, -0.3);
  EXPECT_FALSE(holding_sticking_restitution(coulomb, freed).fixed.count("contact.tangential_restitution"));
  FitOptions dem = freed;
  dem.model = Model::dem;
  EXPECT_THROW(holding_sticking_restitution(coulomb, dem), InputError);
  Scenario faced = coulomb;
  faced.theory.dem_contact_face = true;
  FitOptions theory = theory_fit();
  theory.freed = freed.freed;
  EXPECT_THROW(holding_sticking_restitution(faced, theory), InputError);
  EXPECT_EQ(second_contact_start(coulomb, theory).contact.tangential_restitution, -0.3);
  FitOptions both = freed;
  both.fixed["contact.tangential_restitution"] = 0.1;
  EXPECT_THROW(holding_sticking_restitution(coulomb, both), InputError);
  FitOptions other_key;
  other_key.freed.insert("contact.normal_restitution");
  EXPECT_THROW(holding_sticking_restitution(coulomb, other_key), InputError);
  Scenario constant = coulomb;
  constant.contact.tangential = TangentialModel::constant;
  EXPECT_EQ(second_contact_start(constant, FitOptions{}).contact.tangential_restitution,
            -0.3);  // fitted: the other side
}

// --free contact.tangential_restitution fits Walton's sticking beta_0 with e and mu: theory data
// at beta_0 = -0.2 give it back from the scenario's 0.4, and e and mu with it (the three enter the Walton averages
// apart: theory notes section 3, eta_0 and K). At 2 % noise on 19 points mu and beta_0 trade off (+-0.34 and +-0.5):
// 0.2 % noise, as of the 256-realization ensembles the EDMD data are made of, separates them.
TEST(Diagnosis, TheoryFitRecoversWaltonsStickingRestitution) {
  Scenario truth = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml");
  truth.data.file.clear();
  truth.contact.tangential_restitution = -0.2;
  truth.contact.friction_coefficient = 0.3;
  truth.wall = truth.contact;
  const MeasuredData data = synthetic(truth, 4, 0.002);
  const Scenario start =
      fit_scenario(data, load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml"));
  ASSERT_EQ(start.contact.tangential_restitution, 0.4);
  FitOptions o = theory_fit();
  o.freed.insert("contact.tangential_restitution");
  const FitResult r = fit_effects(start, data, {}, o);
  std::string table = fmt::format("chi2/dof {:.2f}:", r.chi2_per_dof);
  for (const auto& p : r.fitted) table += fmt::format(" {}={:.4g}+-{:.2g}", p.key, p.value, p.sigma);
  std::printf("%s\n", table.c_str());
  ASSERT_EQ(r.fitted.size(), 5u) << table;
  ASSERT_EQ(r.fitted[2].key, "contact.tangential_restitution") << table;
  EXPECT_NEAR(r.fitted[0].value, 0.8, 3 * r.fitted[0].sigma + 0.002) << table;
  EXPECT_NEAR(r.fitted[1].value, 0.3, 3 * r.fitted[1].sigma + 0.01) << table;
  EXPECT_NEAR(r.fitted[2].value, -0.2, 3 * r.fitted[2].sigma + 0.01) << table;
  EXPECT_LT(r.fitted[2].sigma, 0.15) << table;  // identified, not merely within a wide error
  EXPECT_NEAR(r.chi2_per_dof, 1.0, 0.6) << table;
}

// The refinement's guard against trials decades from the data (Stokes drag at four times the
// hidden-effect test's strength proposed an initial spin energy of 1e27 J): the data's first
// energies, brought to 3D by the observed degrees of freedom, bound the trial's within 1e3.
TEST(Diagnosis, TrialEnergiesFarFromTheDataAreImplausible) {
  MeasuredData data = synthetic(box_scenario(), 4);
  data.observed_translational_dof = 2;  // a camera's plane: 2 of the 3 translational dof
  const double translational = data["translational_energy"].front() * 1.5,
               rotational = data["rotational_energy"].front() * 3.0 / data.observed_rotational_dof;
  Scenario s = fit_scenario(data, std::nullopt);
  ASSERT_DOUBLE_EQ(s.initial.translational_energy, translational);
  EXPECT_TRUE(plausible_initial_energies(s, data));
  s.initial.translational_energy = 999 * translational;
  EXPECT_TRUE(plausible_initial_energies(s, data));
  s.initial.translational_energy = 1001 * translational;
  EXPECT_FALSE(plausible_initial_energies(s, data));
  s.initial.translational_energy = 0.99e-3 * translational;
  EXPECT_FALSE(plausible_initial_energies(s, data));
  s.initial.translational_energy = translational;
  s.initial.rotational_energy = 1e27;
  EXPECT_FALSE(plausible_initial_energies(s, data));
  s.initial.rotational_energy = 1.01e-3 * rotational;
  EXPECT_TRUE(plausible_initial_energies(s, data));
  data.columns.erase("rotational_energy");  // a spin the data do not measure is not bounded
  s.initial.rotational_energy = 1e27;
  EXPECT_TRUE(plausible_initial_energies(s, data));
}

// The space mapping's secant is linear in the solver's internal coordinates (a logit for a
// bounded parameter, a log for an energy): 0 at the point the correction was measured at, 1 at
// the trial, in between for a point between them, clamped beyond.
TEST(Diagnosis, SecantPositionIsTheProjectionOnTheStepInInternalCoordinates) {
  const FittedParameter e{"contact.normal_restitution", 0.8, 0.0, 0.0, 1.0};
  const FittedParameter energy{"initial.translational_energy", 1e-3, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  EnsembleCorrection::Secant secant{{e, energy}, {e, energy}, {}};
  secant.to[0].value = 0.5;   // logit 1.386 -> 0
  secant.to[1].value = 4e-3;  // log: + ln 4
  Scenario s = box_scenario();
  s.contact.normal_restitution = 0.8;
  s.initial.translational_energy = 1e-3;
  EXPECT_NEAR(secant_position(secant, s), 0.0, 1e-12);
  s.contact.normal_restitution = 0.5;
  s.initial.translational_energy = 4e-3;
  EXPECT_NEAR(secant_position(secant, s), 1.0, 1e-12);
  s.contact.normal_restitution = 1 / (1 + std::exp(-0.5 * std::log(4.0)));  // halfway in logit
  s.initial.translational_energy = 2e-3;                                    // halfway in log
  EXPECT_NEAR(secant_position(secant, s), 0.5, 1e-12);
  s.initial.translational_energy = 1e-3;  // half of the step along one of its two equal components
  EXPECT_NEAR(secant_position(secant, s), 0.25, 1e-12);
  s.contact.normal_restitution = 0.01;
  s.initial.translational_energy = 1.0;
  EXPECT_DOUBLE_EQ(secant_position(secant, s), 2.0);
}

// The fallback's Gauss-Newton on a residual with a known minimum: Haff's law T(t) = T0/(1 +
// t/tau)^2 (Haff, J. Fluid Mech. 134, 401 (1983)) against points made from it at T0 = 1e-3 J and
// tau = 0.8 s, in x = (ln T0, ln tau), from 0.3 away in each. A third coordinate the residual
// does not see must not move, and where the residual cannot be evaluated (just above the start
// in T0, so the first difference there is one-sided) it still converges.
TEST(Diagnosis, DifferenceGaussNewtonFindsHaffsLawFromItsOwnPoints) {
  const double t0 = 1e-3, tau = 0.8;
  std::vector<double> times;
  for (int k = 0; k <= 24; ++k) times.push_back(0.25 * k);
  const auto haff = [&](double energy, double time_scale, double t) {
    return energy / std::pow(1 + t / time_scale, 2);
  };
  int calls = 0, failed = 0;
  const auto residual = [&](const Eigen::VectorXd& x, const std::string&) -> std::optional<Eigen::VectorXd> {
    ++calls;
    if (x[0] > std::log(t0) + 0.31) {  // "the theory fails there"
      ++failed;
      return std::nullopt;
    }
    Eigen::VectorXd r(static_cast<Eigen::Index>(times.size()));
    for (std::size_t i = 0; i < times.size(); ++i) {
      const double truth = haff(t0, tau, times[i]);
      r[static_cast<Eigen::Index>(i)] = (haff(std::exp(x[0]), std::exp(x[1]), times[i]) - truth) / (0.01 * truth);
    }
    return r;
  };
  Eigen::VectorXd x0(3);
  x0 << std::log(t0) + 0.3, std::log(tau) - 0.3, 0.7;
  const DifferenceGaussNewton fit = difference_gauss_newton(x0, *residual(x0, "start"), residual, 1.0 / 16, 40);
  EXPECT_NEAR(fit.x[0], std::log(t0), 1e-4);
  EXPECT_NEAR(fit.x[1], std::log(tau), 1e-4);
  EXPECT_DOUBLE_EQ(fit.x[2], 0.7);
  EXPECT_LT(fit.objective, 1e-6);
  EXPECT_LE(fit.evaluations, 40);
  EXPECT_EQ(fit.evaluations + 1, calls);
  EXPECT_GE(failed, 1);
}

// The correction's smoothing (fit/correction.cpp, correction): a cubic where a cubic is within
// the noise, and the lowest degree that is where it is not. Noise drawn from a seeded normal
// distribution; the curves are analytic, so the bias left is known.
TEST(Diagnosis, CorrectionSmoothingRaisesItsDegreeOnlyWhereTheCubicIsBiased) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> x, cubic, wavy, noise;
  for (int i = 0; i < 49; ++i) {
    const double xi = std::log1p(static_cast<double>(i));  // ln(1 + t/t1) on the data's 49 times
    const double sigma = i == 0 ? 0.0 : 0.005;
    x.push_back(xi);
    noise.push_back(sigma);
    cubic.push_back(0.1 - 0.05 * xi + 0.02 * xi * xi - 0.003 * xi * xi * xi + sigma * normal(rng));
    // A transient a cubic in ln t cannot follow (the EDMD's viscoelastic gas against the theory's).
    wavy.push_back(0.15 * std::exp(-xi * xi) * std::sin(3 * xi) + sigma * normal(rng));
  }
  const auto [d_cubic, c_cubic] = smoothing_polynomial(x, cubic, noise);
  EXPECT_EQ(d_cubic, 3);
  EXPECT_NEAR(c_cubic[3], -0.003, 0.002);
  const auto [d_wavy, c_wavy] = smoothing_polynomial(x, wavy, noise);
  EXPECT_GT(d_wavy, 3);
  EXPECT_LT(d_wavy, 8);
  double chi2 = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    double fitted = 0;
    for (int k = 0; k <= d_wavy; ++k) fitted += c_wavy[k] * std::pow(x[i], k);
    chi2 += std::pow((wavy[i] - fitted) / noise[i], 2);
  }
  EXPECT_LT(chi2 / (48 - d_wavy - 1), 4.0) << "degree " << d_wavy;
  std::printf("wavy: degree %d, chi2/dof %.2f\n", d_wavy, chi2 / (48 - d_wavy - 1));
  // Without noise (one realization) there is nothing to judge the bias by: the cubic.
  const auto [d_silent, c_silent] = smoothing_polynomial(x, wavy, std::vector<double>(x.size(), 0.0));
  EXPECT_EQ(d_silent, 3);
}

namespace {

// EDMD data of the hidden-effect box and an EDMD fit's start of two realizations on it.
struct EdmdTrialCase {
  MeasuredData data;
  FitOptions options;
  Scenario start;
};
EdmdTrialCase edmd_trial_case() {
  const Scenario truth = box_scenario();
  EdmdTrialCase c{synthetic(truth, 6), {}, {}};
  c.options.model = Model::edmd;
  c.start = fit_scenario(c.data, truth);
  c.start.run.realizations = 2;
  return c;
}

}  // namespace

// A trial of the particle fit whose EDMD realization takes over 100 times the events of one at the
// point it starts from is rejected (not evaluable), not waited for; within that budget it is the
// particle model there, its scenario without the budget.
TEST(Diagnosis, ATrialBeyondItsEventBudgetIsRejected) {
  const auto [data, o, start] = edmd_trial_case();
  const std::vector<FittedParameter> at{{"contact.normal_restitution", 0.8, 0.0, 0.0, 1.0}};
  FitResult around = particle_fit_at(start, at, data, o);
  ASSERT_GT(around.correction.steps, 100.0);
  const std::vector<FittedParameter> elastic{{"contact.normal_restitution", 0.99, 0.0, 0.0, 1.0}};
  const std::optional<FitResult> within = particle_trial(around, elastic, data, o);
  ASSERT_TRUE(within.has_value());
  EXPECT_EQ(within->scenario.edmd.max_events, 0);
  EXPECT_GT(within->correction.steps, around.correction.steps);  // more elastic spheres collide more
  around.correction.steps = within->correction.steps / 101.0;
  EXPECT_FALSE(particle_trial(around, elastic, data, o).has_value());
}

// Two refined fits are compared on the same fresh seeds, ensemble by ensemble: the paired
// difference's mean and standard error (by hand: differences 3, 5, 1, 7 give 4 +- sqrt(20/3)/2),
// an ensemble only one fit can evaluate decides against it, and one neither can is left out.
// The m-th fresh ensemble depends on m alone, so a fit against itself differs by nothing.
TEST(Diagnosis, FreshEnsemblesComparePairedSeedBySeed) {
  const BicGap gap = paired_gap(FreshBic{{10, 20, 30, 40}}, FreshBic{{13, 25, 31, 47}});
  EXPECT_DOUBLE_EQ(gap.mean, 4.0);
  EXPECT_NEAR(gap.standard_error, std::sqrt(20.0 / 3.0) / 2.0, 1e-12);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(paired_gap(FreshBic{{10, 20, 30}}, FreshBic{{12, inf, 33}}).mean, inf);
  const BicGap neither = paired_gap(FreshBic{{10, inf, 30}}, FreshBic{{12, inf, 33}});
  EXPECT_DOUBLE_EQ(neither.mean, 2.5);
  EXPECT_EQ(paired_gap(FreshBic{{10}}, FreshBic{{12}}).standard_error, inf);  // one pair has no spread

  const auto [data, o, start] = edmd_trial_case();
  const FitResult at = particle_fit_at(start, {{"contact.normal_restitution", 0.8, 0.0, 0.0, 1.0}}, data, o);
  const FreshBic three = fresh_bic(at, data, o, 3), two = fresh_bic(at, data, o, 2);
  ASSERT_EQ(three.bic.size(), 3u);
  EXPECT_EQ(two.bic[0], three.bic[0]);
  EXPECT_EQ(two.bic[1], three.bic[1]);
  EXPECT_NE(three.bic[0], three.bic[1]);  // other seeds, other noise
  const BicGap itself = paired_gap(three, fresh_bic(at, data, o, 3));
  EXPECT_EQ(itself.mean, 0.0);
  EXPECT_EQ(itself.standard_error, 0.0);
}

// The particle-model fit (trust-region space mapping) on data made by the same particle model at
// known parameters: it must give them back within their uncertainties. EDMD ensembles of the
// hidden-effect box, the data's seeds other than the fit's.
TEST(Diagnosis, ParticleModelFitRecoversTheGeneratingParameters) {
  const std::string config = std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml";
  const Scenario truth = load_scenario(config, {"initial.seed=31", "run.realizations=16"});
  SyntheticOptions so;
  so.model = Model::edmd;
  so.realizations = 16;
  const MeasuredData data = synthesize(truth, so);
  FitOptions o;
  o.model = Model::edmd;
  Scenario start = fit_scenario(data, load_scenario(config, {"run.realizations=16"}));
  start.contact.normal_restitution = 0.9;  // away from the truth (0.8, 0.5)
  start.contact.friction_coefficient = 0.2;
  const FitResult r = fit_effects(start, data, {}, o);
  std::string table =
      fmt::format("chi2/dof {:.2f}, fresh ensemble {:.2f}:", r.chi2_per_dof, r.verification.chi2_per_dof);
  for (const auto& p : r.fitted) table += fmt::format(" {}={:.4g}+-{:.2g}", p.key, p.value, p.sigma);
  std::printf("%s\n", table.c_str());
  ASSERT_EQ(r.fitted[0].key, "contact.normal_restitution");
  ASSERT_EQ(r.fitted[1].key, "contact.friction_coefficient");
  EXPECT_NEAR(r.fitted[0].value, truth.contact.normal_restitution, 3 * r.fitted[0].sigma + 0.005) << table;
  EXPECT_NEAR(r.fitted[1].value, truth.contact.friction_coefficient, 3 * r.fitted[1].sigma + 0.02) << table;
  EXPECT_LT(r.verification.chi2_per_dof, 3.0) << table;
}

TEST(NoiseModel, GeneralizedChi2OfAnAutoregressiveNoiseIsTheTridiagonalForm) {
  // For C_ij = rho^|i-j| the inverse is tridiagonal: z^T C^{-1} z = (sum z_i^2 + rho^2 sum_{1<i<n}
  // z_i^2 - 2 rho sum z_i z_{i+1}) / (1 - rho^2) (the AR(1) likelihood).
  const int n = 30;
  const double rho = 0.8;
  EnsembleCorrection c;
  c.realizations = 32;
  c.noise_correlation.resize(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) c.noise_correlation(i, j) = std::pow(rho, std::abs(i - j));
  c.noise_spread.assign(n, 0.0);  // no model noise
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> z(n), sigma(n, 1.0);
  for (auto& v : z) v = g(rng);
  double sum = 0, inner = 0, lag = 0;
  for (int i = 0; i < n; ++i) {
    sum += z[i] * z[i];
    if (i > 0 && i < n - 1) inner += z[i] * z[i];
    if (i + 1 < n) lag += z[i] * z[i + 1];
  }
  EXPECT_NEAR(generalized_chi2(z, sigma, &c), (sum + rho * rho * inner - 2 * rho * lag) / (1 - rho * rho), 1e-9);
  // The model's own noise: R realizations of spread s add s^2/R to every (co)variance.
  c.noise_spread.assign(n, std::sqrt(32.0));  // s^2/R = sigma^2: the covariance doubles
  EXPECT_NEAR(generalized_chi2(z, sigma, &c), 0.5 * (sum + rho * rho * inner - 2 * rho * lag) / (1 - rho * rho), 1e-9);
  EXPECT_DOUBLE_EQ(generalized_chi2(z, sigma, nullptr), sum);
}

TEST(NoiseModel, ShrinkageRemovesSpuriousCorrelationAndKeepsARealOne) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  const int m = 32, n = 50;
  // Independent points: the sample correlations are noise of order 1/sqrt(m) and go.
  Eigen::MatrixXd independent(m, n);
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < n; ++j) independent(k, j) = g(rng);
  const Eigen::MatrixXd a = shrunk_correlation(independent);
  EXPECT_LT((a - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 0.1);
  // One common fluctuation with a little noise (correlation 0.99 between every pair): kept but for
  // the intensity's own estimate, Var(x_i x_j) ~ 2/m over r^2 ~ 1, so about 0.99 (1 - 2/m).
  Eigen::MatrixXd common(m, n);
  for (int k = 0; k < m; ++k) {
    const double shared = g(rng);
    for (int j = 0; j < n; ++j) common(k, j) = shared + 0.1 * g(rng);
  }
  const Eigen::MatrixXd b = shrunk_correlation(common);
  EXPECT_NEAR(b(0, n - 1), 0.99 * (1 - 2.0 / m), 0.03);
  EXPECT_DOUBLE_EQ(b(3, 3), 1.0);
  // A point without spread (t = 0) is independent of the rest.
  common.col(0).setZero();
  const Eigen::MatrixXd c = shrunk_correlation(common);
  EXPECT_DOUBLE_EQ(c(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(c(0, 0), 1.0);
}

// Data with an effect the fit is not offered: theory data with Newton drag of a dense gas
// (600 kg/m3, the hidden-effect test's strength), fitted with candidates that cannot stand in for
// it. Nothing may be selected, and diagnosis.json's unexplained_residual must say where the
// model misses and by how much; with the drag offered, it is found and nothing is unexplained.
TEST(Diagnosis, AnEffectTheFitIsNotOfferedIsAnUnexplainedResidual) {
  Scenario truth = box_scenario();
  truth.effects.push_back(
      {"air_drag_quadratic", {{"air_density", 600.0}, {"drag_coefficient", 0.5}, {"moment_coefficient", 0.35}}});
  const MeasuredData data = synthetic(truth, 6);
  FitOptions o = theory_fit();
  o.candidates = {"velocity_dependent_restitution", "wall_dissipation"};
  const Diagnosis d = diagnose(fit_scenario(data, box_scenario()), data, o);
  std::string table = fmt::format("baseline chi2/dof {:.2f}, final {:.2f}, selected [{}]\n", d.baseline.chi2_per_dof,
                                  d.final_fit.chi2_per_dof, fmt::join(d.selected_effects, ", "));
  for (std::size_t i = 0; i < d.candidates.size(); ++i)
    table += fmt::format("  {} BIC {:.1f} chi2/dof {:.2f}\n", d.candidate_effects[i], d.candidates[i].bic,
                         d.candidates[i].chi2_per_dof);
  EXPECT_TRUE(d.selected_effects.empty()) << table;
  ASSERT_TRUE(d.unexplained.has_value()) << table;
  EXPECT_GT(d.unexplained->chi2_per_dof, kUnexplainedChi2);
  ASSERT_FALSE(d.unexplained->observables.empty());
  for (const ObservableExcess& e : d.unexplained->observables) {
    EXPECT_GT(e.chi2_per_point, 1.0) << e.observable;
    EXPECT_LE(e.window_start, e.window_end) << e.observable;
    EXPECT_GE(e.window_points, 1) << e.observable;
  }
  const std::string text = warnings_text(d);
  std::printf("%s%s", table.c_str(), text.c_str());
  EXPECT_EQ(text.rfind("UNEXPLAINED RESIDUAL", 0), 0u) << text;

  o.candidates.push_back("air_drag_quadratic");
  const Diagnosis found = diagnose(fit_scenario(data, box_scenario()), data, o);
  EXPECT_EQ(found.selected_effects, std::vector<std::string>{"air_drag_quadratic"});
  EXPECT_FALSE(found.unexplained.has_value());
}

// What the user reads decides: a fit is better only at a lower chi2/dof and an rms error no
// higher, by a fresh ensemble where both have one (particle models), else by the fit itself.
TEST(Diagnosis, AFitIsBetterOnlyWhereChi2AndErrorAreNotWorse) {
  FitResult without, with;
  without.chi2_per_dof = 2.0, without.rms_relative_error = 0.05;
  with.chi2_per_dof = 1.0, with.rms_relative_error = 0.04;
  EXPECT_TRUE(fits_better(with, without));
  with.rms_relative_error = 0.06;
  EXPECT_FALSE(fits_better(with, without));
  with.rms_relative_error = 0.04;
  with.verification = {true, 3.0, 0.04};  // the fresh ensemble says worse
  without.verification = {true, 2.5, 0.05};
  EXPECT_FALSE(fits_better(with, without));
  with.verification.chi2_per_dof = 2.4;
  EXPECT_TRUE(fits_better(with, without));
}

// The default inner model: the EDMD for a hard-sphere law up to kAutoEdmdParticles spheres, the
// theory where the law is the DEM contact's or the gas too large.
TEST(Diagnosis, TheDefaultInnerModelIsTheEdmdWhereItRunsTheLaw) {
  Scenario s = box_scenario();
  EXPECT_EQ(default_inner_model(s).first, Model::edmd);
  EXPECT_EQ(with_inner_model(s, FitOptions{}).model, Model::edmd);
  EXPECT_EQ(with_inner_model(s, theory_fit()).model, Model::theory);
  s.particles.count = kAutoEdmdParticles + 1;
  EXPECT_EQ(default_inner_model(s).first, Model::theory);
  s = box_scenario();
  s.theory.dem_contact_face = true;
  EXPECT_EQ(default_inner_model(s).first, Model::theory);
}

// An effect hidden behind another: theory data with rolling resistance (0.06) and a Stokes drag
// (3e-4 Pa s) too weak to show beside it at 2 % noise. The drag alone stands in for much of the
// rolling resistance (significant in the first round); beside it the data lean toward it without
// deciding (BIC 53.3 against 56.2). At 0.05 the drag alone comes within the threshold of the
// rolling resistance, and the two are a tie of the ranking instead. The fit must not keep silent
// about an effect that is there: a tie "beside" names it, with the BIC with and without it.
TEST(Diagnosis, AnEffectTheDataCannotDecideBesideTheSelectedIsATie) {
  FitOptions o = theory_fit();
  o.candidates = {"rolling_resistance", "air_drag_linear"};
  Scenario truth = box_scenario();
  truth.effects.push_back({"rolling_resistance", {{"coefficient", 0.06}}});
  truth.effects.push_back({"air_drag_linear", {{"viscosity", 3e-4}}});
  const MeasuredData data = synthetic(truth, 1);
  const Diagnosis d = diagnose(fit_scenario(data, box_scenario()), data, o);
  const std::string text = warnings_text(d);
  std::printf("%s", text.c_str());
  ASSERT_EQ(d.selected_effects, std::vector<std::string>{"rolling_resistance"}) << text;
  const auto beside = std::find_if(d.ties.begin(), d.ties.end(), [](const Tie& t) { return t.where == "beside"; });
  ASSERT_NE(beside, d.ties.end()) << text;
  EXPECT_EQ(beside->effects, (std::vector<std::string>{"rolling_resistance", "air_drag_linear"}));
  ASSERT_EQ(beside->bic.size(), 2u);
  EXPECT_LT(beside->bic[1], beside->bic[0]);                       // the data lean toward it
  EXPECT_LE(beside->bic[0] - beside->bic[1], o.significance_bic);  // without deciding
  const auto alone = std::find(d.candidate_effects.begin(), d.candidate_effects.end(), "air_drag_linear");
  ASSERT_NE(alone, d.candidate_effects.end());
  EXPECT_GT(d.candidate_reference_bic - d.candidates[alone - d.candidate_effects.begin()].bic, o.significance_bic);
  EXPECT_NE(text.find("cannot tell whether air_drag_linear acts beside rolling_resistance"), std::string::npos);
}

// Two sinks the energies cannot tell apart: theory data with rolling resistance (0.05) fit as well
// with Newton drag (BIC 50.0 against 50.5, 2 % noise). The fit must not drop one silently: the
// selected effect comes with a tie that names the true one and gives each one's evidence.
TEST(Diagnosis, DegenerateEffectsAreReportedAsATie) {
  FitOptions o = theory_fit();
  o.candidates = {"rolling_resistance", "air_drag_quadratic"};
  o.max_effects = 1;
  Scenario truth = box_scenario();
  truth.effects.push_back({"rolling_resistance", {{"coefficient", 0.05}}});
  const MeasuredData data = synthetic(truth, 1);
  const Diagnosis d = diagnose(fit_scenario(data, box_scenario()), data, o);
  const std::string text = warnings_text(d);
  std::printf("%s", text.c_str());
  ASSERT_EQ(d.selected_effects.size(), 1u) << text;
  ASSERT_EQ(d.ties.size(), 1u) << text;
  const Tie& t = d.ties.front();
  EXPECT_EQ(t.where, "ranking");
  EXPECT_EQ(t.effects.front(), d.selected_effects.front());
  EXPECT_NE(std::find(t.effects.begin(), t.effects.end(), "rolling_resistance"), t.effects.end()) << text;
  ASSERT_EQ(t.bic.size(), t.effects.size());
  for (double b : t.bic) {
    EXPECT_LT(b, t.reference_bic - o.significance_bic);  // each significant alone
    EXPECT_LE(b - t.bic.front(), o.significance_bic);    // and within the threshold of the kept one
  }
  EXPECT_NE(text.find("TIE"), std::string::npos);
}

// The fit's face of the library (core/effects.hpp): every effect the fit offers by default must
// give a candidate something to fit, a free strength or a start grid, and every free parameter's
// start must lie in its range; and a candidate starts where its effect says (with_candidate).
TEST(EffectLibrary, EveryDefaultCandidateHasSomethingToFit) {
  for (const EffectInfo& e : effect_library()) {
    const bool free = std::any_of(e.parameters.begin(), e.parameters.end(),
                                  [](const EffectParameter& p) { return p.fit != FitRole::held; });
    if (e.default_candidate) {
      EXPECT_TRUE(free || e.start_grid) << e.name;
    }
    for (const EffectParameter& p : e.parameters) {
      const double start = std::isnan(p.fit_start) ? p.default_value : p.fit_start;
      EXPECT_TRUE(start >= p.minimum && start <= p.maximum) << e.name << "." << p.name;
      for (double v : p.start_scan) EXPECT_TRUE(v >= p.minimum && v <= p.maximum) << e.name << "." << p.name;
    }
  }
}

TEST(EffectLibrary, CandidatesStartAtTheirEffectsFitStart) {
  Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml");
  const MeasuredData data = synthesize(s, {Model::edmd, 2, 0.01, "xyz"});
  const Scenario jitter = with_candidate(s, "residual_acceleration", data, nullptr, Estimator::weighted);
  EXPECT_EQ((*jitter.effect("residual_acceleration"))["correlation_time"], 0.01);  // white jitter, not a steady field
  const Scenario walls = with_candidate(s, "wall_dissipation", data, nullptr, Estimator::weighted);
  // The grid holds the walls of the spheres' tangential law and its first point their whole law.
  EXPECT_EQ((*walls.effect("wall_dissipation"))["tangential_restitution"], s.contact.tangential_restitution);
  EXPECT_FALSE(walls_follow_contact(walls));
  EXPECT_TRUE(walls_follow_contact(s));
}

// The EDMD runs no Newton drag beside a residual field: the particle correction of such a
// candidate pair leaves the last switched on to the theory, as it does an effect without a face.
TEST(Diagnosis, AnEffectTheEdmdCannotAddIsLeftToTheTheory) {
  const Scenario s =
      load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
                    {"effects.air_drag_quadratic.air_density=10", "effects.clustering.density_variance=0.1",
                     "effects.residual_acceleration.acceleration=0.1"});
  ASSERT_FALSE(edmd_conflict(edmd_settings(s)).empty());
  const Scenario faced = fit::with_faces_of(s, Model::edmd);
  ASSERT_EQ(faced.effects.size(), 1u);
  EXPECT_NE(faced.effect("air_drag_quadratic"), nullptr);
  EXPECT_EQ(fit::with_faces_of(s, Model::dem).effects.size(), 2u);  // the DEM runs both; clustering has no face
}

// The exchange step: with two effects selected, every swap of one of them for another candidate
// that fits within the threshold of the selection is reported as a tie (where: exchange), so
// that two sinks the data cannot tell apart are named. The swaps are refitted here by fit_effects
// from the selection's optimum.
TEST(Diagnosis, EverySwapAsGoodAsTheSelectionIsATie) {
  FitOptions o = theory_fit();
  // Rolling resistance and quadratic drag drain spin and translation alike on these data
  // (DegenerateEffectsAreReportedAsATie); a field beside them is told apart.
  o.candidates = {"rolling_resistance", "air_drag_quadratic", "residual_acceleration"};
  Scenario truth = box_scenario();
  truth.effects.push_back({"rolling_resistance", {{"coefficient", 0.05}}});
  truth.effects.push_back(
      {"residual_acceleration", {{"acceleration", 0.23}, {"correlation_time", 0.05}, {"stream_dissipation", 0.0}}});
  const MeasuredData data = synthetic(truth, 3);
  const Scenario start = fit_scenario(data, box_scenario());
  const Diagnosis d = diagnose(start, data, o);
  const std::string text = warnings_text(d);
  std::printf("selected [%s]\n%s", fmt::format("{}", fmt::join(d.selected_effects, ", ")).c_str(), text.c_str());
  ASSERT_EQ(d.selected_effects.size(), 2u) << text;
  int exchanged = 0;
  for (std::size_t k = 0; k < 2; ++k)
    for (const std::string& other : o.candidates) {
      if (std::count(d.selected_effects.begin(), d.selected_effects.end(), other)) continue;
      std::vector<std::string> swapped = d.selected_effects;
      swapped[k] = other;
      Scenario from = d.final_fit.scenario;  // the selection's optimum, without the swapped effect
      std::erase_if(from.effects, [&](const EffectSpec& e) { return e.name == d.selected_effects[k]; });
      const double bic = fit_effects(from, data, swapped, o).bic;
      const bool tied = std::any_of(d.ties.begin(), d.ties.end(), [&](const Tie& t) {
        return t.where == "exchange" && t.effects == std::vector<std::string>{d.selected_effects[k], other};
      });
      std::printf("%s in place of %s: BIC %.1f against %.1f\n", other.c_str(), d.selected_effects[k].c_str(), bic,
                  d.final_fit.bic);
      if (bic - d.final_fit.bic <= o.significance_bic - 1.0) {
        EXPECT_TRUE(tied) << other << "\n" << text;
      }
      if (bic - d.final_fit.bic > o.significance_bic + 1.0) {
        EXPECT_FALSE(tied) << other << "\n" << text;
      }
      exchanged += tied;
    }
  EXPECT_GE(exchanged, 1) << "the rolling resistance's twin, quadratic drag, is named\n" << text;
}
