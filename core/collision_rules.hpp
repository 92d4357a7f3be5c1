#pragma once
// Instantaneous binary collision rules for rough spheres, as pure functions shared by every
// engine (EDMD applies them; the DEM's rigid-body limits and the theory's Monte Carlo are
// checked against them).
//
// Convention (theory notes §0): n points from body 2 to body 1; the contact velocity is
// g = v1 - v2 - (R1 w1 + R2 w2) x n. The rule gives n.g' = -e n.g and n x g' = -beta n x g
// (Huthmann & Zippelius, PRE 56, R6275 (1997), Eqs. 2-3). With Coulomb friction beta is
// min{beta0, -1 + mu (1 + e) (K_t/K_n) |g_n|/|g_t|} (Walton & Braun, J. Rheol. 30, 949 (1986);
// Luding et al., PRE 58, 3416 (1998), Eq. 7), which is |J_t| = mu |J_n| on the sliding branch.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/hertz.hpp"
#include "core/scenario.hpp"

namespace roughgas {

struct Kinematics {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s
};

struct BodyInertia {
  double mass;               // kg
  double moment_of_inertia;  // kg m^2
  double radius;             // m
};

inline BodyInertia body_inertia(const ParticleSpec& p) { return {p.mass, p.moment_of_inertia, p.radius()}; }

struct ContactImpulse {
  Eigen::Vector3d impulse;        // on body 1 (N s); body 2 receives the opposite
  double tangential_restitution;  // the beta actually applied
  bool sliding;                   // Coulomb branch taken
};

// Impulse that realises the restitution law for a contact velocity g with normal n.
// inverse_mass_normal K_n = 1/m1 + 1/m2 relates the normal impulse to the change of g_n;
// inverse_mass_tangential K_t = K_n + R1^2/I1 + R2^2/I2 the tangential one (an infinitely
// massive wall contributes zero to both).
inline ContactImpulse contact_impulse(const Eigen::Vector3d& g, const Eigen::Vector3d& n, double inverse_mass_normal,
                                      double inverse_mass_tangential, const ContactLaw& law) {
  const double e = law.normal_restitution;
  const double g_n = g.dot(n);
  const Eigen::Vector3d g_t = g - g_n * n;
  const double g_t_norm = g_t.norm();
  double beta = law.tangential_restitution;
  bool sliding = false;
  if (law.tangential == TangentialModel::coulomb && g_t_norm > 0.0) {
    // Walton's sliding branch: the largest beta that keeps |J_t| <= mu |J_n|.
    const double beta_slide = -1.0 + law.friction_coefficient * (1.0 + e) *
                                         (inverse_mass_tangential / inverse_mass_normal) * std::abs(g_n) / g_t_norm;
    if (beta_slide < beta) {
      beta = beta_slide;
      sliding = true;
    }
  }
  const Eigen::Vector3d impulse =
      (-(1.0 + e) * g_n / inverse_mass_normal) * n - ((1.0 + beta) / inverse_mass_tangential) * g_t;
  return {impulse, beta, sliding};
}

struct PairCollision {
  Kinematics first, second;
  double tangential_restitution;
  bool sliding;
};

// n: unit vector from the centre of `second` to the centre of `first`, at contact.
inline PairCollision collide_pair(const Kinematics& a, const Kinematics& b, const Eigen::Vector3d& n,
                                  const BodyInertia& ia, const BodyInertia& ib, const ContactLaw& law) {
  const Eigen::Vector3d g =
      a.velocity - b.velocity - (ia.radius * a.angular_velocity + ib.radius * b.angular_velocity).cross(n);
  const double k_n = 1.0 / ia.mass + 1.0 / ib.mass;
  const double k_t = k_n + ia.radius * ia.radius / ia.moment_of_inertia + ib.radius * ib.radius / ib.moment_of_inertia;
  const ContactImpulse c = contact_impulse(g, n, k_n, k_t, law);
  // The impulse acts at the contact point, -R1 n from centre 1 and +R2 n from centre 2.
  const Eigen::Vector3d n_cross_j = n.cross(c.impulse);
  PairCollision out{a, b, c.tangential_restitution, c.sliding};
  out.first.velocity += c.impulse / ia.mass;
  out.second.velocity -= c.impulse / ib.mass;
  out.first.angular_velocity -= (ia.radius / ia.moment_of_inertia) * n_cross_j;
  out.second.angular_velocity -= (ib.radius / ib.moment_of_inertia) * n_cross_j;
  return out;
}

struct WallCollision {
  Kinematics body;
  double tangential_restitution;
  bool sliding;
};

// n: unit wall normal pointing from the wall into the gas; the wall is infinitely massive and
// moves with wall_velocity (zero for a resting wall).
inline WallCollision collide_wall(const Kinematics& a, const Eigen::Vector3d& n, const BodyInertia& ia,
                                  const ContactLaw& law,
                                  const Eigen::Vector3d& wall_velocity = Eigen::Vector3d::Zero()) {
  const Eigen::Vector3d g = a.velocity - wall_velocity - ia.radius * a.angular_velocity.cross(n);
  const double k_n = 1.0 / ia.mass;
  const double k_t = k_n + ia.radius * ia.radius / ia.moment_of_inertia;
  const ContactImpulse c = contact_impulse(g, n, k_n, k_t, law);
  WallCollision out{a, c.tangential_restitution, c.sliding};
  out.body.velocity += c.impulse / ia.mass;
  out.body.angular_velocity -= (ia.radius / ia.moment_of_inertia) * n.cross(c.impulse);
  return out;
}

// The hard-sphere limit of the soft contact's torques against relative rolling, mu_r R* F_n (Ai et
// al., Powder Technol. 206, 269 (2011)), and against relative twisting, (3 pi/16) mu a F_n with
// a = sqrt(R* delta) (Lubkin 1951), integrated over one Hertz contact of normal impulse J_n:
// angular impulses mu_r R* J_n and (3 pi/16) mu kappa sqrt(R* delta_max) J_n (core/hertz.hpp),
// each capped where it stops the relative rotation, as the DEM's cap I*/dt never reverses it.
struct SpinResistance {
  double rolling_friction = 0.0;   // mu_r
  double twisting_friction = 0.0;  // mu over the contact disc
  bool active() const { return rolling_friction > 0.0 || twisting_friction > 0.0; }
};

// The angular impulse on body 1 (body 2 receives the opposite) for relative spin w1 - w2 (w at a
// wall), contact normal n, normal impulse J_n, R*, the deepest overlap and I* (I/2 for a pair of
// equal spheres, I at a wall: the relative spin changes by L/I*).
inline Eigen::Vector3d spin_resistance_impulse(const Eigen::Vector3d& relative_spin, const Eigen::Vector3d& n,
                                               double normal_impulse, double effective_radius, double max_overlap,
                                               double effective_inertia, const SpinResistance& r) {
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  const double twist = relative_spin.dot(n);
  const Eigen::Vector3d roll = relative_spin - twist * n;
  if (const double rate = roll.norm(); r.rolling_friction > 0.0 && rate > 0.0)
    impulse -= std::min(r.rolling_friction * effective_radius * normal_impulse, effective_inertia * rate) / rate * roll;
  if (r.twisting_friction > 0.0 && twist != 0.0) {
    const double arm = 3.0 * std::numbers::pi / 16.0 * hertz_twist_factor() * std::sqrt(effective_radius * max_overlap);
    impulse -= std::min(r.twisting_friction * arm * normal_impulse, effective_inertia * std::abs(twist)) *
               (twist > 0 ? 1.0 : -1.0) * n;
  }
  return impulse;
}

// The law of a perfectly elastic, perfectly smooth contact: what the TC model applies to a
// collision that follows the previous one within the contact duration.
inline ContactLaw elastic_smooth_law() {
  ContactLaw law;
  law.normal_restitution = 1.0;
  law.tangential = TangentialModel::constant;
  law.tangential_restitution = -1.0;
  return law;
}

}  // namespace roughgas
