// Torsional (spin) friction: Coulomb friction over the contact disc resists relative spin.
#include <cmath>
#include <numbers>

#include "core/effects.hpp"
#include "core/hertz.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// The Hertz contact radius at a wall over a pair's, a_w/a = 2^{2/5} (E*_pair/E*_wall)^{1/5}: a =
// sqrt(R* delta_max) grows as R*^{2/5} m*^{1/5} E*^{-1/5} v^{2/5} (core/hertz.hpp), and a wall
// doubles R* and m* while its impacts come at 1/sqrt(2) of a pair's relative speed.
double wall_contact_radius_factor(const Scenario& s) {
  return std::pow(2.0, 0.4) * std::pow(pair_modulus(s) / wall_modulus(s), 0.2);
}

// Torque (3 pi/16) mu a F_n for a Hertzian pressure on a disc of radius a (Lubkin, J. Appl.
// Mech. 18, 183 (1951)); uncapped, Maxwellian averages give dT_r/dt = -u with u = (omega/3)
// (3 pi/8)(a/sigma)(1+e) mu sqrt(T_t T_r / q) for pairs (theory notes §5c) and (2/3) nu_w
// (3 pi/8)(a_w/sigma)(1+e_w) mu sqrt(T_t T_r / q) at the walls. The angular impulse L never
// reverses the twist Omega_n: it removes (I*/2)[Omega_n^2 - (|Omega_n| - L/I*)_+^2], whose mean
// over a Gaussian Omega_n and the flux-weighted normal speeds is c H(u/c), H(t) = t sqrt(1+t^2) - t^2
// (derived here), with c = (omega/3) T_r or (2/3) nu_w T_r the loss when every contact stops the
// twist. H -> t for small t and -> 1/2 for large t.
double capped_twist(double uncapped, double cap) {
  if (!(cap > 0)) return 0.0;
  const double t = uncapped / cap;
  return cap * t / (std::sqrt(1.0 + t * t) + t);  // t (sqrt(1+t^2) - t), without the cancellation
}

TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  const double q = s.scenario->particles.reduced_inertia();
  const double t_r = s.rotational_temperature;
  const double root = std::sqrt(s.translational_temperature * t_r / q);
  const double per_radius = (3.0 * std::numbers::pi / 8.0) * spec["coefficient"] * root;
  const double a = spec["contact_radius_ratio"], a_wall = wall_contact_radius_factor(*s.scenario) * a;
  const double pair_rate = s.pair_collision_frequency / 3.0, wall_rate = 2.0 / 3.0 * s.wall_collision_frequency;
  const double pair = capped_twist(pair_rate * a * (1.0 + s.pair_normal_restitution) * per_radius, pair_rate * t_r);
  const double wall =
      capped_twist(wall_rate * a_wall * (1.0 + s.wall_normal_restitution) * per_radius, wall_rate * t_r);
  return {0.0, -(pair + wall)};
}

// The DEM torque integrated over a Hertz contact: an angular impulse (core/collision_rules.hpp).
void edmd_setup(const EffectSpec& spec, const Scenario&, EdmdSettings& edmd) {
  edmd.twisting_friction = spec["coefficient"];
}

// The DEM's twisting sub-model with this coefficient at every contact.
void dem_setup(const EffectSpec& spec, const Scenario&, DemSettings& dem) {
  dem.contact_coefficients["twisting_friction"] = spec["coefficient"];
}

}  // namespace

EffectInfo torsional_friction_effect() {
  EffectInfo info{
      "torsional_friction",
      "Coulomb friction over the Hertz contact disc resisting relative spin about the normal",
      "Lubkin, J. Appl. Mech. 18, 183 (1951); Luding, Granular Matter 10, 235 (2008)",
      {{"coefficient", "1", 0.5, 0.0, 10.0, "sliding friction coefficient over the contact disc", FitRole::free},
       {"contact_radius_ratio", "1", 0.02, 0.0, 0.5, "contact radius over diameter, a/sigma"}},
      theory,
      "dT_r/dt -= c H(u/c): u = (omega/3)(3 pi/8)(a/sigma)(1+e) mu sqrt(T_t T_r/q) uncapped, c = omega T_r/3; "
      "at the walls (2/3) nu_w for omega/3, e_w and a_w = 2^{2/5} (E*_pair/E*_wall)^{1/5} a",
      "twisting sub-model: torque against the relative spin about the normal",
      "angular impulse (3 pi/16) mu kappa sqrt(R* delta_max) J_n against the relative twisting, capped"};
  info.dem_setup = dem_setup;
  info.edmd_setup = edmd_setup;
  // The DEM's contact disc has the radius of its overlap, sqrt(R* delta).
  parameter(info, "contact_radius_ratio").used_by = {true, false, false};
  info.default_candidate = false;  // from the cooling curves alone it is rolling resistance
  return info;
}

}  // namespace roughgas
