// Stokes drag of the surrounding gas on translation and rotation.
#include <fmt/format.h>

#include <limits>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

std::string plausible_viscosity(double v, const EffectSpec&, const Scenario&) {
  return fmt::format("{:.3g} times the viscosity of air at 20 C (1.81e-5 Pa s)", v / 1.81e-5);
}

TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  const ParticleSpec& p = s.scenario->particles;
  const double viscosity = spec["viscosity"];
  const double r = p.radius();
  // F = -6 pi mu R v (Stokes 1851) gives dT_t/dt = -(6 pi mu d / m) T_t; the torque
  // M = -8 pi mu R^3 w (Lamb, Hydrodynamics §334) gives dT_r/dt = -(16 pi mu R^3 / I) T_r.
  return {-6.0 * std::numbers::pi * viscosity * p.diameter / p.mass * s.translational_temperature,
          -16.0 * std::numbers::pi * viscosity * r * r * r / p.moment_of_inertia * s.rotational_temperature};
}

// The same force and torque as rates of the exact free flight: 1/tau_d = 6 pi mu R/m, 1/tau_r = 8 pi mu R^3/I.
void edmd_setup(const EffectSpec& spec, const Scenario& s, EdmdSettings& edmd) {
  const double r = s.particles.radius();
  edmd.drag_rate += 6.0 * std::numbers::pi * spec["viscosity"] * r / s.particles.mass;
  edmd.spin_drag_rate += 8.0 * std::numbers::pi * spec["viscosity"] * r * r * r / s.particles.moment_of_inertia;
}

// F = -6 pi mu R v (Stokes 1851), M = -8 pi mu R^3 w (Lamb §334) on every sphere.
void dem_setup(const EffectSpec& spec, const Scenario& s, DemSettings& dem) {
  const double r = s.particles.radius();
  dem.linear_drag += 6.0 * std::numbers::pi * spec["viscosity"] * r;
  dem.linear_spin_drag += 8.0 * std::numbers::pi * spec["viscosity"] * r * r * r;
}

}  // namespace

EffectInfo air_drag_linear_effect() {
  EffectInfo info{"air_drag_linear",
                  "Stokes drag of the residual gas on translation and rotation (low Reynolds number)",
                  "Stokes, Trans. Camb. Phil. Soc. 9, 8 (1851); Lamb, Hydrodynamics (1932) §334",
                  {{"viscosity",
                    "Pa s",
                    1.81e-5,
                    0.0,
                    1.0,
                    "dynamic viscosity of the gas (air at 20 C: 1.81e-5)",
                    FitRole::free,
                    std::numeric_limits<double>::quiet_NaN(),
                    {},
                    plausible_viscosity}},
                  theory,
                  "dT_t/dt -= (6 pi mu d/m) T_t, dT_r/dt -= (16 pi mu R^3/I) T_r",
                  "body force -6 pi mu R v and torque -8 pi mu R^3 w on every sphere",
                  "exact free flight: v e^{-t/tau_d}, w e^{-t/tau_r}, collisions in s = tau_d (1 - e^{-t/tau_d})"};
  info.dem_setup = dem_setup;
  info.edmd_setup = edmd_setup;
  return info;
}

}  // namespace roughgas
