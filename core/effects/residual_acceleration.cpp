// Residual acceleration (g-jitter) of the container, acting on the gas through its walls.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// A uniform force -m a(t) on every sphere drives only the gas's centre-of-mass motion V; pair
// collisions conserve momentum, so only the walls relax it, and the coherent flow is a state of
// its own (TheoryState::bulk_energy, E_i = m <V_i^2>/2 per particle), not heat: its energy
// reaches the thermal motion only as the walls turn the flow round.
//
// Walls: a Maxwellian gas (sigma^2 = T_t/m) drifting at V_i = sqrt(2 E_i/m) against the two walls
// normal to axis i, normal restitution e_w, at any Mach number u = V_i/sigma (effusion fluxes
// of theory notes §5a for a shifted Maxwellian; derived here), per particle:
//   force -(1 + e_w) m sigma G(u) sqrt(2 pi) (A_i/A) nu_w,  G(u) = <v|v|>/sigma^2
//   wall dissipation beyond the resting gas's (1 - e_w^2)(m/2) sigma^2 (H(u) - H(0)) sqrt(2 pi) (A_i/A) nu_w,
//   H(u) = <|v|^3>/sigma^3,
// with A_i one such wall's area, A all walls' and nu_w the wall-hit rate. For u << 1 the flow's
// energy relaxes at 2 gamma_i, gamma_i = 4 (1 + e_w)(A_i/A) nu_w, and the walls dissipate
// (3/4)(1 - e_w) of it; for u >> 1 the whole flow strikes a wall every L_i/V_i.
// The walls parallel to the flow rub it: a hit turns the tangential velocity g by
// -eta g, eta = (1 + beta) q/(1 + q) (the sticking impulse of Walton's rule, theory notes §0;
// beta the wall's (sticking) tangential restitution, q = I/(m r^2)). Per hit the flow loses
// 2 eta E_i, the spin gains q ((1 + beta)/(1 + q))^2 E_i, the thermal motion eta^2 E_i, and the
// remainder, (1 - beta^2) q/(1 + q) E_i, is dissipated. Derived here.
// The rest of the flow's energy the normal walls turn into counter-streams; the share
// stream_dissipation of it is lost in the pair collisions of the dense, counter-streaming layer
// at the walls before it is thermal (0 in the dilute limit), the remainder heats the gas.
//
// Power (linear response, Kubo, Rep. Prog. Phys. 29, 255 (1966)): m Int_0^inf <a(0).a(s)> R(s) ds
// per sphere, R the velocity response of the confined flow, damped by gamma_i and held by the
// lowest sloshing mode omega_i = pi c/L_i, c = sqrt(5 T_t/(3 m)): R(p) = p/(p^2 + gamma_i p + omega_i^2).
// With exponential correlation (time t_j, a^2/3 per axis) the power along i is
// (m a^2/3) t_j/(1 + gamma_i t_j + omega_i^2 t_j^2): m a^2 t_j for fast jitter, zero for a steady
// field (t_j -> inf; the gas settles: the field's work is bounded). Derived here.

// <v|v|>/sigma^2 and <|v|^3>/sigma^3 for v normal with mean u sigma and deviation sigma.
double signed_square(double u) {
  return (u * u + 1.0) * std::erf(u / std::numbers::sqrt2) +
         u * std::sqrt(2.0 / std::numbers::pi) * std::exp(-0.5 * u * u);
}
double absolute_cube(double u) {
  return (u * u * u + 3.0 * u) * std::erf(u / std::numbers::sqrt2) +
         (u * u + 2.0) * std::sqrt(2.0 / std::numbers::pi) * std::exp(-0.5 * u * u);
}

