// The kinetic-theory model of a scenario: the ODE solver against the exact solution and Haff's
// law, the Coulomb-friction regimes of the theory notes §3, viscoelastic cooling, the wall
// terms and the effect terms against Monte Carlo averages.
#include <gtest/gtest.h>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <tuple>

#include "core/collision_rules.hpp"
#include "core/effects.hpp"
#include "core/error.hpp"
#include "core/hertz.hpp"
#include "kinetic_theory/box_model.hpp"
#include "kinetic_theory/homogeneous_cooling.hpp"
#include "core/viscoelastic.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using namespace roughgas::kinetic_theory;
using roughgas::testing::periodic_gas;
using roughgas::testing::scenario_from;

TEST(BoxModel, OdeSolutionMatchesTheExactSolutionInCollisionTime) {
  for (auto [e, beta] : {std::pair{0.8, 0.0}, {0.9, 0.5}, {0.7, -0.5}, {0.8, 1.0}}) {
    Scenario s = scenario_from(periodic_gas(1000, 0.05, e, beta, 0.3, 2.0));
    s.run.samples = 60;
    const Series series = run(s);
    const auto k = cooling_coefficients(e, beta, s.particles.reduced_inertia());
    for (std::size_t i = 0; i < series.time.size(); ++i) {
      // s = int G sqrt(T_t) dt = (4/3) int omega dt = (4/3) N_pp.
      const Temperatures exact =
          exact_temperatures(k, 2.0 / 3.0 * series.translational_energy[0], 2.0 / 3.0 * series.rotational_energy[0],
                             4.0 / 3.0 * series.collisions_particle[i]);
      EXPECT_NEAR(2.0 / 3.0 * series.translational_energy[i] / exact.translational, 1.0, 1e-8) << e << " " << beta;
      EXPECT_NEAR(2.0 / 3.0 * series.rotational_energy[i] / exact.rotational, 1.0, 1e-8) << e << " " << beta;
    }
    EXPECT_GT(series.collisions_particle.back(), 20.0);  // deep into the cooling
  }
}

TEST(BoxModel, SmoothSpheresFollowHaffExactly) {
  const Scenario s = scenario_from(periodic_gas(1000, 0.05, 0.8, -1.0, 0.5, 5.0));
  const Series series = run(s);
  const double n = s.particles.count / s.box.size.prod();
  const double t0 = 2.0 / 3.0 * s.initial.translational_energy;
  const double omega0 =
      collision_frequency(n, s.particles.diameter, contact_value(packing_fraction(s)), t0, s.particles.mass);
  const double tau = 6.0 / ((1 - 0.8 * 0.8) * omega0);  // Haff, J. Fluid Mech. 134, 401 (1983)
  for (std::size_t i = 0; i < series.time.size(); ++i) {
    EXPECT_NEAR(
        series.translational_energy[i] / (s.initial.translational_energy / std::pow(1 + series.time[i] / tau, 2)), 1.0,
        1e-8);
    EXPECT_DOUBLE_EQ(series.rotational_energy[i], s.initial.rotational_energy);  // no coupling
    EXPECT_NEAR(series.collisions_particle[i], omega0 * tau * std::log1p(series.time[i] / tau), 1e-7);
  }
  EXPECT_NEAR(BoxModel(s).homogeneous_cooling().haff_time, tau, 1e-9 * tau);
}

namespace {

Scenario walton_gas(double e, double beta0, double mu) {
  return scenario_from(periodic_gas(1000, 0.05, e, beta0, 1.0, 1.0),
                       {"contact.tangential=\"coulomb\"", "contact.friction_coefficient=" + std::to_string(mu)});
}

}  // namespace

// Theory notes §3 (values verified there by Monte Carlo): e = 0.8, beta0 = 0.4: r = 1.161 (mu = 0.3),
// 1.003 (0.5), 0.994 (1); e = 0.9: r = 0.590 (mu = 0.2), 0.728 (0.5). The notes round to 3 digits.
TEST(BoxModel, WaltonHomogeneousRatiosOfTheTheoryNotes) {
  for (auto [e, mu, r] :
       {std::tuple{0.8, 0.3, 1.161}, {0.8, 0.5, 1.003}, {0.8, 1.0, 0.994}, {0.9, 0.2, 0.590}, {0.9, 0.5, 0.728}}) {
    const HomogeneousCooling h = BoxModel(walton_gas(e, 0.4, mu)).homogeneous_cooling();
    EXPECT_NEAR(h.ratio, r, 1.5e-3) << "e " << e << " mu " << mu;
  }
}

