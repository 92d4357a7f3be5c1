#pragma once
// One least-squares fit of the theory (times a particle model's correction, when given) to the
// data: the residual problem, GSL's trust-region solver (multifit_nlinear), and the fit's result.
#include <Eigen/Cholesky>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fit/correction.hpp"
#include "fit/residual_tests.hpp"

namespace roughgas::fit {

// A particle-model fit checked by a fresh ensemble at its final parameters (the ensemble's own
// noise, about sqrt(2/realizations) of the data's at equal size, enters here).
struct Verification {
  bool done = false;
  double chi2_per_dof = 0.0;
  double rms_relative_error = 0.0;
};

struct FitResult {
  Model model = Model::theory;
  std::vector<FittedParameter> fitted;
  double chi2 = 0.0;
  int points = 0;
  double chi2_per_dof = 0.0;
  double rms_relative_error = 0.0;  // sqrt(mean (model/data - 1)^2) over every data point
  double bic = 0.0;                 // generalized chi2 + k ln n (Schwarz 1978)
  double generalized_chi2 = 0.0;  // with the particle ensemble's noise correlation between points; chi2 for the theory
  std::vector<ResidualStructure> structure;
  std::map<std::string, std::vector<double>> prediction;  // observable -> model at the data's times
  std::map<std::string, std::vector<double>> residual;    // observable -> (model - data)/sigma
  Scenario scenario;                                      // with the fitted values
  EnsembleCorrection correction;                          // empty for the theory
  Verification verification;                              // particle models
};

// A particle-model fit's chi2/dof for the verdict that nothing explains the data: the mean of its
// own ensemble's and the fresh one's. The own ensemble's is low where the fitted parameters took up
// its seeds' noise (a drawn walls-of-their-own case: 2.26, and 6.02 on fresh seeds at the same
// parameters); the fresh one's alone carries a whole ensemble's correlated noise (correct drawn
// fits at 0.40 read 3.12 there). The theory's is its own.
inline double verified_chi2_per_dof(const FitResult& r) {
  return r.verification.done ? 0.5 * (r.chi2_per_dof + r.verification.chi2_per_dof) : r.chi2_per_dof;
}

// What a fit minimizes: the weighted chi2 z.z, or the generalized one z^T S^{-1} z (Aitken's
// estimator), the BIC's own measure, where a particle model's noise correlation is known.
enum class Estimator { weighted, generalized };

// The fit's objective at `s` (infinite where the model cannot run).
double chi2_of(const Scenario& s, const MeasuredData& d, const EnsembleCorrection* correction, Estimator estimator);

struct Problem {
  Scenario base;
  const MeasuredData* data;
  FitOptions options;
  std::vector<FittedParameter> params;
  std::vector<Observed> obs;       // sigmas of the weighted chi2 (weighted_observables)
  std::vector<double> data_sigma;  // the data's own, every point in observables() order (generalized chi2)
  std::size_t residual_count = 0;
  const EnsembleCorrection* correction = nullptr;  // particle models: the space-mapping correction
  // Estimator::generalized: the residuals whitened by S's Cholesky factor, w = L^{-1} z, so that
  // the solver's w.w is the generalized chi2.
  std::optional<Eigen::LLT<Eigen::MatrixXd>> whitening;
};

// The residual problem of a scenario against the data, before any parameter is chosen.
Problem make_problem(const Scenario& scenario, const MeasuredData& data, const FitOptions& options,
                     const EnsembleCorrection* correction);

// The fit result of the problem at `fitted`: prediction, residuals and their tests, chi2, BIC.
FitResult evaluate(const Problem& p, const std::vector<FittedParameter>& fitted);

// One least-squares fit of the theory (times `correction`, when given), by `estimator`, with
// `effects` switched on at a scanned start.
FitResult fit_surrogate(const Scenario& scenario, const MeasuredData& data, const std::vector<std::string>& effects,
                        const FitOptions& options, const EnsembleCorrection* correction,
                        Estimator estimator = Estimator::weighted);

// The fit from `s` and from `s` with the declared contact law, the better of the two: a model
// that bent e and mu to mimic an effect it lacks (e -> 1 against a heating) can hold the fit in a
// side minimum.
FitResult fit_from_both(const Scenario& s, const ContactLaw& declared, const MeasuredData& data,
                        const std::vector<std::string>& effects, const FitOptions& options,
                        const EnsembleCorrection* correction, Estimator estimator, const std::string& label = {});

}  // namespace roughgas::fit