// A steady field a along -z: the gas settles into an isothermal atmosphere, n(z) ~ e^{-z/l} with
// l = T_t/(m a), over the height h its centres reach, followed quasi-statically as it cools. Its
// potential energy per particle, U = T_t [1 - lambda/(e^lambda - 1)] with lambda = h/l, is
// released into the translation as T_t falls: dU/dT_t = 1 - (lambda/2)^2/sinh^2(lambda/2) (0 for a
// uniform gas, 1 for spheres hopping on the floor). The density contrast raises the pair
// collisions by <n^2>/<n>^2 - 1 = (lambda/2) coth(lambda/2) - 1 and the hits on floor and ceiling,
// n(0) + n(h) against 2 <n>, by the same factor; the side walls see the mean density. A layer is
// at least a diameter thick, so there l + sigma takes the place of l (the hopping monolayer's
// density, not a collapse). Derived here (the barometric distribution, Landau & Lifshitz,
// Statistical Physics §38).
TemperatureRates settling(double a, const TheoryState& s) {
  const Scenario& scenario = *s.scenario;
  const Eigen::Vector3d reach = scenario.box.size.array() - scenario.particles.diameter;
  const double l = s.translational_temperature / (scenario.particles.mass * a);
  const double half = 0.5 * reach[2] / l, layer = 0.5 * reach[2] / (l + scenario.particles.diameter);
  TemperatureRates out;
  if (!(half > 1e-6)) return out;
  const double contrast = layer / std::tanh(layer) - 1.0;
  out.translational_heat_capacity = half > 350.0 ? 1.0 : 1.0 - std::pow(half / std::sinh(half), 2);
  out.pair_collision_enhancement = contrast;
  out.wall_collision_enhancement = 2.0 * wall_area_share(scenario, 2) * contrast;
  return out;
}

TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  if (s.wall_collision_frequency <= 0.0 || s.translational_temperature <= 0.0) return {};  // periodic: a Galilean boost
  const double a = spec["acceleration"], t_j = spec["correlation_time"];
  const Scenario& scenario = *s.scenario;
  const double m = scenario.particles.mass;
  const double sigma2 = s.translational_temperature / m;
  const double sound = std::sqrt(5.0 * sigma2 / 3.0);
  const double e_w = s.wall_normal_restitution;
  const double q = scenario.particles.reduced_inertia();
  const double beta = wall_contact_law(scenario).tangential_restitution;
  const double eta = (1.0 + beta) * q / (1.0 + q);
  TemperatureRates out = std::isinf(t_j) ? settling(a, s) : TemperatureRates{};
  for (int i = 0; i < 3; ++i) {
    const double share = wall_area_share(scenario, i);  // A_i/A
    const double walls = std::sqrt(2.0 * std::numbers::pi) * share * s.wall_collision_frequency;
    const double linear_damping = 4.0 * (1.0 + e_w) * walls / std::sqrt(2.0 * std::numbers::pi);
    const double flow = std::max(s.bulk_energy[i], 0.0);
    const double u = std::sqrt(2.0 * flow / m / sigma2);
    const double relaxed = (1.0 + e_w) * m * sigma2 * u * signed_square(u) * walls;  // -F V_i
    const double at_walls = (1.0 - e_w * e_w) * 0.5 * m * sigma2 * (absolute_cube(u) - absolute_cube(0.0)) * walls;
    // Hits per particle and second on the four walls parallel to axis i, at rest: nu_w (1 - 2 A_i/A).
    const double rubbing = s.wall_collision_frequency * (1.0 - 2.0 * share);
    // The flow's momentum relaxation rate, (relaxed/(2 E_i), the linear one while there is no flow) + rubbing.
    const double damping = (u > 1e-8 ? relaxed / (2.0 * flow) : linear_damping) + eta * rubbing;
    const double omega = std::numbers::pi * sound / scenario.box.size[i];
    const double power =
        std::isinf(t_j) ? 0.0 : (m * a * a / 3.0) * t_j / (1.0 + damping * t_j + omega * omega * t_j * t_j);
    out.bulk_energy[i] = power - relaxed - 2.0 * eta * flow * rubbing;
    out.rotational += (2.0 / 3.0) * q * std::pow((1.0 + beta) / (1.0 + q), 2) * flow * rubbing;
    out.translational += (2.0 / 3.0) * eta * eta * flow * rubbing;
    // Hits on the two walls of axis i, which take 2 A_i/A of the resting gas's: <|v|> of the
    // drifting Maxwellian over its value at rest.
    const double hits =
        u * std::erf(u / std::numbers::sqrt2) + std::sqrt(2.0 / std::numbers::pi) * (std::exp(-0.5 * u * u) - 1.0);
    out.wall_collisions += walls * hits;  // nu_w (2 A_i/A) hits/sqrt(2/pi)
    // The flow sloshes against the walls as the box's lowest acoustic modes, whose density
    // contrast is V/c (linear acoustics: delta n/n = v/c): the pair collisions, which go as n^2,
    // rise by <(delta n/n)^2> = 2 E_i/(m c^2). Derived here.
    out.pair_collision_enhancement += 2.0 * flow / (m * sound * sound);
    out.translational += (2.0 / 3.0) * (1.0 - spec["stream_dissipation"]) * (relaxed - at_walls);  // dT_t = (2/3) dE
  }
  return out;
}

