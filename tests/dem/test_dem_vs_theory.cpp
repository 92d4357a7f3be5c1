// The g-jitter face of the kinetic theory against the DEM: how the box's walls relax a coherent
// flow of the gas. A DEM gas started with a uniform drift (no jitter) must slow down as the
// face's damped sloshing mode, dV/dt = -gamma V - omega^2 X, with gamma the face's wall
// relaxation (a drifting Maxwellian at the walls plus the rubbing of the parallel walls) and
// omega = pi c/L the box's lowest acoustic mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "core/effects.hpp"
#include "core/initial_state.hpp"
#include "dem/engine.hpp"
#include "kinetic_theory/box_model.hpp"

using namespace roughgas;

TEST(DemVsTheory, CoherentFlowRelaxesAsTheJitterFacesSloshingMode) {
  const double drift = 0.03;  // m/s along x: Mach 0.55 at the 1e-4 J per particle set below
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml",
                                   {"initial.translational_energy=1e-4", "initial.rotational_energy=0.6e-4"});
  constexpr int realizations = 64, samples = 16;
  constexpr double step = 0.1;  // s
  std::vector<double> flow(samples, 0.0), temperature(samples, 0.0);
  for (int r = 0; r < realizations; ++r) {
    ParticleState p = initial_state(s, realization_seed(7, r));
    for (auto& v : p.velocity) v.x() += drift;
    dem::Simulation sim(s, p, realization_seed(9, r));
    for (int k = 0; k < samples; ++k) {
      if (k) sim.run(k * step);
      const ParticleState q = sim.state();
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& v : q.velocity) mean += v;
      mean /= static_cast<double>(q.velocity.size());
      double thermal = 0.0;
      for (const auto& v : q.velocity) thermal += (v - mean).squaredNorm();
      flow[k] += mean.x() / (drift * realizations);
      temperature[k] += s.particles.mass * thermal / (3.0 * q.velocity.size() * realizations);
    }
  }
  // The face's relaxation rate of a slow flow along x at the DEM's thermal temperature.
  EffectSpec face{"residual_acceleration", {}};
  for (const auto& par : find_effect("residual_acceleration")->parameters)
    face.parameters[par.name] = par.default_value;
  const kinetic_theory::BoxModel model(s);
  auto damping = [&](double t_t) {
    const double slow = 1e-8 * t_t;
    const TheoryState state{t_t,
                            0.6 * t_t,
                            model.pair_collision_frequency(t_t),
                            model.wall_collision_frequency(t_t),
                            s.contact.normal_restitution,
                            s.wall.normal_restitution,
                            &s,
                            {slow, 0.0, 0.0}};
    return -find_effect("residual_acceleration")->theory_rates(face, state).bulk_energy[0] / (2.0 * slow);
  };
  auto sloshing = [&](double t_t) {
    return std::numbers::pi * std::sqrt(5.0 * t_t / (3.0 * s.particles.mass)) / s.box.size.x();
  };
  // dX/dt = V, dV/dt = -gamma V - omega^2 X from V = 1, X = 0, the rates at the DEM's T(t) (RK4).
  double x = 0.0, v = 1.0, worst = 0.0, worst_without_sloshing = 0.0, decay = 0.0;
  for (int k = 1; k < samples; ++k) {
    const int substeps = 100;
    const double h = step / substeps;
    for (int j = 0; j < substeps; ++j) {
      const double f = (j + 0.5) / substeps;
      const double t_t = (1 - f) * temperature[k - 1] + f * temperature[k];
      const double g = damping(t_t), w2 = std::pow(sloshing(t_t), 2);
      auto a = [&](double xx, double vv) { return -g * vv - w2 * xx; };
      const double k1x = v, k1v = a(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = a(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = a(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = a(x + h * k3x, v + h * k3v);
      x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      decay += h * g;
    }
    worst = std::max(worst, std::abs(flow[k] - v));
    worst_without_sloshing = std::max(worst_without_sloshing, std::abs(flow[k] - std::exp(-decay)));
  }
  std::printf(
      "drift at 1.5 s: DEM %.3f, sloshing mode %.3f, decay alone %.3f; largest deviation %.3f (decay alone %.3f)\n",
      flow.back(), v, std::exp(-decay), worst, worst_without_sloshing);
  // Noise of the mean drift: sigma/sqrt(N R) over the drift, about 0.025 here.
  EXPECT_LT(worst, 0.08) << "DEM drift at 1.5 s " << flow.back() << ", the face's sloshing mode " << v;
  // The sloshing matters: a flow that only decayed would stay far above the DEM's by 1.5 s.
  EXPECT_GT(worst_without_sloshing, 2.0 * worst);
}
