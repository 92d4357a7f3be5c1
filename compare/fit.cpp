#include "compare/fit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>

#include "core/error.hpp"

namespace roughgas::compare {

namespace {

struct Points {
  std::vector<double> t, e, w;  // w = 1/sigma
};

int residuals(const gsl_vector* p, void* data, gsl_vector* f) {
  const auto& d = *static_cast<const Points*>(data);
  const double e0 = gsl_vector_get(p, 0), tau = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d.t.size(); ++i)
    gsl_vector_set(f, i, (e0 / std::pow(1.0 + d.t[i] / tau, 2) - d.e[i]) * d.w[i]);
  return GSL_SUCCESS;
}

int jacobian(const gsl_vector* p, void* data, gsl_matrix* j) {
  const auto& d = *static_cast<const Points*>(data);
  const double e0 = gsl_vector_get(p, 0), tau = gsl_vector_get(p, 1);
  for (std::size_t i = 0; i < d.t.size(); ++i) {
    const double x = 1.0 + d.t[i] / tau;
    gsl_matrix_set(j, i, 0, d.w[i] / (x * x));
    gsl_matrix_set(j, i, 1, d.w[i] * 2.0 * e0 * d.t[i] / (tau * tau * x * x * x));  // dE/dtau
  }
  return GSL_SUCCESS;
}

}  // namespace

HaffFit fit_haff(const std::vector<double>& time, const std::vector<double>& energy, const std::vector<double>& sigma,
                 double t_min, double t_max) {
  Points d;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] >= t_min && time[i] <= t_max && energy[i] > 0) {
      d.t.push_back(time[i]);
      d.e.push_back(energy[i]);
      // Without sigmas, relative residuals: every decade of a cooling curve counts alike.
      d.w.push_back(sigma.empty() ? 1.0 / energy[i] : 1.0 / sigma[i]);
    }
  const std::size_t n = d.t.size();
  if (n < 3) throw InputError(fmt::format("Haff fit: only {} points in [{}, {}] s; need at least 3", n, t_min, t_max));
  // Start from the straight line sqrt(E(t0)/E) = c (1 + t/tau).
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = std::sqrt(d.e[0] / d.e[i]);
    sx += d.t[i], sy += y, sxx += d.t[i] * d.t[i], sxy += d.t[i] * y;
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx), intercept = (sy - slope * sx) / n;
  double start[2] = {d.e[0] / (intercept * intercept), slope > 0 ? intercept / slope : 10.0 * (d.t.back() + 1.0)};
  if (!(start[1] > 0) || !std::isfinite(start[1])) start[1] = d.t.back() + 1.0;

  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals;
  fdf.df = jacobian;
  fdf.n = n;
  fdf.p = 2;
  fdf.params = &d;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, 2);
  gsl_vector_view x0 = gsl_vector_view_array(start, 2);
  gsl_multifit_nlinear_init(&x0.vector, &fdf, w);
  int info = 0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int status = gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  gsl_set_error_handler(old);
  HaffFit out;
  double rss = 0.0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &rss);
  // Noise-free data sit on the solution from the first step, where the convergence tests can
  // keep failing on rounding alone; a residual at rounding level is converged.
  const bool exact = status == GSL_EMAXITER && rss < 1e-20 * static_cast<double>(n);
  if (status != GSL_SUCCESS && !exact) {
    gsl_multifit_nlinear_free(w);
    throw InputError(fmt::format("Haff fit did not converge: {}", gsl_strerror(status)));
  }
  gsl_matrix* covariance = gsl_matrix_alloc(2, 2);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covariance);
  double chi2 = 0.0;
  gsl_blas_ddot(gsl_multifit_nlinear_residual(w), gsl_multifit_nlinear_residual(w), &chi2);
  const double dof = n > 2 ? static_cast<double>(n - 2) : 1.0;
  out.weighted = !sigma.empty();
  out.chi2_per_dof = out.weighted ? chi2 / dof : 1.0;
  // Unweighted: the residual scatter sets the scale of the uncertainties.
  const double scale = out.weighted ? 1.0 : std::sqrt(chi2 / dof);
  out.initial_energy = gsl_vector_get(gsl_multifit_nlinear_position(w), 0);
  out.tau = gsl_vector_get(gsl_multifit_nlinear_position(w), 1);
  out.initial_energy_sigma = scale * std::sqrt(gsl_matrix_get(covariance, 0, 0));
  out.tau_sigma = scale * std::sqrt(gsl_matrix_get(covariance, 1, 1));
  gsl_matrix_free(covariance);
  gsl_multifit_nlinear_free(w);
  // A heated gas can drive the fit to tau <= 0 or to a tau it does not fix: no cooling law.
  if (!(out.tau > 0.0) || !(out.tau_sigma < out.tau))
    throw InputError(
        fmt::format("Haff fit: tau = {:.3g} +- {:.3g} s does not describe a cooling", out.tau, out.tau_sigma));
  return out;
}

double fit_log_law(const std::vector<double>& time, const std::vector<double>& count, double tau, double t_min,
                   double t_max) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] >= t_min && time[i] <= t_max) {
      const double l = std::log1p(time[i] / tau);
      num += count[i] * l;
      den += l * l;
    }
  return den > 0 ? num / den : 0.0;
}

}  // namespace roughgas::compare