std::string plausible_acceleration(double a, const EffectSpec& spec, const Scenario& s) {
  const double t_j = spec["correlation_time"];
  if (std::isinf(t_j))
    return fmt::format(
        "{:.3g} g (drop towers about 1e-6 g, parabolic flights up to 1e-2 g), steady: a potential energy m a h of "
        "{:.3g} J per sphere over the box's height",
        a / 9.81, s.particles.mass * a * (s.box.size[2] - s.particles.diameter));
  return fmt::format(
      "{:.3g} g (drop towers about 1e-6 g, parabolic flights up to 1e-2 g) at a correlation time of {:.3g} s: "
      "a jitter power m a^2 t_j of {:.3g} W per sphere",
      a / 9.81, t_j, s.particles.mass * a * a * t_j);
}

// The EDMD's flight under the same field: pair predictions stay straight (every sphere feels it).
void edmd_setup(const EffectSpec& spec, const Scenario&, EdmdSettings& edmd) {
  edmd.container_jitter = true;
  edmd.jitter_rms = spec["acceleration"];
  edmd.jitter_time = spec["correlation_time"];
}

// The container's acceleration as a uniform field on every sphere.
void dem_setup(const EffectSpec& spec, const Scenario&, DemSettings& dem) {
  dem.container_jitter = true;
  dem.jitter_rms = spec["acceleration"];
  dem.jitter_time = spec["correlation_time"];
}

}  // namespace

EffectInfo residual_acceleration_effect() {
  EffectInfo info{
      "residual_acceleration",
      "Residual acceleration of the container (g-jitter), feeding energy through the walls",
      "this work (theory face); drop tower 1e-6 g, parabolic flight up to 0.1 g: seed paper §2",
      {{"acceleration",
        "m s-2",
        9.81e-6,
        0.0,
        100.0,
        "rms magnitude of the container's acceleration",
        FitRole::free,
        std::numeric_limits<double>::quiet_NaN(),
        {},
        plausible_acceleration},
       // Two hypotheses the fit's candidate scans: a steady field (the library's default), in
       // which a confined gas settles, and white jitter of 0.01 s. Jitter faster than the wall
       // relaxation (1/gamma_i, about 0.5 s here at the start) and the samples heats by its low-frequency
       // power m a^2 t_j alone, so there the fitted acceleration measures that power (report:
       // "power").
       {"correlation_time",
        "s",
        std::numeric_limits<double>::infinity(),
        1e-9,
        std::numeric_limits<double>::infinity(),
        "correlation time of the jitter (inf: a constant acceleration)",
        FitRole::held,
        0.01,
        {0.01, std::numeric_limits<double>::infinity()}},
       // A dimensionless share the data may put anywhere in [0, 1]: scanned beside the strength.
       {"stream_dissipation",
        "1",
        0.0,
        0.0,
        1.0,
        "share of the heat made by the walls from the flow that pair collisions dissipate before it is thermal (0: "
        "the dilute limit)",
        FitRole::free_theory_only,
        std::numeric_limits<double>::quiet_NaN(),
        {0.0, 0.4, 0.8}}},
      theory,
      "centre-of-mass flow E_i as a state: dE_i/dt = (m a^2/3) t_j/(1 + g_i t_j + (pi c t_j/L_i)^2) - (wall "
      "relaxation of a drifting Maxwellian, any Mach number); heat: what the walls do not dissipate, less "
      "stream_dissipation; observed E_T = 3 T_t/2 + sum E_i; a steady field: the isothermal atmosphere's "
      "potential energy released as it cools, collisions raised by its density contrast",
      "uniform body force m a(t) (steady along -z, or an Ornstein-Uhlenbeck jitter)",
      "exact parabolic free flight in a(t), held over steps of t_j/4 of the Ornstein-Uhlenbeck jitter"};
  info.dem_setup = dem_setup;
  info.edmd_setup = edmd_setup;
  // A closure of the theory's flow states: the particle models resolve the streaming layer.
  parameter(info, "stream_dissipation").used_by = {true, false, false};
  return info;
}

}  // namespace roughgas
