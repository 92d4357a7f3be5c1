#pragma once
// Mean energy changes per collision for Maxwellian, uncorrelated impacts, for one contact type:
// a pair of equal spheres or a sphere on an infinitely massive wall. One formulation serves
// both (and constant or Coulomb tangential restitution, constant or speed-dependent normal
// restitution): the normal impact speed x is flux weighted, p(x) = (x/s_v^2) exp(-x^2/2s_v^2),
// the tangential contact velocity u = |g_t| is a 2-D Gaussian of per-component variance
// s_g^2 = s_v^2 + s_w^2 (centre velocities plus spins), independent of x. With the impulse
// J = -(1+e) x/K_n n - (1+beta) g_t/K_t (core/collision_rules.hpp) and
// E[v_t | g_t] = lambda g_t, lambda = s_v^2/s_g^2, the exact means are
//   <dE_t> = -<(1-e^2) x^2>/(2K_n) - lambda T1/K_t + K_n T2/(2K_t^2)
//   <dE_r> = -(1-lambda) T1/K_t + (K_t - K_n) T2/(2K_t^2)
// with T1 = <(1+beta) u^2>, T2 = <(1+beta)^2 u^2>. For constant e and beta these reduce to the
// Huthmann-Zippelius coefficients (theory notes §1) and the wall terms of §5a; for Walton's
// beta = min{beta0, -1 + mu (1+e)(K_t/K_n) x/u} the inner u-integrals are closed forms, and so
// is the x-integral at a constant e (GSL quadrature for a speed-dependent e); a soft contact's measured beta(chi)
// (ContactLaw:: soft_tangential) enters through its tabulated u-moments the same way.
#include <functional>

#include "core/scenario.hpp"

namespace roughgas::kinetic_theory {

struct ImpactGeometry {
  double inverse_mass_normal;      // K_n: 2/m for a pair, 1/m at a wall
  double inverse_mass_tangential;  // K_t = K_n + sum R^2/I
  double velocity_variance;        // s_v^2: per-component variance of the relative centre velocity
  double spin_variance;            // s_w^2: per-component variance of (R1 w1 + R2 w2) x n
};

// Equal spheres at temperatures T_t, T_r (J), and one sphere on a wall.
ImpactGeometry pair_geometry(const ParticleSpec& p, double translational_temperature, double rotational_temperature);
ImpactGeometry wall_geometry(const ParticleSpec& p, double translational_temperature, double rotational_temperature);

struct EnergyChange {
  double translational;  // J per collision, both partners together
  double rotational;
};

// restitution(x): normal restitution at normal impact speed x; empty means law.normal_restitution.
using RestitutionLaw = std::function<double(double)>;

EnergyChange mean_energy_change(const ImpactGeometry& g, const ContactLaw& law, const RestitutionLaw& restitution = {});

}  // namespace roughgas::kinetic_theory
