// Quadratic (Newton) drag of the surrounding gas on translation and rotation.
#include <fmt/format.h>

#include <limits>
#include <cmath>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// <|x|^3> of a Maxwellian 3-vector with <x_i^2> = s2: 8 sqrt(2/pi) s2^{3/2}.
// The sphere's C_D and C_M are known; the residual gas's density is not (an evacuated drop
// capsule, a parabolic-flight cabin): the fit frees the density alone.
std::string plausible_density(double v, const EffectSpec&, const Scenario&) {
  return fmt::format("{:.3g} times the density of air at 1 atm (1.2 kg/m3); a drop capsule is evacuated", v / 1.2);
}

TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  const ParticleSpec& p = s.scenario->particles;
  const double rho = spec["air_density"], c_d = spec["drag_coefficient"], c_m = spec["moment_coefficient"];
  const double r = p.radius();
  const double area = std::numbers::pi * r * r;
  const double k = 8.0 * std::sqrt(2.0) / (3.0 * std::sqrt(std::numbers::pi));
  // F = -(1/2) rho C_D pi R^2 |v| v: dT_t/dt = -(8 sqrt2/(3 sqrt pi)) rho C_D A (T_t/m)^{3/2}
  // (theory notes §5d); M = -(1/2) rho C_M R^5 |w| w (Sawatzki 1970) likewise with I for m.
  return {-k * rho * c_d * area * std::pow(s.translational_temperature / p.mass, 1.5),
          -k * rho * c_m * std::pow(r, 5) * std::pow(s.rotational_temperature / p.moment_of_inertia, 1.5)};
}

// The same force and torque per mass and moment of inertia, for the EDMD's exact free flight
// |v|(t) = |v0|/(1 + k |v0| t).
void edmd_setup(const EffectSpec& spec, const Scenario& s, EdmdSettings& edmd) {
  const double r = s.particles.radius();
  edmd.quadratic_drag +=
      0.5 * spec["air_density"] * spec["drag_coefficient"] * std::numbers::pi * r * r / s.particles.mass;
  edmd.quadratic_spin_drag +=
      0.5 * spec["air_density"] * spec["moment_coefficient"] * std::pow(r, 5) / s.particles.moment_of_inertia;
}

// F = -(1/2) rho C_D pi R^2 |v| v, M = -(1/2) rho C_M R^5 |w| w on every sphere.
void dem_setup(const EffectSpec& spec, const Scenario& s, DemSettings& dem) {
  const double r = s.particles.radius();
  dem.quadratic_drag += 0.5 * spec["air_density"] * spec["drag_coefficient"] * std::numbers::pi * r * r;
  dem.quadratic_spin_drag += 0.5 * spec["air_density"] * spec["moment_coefficient"] * std::pow(r, 5);
}

}  // namespace

EffectInfo air_drag_quadratic_effect() {
  EffectInfo info{
      "air_drag_quadratic",
      "Newton drag of the residual gas, force (1/2) rho C_D pi R^2 v^2 and torque (1/2) rho C_M R^5 w^2",
      "Newton drag, e.g. Clift, Grace & Weber, Bubbles, Drops and Particles (1978); rotating sphere: "
      "Sawatzki, Acta Mech. 9, 159 (1970)",
      {{"air_density",
        "kg m-3",
        1.2,
        0.0,
        1e3,
        "density of the gas (air at 20 C, 1 atm: 1.2)",
        FitRole::free,
        std::numeric_limits<double>::quiet_NaN(),
        {},
        plausible_density},
       {"drag_coefficient", "1", 0.5, 0.0, 10.0, "C_D of a sphere (about 0.5 at Re 1e3-1e5)"},
       {"moment_coefficient", "1", 0.35, 0.0, 10.0,
        "C_M of a rotating sphere (Sawatzki: 6.45/sqrt(Re_w) + 32.1/Re_w, 0.35 at Re_w = 500)"}},
      theory,
      "dT_t/dt -= (8 sqrt2/(3 sqrt pi)) rho C_D pi R^2 (T_t/m)^{3/2}; dT_r/dt -= the same with C_D pi R^2 -> C_M "
      "R^5, m -> I",
      "body force -(rho C_D pi R^2/2)|v| v and torque -(rho C_M R^5/2)|w| w",
      "exact free flight |v0|/(1 + k |v0| t) along v0; pair contacts by conservative advancement"};
  info.dem_setup = dem_setup;
  info.edmd_setup = edmd_setup;
  return info;
}

}  // namespace roughgas
