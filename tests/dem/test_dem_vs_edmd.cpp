// The DEM against the exact hard-sphere model of the same box: the paper's drop57 cooling with
// Walton friction, the same e and mu. The DEM's tangential restitution is not an input: EDMD
// gets the beta_0 that matches the DEM's binary impacts (matched_sticking_restitution).
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <random>

#include "dem/engine.hpp"
#include "dem/impact.hpp"
#include "edmd/engine.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::haff_line;

namespace {

// Tangential restitution of one DEM impact (no spin, relative contact speed 0.4 m/s, 200 steps
// per contact) at impact angle tan psi = |g_t|/|g_n|.
double dem_tangential_restitution(const Scenario& drop, double tan_psi) {
  Scenario s = drop;
  s.dem.time_step_safety = 0.005;
  s.dem.max_impact_speed = 0.4;
  s.initial.translational_energy = 0.25 * s.particles.mass * 0.4 * 0.4;  // sqrt(4 E/m) = 0.4 m/s
  return dem::single_impact(s, false, tan_psi).tangential_restitution;
}

// The rigid-body beta_0 that gives Walton's rule (same e and mu) the DEM's mean loss of
// translational energy per collision, which sets the Haff time. A soft frictional contact has no
// single beta: micro-slip makes it depend on the impact angle (Maw, Barber & Fawcett, Wear 38,
// 101 (1976)), so beta_0 is matched over the impacts of the gas: flux-weighted normal speed x,
// Gaussian tangential contact speed u with <u^2>/<x^2> = 1 + theta/q (spins included). From
// kinetic_theory/impact_averages.hpp the tangential part of <dE_t> is proportional to
// -lambda <(1+beta) u^2> + (K_n/2K_t) <(1+beta)^2 u^2>, lambda = 1/(1 + theta/q).
double matched_sticking_restitution(const Scenario& drop) {
  std::vector<double> tan_psi, beta;
  for (double t = 0.02; t < 40.0; t *= 1.25) {
    tan_psi.push_back(t);
    beta.push_back(dem_tangential_restitution(drop, t));
  }
  auto dem_beta = [&](double t) {
    if (t <= tan_psi.front()) return beta.front();
    if (t >= tan_psi.back()) return beta.back();
    const std::size_t k = std::upper_bound(tan_psi.begin(), tan_psi.end(), t) - tan_psi.begin();
    const double w = std::log(t / tan_psi[k - 1]) / std::log(tan_psi[k] / tan_psi[k - 1]);
    return (1 - w) * beta[k - 1] + w * beta[k];
  };
  const double q = drop.particles.reduced_inertia();
  const double theta = drop.initial.rotational_energy / drop.initial.translational_energy;
  const double mu = drop.contact.friction_coefficient, e = drop.contact.normal_restitution;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<std::pair<double, double>> impacts;  // (x, u), x flux weighted
  for (int k = 0; k < 200000; ++k) {
    const double x = std::sqrt(-2.0 * std::log(1.0 - std::uniform_real_distribution<double>(0, 1)(rng)));
    const double su = std::sqrt(1 + theta / q);
    impacts.push_back({x, su * std::hypot(g(rng), g(rng))});
  }
  const double lambda = 1.0 / (1.0 + theta / q), kn_over_kt = q / (1.0 + q);
  auto dissipation = [&](auto&& beta_of) {
    double sum = 0.0;
    for (auto [x, u] : impacts) {
      const double b = 1.0 + beta_of(x, u);
      sum += (lambda * b - 0.5 * kn_over_kt * b * b) * u * u;
    }
    return sum;
  };
  const double target = dissipation([&](double x, double u) { return dem_beta(u / x); });
  auto walton = [&](double beta0) {
    return dissipation([&](double x, double u) { return std::min(beta0, -1 + mu * (1 + e) * (1 + 1 / q) * x / u); });
  };
  // The loss grows monotonically with beta_0 on [-1, 1] for these lambda and q: bisection.
  double lo = -1.0, hi = 1.0;
  const bool rising = walton(hi) > walton(lo);
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((walton(mid) < target) == rising)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

struct Ensemble {
  std::vector<double> time, translational, rotational;
  double collision_ratio = 0.0;
};

template <class Run>
Ensemble average(int realizations, Run run_one) {
  Ensemble out;
  double pp = 0, wall = 0;
  for (int k = 0; k < realizations; ++k) {
    const Series s = run_one(k);
    if (out.time.empty()) {
      out.time = s.time;
      out.translational.assign(s.time.size(), 0.0);
      out.rotational.assign(s.time.size(), 0.0);
    }
    for (std::size_t i = 0; i < s.time.size(); ++i) {
      out.translational[i] += s.translational_energy[i] / realizations;
      out.rotational[i] += s.rotational_energy[i] / realizations;
    }
    pp += s.collisions_particle.back();
    wall += s.collisions_wall.back();
  }
  out.collision_ratio = pp / wall;
  return out;
}

}  // namespace

TEST(DemVsEdmd, Drop57CoolingWithWaltonFriction) {
  Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
                             {"output.collision_log=false", "dem.time_step_safety=0.04"});
  const double sticking = dem_tangential_restitution(s, 0.05);
  const double beta0 = matched_sticking_restitution(s);
  std::printf("DEM sticking beta %.3f, matched Walton beta_0 %.3f\n", sticking, beta0);
  EXPECT_GT(beta0, -1.0);
  EXPECT_LT(beta0, 1.0);
  Scenario hard = s;
  hard.contact.tangential_restitution = hard.wall.tangential_restitution = beta0;
  hard.edmd.collapse_time = 0.0;  // instantaneous collisions, as the matching assumes
  // The same 8 initial states through both models (realization seeds are shared), so most of the
  // finite-N noise cancels in the comparison.
  const int realizations = 8;
  const Ensemble dem = average(realizations, [&](int k) { return dem::run(s, k).series; });
  const Ensemble edmd = average(realizations, [&](int k) { return edmd::run(hard, k); });
  const double window = 4.7;
  const double tau_dem = haff_line(dem.time, dem.translational, 0.0, window).tau;
  const double tau_edmd = haff_line(edmd.time, edmd.translational, 0.0, window).tau;
  const double r_dem = dem.rotational.back() / dem.translational.back();
  const double r_edmd = edmd.rotational.back() / edmd.translational.back();
  std::printf(
      "drop57, matched beta_0 = %.3f: tau DEM %.3f s, EDMD %.3f s (%+.1f%%); E_R/E_T at 10 s DEM %.3f, EDMD %.3f; "
      "N_pp/N_wall DEM %.3f, EDMD %.3f\n",
      beta0, tau_dem, tau_edmd, 100 * (tau_dem / tau_edmd - 1), r_dem, r_edmd, dem.collision_ratio,
      edmd.collision_ratio);
  EXPECT_NEAR(tau_dem / tau_edmd, 1.0, 0.05);
  EXPECT_NEAR(dem.collision_ratio / edmd.collision_ratio, 1.0, 0.1);
}

