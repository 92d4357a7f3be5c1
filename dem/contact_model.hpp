#pragma once
// Soft-sphere contact forces composed from sub-models, each a small type with one job (after the
// LAMMPS GRANULAR package): normal elasticity, normal damping, tangential spring with Coulomb
// limit, rolling resistance and twisting resistance. A ContactModel holds one of each for one
// contact type (sphere-sphere or sphere-wall); contact_force() is a pure function of the
// contact's geometry, the bodies' velocities and the contact's tangential history.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/scenario.hpp"

namespace roughgas::dem {

// Elastic normal force F(delta) and the incremental stiffness dF/d delta.
struct NormalElasticity {
  NormalForceModel model;
  double hertz_constant;    // K = (4/3) E* sqrt(R*): F = K delta^{3/2} (Hertz 1882; theory notes §4)
  double linear_stiffness;  // F = k delta
  double force(double delta) const {
    return model == NormalForceModel::hertz ? hertz_constant * delta * std::sqrt(delta) : linear_stiffness * delta;
  }
  double stiffness(double delta) const {
    return model == NormalForceModel::hertz ? 1.5 * hertz_constant * std::sqrt(delta) : linear_stiffness;
  }
};

// Normal damping force along the approach rate d(delta)/dt.
struct NormalDamping {
  DampingModel model;
  double coefficient;  // alpha (constant restitution) or A (viscoelastic, s)
  double effective_mass;
  double force(const NormalElasticity& elastic, double delta, double approach_rate) const {
    if (model == DampingModel::viscoelastic)  // F = (3/2) A rho delta^{1/2} d(delta)/dt, Brilliantov et al. 1996
      return 1.5 * coefficient * elastic.hertz_constant * std::sqrt(delta) * approach_rate;
    if (elastic.model == NormalForceModel::hertz)  // alpha sqrt(m* K) delta^{1/4} d(delta)/dt (Tsuji 1992 form)
      return coefficient * std::sqrt(effective_mass * elastic.hertz_constant) * std::sqrt(std::sqrt(delta)) *
             approach_rate;
    return coefficient * std::sqrt(effective_mass * elastic.linear_stiffness) * approach_rate;  // 2 zeta sqrt(m* k)
  }
};

// alpha that makes the restitution exactly e for a contact ending at delta = 0: Hertz with
// delta^{1/4} damping, alpha = sqrt(5)(-ln e)/sqrt(pi^2 + ln^2 e) (Antypov & Elliott, EPL 94, 50004
// (2011)); linear spring-dashpot, 2 zeta = 2 (-ln e)/sqrt(pi^2 + ln^2 e) (theory notes §4).
inline double damping_for_restitution(NormalForceModel model, double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(std::max(e, 1e-12));
  const double base = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  return model == NormalForceModel::hertz ? std::sqrt(5.0) * base : 2.0 * base;
}

// Tangential spring with history (Mindlin no-slip stiffness k_t = ratio * k_n(delta); with a
// linear normal spring this is Cundall & Strack, Geotechnique 29, 47 (1979)), viscous damping
// and the Coulomb limit |F_t| <= mu F_n.
struct TangentialSpring {
  TangentialForceModel model;
  double stiffness_ratio;
  double damping_ratio;  // tangential damping over the normal one at the same stiffness
  double friction_coefficient;
};

// Torques against relative rolling (Ai et al., Powder Technol. 206, 269 (2011), model A:
// mu_r R* F_n) and relative twisting ((3 pi/16) mu a F_n over a Hertz contact disc, Lubkin 1951).
struct RollingResistance {
  double coefficient;
};
struct TwistingResistance {
  double coefficient;
};

struct ContactModel {
  NormalElasticity normal;
  NormalDamping damping;
  TangentialSpring tangential;
  RollingResistance rolling;
  TwistingResistance twisting;
  double effective_radius;    // R*: R/2 for a pair, R at a wall
  double effective_mass;      // m*
  double rotational_inertia;  // I of the lighter partner's relative rotation: I/2 for a pair, I at a wall
};

struct ContactGeometry {
  double overlap;                     // delta > 0
  Eigen::Vector3d normal;             // unit, from body 2 to body 1
  Eigen::Vector3d relative_velocity;  // contact-point velocity of 1 relative to 2, v1 - v2 - (R1 w1 + R2 w2) x n
  Eigen::Vector3d relative_spin;      // w1 - w2
};

struct ContactForce {
  Eigen::Vector3d force;   // on body 1 (body 2 receives -force)
  Eigen::Vector3d torque;  // on body 1 from the rolling and twisting sub-models (body 2: -torque)
  double normal_force;     // elastic plus damping, N (may be slightly negative near separation)
  double elastic_energy;   // stored in the normal and tangential springs, J
  bool sliding;
};

// `spring` is the tangential displacement carried by the contact; it is rotated into the current
// tangent plane, advanced by the tangential velocity over dt and capped at the Coulomb limit.
// The tangential force acts at the contact point: the caller adds -R_i n x F to the torques.
inline ContactForce contact_force(const ContactModel& m, const ContactGeometry& c, Eigen::Vector3d& spring, double dt) {
  const Eigen::Vector3d& n = c.normal;
  const double approach = -c.relative_velocity.dot(n);  // d(delta)/dt
  const double f_elastic = m.normal.force(c.overlap);
  const double f_n = f_elastic + m.damping.force(m.normal, c.overlap, approach);
  const Eigen::Vector3d v_t = c.relative_velocity + approach * n;

  const double k_n = m.normal.stiffness(c.overlap);
  const double normal_gamma = m.damping.model == DampingModel::viscoelastic
                                  ? 1.5 * m.damping.coefficient * k_n
                                  : m.damping.coefficient * std::sqrt(m.effective_mass * k_n);
  Eigen::Vector3d f_t;
  double k_t = 0.0;
  bool sliding = false;
  const double limit = m.tangential.friction_coefficient * std::max(f_n, 0.0);
  if (m.tangential.model == TangentialForceModel::viscous) {
    // Haff & Werner, Powder Technol. 48, 239 (1986): F_t = -min(gamma_t |v_t|, mu F_n) v_t/|v_t|,
    // gamma_t = 2 sqrt(m* k_n) times tangential_damping (critical damping of the normal spring).
    const double gamma = 2.0 * m.tangential.damping_ratio * std::sqrt(m.effective_mass * k_n);
    f_t = -gamma * v_t;
    if (f_t.norm() > limit) {
      sliding = true;
      f_t *= limit / f_t.norm();
    }
    spring.setZero();
  } else {
    // Keep the history in the tangent plane with its length (the contact frame rotates).
    const double length = spring.norm();
    spring -= spring.dot(n) * n;
    const double projected = spring.norm();
    if (projected > 0.0) spring *= length / projected;
    spring += v_t * dt;

    k_t = m.tangential.stiffness_ratio * k_n;
    const double gamma_t = m.tangential.damping_ratio * normal_gamma;
    f_t = -k_t * spring - gamma_t * v_t;
    if (f_t.norm() > limit) {
      // Sliding: force on the Coulomb cone, spring set to the value consistent with it.
      sliding = true;
      const double norm = f_t.norm();
      f_t *= limit / norm;
      spring = k_t > 0.0 ? Eigen::Vector3d(-(f_t + gamma_t * v_t) / k_t) : Eigen::Vector3d::Zero();
    }
  }

  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  const double load = std::max(f_n, 0.0);
  const double torque_cap = m.rotational_inertia / dt;  // never reverse the relative rotation in one step
  if (m.rolling.coefficient > 0.0) {
    const Eigen::Vector3d roll = c.relative_spin - c.relative_spin.dot(n) * n;
    const double rate = roll.norm();
    if (rate > 0.0)
      torque -= std::min(m.rolling.coefficient * m.effective_radius * load, torque_cap * rate) * roll / rate;
  }
  if (m.twisting.coefficient > 0.0) {
    const double twist = c.relative_spin.dot(n);
    const double contact_radius = std::sqrt(m.effective_radius * c.overlap);
    if (twist != 0.0)
      torque -= std::min(3.0 * std::numbers::pi / 16.0 * m.twisting.coefficient * contact_radius * load,
                         torque_cap * std::abs(twist)) *
                (twist > 0 ? 1.0 : -1.0) * n;
  }

  const double normal_energy = m.normal.model == NormalForceModel::hertz
                                   ? 0.4 * m.normal.hertz_constant * std::pow(c.overlap, 2.5)
                                   : 0.5 * m.normal.linear_stiffness * c.overlap * c.overlap;
  return {f_n * n + f_t, torque, f_n, normal_energy + 0.5 * k_t * spring.squaredNorm(), sliding};
}

}  // namespace roughgas::dem
