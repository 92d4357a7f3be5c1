// Rolling resistance at particle and wall contacts (constant directional torque model).
#include <cmath>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// Torque mu_r R* F_n against the relative rolling rate (Ai et al. 2011, model A). Per collision
// the loss is mu_r R* J_n <|Omega_t|> with J_n = m*(1+e) g_n; Maxwellian averages give
// dT_r/dt = -(pi (1+e)/(12 sqrt q)) mu_r omega sqrt(T_t T_r) (theory notes §5b) for pairs and
// -(pi (1+e_w)/(3 sqrt q)) mu_r nu_w sqrt(T_t T_r) at the walls (R* = R, m* = m, Omega = w).
TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  const double q = s.scenario->particles.reduced_inertia();
  const double mu_r = spec["coefficient"];
  const double root = std::sqrt(s.translational_temperature * s.rotational_temperature);
  const double pi = std::numbers::pi;
  return {0.0, -(pi * (1.0 + s.pair_normal_restitution) / (12.0 * std::sqrt(q))) * mu_r *
                       s.pair_collision_frequency * root -
                   (pi * (1.0 + s.wall_normal_restitution) / (3.0 * std::sqrt(q))) * mu_r *
                       s.wall_collision_frequency * root};
}

}  // namespace

EffectInfo rolling_resistance_effect() {
  return {"rolling_resistance",
          "Rolling resistance torque mu_r R* F_n opposing the relative rolling of the contact",
          "Ai, Chen, Rotter & Ooi, Powder Technol. 206, 269 (2011), model A",
          {{"coefficient", "1", 0.05, 0.0, 1.0, "rolling friction coefficient mu_r"}},
          theory,
          "dT_r/dt -= pi(1+e)/(12 sqrt q) mu_r omega sqrt(T_t T_r) + pi(1+e_w)/(3 sqrt q) mu_r nu_w sqrt(T_t T_r)"};
}

}  // namespace roughgas
