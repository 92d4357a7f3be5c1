#pragma once
// Closed forms of the homogeneous cooling state of rough spheres with constant normal and
// tangential restitution (theory notes §1-2).
#include "core/scenario.hpp"

namespace roughgas::kinetic_theory {

// Carnahan-Starling contact value of the pair correlation, chi = (1 - phi/2)/(1 - phi)^3.
double contact_value(double packing_fraction);

// Enskog collision frequency per particle, omega = 4 sqrt(pi) n sigma^2 chi sqrt(T_t/m)
// (Chapman & Cowling, ch. 16; theory notes §1), with T_t = m<v^2>/3 in J.
double collision_frequency(double number_density, double diameter, double chi, double temperature, double mass);

// Coefficients of dT_t/dt = G[-A T_t^{3/2} + B T_t^{1/2} T_r], dT_r/dt = G[B T_t^{3/2} - C T_t^{1/2} T_r]
// (Huthmann & Zippelius, PRE 56, R6275 (1997); Luding et al., PRE 58, 3416 (1998), Eqs. 11-12),
// G = (4/3) omega / sqrt(T_t).
struct CoolingCoefficients {
  double A, B, C;
};
CoolingCoefficients cooling_coefficients(double normal_restitution, double tangential_restitution,
                                         double reduced_inertia);

// r = T_r/T_t of the homogeneous cooling state: r = h + sqrt(1 + h^2), h = (A - C)/(2B).
double homogeneous_ratio(const CoolingCoefficients& k);
// Eigenvalues (A + C)/2 -+ sqrt(((A - C)/2)^2 + B^2) of the linear system in collision time.
double slow_eigenvalue(const CoolingCoefficients& k);
double fast_eigenvalue(const CoolingCoefficients& k);

// Haff time of T_t = T_t0/(1 + t/tau)^2 in the homogeneous cooling state: tau = 3/(2 omega_0 lambda_-)
// (theory notes §2; Haff, J. Fluid Mech. 134, 401 (1983) in the smooth limit).
double haff_time(double initial_collision_frequency, const CoolingCoefficients& k);

// Exact solution in the collision time s = int G sqrt(T_t) dt, where the equations are linear:
// d(T_t, T_r)/ds = [[-A, B], [B, -C]] (T_t, T_r) (theory notes §1). Returns (T_t, T_r) at s.
struct Temperatures {
  double translational, rotational;
};
Temperatures exact_temperatures(const CoolingCoefficients& k, double translational0, double rotational0,
                                double collision_time);

}  // namespace roughgas::kinetic_theory
