#include "fit/gauss_newton.hpp"

#include <Eigen/QR>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "fit/space_mapping.hpp"

namespace roughgas::fit {

DifferenceGaussNewton difference_gauss_newton(
    const Eigen::VectorXd& x0, const Eigen::VectorXd& r0,
    const std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&, const std::string&)>& residual,
    double step, int budget) {
  const Eigen::Index k = x0.size();
  DifferenceGaussNewton best{x0, r0.squaredNorm(), 0};
  Eigen::VectorXd x = x0, z = r0;
  const auto evaluate_at = [&](const Eigen::VectorXd& at, const std::string& what) {
    std::optional<Eigen::VectorXd> r = residual(at, what);
    ++best.evaluations;
    if (r && r->squaredNorm() < best.objective) {
      best.x = at;
      best.objective = r->squaredNorm();
    }
    return r;
  };
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(z.size(), k);
  for (Eigen::Index j = 0; j < k; ++j) {
    std::optional<Eigen::VectorXd> side[2];
    for (int s = 0; s < 2; ++s) {
      Eigen::VectorXd at = x0;
      at[j] += s == 0 ? step : -step;
      side[s] = evaluate_at(at, fmt::format("difference {} in parameter {}", s == 0 ? "up" : "down", j));
    }
    if (side[0] && side[1])
      jacobian.col(j) = (*side[0] - *side[1]) / (2 * step);
    else if (side[0] || side[1])
      jacobian.col(j) = side[0] ? Eigen::VectorXd((*side[0] - z) / step) : Eigen::VectorXd((z - *side[1]) / step);
  }
  double radius = 2 * step;
  while (best.evaluations < budget && radius >= step / 4) {
    // Rank-revealing: a parameter the residual does not see gets no step.
    Eigen::VectorXd d = jacobian.colPivHouseholderQr().solve(-z);
    const double longest = d.cwiseAbs().maxCoeff();
    if (!(longest > 0) || !std::isfinite(longest)) break;
    if (longest > radius) d *= radius / longest;
    std::optional<Eigen::VectorXd> r =
        evaluate_at(x + d, fmt::format("step of {:.3g} (linearized |r|^2 {:.4g})", std::min(longest, radius),
                                       (z + jacobian * d).squaredNorm()));
    if (!r) {
      radius /= 2;
      continue;
    }
    jacobian += (*r - z - jacobian * d) * d.transpose() / d.squaredNorm();
    if (r->squaredNorm() < z.squaredNorm()) {
      x += d;
      z = *r;
      radius = std::min(2 * radius, 1.0);
    } else {
      radius /= 2;
    }
  }
  return best;
}

namespace {

// (model - data)/sigma at every data point, observable by observable.
Eigen::VectorXd standardized_residual(const FitResult& r) {
  std::vector<double> z;
  for (const auto& [name, res] : r.residual) z.insert(z.end(), res.begin(), res.end());
  return Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
}

}  // namespace

// For a refinement whose space mapping did not converge (refine): difference_gauss_newton on the
// particle model itself, the theory left out, in the solver's internal coordinates with a
// difference step of 1/16 (in logit e about 0.01 near e = 0.8, which moves a 12-s record's late
// energies by several of their sigmas) and six ensembles per parameter; the same seeds at every
// point (the common random numbers of space_map). Where the particle model's dependence on the
// parameters is not the theory's, the corrected theory's proposals fail where this descends
// (DEM hidden-effect data with rolling resistance, seed 204: the baseline's every trial rejected
// from both starts at chi2/dof 42.5; with this the case ends at rms 0.228 -> 0.036 against 0.233 ->
// 0.041; Stokes drag at twice the test's strength, seed 102: stuck at 309.6, 0.505 -> 0.024).
FitResult particle_gauss_newton(FitResult current, const MeasuredData& data, const std::vector<std::string>& effects,
                                const FitOptions& options) {
  std::vector<std::size_t> free;  // the theory's own closures are not the particle model's
  for (std::size_t k = 0; k < current.fitted.size(); ++k)
    if (!surrogate_only(current.fitted[k].key)) free.push_back(k);
  const FitResult start = current;
  const auto values_at = [&](const Eigen::VectorXd& x) {
    std::vector<FittedParameter> out = start.fitted;
    for (std::size_t j = 0; j < free.size(); ++j)
      out[free[j]].value = to_external(out[free[j]], x[static_cast<Eigen::Index>(j)]);
    return out;
  };
  Eigen::VectorXd x0(static_cast<Eigen::Index>(free.size()));
  for (std::size_t j = 0; j < free.size(); ++j)
    x0[static_cast<Eigen::Index>(j)] = to_internal(start.fitted[free[j]], start.fitted[free[j]].value);
  int used = 0;
  const auto ensemble = [&](const Eigen::VectorXd& x, const std::string& what) -> std::optional<Eigen::VectorXd> {
    const std::vector<FittedParameter> values = values_at(x);
    std::optional<FitResult> r = particle_trial(start, values, data, options);
    if (options.progress) {
      std::string where;
      for (const auto& q : values) where += fmt::format(" {}={:.4g}", q.key, q.value);
      fmt::print(stderr, "  {} Gauss-Newton [{}] ensemble {}: {} at{}, chi2/dof {:.2f} -> {:.2f}{}\n", *options.model,
                 fmt::join(effects, ", "), ++used, what, where, current.chi2_per_dof, r ? r->chi2_per_dof : kInf,
                 r && r->chi2 < current.chi2 ? "" : " (worse)");
    }
    if (!r) return std::nullopt;
    Eigen::VectorXd z = standardized_residual(*r);
    if (r->chi2 < current.chi2) current = std::move(*r);
    return z;
  };
  difference_gauss_newton(x0, standardized_residual(start), ensemble, 1.0 / 16, 6 * static_cast<int>(free.size()));
  return current;
}

}  // namespace roughgas::fit
