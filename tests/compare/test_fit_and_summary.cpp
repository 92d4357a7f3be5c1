// The fits and the summary numbers against hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "compare/comparison.hpp"
#include "compare/fit.hpp"
#include "core/error.hpp"

using namespace roughgas;
using namespace roughgas::compare;

TEST(HaffFit, RecoversExactParameters) {
  std::vector<double> t, e;
  for (int k = 0; k <= 20; ++k) {
    t.push_back(0.25 * k);
    e.push_back(2e-3 / std::pow(1 + t.back() / 1.3, 2));
  }
  const HaffFit f = fit_haff(t, e, {}, 0.0, 5.0);
  EXPECT_NEAR(f.tau, 1.3, 1e-8);
  EXPECT_NEAR(f.initial_energy, 2e-3, 1e-12);
  EXPECT_LT(f.tau_sigma, 1e-8);
}

// With Gaussian noise of known sigma, the reported uncertainty of tau matches the scatter of tau
// over repeated noisy data sets, and chi2 per degree of freedom is about one.
TEST(HaffFit, UncertaintiesMatchTheScatterOfRepeatedFits) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> taus, sigmas, chi2;
  for (int rep = 0; rep < 300; ++rep) {
    std::vector<double> t, e, s;
    for (int k = 0; k <= 18; ++k) {
      t.push_back(0.25 * k);
      const double exact = 0.94e-3 / std::pow(1 + t.back() / 1.2, 2);
      s.push_back(0.05 * exact);
      e.push_back(exact + s.back() * g(rng));
    }
    const HaffFit f = fit_haff(t, e, s, 0.0, 4.5);
    taus.push_back(f.tau);
    sigmas.push_back(f.tau_sigma);
    chi2.push_back(f.chi2_per_dof);
  }
  double mean = 0, var = 0, mean_sigma = 0, mean_chi2 = 0;
  for (std::size_t i = 0; i < taus.size(); ++i) mean += taus[i], mean_sigma += sigmas[i], mean_chi2 += chi2[i];
  mean /= taus.size(), mean_sigma /= taus.size(), mean_chi2 /= taus.size();
  for (double x : taus) var += (x - mean) * (x - mean);
  const double scatter = std::sqrt(var / (taus.size() - 1));
  EXPECT_NEAR(mean, 1.2, 3 * scatter / std::sqrt(taus.size()) + 0.01);
  EXPECT_NEAR(mean_sigma / scatter, 1.0, 0.15);
  EXPECT_NEAR(mean_chi2, 1.0, 0.1);
}

// A gas heated by g-jitter warms up: no Haff law fits (tau would be negative or unfixed). The fit
// says so, and the summary of such a run stands without a Haff time instead of aborting.
TEST(HaffFit, AHeatedGasHasNoHaffTime) {
  std::vector<double> t, e, zero;
  for (int k = 0; k <= 20; ++k) {
    t.push_back(0.25 * k);
    e.push_back(1e-3 * (1.0 + 0.3 * t.back()));
    zero.push_back(0.0);
  }
  EXPECT_THROW(fit_haff(t, e, {}, 0.0, 5.0), InputError);
  const Summary s = summarize(t, e, {}, e, zero, zero, {1.0}, 0.0, 5.0);
  EXPECT_FALSE(s.haff.converged);
  EXPECT_TRUE(std::isnan(s.haff.tau));
  ASSERT_EQ(s.ratio_rot_trans.size(), 1u);
  EXPECT_DOUBLE_EQ(s.ratio_rot_trans[0], 1.0);
}

TEST(HaffFit, TooFewPointsIsAnError) { EXPECT_THROW(fit_haff({0, 1}, {1, 0.5}, {}, 0, 1), InputError); }

TEST(LogLaw, ExactCoefficient) {
  std::vector<double> t, n;
  for (int k = 0; k <= 10; ++k) {
    t.push_back(0.5 * k);
    n.push_back(3.65 * std::log1p(t.back() / 1.2));
  }
  EXPECT_NEAR(fit_log_law(t, n, 1.2, 0, 5), 3.65, 1e-12);
}

