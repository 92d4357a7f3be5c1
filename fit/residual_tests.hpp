#pragma once
// Tests of a fit's residual for structure, and the verdict that nothing explains the data.
#include <optional>
#include <string>
#include <vector>

#include "compare/measured_data.hpp"

namespace roughgas::fit {

using compare::MeasuredData;
struct FitResult;

// Residual structure of one observable, normalized residuals r_i = (model - data)/sigma.
struct ResidualStructure {
  std::string observable;
  int points = 0;
  double runs_z = 0.0;  // Wald-Wolfowitz runs test on the signs (Wald & Wolfowitz 1940)
  double lag1_autocorrelation = 0.0;
  double log_trend_slope = 0.0;  // d ln(model/data) / d ln t
  double log_trend_t = 0.0;      // its t statistic
  bool systematic = false;       // |runs z| > 2, lag-1 autocorrelation > 2/sqrt(n), or |trend t| > 3
};

// The tests on one observable's residual r, its model and data at `time`.
ResidualStructure structure_of(const std::string& name, const std::vector<double>& r, const std::vector<double>& model,
                               const std::vector<double>& data, const std::vector<double>& time);

// Where the final model still misses the data beyond their noise in a structured way: one entry
// per observable whose residual is systematic and above the noise (chi2 per point above 1), with
// the stretch of same-signed residuals that carries most of its chi2.
struct ObservableExcess {
  std::string observable;
  double chi2_per_point = 0.0;                  // mean z^2 over the observable's points (1: the noise)
  double window_start = 0.0, window_end = 0.0;  // s
  double window_mean_z = 0.0;                   // mean (model - data)/sigma over the window: > 0 the model is above
  int window_points = 0;
};
struct UnexplainedResidual {
  double chi2_per_dof = 0.0;  // of the final fit (verified_chi2_per_dof)
  std::vector<ObservableExcess> observables;
};

// The final fit's systematic residual, where it has one (a residual test fails) at chi2/dof above
// kUnexplainedChi2 (verified_chi2_per_dof): nothing in the library explains the data.
constexpr double kUnexplainedChi2 = 3.0;
std::optional<UnexplainedResidual> unexplained_residual(const FitResult& r, const MeasuredData& data);

}  // namespace roughgas::fit