// Below mu_c = sqrt((1-e)/(1+e)) large spins freeze (T_r/T_t -> inf attracts); a finite state
// exists only above mu = 0.23 at e = 0.8, so 0.23 < mu < mu_c = 0.333 is bistable.
TEST(BoxModel, WaltonRegimesFrozenSpinAndBistability) {
  const double e = 0.8, mu_c = std::sqrt((1 - e) / (1 + e));
  EXPECT_NEAR(mu_c, 0.3333, 1e-4);
  const HomogeneousCooling low = BoxModel(walton_gas(e, 0.4, 0.2)).homogeneous_cooling();
  EXPECT_TRUE(low.spin_freezes);
  EXPECT_TRUE(std::isnan(low.ratio)) << "no finite homogeneous state at mu = 0.2";
  const HomogeneousCooling bistable = BoxModel(walton_gas(e, 0.4, 0.3)).homogeneous_cooling();
  EXPECT_TRUE(bistable.spin_freezes);
  EXPECT_TRUE(std::isfinite(bistable.ratio));
  int stable = 0, unstable = 0;
  for (const auto& fp : bistable.fixed_points) (fp.stable ? stable : unstable)++;
  EXPECT_EQ(stable, 1);
  EXPECT_EQ(unstable, 1);  // the separatrix between the two attractors
  const HomogeneousCooling high = BoxModel(walton_gas(e, 0.4, 0.4)).homogeneous_cooling();
  EXPECT_FALSE(high.spin_freezes);
  EXPECT_TRUE(std::isfinite(high.ratio));
  // Where the threshold lies: finite states appear between mu = 0.22 and 0.24.
  EXPECT_TRUE(std::isnan(BoxModel(walton_gas(e, 0.4, 0.22)).homogeneous_cooling().ratio));
  EXPECT_TRUE(std::isfinite(BoxModel(walton_gas(e, 0.4, 0.24)).homogeneous_cooling().ratio));
}

TEST(BoxModel, FrozenSpinsKeepTheirEnergyInTime) {
  Scenario s = walton_gas(0.8, 0.4, 0.1);
  s.initial.rotational_energy = 5.0 * s.initial.translational_energy;
  s.run.duration = 20.0;
  s.run.spacing = SampleSpacing::linear;
  s.run.samples = 3;
  const Series series = run(s);
  // Over the second half T_t keeps falling while T_r has all but levelled off (theory notes §3):
  // its logarithmic decay is a few percent of the translational one.
  const double translational = std::log(series.translational_energy[2] / series.translational_energy[1]);
  const double rotational = std::log(series.rotational_energy[2] / series.rotational_energy[1]);
  EXPECT_LT(translational, std::log(0.5));
  EXPECT_LT(rotational / translational, 0.05);
}

TEST(Viscoelastic, SeriesCoefficients) {
  EXPECT_NEAR(viscoelastic_c1(), 1.153449, 1e-6);  // theory notes §4
  EXPECT_NEAR(viscoelastic_c2(), 0.798267, 1e-6);
}

TEST(Viscoelastic, CoolingLawExponentIsMinusFiveThirds) {
  Scenario s = scenario_from(periodic_gas(1000, 0.05, 1.0, -1.0, 0.0, 1e5,
                                          "[effects.velocity_dependent_restitution]\n"
                                          "dissipation_time = 2e-6\n"));
  s.run.samples = 200;
  const Series series = run(s);
  const std::size_t n = series.time.size();
  // Local exponent d ln T / d ln t over the last decade of the run.
  std::size_t k = 0;
  while (series.time[k] < series.time.back() / 10) ++k;
  const double slope = std::log(series.translational_energy[n - 1] / series.translational_energy[k]) /
                       std::log(series.time[n - 1] / series.time[k]);
  EXPECT_NEAR(slope, -5.0 / 3.0, 0.01) << "late-time exponent";
  // And the first-order tau0 of the notes predicts the early decay: T/T0 = (1 + t/tau0)^{-5/3}.
  const double nd = s.particles.count / s.box.size.prod();
  const double e_star = effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio, s.contact.youngs_modulus,
                                          s.contact.poisson_ratio);
  const double kappa = viscoelastic_kappa(e_star, 0.5 * s.particles.radius(), 0.5 * s.particles.mass);
  const double tau0 = viscoelastic_cooling_time(
      2e-6, kappa, nd * std::pow(s.particles.diameter, 2) * contact_value(packing_fraction(s)),
      2.0 / 3.0 * s.initial.translational_energy, s.particles.mass);
  std::size_t j = 0;
  while (series.time[j] < 0.01 * tau0) ++j;
  EXPECT_NEAR(series.translational_energy[j] / series.translational_energy[0],
              std::pow(1 + series.time[j] / tau0, -5.0 / 3.0), 2e-3);
}

// theory notes §5a: walls of the same (e, beta) act like extra collisions, omega -> omega + 2 nu_w,
// and leave the homogeneous ratio unchanged.
TEST(BoxModel, WallsOfTheSameMaterialLeaveTheRatioUnchanged) {
  const std::string same_walls = R"(
[box]
size = [0.30, 0.30, 0.40]
)" + roughgas::testing::rubber_spheres(57) +
                                 R"([contact]