// The paper's DEM finding, E_R/E_T rising with time at e = 0.8, mu = 0.5, E = 50 MPa, appears
// when the walls do not act on the spins (frictionless walls: they dissipate translation only);
// with walls as frictional as the spheres the ratio stays flat, as in the experiment.
TEST(DemPaperFinding, RotationalShareRisesWithFrictionlessWalls) {
  auto ratio_growth = [](double wall_friction) {
    Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
                               {"output.collision_log=false", "dem.time_step_safety=0.04",
                                "wall.friction_coefficient=" + std::to_string(wall_friction)});
    const Ensemble e = average(3, [&](int k) { return dem::run(s, k).series; });
    // Window means damp the sample-to-sample noise of 57 spheres.
    auto mean_ratio = [&](double from, double to) {
      double sum = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < e.time.size(); ++i)
        if (e.time[i] >= from && e.time[i] <= to) sum += e.rotational[i] / e.translational[i], ++n;
      return sum / n;
    };
    return mean_ratio(6.0, 10.0) / mean_ratio(0.5, 1.5);
  };
  const double smooth = ratio_growth(0.0), rough = ratio_growth(0.5);
  std::printf("E_R/E_T over 6-10 s / over 0.5-1.5 s: frictionless walls %.3f, walls with mu = 0.5 %.3f\n", smooth,
              rough);
  EXPECT_GT(smooth, 1.3);
  EXPECT_LT(rough, 1.15);
}
