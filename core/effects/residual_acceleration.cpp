// Residual acceleration (g-jitter) of the container, acting on the gas through its walls.
#include <cmath>
#include <limits>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// In the freely falling frame the walls move with the velocity u(t) the container gains from
// its acceleration a(t) (rms magnitude a, exponential correlation time t_j). A wall hit at
// speed u_n returns (1+e_w)^2 m <u_n^2>/2 on average; u accumulates since the sphere's last wall
// hit (exponential with rate nu_w), so <u^2> = 2 a^2 t_j / (nu_w (1 + nu_w t_j)) (Ornstein-
// Uhlenbeck velocity; t_j -> inf is a constant acceleration) and <u_n^2> = <u^2>/3. Hence
// dT_t/dt += (2/9) m (1+e_w)^2 a^2 t_j / (1 + nu_w t_j). Derived here; theory notes §5e.
TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  if (s.wall_collision_frequency <= 0.0) return {};  // a uniform field is a Galilean boost
  const double a = spec["acceleration"], t_j = spec["correlation_time"];
  const double e = s.wall_normal_restitution;
  const double memory = 1.0 / (1.0 / t_j + s.wall_collision_frequency);  // t_j/(1 + nu_w t_j)
  return {(2.0 / 9.0) * s.scenario->particles.mass * (1.0 + e) * (1.0 + e) * a * a * memory, 0.0};
}

}  // namespace

EffectInfo residual_acceleration_effect() {
  return {"residual_acceleration",
          "Residual acceleration of the container (g-jitter), feeding energy through the walls",
          "this work (theory face); drop tower 1e-6 g, parabolic flight up to 0.1 g: seed paper §2",
          {{"acceleration", "m s-2", 9.81e-6, 0.0, 100.0, "rms magnitude of the container's acceleration"},
           {"correlation_time", "s", std::numeric_limits<double>::infinity(), 1e-9,
            std::numeric_limits<double>::infinity(), "correlation time of the jitter (inf: a constant acceleration)"}},
          theory,
          "dT_t/dt += (2/9) m (1+e_w)^2 a^2 t_j/(1 + nu_w t_j)",
          "uniform body force m a(t) (steady along -z, or an Ornstein-Uhlenbeck jitter)",
          ""};
}

}  // namespace roughgas
