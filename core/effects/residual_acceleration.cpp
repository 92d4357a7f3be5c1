// Residual acceleration (g-jitter) of the container, acting on the gas through its walls.
#include <cmath>
#include <limits>
#include <numbers>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// A uniform force -m a(t) on every sphere feeds only the gas's centre-of-mass motion, which the
// walls relax and confine. Linear response (Kubo, Rep. Prog. Phys. 29, 255 (1966)): the power
// per sphere is m Int_0^inf <a(0).a(s)> R(s) ds with R the velocity response of the confined
// motion. For a damped oscillation along each box edge L_i (relaxation by the wall hits at rate
// nu_w, frequency omega_i = pi c/L_i of the lowest sloshing mode, c = sqrt(5 T_t/(3 m))),
// R(p) = p/(p^2 + nu_w p + omega_i^2), and for exponential correlation (time t_j, a^2/3 per axis)
// the power is (m a^2/3) sum_i t_j/(1 + nu_w t_j + omega_i^2 t_j^2): m a^2 t_j for fast jitter,
// zero for a steady field (t_j -> inf; the gas settles: the field's work is bounded), and without
// the confinement the free-particle limit. dT_t/dt = (2/3) of the power. Derived here.
TemperatureRates theory(const EffectSpec& spec, const TheoryState& s) {
  if (s.wall_collision_frequency <= 0.0) return {};  // a periodic box: a uniform field is a Galilean boost
  const double a = spec["acceleration"], t_j = spec["correlation_time"];
  if (std::isinf(t_j)) return {};
  const double m = s.scenario->particles.mass;
  const double sound = std::sqrt(5.0 * s.translational_temperature / (3.0 * m));
  double power = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double omega = std::numbers::pi * sound / s.scenario->box.size[i];
    power += (m * a * a / 3.0) * t_j / (1.0 + s.wall_collision_frequency * t_j + omega * omega * t_j * t_j);
  }
  return {(2.0 / 3.0) * power, 0.0};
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
          "dT_t/dt += (2/9) m a^2 sum_i t_j/(1 + nu_w t_j + (pi c t_j/L_i)^2), c = sqrt(5 T_t/3m): zero for a steady field",
          "uniform body force m a(t) (steady along -z, or an Ornstein-Uhlenbeck jitter)",
          ""};
}

}  // namespace roughgas
