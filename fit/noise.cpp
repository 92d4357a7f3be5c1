#include "fit/noise.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>

namespace roughgas::fit {

Eigen::MatrixXd shrunk_correlation(const Eigen::MatrixXd& deviations) {
  const Eigen::Index m = deviations.rows(), n = deviations.cols();
  Eigen::MatrixXd out = Eigen::MatrixXd::Identity(n, n);
  if (m < 3) return out;
  const double mm = static_cast<double>(m);
  Eigen::MatrixXd x = deviations;  // standardized
  std::vector<bool> varies(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const double sd = std::sqrt(x.col(j).squaredNorm() / (mm - 1));
    varies[j] = sd > 0;  // t = 0: every realization starts alike
    if (varies[j])
      x.col(j) /= sd;
    else
      x.col(j).setZero();
  }
  const Eigen::MatrixXd corr = x.transpose() * x / (mm - 1);
  // lambda = sum Var(r_ij) / sum r_ij^2 over i != j, Var(r_ij) = m/(m-1)^3 sum_k (w_kij - mean w_ij)^2,
  // w_kij = x_ki x_kj (Schaefer & Strimmer 2005, appendix A, target D).
  double variance = 0, square = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j || !varies[i] || !varies[j]) continue;
      const Eigen::ArrayXd w = x.col(i).array() * x.col(j).array();
      variance += mm / std::pow(mm - 1, 3) * (w - w.mean()).square().sum();
      square += corr(i, j) * corr(i, j);
    }
  const double shrinkage = square > 0 ? std::clamp(variance / square, 0.0, 1.0) : 1.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j && varies[i] && varies[j]) out(i, j) = (1 - shrinkage) * corr(i, j);
  return out;
}

// The Cholesky factor of the residuals' noise covariance S (generalized_chi2); none where there
// is no noise model (the theory alone) or S is not positive definite.
std::optional<Eigen::LLT<Eigen::MatrixXd>> noise_factor(const std::vector<double>& sigma, const EnsembleCorrection* c) {
  if (!c || c->noise_correlation.rows() != static_cast<Eigen::Index>(sigma.size())) return std::nullopt;
  Eigen::MatrixXd cov = c->noise_correlation;
  std::vector<double> ratio;  // s_i / (sqrt(R) sigma_i)
  for (std::size_t i = 0; i < sigma.size(); ++i)
    ratio.push_back(c->noise_spread[i] / (std::sqrt(static_cast<double>(std::max(1, c->realizations))) * sigma[i]));
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < cov.cols(); ++j) cov(i, j) *= 1.0 + ratio[i] * ratio[j];
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) return std::nullopt;
  return llt;
}

double generalized_chi2(const std::vector<double>& z, const std::vector<double>& sigma, const EnsembleCorrection* c) {
  const Eigen::Map<const Eigen::VectorXd> zv(z.data(), static_cast<Eigen::Index>(z.size()));
  const auto llt = noise_factor(sigma, c);
  return llt ? zv.dot(llt->solve(zv)) : zv.squaredNorm();
}

std::pair<int, Eigen::VectorXd> smoothing_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                                                     const std::vector<double>& noise) {
  constexpr int kLowest = 3, kHighest = 8;
  constexpr double kBias = 4.0;
  const Eigen::Map<const Eigen::VectorXd> yv(y.data(), static_cast<Eigen::Index>(y.size()));
  const int n = static_cast<int>(x.size());
  int counted = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (noise[i] > 0) ++counted;
  int degree = std::min(kLowest, n - 1);
  Eigen::VectorXd coef = Eigen::VectorXd::Zero(std::max(degree + 1, 1));
  for (; degree >= 0; ++degree) {
    Eigen::MatrixXd a(n, degree + 1);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= degree; ++k) a(i, k) = std::pow(x[static_cast<std::size_t>(i)], k);
    coef = a.colPivHouseholderQr().solve(yv);
    if (degree >= kHighest || degree + 2 >= counted) break;
    const Eigen::VectorXd r = yv - a * coef;
    double chi2 = 0;
    for (int i = 0; i < n; ++i)
      if (noise[static_cast<std::size_t>(i)] > 0) chi2 += std::pow(r[i] / noise[static_cast<std::size_t>(i)], 2);
    if (chi2 / (counted - degree - 1) < kBias) break;
  }
  return {std::max(degree, 0), coef};
}

}  // namespace roughgas::fit
