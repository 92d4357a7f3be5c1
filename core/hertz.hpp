#pragma once
// Hertz contact of elastic spheres: effective modulus, radius and mass, and the contact
// duration of a head-on impact (theory notes §4; Landau & Lifshitz, Theory of Elasticity §9).
#include <cmath>

#include "core/scenario.hpp"

namespace roughgas {

// 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
inline double effective_modulus(double youngs_1, double poisson_1, double youngs_2, double poisson_2) {
  return 1.0 / ((1.0 - poisson_1 * poisson_1) / youngs_1 + (1.0 - poisson_2 * poisson_2) / youngs_2);
}

// t_c = 2.8683 (m*^2 / (R* E*^2 v))^(1/5) for impact speed v (theory notes §4, verified there to 1e-6).
inline double hertz_contact_time(double effective_mass, double effective_radius, double effective_mod,
                                 double impact_speed) {
  return 2.8683 *
         std::pow(effective_mass * effective_mass / (effective_radius * effective_mod * effective_mod * impact_speed),
                  0.2);
}

// K = (4/3) E* sqrt(R*) of the Hertz force F = K delta^{3/2} (theory notes §4).
inline double hertz_force_constant(double effective_mod, double effective_radius) {
  return 4.0 / 3.0 * effective_mod * std::sqrt(effective_radius);
}

// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^{2/5}, the deepest overlap of an elastic head-on
// impact at speed v (Landau & Lifshitz §9).
inline double hertz_max_overlap(double effective_mass, double effective_radius, double effective_mod,
                                double impact_speed) {
  return std::pow(
      15.0 * effective_mass * impact_speed * impact_speed / (16.0 * effective_mod * std::sqrt(effective_radius)), 0.4);
}

// kappa = Int g^2 dt / Int g^{3/2} dt over the Hertz pulse g = delta(t)/delta_max (u'' = -u^{3/2}
// from u = 0, u' = 1), so that Int sqrt(R* delta) F_n dt = kappa sqrt(R* delta_max) J_n for an
// impact of normal impulse J_n; 0.89552 (closed form in hertz.cpp).
double hertz_twist_factor();

// E* of two spheres of the scenario's [contact] material, and of such a sphere on its [wall].
inline double pair_modulus(const Scenario& s) {
  return effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio, s.contact.youngs_modulus,
                           s.contact.poisson_ratio);
}
inline double wall_modulus(const Scenario& s) {
  return effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio, s.wall.youngs_modulus,
                           s.wall.poisson_ratio);
}

// Two equal spheres of the [contact] material: m* = m/2, R* = R/2.
inline double pair_contact_time(const ParticleSpec& p, const ContactLaw& law, double impact_speed) {
  const double e_star = effective_modulus(law.youngs_modulus, law.poisson_ratio, law.youngs_modulus, law.poisson_ratio);
  return hertz_contact_time(0.5 * p.mass, 0.5 * p.radius(), e_star, impact_speed);
}

}  // namespace roughgas
