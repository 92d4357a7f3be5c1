#pragma once
// Fits used by the comparison: Haff's law E(t) = E0/(1 + t/tau)^2 by weighted nonlinear least
// squares (GSL multifit_nlinear, Levenberg-Marquardt), and the logarithmic collision law
// N(t) = C ln(1 + t/tau) at a given tau.
#include <vector>

namespace roughgas::compare {

struct HaffFit {
  double initial_energy = 0.0;  // E0, J
  double tau = 0.0;             // s
  double initial_energy_sigma = 0.0;
  double tau_sigma = 0.0;
  double chi2_per_dof = 0.0;  // with the given sigmas; 1 when the fit was unweighted
  bool weighted = false;
  bool converged = true;  // false: the energy does not follow Haff's law (a driven gas); the numbers are NaN
};

// sigma empty: relative residuals (weights 1/E), and the uncertainties are scaled by the
// residual scatter (sqrt(chi2/dof)). Points outside [t_min, t_max] are ignored. Throws InputError when fewer than
// three points remain or the fit does not converge.
HaffFit fit_haff(const std::vector<double>& time, const std::vector<double>& energy, const std::vector<double>& sigma,
                 double t_min, double t_max);

// Least-squares C of N = C ln(1 + t/tau) over [t_min, t_max]: C = sum N L / sum L^2.
double fit_log_law(const std::vector<double>& time, const std::vector<double>& count, double tau, double t_min,
                   double t_max);

}  // namespace roughgas::compare