normal_restitution = 0.8
tangential_restitution = 0.2
[initial]
translational_energy = 1e-3
rotational_energy = 0.8e-3
[run]
duration = 5.0
)";
  const Scenario box = scenario_from(same_walls);
  const Scenario periodic = scenario_from(same_walls, {"box.boundary=periodic"});
  const BoxModel walls(box);
  const HomogeneousCooling h = walls.homogeneous_cooling();
  const auto k = cooling_coefficients(0.8, 0.2, box.particles.reduced_inertia());
  EXPECT_NEAR(h.ratio, homogeneous_ratio(k), 1e-9);
  const double t0 = 2.0 / 3.0 * 1e-3;
  const double omega = walls.pair_collision_frequency(t0), nu = walls.wall_collision_frequency(t0);
  EXPECT_NEAR(h.haff_time, haff_time(omega + 2 * nu, k), 1e-9 * h.haff_time);
  EXPECT_GT(nu / omega, 0.3);  // walls carry a large share here (theory notes §7)
  EXPECT_EQ(BoxModel(periodic).wall_collision_frequency(t0), 0.0);
}

// The effect terms are Maxwellian averages; check them against sampled Maxwellian gases.
TEST(Effects, DragTermsAreMaxwellianAveragesOfTheForces) {
  const Scenario s = scenario_from(
      periodic_gas(10, 0.01, 0.8, 0.0, 0.7, 1.0, "[effects.air_drag_linear]\n[effects.air_drag_quadratic]\n"));
  const ParticleSpec& p = s.particles;
  const double tt = 2.0 / 3.0 * s.initial.translational_energy, tr = 2.0 / 3.0 * s.initial.rotational_energy;
  const TheoryState state{tt, tr, 0.0, 0.0, 0.8, 0.8, &s};
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  const int samples = 400000;
  double lin_t = 0, lin_r = 0, quad_t = 0, quad_r = 0;
  const double mu_a = (*s.effect("air_drag_linear"))["viscosity"];
  const auto& q = *s.effect("air_drag_quadratic");
  const double r = p.radius();
  for (int k = 0; k < samples; ++k) {
    const Eigen::Vector3d v = std::sqrt(tt / p.mass) * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const Eigen::Vector3d w = std::sqrt(tr / p.moment_of_inertia) * Eigen::Vector3d(g(rng), g(rng), g(rng));
    // Power of each force, dE/dt = F.v and M.w; dT/dt = (2/3) <dE/dt>.
    lin_t += -6 * std::numbers::pi * mu_a * r * v.squaredNorm();
    lin_r += -8 * std::numbers::pi * mu_a * r * r * r * w.squaredNorm();
    quad_t += -0.5 * q["air_density"] * q["drag_coefficient"] * std::numbers::pi * r * r * std::pow(v.norm(), 3);
    quad_r += -0.5 * q["air_density"] * q["moment_coefficient"] * std::pow(r, 5) * std::pow(w.norm(), 3);
  }
  const double f = 2.0 / 3.0 / samples;
  const TemperatureRates lin = find_effect("air_drag_linear")->theory_rates(*s.effect("air_drag_linear"), state);
  const TemperatureRates quad = find_effect("air_drag_quadratic")->theory_rates(q, state);
  EXPECT_NEAR(lin.translational / (f * lin_t), 1.0, 0.01);
  EXPECT_NEAR(lin.rotational / (f * lin_r), 1.0, 0.01);
  EXPECT_NEAR(quad.translational / (f * quad_t), 1.0, 0.01);
  EXPECT_NEAR(quad.rotational / (f * quad_r), 1.0, 0.01);
}

namespace {

// dT_r/dt of the collision rule's angular impulse (spin_resistance_impulse) in a Maxwellian gas,
// flux-weighted Monte Carlo: pair collisions at rate omega (R* = R/2, I* = I/2, J_n = m*(1+e) g_n;
// dT_r/dt = (omega/3) <dE_r> per collision) or wall hits at nu_w (R* = R, I* = I, J_n = m(1+e)
// v_n; (2/3) nu_w <dE_r>). The twisting arm is the Hertz one at each impact's speed, or where
// `contact_radius` is given the disc of that radius.
double sampled_spin_loss_rate(const Scenario& s, const SpinResistance& law, bool wall, double tt, double tr,
                              double rate, double e, std::optional<double> contact_radius = std::nullopt) {
  const ParticleSpec& p = s.particles;
  const double r_star = wall ? p.radius() : p.radius() / 2, m_star = wall ? p.mass : p.mass / 2;
  const double i_star = wall ? p.moment_of_inertia : p.moment_of_inertia / 2;
  const double modulus = wall ? wall_modulus(s) : pair_modulus(s);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  const double speed = std::sqrt((wall ? 1 : 2) * tt / p.mass), spin = std::sqrt(tr / p.moment_of_inertia);
  double weight = 0, loss = 0;
  for (int k = 0; k < 400000; ++k) {
    const Eigen::Vector3d n = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double gn = -speed * Eigen::Vector3d(g(rng), g(rng), g(rng)).dot(n);
    const Eigen::Vector3d w1 = spin * Eigen::Vector3d(g(rng), g(rng), g(rng));
    const Eigen::Vector3d w2 =
        wall ? Eigen::Vector3d::Zero() : Eigen::Vector3d(spin * Eigen::Vector3d(g(rng), g(rng), g(rng)));
    if (gn <= 0) continue;
    weight += gn;
    // The Hertz arm kappa sqrt(R* delta) of the rule, or the overlap whose arm is the given disc.
    const double overlap = contact_radius ? std::pow(*contact_radius / hertz_twist_factor(), 2) / r_star
                                          : hertz_max_overlap(m_star, r_star, modulus, gn);
    const Eigen::Vector3d l = spin_resistance_impulse(w1 - w2, n, m_star * (1 + e) * gn, r_star, overlap, i_star, law);
    const Eigen::Vector3d w1_after = w1 + l / p.moment_of_inertia,
                          w2_after = wall ? w2 : Eigen::Vector3d(w2 - l / p.moment_of_inertia);
    loss += gn * 0.5 * p.moment_of_inertia *
            (w1.squaredNorm() + w2.squaredNorm() - w1_after.squaredNorm() - w2_after.squaredNorm());
  }
  return -(wall ? 2.0 / 3.0 : 1.0 / 3.0) * rate * loss / weight;
}

}  // namespace

