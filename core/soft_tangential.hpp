#pragma once
// The tangential restitution of a soft frictional contact as a function of the impact angle.
// A Mindlin spring with a Coulomb limit has no single beta_0: micro-slip makes beta depend on the
// impact angle (Maw, Barber & Fawcett, Wear 38, 101 (1976)). In Walton's scaled angle
// chi = |g_t| / (mu (1+e) (K_t/K_n) g_n) his rule is beta = min{beta_0, -1 + 1/chi}; for the
// spring-dashpot contact of dem/ the tangential equations are homogeneous in (spring, g_t, mu)
// at a given normal force history, so beta is a function of chi alone, measured once by single
// impacts (dem/impact.hpp) and used by the kinetic theory in place of Walton's rule when the
// theory is the DEM's surrogate (compare/: roughgas fit --model dem).
#include <memory>
#include <vector>

namespace roughgas {

class SoftTangentialRestitution {
 public:
  // beta at ascending chi; below the first chi beta stays the first value (the contact sticks),
  // beyond the last it is gross sliding, -1 + 1/chi.
  SoftTangentialRestitution(std::vector<double> chi, std::vector<double> beta);
  // The curve of these values, one object for every caller that asks for the same values: a fit
  // measures the same curve again at each trial that changes no parameter a single impact sees
  // (an effect's own: a third of its theory runs), and the theory's impact tables, found by the
  // curve's address (kinetic_theory/box_model.cpp), are then reused instead of rebuilt.
  static std::shared_ptr<const SoftTangentialRestitution> shared(std::vector<double> chi, std::vector<double> beta);

  double beta(double chi) const;
  struct Moments {
    double first, second;  // g1 and g2, or G1 and G2
  };
  // Moments over a 2-D Gaussian tangential contact velocity of unit variance per component,
  // s with density s exp(-s^2/2), at a scaled normal speed r = mu (1+e) (K_t/K_n) x / s_g:
  // g1(r) = <(1 + beta(s/r)) s^2>, g2(r) = <(1 + beta(s/r))^2 s^2> (kinetic_theory/impact_averages).
  // Both at once: one logarithm and one table position serve the two.
  Moments moments(double r) const;
  // The same over the flux-weighted normal speed at a constant restitution, r = a u with u^2 an
  // exponential variate: G_k(a) = int_0^inf 2 u exp(-u^2) g_k(a u) du, so that a theory of
  // constant e needs no quadrature per impact average.
  Moments flux_moments(double a) const;

  const std::vector<double>& chi() const { return chi_; }
  const std::vector<double>& beta_values() const { return beta_; }

 private:
  std::vector<double> chi_, beta_;
  std::vector<double> g1_, g2_;            // on ln r = kLnRMin + k kLnRStep
  std::vector<double> flux_g1_, flux_g2_;  // on ln a, the same grid
};

}  // namespace roughgas
