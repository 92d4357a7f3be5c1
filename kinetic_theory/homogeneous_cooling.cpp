#include "kinetic_theory/homogeneous_cooling.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace roughgas::kinetic_theory {

double contact_value(double phi) { return (1.0 - 0.5 * phi) / std::pow(1.0 - phi, 3); }

double collision_frequency(double n, double sigma, double chi, double temperature, double mass) {
  return 4.0 * std::sqrt(std::numbers::pi) * n * sigma * sigma * chi * std::sqrt(temperature / mass);
}

CoolingCoefficients cooling_coefficients(double e, double beta, double q) {
  const double eta = q * (1.0 + beta) / (2.0 * (1.0 + q));  // theory notes §0
  return {(1.0 - e * e) / 4.0 + eta * (1.0 - eta), eta * eta / q, (eta / q) * (1.0 - eta / q)};
}

double homogeneous_ratio(const CoolingCoefficients& k) {
  if (k.B == 0.0) return std::numeric_limits<double>::infinity();  // smooth spheres: spin decouples
  const double h = (k.A - k.C) / (2.0 * k.B);
  // h + sqrt(1 + h^2) written to stay accurate for large negative h.
  return h >= 0 ? h + std::sqrt(1.0 + h * h) : 1.0 / (-h + std::sqrt(1.0 + h * h));
}

double slow_eigenvalue(const CoolingCoefficients& k) {
  const double half = 0.5 * (k.A - k.C);
  return 0.5 * (k.A + k.C) - std::sqrt(half * half + k.B * k.B);
}

double fast_eigenvalue(const CoolingCoefficients& k) {
  const double half = 0.5 * (k.A - k.C);
  return 0.5 * (k.A + k.C) + std::sqrt(half * half + k.B * k.B);
}

double haff_time(double omega0, const CoolingCoefficients& k) {
  // In the smooth limit the translational rate is A alone (T_r decouples); otherwise lambda_-.
  const double lambda = k.B == 0.0 ? k.A : slow_eigenvalue(k);
  return 3.0 / (2.0 * omega0 * lambda);
}

Temperatures exact_temperatures(const CoolingCoefficients& k, double t0, double r0, double s) {
  // Symmetric 2x2 matrix: M = sum_i lambda_i v_i v_i^T with eigenvalues -lambda_-, -lambda_+.
  const double slow = slow_eigenvalue(k), fast = fast_eigenvalue(k);
  if (k.B == 0.0) return {t0 * std::exp(-k.A * s), r0 * std::exp(-k.C * s)};
  // Eigenvector of -slow: (B, A - slow) up to normalisation, orthogonal to that of -fast.
  double vx = k.B, vy = k.A - slow;
  const double norm = std::hypot(vx, vy);
  vx /= norm, vy /= norm;
  const double along = t0 * vx + r0 * vy, across = -t0 * vy + r0 * vx;
  const double es = std::exp(-slow * s), ef = std::exp(-fast * s);
  return {along * es * vx - across * ef * vy, along * es * vy + across * ef * vx};
}

}  // namespace roughgas::kinetic_theory