TEST(Effects, RollingResistanceIsTheFluxWeightedTorqueWork) {
  // The rule's angular impulse mu_r R* J_n works against the relative rolling rate |Omega_t|
  // until it stops it: from nearly uncapped to fully capped, at pairs and at walls.
  for (auto [mu_r, tr] : {std::pair{0.05, 0.7e-3}, {0.2, 0.1e-3}, {1.0, 1e-6}}) {
    SpinResistance law;
    law.rolling_friction = mu_r;
    const Scenario s = scenario_from(periodic_gas(
        10, 0.01, 0.8, 0.0, 0.7, 1.0, fmt::format("[effects.rolling_resistance]\ncoefficient = {}\n", mu_r)));
    const double tt = 1e-3, omega = 10.0, nu_w = 4.0, e = 0.8, e_w = 0.6;
    const EffectInfo& effect = *find_effect("rolling_resistance");
    const TemperatureRates pair =
        effect.theory_rates(*s.effect("rolling_resistance"), {tt, tr, omega, 0.0, e, e_w, &s});
    const TemperatureRates wall = effect.theory_rates(*s.effect("rolling_resistance"), {tt, tr, 0.0, nu_w, e, e_w, &s});
    EXPECT_NEAR(pair.rotational / sampled_spin_loss_rate(s, law, false, tt, tr, omega, e), 1.0, 0.01)
        << "mu_r " << mu_r << " T_r " << tr;
    EXPECT_NEAR(wall.rotational / sampled_spin_loss_rate(s, law, true, tt, tr, nu_w, e_w), 1.0, 0.01)
        << "mu_r " << mu_r << " T_r " << tr;
    EXPECT_EQ(pair.translational, 0.0);
  }
}

TEST(Effects, TorsionalFrictionIsTheFluxWeightedTwistWork) {
  // The twisting impulse over a contact disc of the theory's radius, at pairs and at walls (the
  // wall's disc a_w from the pair's a), from nearly uncapped to fully capped; and a_w/a itself
  // from the rule's Hertz arms at every impact's speed, nearly uncapped, for walls of the spheres'
  // rubber and of steel.
  const double tt = 1e-3, omega = 10.0, nu_w = 4.0, e = 0.8, e_w = 0.6;
  for (auto [mu, tr, wall_modulus] :
       {std::tuple{0.05, 0.7e-3, 50e6}, {0.05, 0.7e-3, 200e9}, {0.5, 0.7e-3, 50e6}, {2.0, 1e-6, 50e6}}) {
    SpinResistance law;
    law.twisting_friction = mu;
    const Scenario s = scenario_from(
        periodic_gas(10, 0.01, 0.8, 0.0, 0.7, 1.0, fmt::format("[effects.torsional_friction]\ncoefficient = {}\n", mu)),
        {fmt::format("wall.youngs_modulus={}", wall_modulus), "wall.poisson_ratio=0.3"});
    const EffectSpec& spec = *s.effect("torsional_friction");
    const EffectInfo& effect = *find_effect("torsional_friction");
    const TemperatureRates pair = effect.theory_rates(spec, {tt, tr, omega, 0.0, e, e_w, &s});
    const TemperatureRates wall = effect.theory_rates(spec, {tt, tr, 0.0, nu_w, e, e_w, &s});
    const double a = spec["contact_radius_ratio"] * s.particles.diameter;
    const double sampled_pair = sampled_spin_loss_rate(s, law, false, tt, tr, omega, e, a);
    // The wall's disc the theory implies: per hit and per unit (1+e) its term is 2 a_w/a the pair's.
    const double a_wall = a * (wall.rotational / nu_w / (1 + e_w)) / (pair.rotational / omega / (1 + e)) / 2;
    EXPECT_NEAR(pair.rotational / sampled_pair, 1.0, 0.01) << "mu " << mu << " T_r " << tr;
    EXPECT_NEAR(wall.rotational / sampled_spin_loss_rate(s, law, true, tt, tr, nu_w, e_w, a_wall), 1.0, 0.01)
        << "mu " << mu << " T_r " << tr;
    EXPECT_EQ(wall.translational, 0.0);
    if (mu > 0.1) continue;
    // With the Hertz arms: the wall's loss over the pair's, per hit and per unit (1+e), is the
    // theory's.
    const double hertz_ratio = (sampled_spin_loss_rate(s, law, true, tt, tr, nu_w, e_w) / nu_w / (1 + e_w)) /
                               (sampled_spin_loss_rate(s, law, false, tt, tr, omega, e) / omega / (1 + e));
    EXPECT_NEAR(hertz_ratio / ((wall.rotational / nu_w / (1 + e_w)) / (pair.rotational / omega / (1 + e))), 1.0, 0.01)
        << "wall modulus " << wall_modulus;
  }
}

