#pragma once
// Tangential spring with history, viscous damping and the Coulomb limit |F_t| <= mu F_n: Mindlin's
// no-slip stiffness k_t = ratio k_n(delta), with a linear normal spring Cundall & Strack,
// Geotechnique 29, 47 (1979).
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "core/contact/submodel.hpp"

namespace roughgas::contact {

// What a tangential sub-model sees of one contact in one step.
struct TangentialInput {
  const Eigen::Vector3d& normal;
  const Eigen::Vector3d& sliding_velocity;  // tangential part of the contact-point velocity, m/s
  double normal_stiffness;                  // k_n(delta), N/m
  double normal_damping_rate;               // the normal damping's rate at k_n, N s/m
  double coulomb_limit;                     // mu F_n, N
  double time_step;                         // s
};

struct TangentialOutput {
  Eigen::Vector3d force;  // on body 1, N
};

struct TangentialSpring {
  static constexpr Role role = Role::tangential;
  static constexpr std::string_view name = "spring";
  static constexpr std::string_view summary =
      "Mindlin/Cundall-Strack spring with history, damped, capped at the Coulomb limit";
  static constexpr std::array<Coefficient, 2> coefficients{{
      {"tangential_stiffness_ratio", "1", kDerived, 0.0, true,
       "k_t/k_n; default Mindlin's 4 G*/E* = 2(1 - nu)/(2 - nu) for equal materials"},
      {"tangential_damping", "1", 1.0, 0.0, false, "tangential over normal damping at the same stiffness"},
  }};

  double stiffness_ratio;
  double damping_ratio;

  static TangentialSpring make(const Setup& s) {
    const double ratio = s.coefficient("tangential_stiffness_ratio");
    // Mindlin (1949): k_t/k_n = 8 G* a / (2 E* a) = 4 G*/E*.
    return {std::isnan(ratio) ? 4.0 * s.effective_shear_modulus / s.effective_modulus : ratio,
            s.coefficient("tangential_damping")};
  }

  // `spring`, the displacement the contact carries, is rotated into the current tangent plane with
  // its length kept (the contact frame rotates), advanced by v_t dt and, when sliding, set to the
  // value consistent with the force on the Coulomb cone.
  TangentialOutput force(const TangentialInput& in, Eigen::Vector3d& spring) const {
    const Eigen::Vector3d& n = in.normal;
    // Squared lengths and one square root each, where most contacts stick: the spring's rescale
    // and the cone's test are on the hot path of every touching pair.
    const double length2 = spring.squaredNorm();
    spring -= spring.dot(n) * n;
    const double projected2 = spring.squaredNorm();
    if (projected2 > 0.0) spring *= std::sqrt(length2 / projected2);
    spring += in.sliding_velocity * in.time_step;

    const double k_t = stiffness_ratio * in.normal_stiffness;
    const double gamma_t = damping_ratio * in.normal_damping_rate;
    Eigen::Vector3d f_t = -k_t * spring - gamma_t * in.sliding_velocity;
    const double force2 = f_t.squaredNorm();
    if (force2 > in.coulomb_limit * in.coulomb_limit) {  // sliding
      f_t *= in.coulomb_limit / std::sqrt(force2);
      spring = k_t > 0.0 ? Eigen::Vector3d(-(f_t + gamma_t * in.sliding_velocity) / k_t) : Eigen::Vector3d::Zero();
    }
    return {f_t};
  }
  // The energy k_t |spring|^2 / 2 stored in the spring at normal stiffness k_n.
  double spring_energy(double normal_stiffness, const Eigen::Vector3d& spring) const {
    const double k_t = stiffness_ratio * normal_stiffness;
    return 0.5 * k_t * spring.squaredNorm();
  }
};

}  // namespace roughgas::contact
