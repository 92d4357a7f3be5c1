// Rolling resistance at particle and wall contacts (constant directional torque model).
#include <cmath>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// The torque never reverses the relative rolling within a contact: an angular impulse of
// L = mu_r R* J_n (at most I* |Omega_t|, I* = I/2 for a pair, I at a wall) removes
// L |Omega_t| - L^2/(2 I*), and I* |Omega_t|^2/2 where it stops the rolling. With the
// flux-weighted normal speed and the Gaussian tangential spin of a Maxwellian gas the mean is
// c G(r): c = <I* |Omega_t|^2/2> the loss when every collision stops the rolling, u the
// uncapped mean loss, r = u/c, and
//   G(r) = int_0^inf X e^{-X^2/2} [1 - e^{-s^2/2} + s sqrt(pi/2) erfc(s/sqrt2)] dX,
// s = k X, k = 2 r / pi (the inner average over |Omega_t| in closed form), and in closed form
// G = k arccot k (derived here). G -> r for small r (the uncapped law) and -> 1 for large r.
double capped_fraction(double r) {
  if (!(r > 0)) return 0.0;
  const double k = 2.0 * r / std::numbers::pi;
  return k * std::atan2(1.0, k);
}

// Torque mu_r R* F_n against the relative rolling rate (Ai et al. 2011, model A). Uncapped, the
// loss per collision is mu_r R* J_n <|Omega_t|> with J_n = m*(1+e) g_n; Maxwellian averages give
// dT_r/dt = -(pi (1+e)/(12 sqrt q)) mu_r omega sqrt(T_t T_r) for pairs (theory notes §5b) and
// -(pi (1+e_w)/(3 sqrt q)) mu_r nu_w sqrt(T_t T_r) at the walls; the caps are (omega/3) T_r and
// (2/3) nu_w T_r (every collision stopping the relative rolling).
TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  const double q = s.scenario->particles.reduced_inertia();
  const double mu_r = spec["coefficient"];
  const double t_r = s.rotational_temperature;
  const double root = std::sqrt(s.translational_temperature * t_r);
  const double pi = std::numbers::pi;
  auto capped = [](double uncapped, double cap) { return cap > 0 ? cap * capped_fraction(uncapped / cap) : 0.0; };
  const double pair = capped(
      (pi * (1.0 + s.pair_normal_restitution) / (12.0 * std::sqrt(q))) * mu_r * s.pair_collision_frequency * root,
      s.pair_collision_frequency / 3.0 * t_r);
  const double wall =
      capped((pi * (1.0 + s.wall_normal_restitution) / (3.0 * std::sqrt(q))) * mu_r * s.wall_collision_frequency * root,
             2.0 / 3.0 * s.wall_collision_frequency * t_r);
  return {0.0, -(pair + wall)};
}

std::string plausible_rolling(double, const EffectSpec&, const Scenario&) {
  return "rolling friction of rubber: of order 0.01-0.1 (theory notes: about 0.05)";
}

// The DEM torque integrated over a contact: an angular impulse mu_r R* J_n (core/collision_rules.hpp).
void edmd_setup(const EffectSpec& spec, const Scenario&, EdmdSettings& edmd) {
  edmd.rolling_friction = spec["coefficient"];
}

// The DEM's rolling sub-model with this coefficient at every contact.
void dem_setup(const EffectSpec& spec, const Scenario&, DemSettings& dem) {
  dem.contact_coefficients["rolling_friction"] = spec["coefficient"];
}

}  // namespace

EffectInfo rolling_resistance_effect() {
  EffectInfo info{
      "rolling_resistance",
      "Rolling resistance torque mu_r R* F_n opposing the relative rolling of the contact",
      "Ai, Chen, Rotter & Ooi, Powder Technol. 206, 269 (2011), model A",
      {{"coefficient",
        "1",
        0.05,
        0.0,
        1.0,
        "rolling friction coefficient mu_r",
        FitRole::free,
        std::numeric_limits<double>::quiet_NaN(),
        {},
        plausible_rolling}},
      theory,
      "dT_r/dt -= c G(u/c) for pairs and walls: u = pi(1+e)/(12 sqrt q) mu_r omega sqrt(T_t T_r), c = omega T_r/3 "
      "(walls: "
      "pi(1+e_w)/(3 sqrt q) mu_r nu_w sqrt(T_t T_r), 2 nu_w T_r/3); G(r) -> r uncapped, -> 1 when every contact "
      "stops the rolling",
      "rolling sub-model: torque mu_r R* F_n against the relative rolling",
      "angular impulse mu_r R* J_n against the relative rolling, capped where it stops it"};
  info.dem_setup = dem_setup;
  info.edmd_setup = edmd_setup;
  return info;
}

}  // namespace roughgas
