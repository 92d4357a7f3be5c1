// Torsional (spin) friction: Coulomb friction over the contact disc resists relative spin.
#include <cmath>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// Torque (3 pi/16) mu a F_n for a Hertzian pressure on a disc of radius a (Lubkin, J. Appl.
// Mech. 18, 183 (1951)); Maxwellian averages give dT_r/dt = -(omega/3)(3 pi/8)(a/sigma)(1+e) mu
// sqrt(T_t T_r / q) (theory notes §5c).
TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  const double q = s.scenario->particles.reduced_inertia();
  const double root = std::sqrt(s.translational_temperature * s.rotational_temperature / q);
  return {0.0, -(s.pair_collision_frequency / 3.0) * (3.0 * std::numbers::pi / 8.0) * spec["contact_radius_ratio"] *
                   (1.0 + s.pair_normal_restitution) * spec["coefficient"] * root};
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
      "dT_r/dt -= (omega/3)(3 pi/8)(a/sigma)(1+e) mu sqrt(T_t T_r/q)",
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