// A case computed by hand: data with tau = 1.2 s, E_R/E_T = 0.6, N_pp = 3 ln(1+t/tau),
// N_wall = 1.5 ln(1+t/tau); a model with tau = 1.5 s, E_R/E_T = 0.75, N_pp/N_wall = 2.4.
TEST(Summary, HandComputedCase) {
  std::vector<double> t, et, er, npp, nw, mt, me, mr, mpp, mw;
  for (int k = 0; k <= 18; ++k) {
    t.push_back(0.25 * k);
    const double l = std::log1p(t.back() / 1.2);
    et.push_back(1e-3 / std::pow(1 + t.back() / 1.2, 2));
    er.push_back(0.6 * et.back());
    npp.push_back(3.0 * l);
    nw.push_back(1.5 * l);
  }
  const Summary data = summarize(t, et, {}, er, npp, nw, {1.0, 2.5, 4.5}, 0.0, 4.5);
  EXPECT_NEAR(data.haff.tau, 1.2, 1e-8);
  for (double r : data.ratio_rot_trans) EXPECT_NEAR(r, 0.6, 1e-12);
  EXPECT_NEAR(data.collision_ratio, 2.0, 1e-12);
  EXPECT_NEAR(data.collisions_particle_coefficient, 3.0, 1e-9);
  EXPECT_NEAR(data.collisions_wall_coefficient, 1.5, 1e-9);

  ModelResult model;
  for (int k = 0; k <= 90; ++k) {
    const double x = 0.05 * k;
    model.time.push_back(x);
    me.push_back(1e-3 / std::pow(1 + x / 1.5, 2));
    mr.push_back(0.75 * me.back());
    mpp.push_back(2.4 * std::log1p(x / 1.5));
    mw.push_back(std::log1p(x / 1.5));
  }
  model.mean["translational_energy_observed"] = me;
  model.mean["rotational_energy_observed"] = mr;
  Summary m = summarize(model.time, me, {}, mr, mpp, mw, {1.0, 2.5, 4.5}, 0.0, 4.5);
  MeasuredData d;
  d.columns["time"] = t;
  d.columns["translational_energy"] = et;
  d.columns["rotational_energy"] = er;
  compare_with_data(m, data, model, d);
  EXPECT_NEAR(*m.tau_deviation, 1.5 / 1.2 - 1, 1e-7);                       // +25 %
  EXPECT_NEAR(*m.collision_ratio_deviation, 2.4 / 2.0 - 1, 1e-9);           // +20 %
  for (double x : m.ratio_deviation) EXPECT_NEAR(x, 0.75 / 0.6 - 1, 1e-9);  // +25 %
  // rms over the 19 + 19 points of (model/data - 1): E_T ratio ((1+t/1.2)/(1+t/1.5))^2, E_R the same x 1.25.
  double sum = 0;
  for (double x : t) {
    const double q = std::pow((1 + x / 1.2) / (1 + x / 1.5), 2);
    sum += (q - 1) * (q - 1) + (1.25 * q - 1) * (1.25 * q - 1);
  }
  EXPECT_NEAR(*m.rms_relative_error, std::sqrt(sum / 38), 1e-4);  // the model is interpolated in log-log
}

TEST(Report, SummaryJsonHasTheContractKeys) {
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml");
  const ScenarioComparison c = compare_scenario(s, {Model::theory, Model::edmd}, 2, false);
  const std::string dir = ROUGHGAS_BINARY_DIR "/tests/report_test";
  write_report({c}, dir, "/usr/bin/python3");
  std::ifstream in(dir + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& sc = j.at("scenarios").at("drop57");
  for (const Model model : {Model::theory, Model::edmd}) {
    const auto& m = sc.at("models").at(model_name(model));
    for (const char* key : {"tau", "tau_sigma", "ratio_rot_trans", "collision_ratio"})
      EXPECT_TRUE(m.contains(key)) << key;
    EXPECT_DOUBLE_EQ(m.at("tau").get<double>(), c.summaries.at(model).haff.tau);
    EXPECT_EQ(m.at("ratio_rot_trans").size(), 3u);
  }
  EXPECT_NEAR(sc.at("data").at("tau").get<double>(), 1.2, 1e-6);  // the reconstruction's own tau
  EXPECT_NEAR(sc.at("data").at("collision_ratio").get<double>(), 3.65 / 2.15, 1e-3);
  for (const char* f : {"/report.md", "/report.html", "/results.h5", "/drop57.png", "/drop57.pdf"})
    EXPECT_TRUE(std::ifstream(dir + f).good()) << f;
}
