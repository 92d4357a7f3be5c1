#pragma once
// Rolling resistance of constant torque mu_r R* F_n against the relative rolling (Ai, Chen, Rotter
// & Ooi, Powder Technol. 206, 269 (2011), model A).
#include <Eigen/Core>
#include <algorithm>
#include <array>

#include "core/contact/submodel.hpp"

namespace roughgas::contact {

// What a torque sub-model sees of one contact in one step.
struct TorqueInput {
  const Eigen::Vector3d& normal;
  const Eigen::Vector3d& relative_spin;  // w1 - w2, rad/s
  double load;                           // max(F_n, 0), N
  double overlap;                        // delta, m
  double torque_cap;                     // I/dt: no torque reverses the relative rotation in one step, N m s
};

struct RollingConstantTorque {
  static constexpr Role role = Role::rolling;
  static constexpr std::string_view name = "constant_torque";
  static constexpr std::string_view summary = "torque mu_r R* F_n against relative rolling (Ai et al. 2011, model A)";
  static constexpr std::array<Coefficient, 1> coefficients{{
      {"rolling_friction", "1", 0.0, 0.0, false, "mu_r of the rolling torque mu_r R* F_n; 0: none"},
  }};

  double coefficient;
  double effective_radius;

  static RollingConstantTorque make(const Setup& s) { return {s.coefficient("rolling_friction"), s.effective_radius}; }

  Eigen::Vector3d torque(const TorqueInput& in) const {
    if (!(coefficient > 0.0)) return Eigen::Vector3d::Zero();
    const Eigen::Vector3d roll = in.relative_spin - in.relative_spin.dot(in.normal) * in.normal;
    const double rate = roll.norm();
    if (!(rate > 0.0)) return Eigen::Vector3d::Zero();
    return -std::min(coefficient * effective_radius * in.load, in.torque_cap * rate) * roll / rate;
  }
};

}  // namespace roughgas::contact