namespace {

// 57 rubber spheres in the drop box under g-jitter; `extra` adds tables or keys.
Scenario jitter_box(const std::string& extra) {
  return scenario_from(R"(
[box]
size = [0.3, 0.3, 0.4]
)" + roughgas::testing::rubber_spheres(57) +
                       R"([contact]
normal_restitution = 0.8
[initial]
translational_energy = 1e-3
rotational_energy = 0.6e-3
[run]
duration = 1.0
)" + extra);
}

}  // namespace

TEST(Effects, ResidualAccelerationLimits) {
  const Scenario s = jitter_box("[effects.residual_acceleration]\nacceleration = 0.1\n");
  const EffectSpec& spec = *s.effect("residual_acceleration");
  const EffectInfo& info = *find_effect("residual_acceleration");
  const double nu = 2.0, e = 0.8, m = s.particles.mass, a2 = 0.01, t_t = 1e-3;
  auto rates = [&](const EffectSpec& j, const Scenario& sc, std::array<double, 3> flow, double e_w = 0.8) {
    return info.theory_rates(j, {t_t, 0.6e-3, 5.0, nu, e, e_w, &sc, flow});
  };
  auto sum = [](const std::array<double, 3>& x) { return x[0] + x[1] + x[2]; };
  // A steady field (correlation time inf, the default) does bounded work on a confined gas: no heating.
  EXPECT_EQ(sum(rates(spec, s, {}).bulk_energy), 0.0);
  // Fast jitter (t_j far below the wall relaxation and the sloshing period): every sphere's
  // velocity diffuses at the same rate, power m a^2 t_j per sphere, all of it into the coherent
  // flow, none into heat while there is no flow yet.
  EffectSpec jitter = spec;
  jitter.parameters["correlation_time"] = 1e-6;
  const TemperatureRates fast = rates(jitter, s, {});
  EXPECT_NEAR(sum(fast.bulk_energy) / (m * a2 * 1e-6), 1.0, 1e-5);
  EXPECT_EQ(fast.translational, 0.0);
  EXPECT_EQ(fast.rotational, 0.0);
  // A slow flow (Mach 1e-3) relaxes at 2 gamma_i, gamma_i = 4 (1 + e_w)(A_i/A) nu_w, and the walls
  // keep (3/4)(1 - e_w) of it: the first order of the drifting Maxwellian's effusion fluxes.
  const Eigen::Vector3d reach = s.box.size.array() - s.particles.diameter;
  const double area = 2.0 * (reach.x() * reach.y() + reach.y() * reach.z() + reach.z() * reach.x());
  const double slow = 1e-6 * 0.5 * t_t;  // E_i = (1/2) m V^2 with V = 1e-3 sigma
  jitter.parameters["acceleration"] = 0.0;
  for (const double e_w : {0.5, 0.8, 1.0}) {
    const TemperatureRates relax = rates(jitter, s, {slow, slow, slow}, e_w);
    double loss = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double gamma = 4.0 * (1.0 + e_w) * (reach.prod() / reach[i] / area) * nu;
      EXPECT_NEAR(-relax.bulk_energy[i] / (2.0 * gamma * slow), 1.0, 1e-5) << "axis " << i << " e_w " << e_w;
      loss += 2.0 * gamma * slow;
    }
    EXPECT_NEAR(1.5 * relax.translational / ((1.0 - 0.75 * (1.0 - e_w)) * loss), 1.0, 1e-5) << "e_w " << e_w;
  }
  // Elastic walls at any Mach number dissipate nothing: what leaves the flow is heat.
  for (const double mach : {0.3, 1.0, 3.0, 10.0}) {
    const double flow = 0.5 * mach * mach * t_t;
    const TemperatureRates r = rates(jitter, s, {flow, 0.0, 2.0 * flow}, 1.0);
    EXPECT_NEAR(1.5 * r.translational / -sum(r.bulk_energy), 1.0, 1e-12) << "Mach " << mach;
  }
  // A fast flow (Mach 30) strikes each wall whole: loss (1 + e_w) m V^3 n_w/n per unit volume, i.e.
  // per sphere (1 + e_w) m V^3 (A_i/V) c_w with c_w the contact factor nu_w sqrt(2 pi m/T)/(A/V);
  // the walls keep (1 - e_w)/2 of it.
  {
    const double mach = 30.0, flow = 0.5 * mach * mach * t_t, v = mach * std::sqrt(t_t / m);
    const TemperatureRates r = rates(jitter, s, {flow, 0.0, 0.0}, e);
    const double contact_rate =
        nu * std::sqrt(2.0 * std::numbers::pi * m / t_t) / area;  // nu_w per unit wall area and speed
    const double expected = (1.0 + e) * m * v * v * v * (reach.prod() / reach[0]) * contact_rate;
    EXPECT_NEAR(-r.bulk_energy[0] / expected, 1.0, 2.0 / (mach * mach));
    EXPECT_NEAR(1.5 * r.translational / ((1.0 - 0.5 * (1.0 - e)) * expected), 1.0, 3.0 / (mach * mach));
  }
  // stream_dissipation takes its share of the heat.
  jitter.parameters["stream_dissipation"] = 0.7;
  const double cut = rates(jitter, s, {slow, slow, slow}).translational;
  jitter.parameters["stream_dissipation"] = 0.0;
  EXPECT_NEAR(cut / rates(jitter, s, {slow, slow, slow}).translational, 0.3, 1e-12);
  // Unconfined (a box far larger than the spheres' flights): no sloshing, the power is that of a
  // free particle relaxed at gamma: (m a^2/3) sum_i t_j/(1 + gamma_i t_j).
  Scenario wide = s;
  wide.box.size = Eigen::Vector3d::Constant(1e7);
  jitter.parameters["acceleration"] = 0.1;
  jitter.parameters["correlation_time"] = 0.5;
  const double gamma_cube = 4.0 * (1.0 + e) / 6.0 * nu;
  EXPECT_NEAR(sum(rates(jitter, wide, {}).bulk_energy) / (m * a2 * 0.5 / (1 + gamma_cube * 0.5)), 1.0, 1e-6);
  // Confinement cuts slow jitter: at t_j = 2 s in the 0.3-0.4 m box (sloshing omega t_j about 5)
  // the gas takes less than a fifth of the free particle's power.
  jitter.parameters["correlation_time"] = 2.0;
  EXPECT_LT(sum(rates(jitter, s, {}).bulk_energy), 0.2 * sum(rates(jitter, wide, {}).bulk_energy));
  // No walls, no effect.
  EXPECT_EQ(sum(info.theory_rates(spec, {1e-3, 0.6e-3, 5.0, 0.0, e, e, &s, {}}).bulk_energy), 0.0);
}

