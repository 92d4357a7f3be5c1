#pragma once
// Coulomb friction over a Hertz contact disc of radius a = sqrt(R* delta) against relative
// twisting: torque (3 pi/16) mu a F_n (Lubkin, J. Appl. Mech. 18, 183 (1951)).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/contact/submodel.hpp"
#include "core/contact/submodels/rolling_constant_torque.hpp"

namespace roughgas::contact {

struct TwistingSlidingDisc {
  static constexpr Role role = Role::twisting;
  static constexpr std::string_view name = "sliding_disc";
  static constexpr std::string_view summary =
      "torque (3 pi/16) mu a F_n of a sliding Hertz contact disc against relative twisting (Lubkin 1951)";
  static constexpr std::array<Coefficient, 1> coefficients{{
      {"twisting_friction", "1", 0.0, 0.0, false, "mu of the friction over the contact disc; 0: none"},
  }};

  double coefficient;
  double effective_radius;

  static TwistingSlidingDisc make(const Setup& s) { return {s.coefficient("twisting_friction"), s.effective_radius}; }

  Eigen::Vector3d torque(const TorqueInput& in) const {
    if (!(coefficient > 0.0)) return Eigen::Vector3d::Zero();
    const double twist = in.relative_spin.dot(in.normal);
    if (twist == 0.0) return Eigen::Vector3d::Zero();
    const double contact_radius = std::sqrt(effective_radius * in.overlap);
    return -std::min(3.0 * std::numbers::pi / 16.0 * coefficient * contact_radius * in.load,
                     in.torque_cap * std::abs(twist)) *
           (twist > 0 ? 1.0 : -1.0) * in.normal;
  }
};

}  // namespace roughgas::contact
