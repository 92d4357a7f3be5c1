#pragma once
// The finite-N noise of particle ensembles: the space mapping's correction with its noise model,
// the shrunk correlation between data points, the generalized chi2, and the smoothing of ln c.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fit/parameters.hpp"

namespace roughgas::fit {

// Particle models: the factor particle ensemble / theory at the fitted values, per observable
// at the data's times (output space mapping), and the ensemble's noise autocorrelation.
struct EnsembleCorrection {
  std::map<std::string, std::vector<double>> factor;
  // The ensemble's finite-N noise between data points, in observables() order: correlation
  // (shrunk) and single-realization spread (fit/correction.cpp, ensemble_curves).
  Eigen::MatrixXd noise_correlation;
  std::vector<double> noise_spread;
  int realizations = 0;
  double steps = 0.0;  // the ensemble's mean events (EDMD) or time steps (DEM) per realization
  // A first-order term along one direction of parameter space (the space mapping's secant, set
  // where a trial's ensemble contradicted the surrogate): ln c(p) = ln c + u ln(c_to/c), u the
  // projection of p - from onto to - from in the solver's internal coordinates, kept in [-1, 2].
  struct Secant {
    std::vector<FittedParameter> from, to;
    std::map<std::string, std::vector<double>> log_ratio;
  };
  std::optional<Secant> secant;
};

// The correlation of finite-N noise between data points from the realizations' deviations
// from their mean (rows: realizations, columns: points), shrunk toward the identity by the
// Schaefer-Strimmer intensity (Stat. Appl. Genet. Mol. Biol. 4, 32 (2005), target D): a few
// tens of realizations cannot fix a matrix of a hundred points. Points without spread (t = 0,
// where every realization starts alike) are independent of the rest.
Eigen::MatrixXd shrunk_correlation(const Eigen::MatrixXd& deviations);

// The Cholesky factor of the residuals' noise covariance S (generalized_chi2); none where there
// is no noise model (the theory alone) or S is not positive definite.
std::optional<Eigen::LLT<Eigen::MatrixXd>> noise_factor(const std::vector<double>& sigma, const EnsembleCorrection* c);

// z^T S^{-1} z for residuals z = (model - data)/sigma in observables() order. For a particle
// model the points share the ensemble's time-correlated finite-N noise, S_ij = C_ij (1 +
// s_i s_j/(R sigma_i sigma_j)): the data's noise with the ensemble's correlation C, plus the
// model's own (the spread s of one realization over the R of the correction); z.z without one.
// Counting every point as independent would take a slow drift of the noise for evidence: this
// is the generalized least-squares chi2 (Aitken, Proc. R. Soc. Edinb. 55, 42 (1935)).
double generalized_chi2(const std::vector<double>& z, const std::vector<double>& sigma, const EnsembleCorrection* c);

// The least-squares polynomial in x through y of the lowest degree from 3 (up to 8) whose
// residual is within the noise: chi2 per degree of freedom against `noise` below 4, a bias at most
// twice the standard error (points without noise, t = 0, are fitted but not counted). Where an
// EDMD curve departs from the theory's in shape (viscoelastic spheres at 1.2e-3 s) a cubic leaves
// chi2 per dof 94 in E_T against the ensemble's own noise (1024 realizations), degree 7 leaves
// 1.4. Without any noise (one realization) the cubic. Returns the degree and its coefficients.
std::pair<int, Eigen::VectorXd> smoothing_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                                                     const std::vector<double>& noise);

}  // namespace roughgas::fit