// Rough walls rub the flow: with elastic walls (e_w = 1) that dissipate nothing in the normal
// direction, a slow flow along x loses 2 eta E per hit on the four walls parallel to it, of which
// the spin takes q ((1 + beta)/(1 + q))^2 E, the thermal motion eta^2 E, and the rest,
// (1 - beta^2) q/(1 + q) E, the sticking impacts dissipate (energy of Walton's sticking rule).
TEST(Effects, RoughWallsTurnTheFlowIntoSpinAndHeat) {
  const Scenario s = jitter_box(R"([wall]
normal_restitution = 1.0
tangential = "constant"
tangential_restitution = 0.3
[effects.residual_acceleration]
acceleration = 0.0
correlation_time = 0.01
)");
  const double nu = 2.0, t_t = 1e-3, flow = 1e-6 * 0.5 * t_t, q = s.particles.reduced_inertia(), beta = 0.3;
  const TemperatureRates r =
      find_effect("residual_acceleration")
          ->theory_rates(*s.effect("residual_acceleration"), {t_t, 0.6e-3, 5.0, nu, 0.8, 1.0, &s, {flow, 0.0, 0.0}});
  const Eigen::Vector3d reach = s.box.size.array() - s.particles.diameter;
  const double area = 2.0 * (reach.x() * reach.y() + reach.y() * reach.z() + reach.z() * reach.x());
  const double rubbing =
      nu * 2.0 * (reach.x() * reach.y() + reach.x() * reach.z()) / area;  // hits on the y and z walls
  const double eta = (1 + beta) * q / (1 + q), normal = 8.0 * 2.0 * (reach.y() * reach.z() / area) * nu * flow;
  const double spin = q * std::pow((1 + beta) / (1 + q), 2) * flow * rubbing;
  EXPECT_NEAR(-r.bulk_energy[0] / (normal + 2.0 * eta * flow * rubbing), 1.0, 1e-5);
  EXPECT_NEAR(1.5 * r.rotational / spin, 1.0, 1e-12);
  EXPECT_NEAR(1.5 * r.translational / (normal + eta * eta * flow * rubbing), 1.0, 1e-5);
  const double dissipated = -r.bulk_energy[0] - 1.5 * (r.translational + r.rotational);
  EXPECT_NEAR(dissipated / ((1 - beta * beta) * q / (1 + q) * flow * rubbing), 1.0, 1e-3);
}

