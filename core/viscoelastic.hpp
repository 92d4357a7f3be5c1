#pragma once
// Viscoelastic spheres (Brilliantov, Spahn, Hertzsch & Poeschel, PRE 53, 5382 (1996)): the
// normal force rho (xi^{3/2} + (3/2) A xi^{1/2} xi') makes the restitution a function of the
// impact speed g through delta = A kappa^{2/5} g^{1/5} alone, with the series
//   eps = 1 - C1 delta + C2 delta^2 + ...
// (Schwager & Poeschel, PRE 57, 650 (1998); Ramirez et al., PRE 60, 4465 (1999)); a gas of
// them cools as T = T0 (1 + t/tau0)^{-5/3} (theory notes §4).
#include <cmath>
#include <numbers>

namespace roughgas {

// C1 = Gamma(3/5) sqrt(pi) / (2^{1/5} 5^{2/5} Gamma(21/10)), C2 = (3/5) C1^2.
inline double viscoelastic_c1() {
  return std::tgamma(0.6) * std::sqrt(std::numbers::pi) / (std::pow(2.0, 0.2) * std::pow(5.0, 0.4) * std::tgamma(2.1));
}
inline double viscoelastic_c2() { return 0.6 * viscoelastic_c1() * viscoelastic_c1(); }

// kappa = (3/2)^{3/2} Y sqrt(R_eff) / (m_eff (1 - nu^2)) for equal materials, written with the
// effective modulus 2E* = Y/(1 - nu^2) so that a sphere on a wall of another material works too.
inline double viscoelastic_kappa(double effective_mod, double effective_radius, double effective_mass) {
  return std::pow(1.5, 1.5) * 2.0 * effective_mod * std::sqrt(effective_radius) / effective_mass;
}

// eps(delta) of the contact integrated exactly (to the return of the overlap to zero, as the DEM
// does), for every delta: the series above is its expansion for small delta and, truncated at
// second order, has a minimum of 0.583 at delta = 0.72, where the exact eps is 0.45 and falls on
// towards 0. Tabulated once on first use (core/viscoelastic.cpp).
double viscoelastic_restitution_of(double delta);

// The delta whose restitution is eps (the inverse of viscoelastic_restitution_of).
double viscoelastic_delta_for(double restitution);

// A kappa^{2/5}: delta = scale g^{1/5}, a constant of the contact that a model may take once.
inline double viscoelastic_delta_scale(double dissipation_time, double kappa) {
  return dissipation_time * std::pow(kappa, 0.4);
}
inline double viscoelastic_restitution_at_scale(double impact_speed, double delta_scale) {
  return viscoelastic_restitution_of(delta_scale * std::pow(impact_speed, 0.2));
}
inline double viscoelastic_restitution(double impact_speed, double dissipation_time, double kappa) {
  return viscoelastic_restitution_at_scale(impact_speed, viscoelastic_delta_scale(dissipation_time, kappa));
}

struct Scenario;

// A kappa^{2/5} of a scenario's pair contacts (equal spheres: R_eff = R/2, m_eff = m/2) and of a
// sphere on its walls' material (R, m), from [effects.velocity_dependent_restitution]; zero where
// that effect is off (core/effects/velocity_dependent_restitution.cpp).
struct ViscoelasticScales {
  double pair = 0.0, wall = 0.0;
};
ViscoelasticScales viscoelastic_scales(const Scenario& s);

// 1/tau0 = (2/5) sqrt(pi) 4^{11/10} Gamma(21/10) C1 A kappa^{2/5} n sigma^2 chi (T0/m)^{3/5}, the
// first-order cooling rate of smooth viscoelastic spheres (theory notes §4, derived there and
// re-derived from the flux-weighted moments <g^{11/5}>).
inline double viscoelastic_cooling_time(double dissipation_time, double kappa, double n_sigma2_chi, double temperature,
                                        double mass) {
  return 1.0 / (0.4 * std::sqrt(std::numbers::pi) * std::pow(4.0, 1.1) * std::tgamma(2.1) * viscoelastic_c1() *
                dissipation_time * std::pow(kappa, 0.4) * n_sigma2_chi * std::pow(temperature / mass, 0.6));
}

}  // namespace roughgas