// Energy conservation of the integrated equations: elastic smooth spheres in elastic smooth walls
// under fast jitter gain exactly the jitter's power m a^2 t_j per sphere, first in the flow,
// which the walls turn into heat; E_T observed is both.
TEST(BoxModel, JitterOnAnElasticGasAddsExactlyItsPower) {
  const Scenario s = scenario_from(R"(
[box]
size = [0.3, 0.3, 0.4]
)" + roughgas::testing::rubber_spheres(57) +
                                   R"([contact]
normal_restitution = 1.0
tangential = "constant"
tangential_restitution = -1.0
[wall]
normal_restitution = 1.0
tangential = "constant"
tangential_restitution = -1.0
[initial]
translational_energy = 1e-3
rotational_energy = 0.6e-3
[run]
duration = 5.0
samples = 11
[effects.residual_acceleration]
acceleration = 0.5
correlation_time = 1e-5
)");
  const Series out = run(s);
  const double power = s.particles.mass * 0.25 * 1e-5;
  for (std::size_t k = 0; k < out.time.size(); ++k) {
    EXPECT_NEAR(out.translational_energy[k] - 1e-3, power * out.time[k], 1e-4 * power * out.time[k] + 1e-15)
        << out.time[k];
    EXPECT_NEAR(out.rotational_energy[k], 0.6e-3, 1e-12);
  }
  // The flow is in the box's frame: its energy shows in the components, largest along the long
  // axis z, whose walls are the smallest and relax it least.
  const Eigen::Vector3d late = out.translational_energy_components.back();
  EXPECT_GT(late.z(), late.x());
  EXPECT_NEAR(late.x(), late.y(), 1e-9 * late.x());
}

// The tabulated Walton averages against the direct quadrature, pairs and walls, across ratios
// far apart and temperatures over eight decades (the table is scale-free).
TEST(BoxModel, TabulatedWaltonAveragesMatchTheQuadrature) {
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml");
  const BoxModel model(s);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log_theta(std::log(1e-3), std::log(1e3)),
      log_t(std::log(1e-9), std::log(1e-1));
  for (int k = 0; k < 200; ++k) {
    const double t_t = std::exp(log_t(rng)), t_r = t_t * std::exp(log_theta(rng));
    const Derivatives d = model.derivatives(t_t, t_r);
    const EnergyChange pair = mean_energy_change(pair_geometry(s.particles, t_t, t_r), s.contact);
    const EnergyChange wall = mean_energy_change(wall_geometry(s.particles, t_t, t_r), s.wall);
    const double omega = model.pair_collision_frequency(t_t), nu = model.wall_collision_frequency(t_t);
    const double dt = omega / 3.0 * pair.translational + 2.0 / 3.0 * nu * wall.translational;
    const double dr = omega / 3.0 * pair.rotational + 2.0 / 3.0 * nu * wall.rotational;
    const double scale = omega * (t_t + t_r);  // the size of the terms
    EXPECT_NEAR(d.translational_temperature, dt, 1e-9 * scale) << t_t << " " << t_r;
    EXPECT_NEAR(d.rotational_temperature, dr, 1e-9 * scale) << t_t << " " << t_r;
  }
}

// With viscoelastic spheres the table has a temperature axis: its bicubic reading against the
// direct quadrature of eps(g) (core/viscoelastic.hpp), pairs and walls, over the ratios and
// temperatures a cooling gas of the hidden-effect box passes through and far beyond.
TEST(BoxModel, TabulatedViscoelasticAveragesMatchTheQuadrature) {
  // The second dissipation time reads the table the first built (one table per contact law).
  for (const double dissipation_time : {6e-4, 2.5e-4}) {
    const Scenario s =
        load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml",
                      {fmt::format("effects.velocity_dependent_restitution.dissipation_time={}", dissipation_time)});
    const BoxModel model(s);
    const ParticleSpec& p = s.particles;
    const double pair_kappa = viscoelastic_kappa(effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio,
                                                                   s.contact.youngs_modulus, s.contact.poisson_ratio),
                                                 0.5 * p.radius(), 0.5 * p.mass);
    const double wall_kappa = viscoelastic_kappa(effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio,
                                                                   s.wall.youngs_modulus, s.wall.poisson_ratio),
                                                 p.radius(), p.mass);
    const RestitutionLaw pair_eps = [&](double g) { return viscoelastic_restitution(g, dissipation_time, pair_kappa); };
    const RestitutionLaw wall_eps = [&](double g) { return viscoelastic_restitution(g, dissipation_time, wall_kappa); };
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> log_theta(std::log(1e-2), std::log(1e2)),
        log_t(std::log(1e-9), std::log(1e-2));
    double worst = 0.0;
    for (int k = 0; k < 60; ++k) {
      const double t_t = std::exp(log_t(rng)), t_r = t_t * std::exp(log_theta(rng));
      const Derivatives d = model.derivatives(t_t, t_r);
      const EnergyChange pair = mean_energy_change(pair_geometry(p, t_t, t_r), s.contact, pair_eps);
      const EnergyChange wall = mean_energy_change(wall_geometry(p, t_t, t_r), s.wall, wall_eps);
      const double omega = model.pair_collision_frequency(t_t), nu = model.wall_collision_frequency(t_t);
      const double dt = omega / 3.0 * pair.translational + 2.0 / 3.0 * nu * wall.translational;
      const double dr = omega / 3.0 * pair.rotational + 2.0 / 3.0 * nu * wall.rotational;
      const double scale = omega * (t_t + t_r);
      worst = std::max(
          {worst, std::abs(d.translational_temperature - dt) / scale, std::abs(d.rotational_temperature - dr) / scale});
      EXPECT_NEAR(d.translational_temperature, dt, 1e-6 * scale) << dissipation_time << " " << t_t << " " << t_r;
      EXPECT_NEAR(d.rotational_temperature, dr, 1e-6 * scale) << dissipation_time << " " << t_t << " " << t_r;
    }
    std::printf("A = %.1e s: worst relative deviation %.2e\n", dissipation_time, worst);
  }
}

// Clustering's theory face (core/effects/clustering.cpp): the pair rate, quadratic in the local
// density, averaged over density fluctuations is <n^2>/<n>^2 = 1 + <dn^2>/n^2 times the uniform
// gas's (Goldhirsch & Zanetti 1993), and the cooling it drives with it.
TEST(Effects, ClusteringRaisesThePairRateByOnePlusTheDensityVariance) {
  const Scenario uniform = scenario_from(periodic_gas(1000, 0.05, 0.8, 0.0, 0.5, 1.0));
  const Scenario clustered =
      scenario_from(periodic_gas(1000, 0.05, 0.8, 0.0, 0.5, 1.0, "[effects.clustering]\ndensity_variance = 0.3\n"));
  const double t_t = 1e-4, t_r = 0.5e-4;
  EXPECT_NEAR(BoxModel(clustered).pair_collision_frequency(t_t) / BoxModel(uniform).pair_collision_frequency(t_t), 1.3,
              1e-12);
  const Derivatives a = BoxModel(uniform).derivatives(t_t, t_r), b = BoxModel(clustered).derivatives(t_t, t_r);
  EXPECT_NEAR(b.translational_temperature / a.translational_temperature, 1.3, 1e-12);
  EXPECT_NEAR(b.rotational_temperature / a.rotational_temperature, 1.3, 1e-12);
}

// The drive's balance (data/scenarios/driven57.toml): Newton's root from the homogeneous start is
// where the time integration settles after 60 s (some 40 relaxation times), and at any state the
// energy rate (3/2)(dT_t/dt + dT_r/dt) is the drive's power less the collisions' loss.
TEST(BoxModel, DrivenSteadyStateIsTheOdesLongTimeLimit) {
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/driven57.toml",
                                   {"run.duration=60", "run.samples=3"});
  const BoxModel model(s);
  const double t_t0 = 2.0 / 3.0 * s.initial.translational_energy, t_r0 = 2.0 / 3.0 * s.initial.rotational_energy;
  const SteadyBalance b = model.steady_state(1.0, t_t0, t_r0);
  ASSERT_TRUE(b.converged);
  const Series ode = run(s);
  EXPECT_NEAR(1.5 * b.translational_temperature / ode.translational_energy.back(), 1.0, 1e-6);
  EXPECT_NEAR(1.5 * b.rotational_temperature / ode.rotational_energy.back(), 1.0, 1e-6);
  EXPECT_GT(b.translational_temperature, 2.0 * t_t0);  // the drive heats the gas from its start
  EXPECT_NEAR(b.collisional_loss / b.drive_power, 1.0, 1e-9);
  for (const auto& [t_t, t_r] : {std::pair{t_t0, t_r0}, std::pair{3.0 * t_t0, 0.1 * t_r0}}) {
    const Derivatives d = model.derivatives(t_t, t_r, {}, 1.0);
    EXPECT_NEAR(1.5 * (d.translational_temperature + d.rotational_temperature), d.drive_power - d.collisional_loss,
                1e-12 * d.collisional_loss);
  }
}

// One sphere is no gas: the theory, whose pair terms count N/V partners, refuses it.
TEST(BoxModel, OneSphereIsRefused) {
  Scenario s = scenario_from(periodic_gas(1000, 0.05, 0.8, 0.4, 0.3, 2.0));
  s.particles.count = 1;
  try {
    BoxModel model(s);
    ADD_FAILURE() << "one sphere accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("particles.count = 1: the kinetic theory's pair collisions need a partner"),
              std::string::npos)
        << e.what();
  }
}
