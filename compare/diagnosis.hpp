#pragma once
// Closing the loop with measured data: fit a model's free parameters to every observable of a
// data file, test the residual for structure, fit each candidate effect of the library on top,
// rank them by BIC, add the significant one, refit, and report the error before and after.
#include <Eigen/Core>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "compare/measured_data.hpp"
#include "core/scenario.hpp"

namespace roughgas::compare {

// A fitted parameter: dotted scenario key, value and 1-sigma uncertainty (from the covariance
// of the weighted least-squares problem).
struct FittedParameter {
  std::string key;
  double value = 0.0;
  double sigma = 0.0;
  double lower = 0.0, upper = 0.0;  // allowed range
};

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

// Particle models: the factor particle ensemble / theory at the fitted values, per observable
// at the data's times (output space mapping), and the ensemble's noise autocorrelation.
struct EnsembleCorrection {
  std::map<std::string, std::vector<double>> factor;
  // The ensemble's finite-N noise between data points, in observables() order: correlation
  // (shrunk) and single-realization spread (compare/diagnosis.cpp, ensemble_curves).
  Eigen::MatrixXd noise_correlation;
  std::vector<double> noise_spread;
  int realizations = 0;
  // A first-order term along one direction of parameter space (the space mapping's secant, set
  // where a trial's ensemble contradicted the surrogate): ln c(p) = ln c + u ln(c_to/c), u the
  // projection of p - from onto to - from in the solver's internal coordinates, kept in [-1, 2].
  struct Secant {
    std::vector<FittedParameter> from, to;
    std::map<std::string, std::vector<double>> log_ratio;
  };
  std::optional<Secant> secant;
};

// A particle-model fit checked by a fresh ensemble at its final parameters (the ensemble's own
// noise, about sqrt(2/realizations) of the data's at equal size, enters here).
struct Verification {
  bool done = false;
  double chi2_per_dof = 0.0;
  double rms_relative_error = 0.0;
};

struct FitResult {
  std::string model;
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

struct FitOptions {
  std::string model = "auto";           // "theory", "edmd", "dem", or "auto" (default_inner_model)
  std::map<std::string, double> fixed;  // --fix KEY=VALUE
  std::set<std::string> freed;          // --free KEY: a parameter held by default, fitted
  double significance_bic =
      10.0;  // an effect is selected when it lowers BIC by more ("very strong", Kass & Raftery 1995)
  int max_effects = 2;
  std::vector<std::string> candidates;  // empty: every effect with a theory face or collision-model face
  bool progress = false;                // one line per stage on stderr
};

// Effects the data cannot tell apart (a spin drag and rolling resistance drain translation and
// spin alike), with the evidence for each. Found in a round's "ranking": every candidate that
// lowers the BIC against the reference (the model without them) by more than the selection
// threshold and lies within it of the best; bic[i] and rms_relative_error[i] are those of the fit
// with effects[i] added, the first the one selected. Or in backward "elimination": the last of
// `effects` was selected but the others explain what it did; bic = {without it, with it}, and
// reference_bic the model with it.
struct Tie {
  std::vector<std::string> effects;
  std::vector<double> bic, rms_relative_error;
  double reference_bic = 0.0;
  std::string where;
};

// An effect the BIC would have selected but that leaves the fit worse by the measure the user
// reads (FitResult::verification for particle models, the fit itself for the theory).
struct RejectedEffect {
  std::string effect;
  double chi2_per_dof_without = 0.0, chi2_per_dof_with = 0.0;
  double rms_without = 0.0, rms_with = 0.0;
};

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
  double chi2_per_dof = 0.0;  // of the final fit
  std::vector<ObservableExcess> observables;
};

// The kinetic theory's known bias in this box (--model theory): the Knudsen number, and an EDMD
// ensemble at the theory's fitted baseline against the theory there, observable by observable.
struct ClosureBias {
  double knudsen_number = 0.0;                            // mean free path over the smallest box edge
  int realizations = 0;                                   // of the EDMD check; 0 where the EDMD cannot run the scenario
  std::map<std::string, double> edmd_over_theory_at_end;  // the ratio at the data's last time
  std::map<std::string, double> largest_deviation;        // max |edmd/theory - 1| over the data's times
};

struct Diagnosis {
  std::string model_choice;  // why the inner model is the one it is
  FitResult baseline;
  std::vector<FitResult> candidates;           // one per effect, in library order
  std::vector<std::string> candidate_effects;  // the effect of each candidate
  std::vector<std::string> selected_effects;
  FitResult final_fit;
  double declared_wall_restitution = 0.0;  // the scenario's [wall] value, for the plausibility notes
  std::vector<Tie> ties;
  std::vector<RejectedEffect> rejected;
  // Set where the final fit leaves a systematic residual at chi2/dof > 3. Effects that lowered
  // the BIC but left it so are not selected: they are `partial_effects`, fitted in `partial_fit`
  // (where the unexplained residual is measured), and the final fit is the baseline.
  std::optional<UnexplainedResidual> unexplained;
  std::vector<std::string> partial_effects;
  std::optional<FitResult> partial_fit;
  std::optional<ClosureBias> closure_bias;  // the theory as inner model
};

// The inner model of `roughgas fit` unless --model names one: the EDMD (the exact hard-sphere
// model) where it runs the declared law at the data's N, the kinetic theory where it cannot (the
// DEM contact's beta(chi) under [theory] dem_contact_face, or more than kAutoEdmdParticles
// spheres). The Maxwellian theory is biased for the rotation in a near-Knudsen box (theory notes
// section 7): as the default it found drag on effect-free EDMD data. Returns the model and why.
constexpr int kAutoEdmdParticles = 5000;
std::pair<std::string, std::string> default_inner_model(const Scenario& s);

// The options with "auto" replaced by default_inner_model's choice.
FitOptions with_inner_model(const Scenario& s, const FitOptions& given);

// Whether `with` fits better than `without` by what the user reads: a fresh ensemble's chi2/dof
// and rms error for particle models (FitResult::verification), the fit's own for the theory.
// Better means a lower chi2/dof and an rms error no higher.
bool fits_better(const FitResult& with, const FitResult& without);

// The final fit's systematic residual, where it has one (a residual test fails) at chi2/dof above
// kUnexplainedChi2: nothing in the library explains the data.
constexpr double kUnexplainedChi2 = 3.0;
std::optional<UnexplainedResidual> unexplained_residual(const FitResult& r, const MeasuredData& data);

// The correlation of finite-N noise between data points from the realizations' deviations
// from their mean (rows: realizations, columns: points), shrunk toward the identity by the
// Schaefer-Strimmer intensity (Stat. Appl. Genet. Mol. Biol. 4, 32 (2005), target D): a few
// tens of realizations cannot fix a matrix of a hundred points. Points without spread (t = 0,
// where every realization starts alike) are independent of the rest.
Eigen::MatrixXd shrunk_correlation(const Eigen::MatrixXd& deviations);

// z^T S^{-1} z for residuals z = (model - data)/sigma in observables() order. For a particle
// model the points share the ensemble's time-correlated finite-N noise, S_ij = C_ij (1 +
// s_i s_j/(R sigma_i sigma_j)): the data's noise with the ensemble's correlation C, plus the
// model's own (the spread s of one realization over the R of the correction); z.z without one.
// Counting every point as independent would take a slow drift of the noise for evidence: this
// is the generalized least-squares chi2 (Aitken, Proc. R. Soc. Edinb. 55, 42 (1935)).
double generalized_chi2(const std::vector<double>& z, const std::vector<double>& sigma, const EnsembleCorrection* c);

// Where `s` lies along the secant's direction: 0 at its `from`, 1 at its `to`, kept in [-1, 2]
// (beyond its two ensembles a linear ln c is a guess).
double secant_position(const EnsembleCorrection::Secant& secant, const Scenario& s);

// The least-squares polynomial in x through y of the lowest degree from 3 (up to 8) whose
// residual is within the noise: chi2 per degree of freedom against `noise` below 4, a bias at most
// twice the standard error (points without noise, t = 0, are fitted but not counted). A cubic
// served every case until the viscoelastic spheres at 1.2e-3 s: there the EDMD's curve departs
// from the theory's in shape, the cubic left chi2 per dof 94 in E_T against the EDMD ensemble's
// own noise (1024 realizations), and the truth's own smoothed ensemble then missed its data by
// chi2/dof 5.3 (its raw ensemble by 1.5 in E_T); degree 7 leaves 1.4. Without any noise (one
// realization) the cubic. Returns the degree and its coefficients.
std::pair<int, Eigen::VectorXd> smoothing_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                                                     const std::vector<double>& noise);

// A derivative-free Gauss-Newton least-squares fit (Cartis & Roberts, Math. Program. Comput. 11,
// 631 (2019)) of a residual that each evaluation measures, as a particle ensemble does: the
// Jacobian from central differences of `step` about x0, then kept up to date by Broyden's update
// (Math. Comp. 19, 577 (1965)) from each step; each least-squares step of the linearized residual
// is cut to a trust region in its largest component (2 step at first, doubled after a step that
// lowers |r|^2, halved after one that does not). Ends after `budget` evaluations or when the
// region is below step/4. `residual` returns nothing where it cannot be evaluated; its second
// argument says what the point is, for progress lines. Returns the best point evaluated.
struct DifferenceGaussNewton {
  Eigen::VectorXd x;
  double objective = 0.0;  // |r(x)|^2
  int evaluations = 0;
};
DifferenceGaussNewton difference_gauss_newton(
    const Eigen::VectorXd& x0, const Eigen::VectorXd& r0,
    const std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&, const std::string&)>& residual,
    double step, int budget);

// The options with Walton's sticking beta_0 (contact.tangential_restitution under Coulomb
// friction) held at the scenario's value unless --free names it. The free-cooling energies fix e
// and one measure of the tangential law, hardly two: EDMD data of e = 0.8, mu = 0.5, beta_0 = 0.08
// (16 realizations) fitted with beta_0 free ended at mu = 5 (its bound: always sticking) and
// beta_0 = -0.017, at chi2/dof 0.75. Freeing it is an error where the inner model does not read
// it: the DEM (its tangential spring has no beta_0) and the theory with [theory] dem_contact_face.
FitOptions holding_sticking_restitution(const Scenario& s, const FitOptions& given);

// The baseline's second start for the contact law, on the other side of the usual values (the
// cooling curves of e and mu trade off, and one start can end in a side minimum): e, mu and,
// where it is fitted, the tangential restitution. Where holding_sticking_restitution holds
// Walton's beta_0 it stays: moving it changes the model itself (viscoelastic hidden-effect data at
// 3e-4 s: a second start at beta_0 = -0.3 won and held the whole baseline at the wrong beta_0, rms
// 0.062, where with the declared 0.08 it reaches 0.022).
Scenario second_contact_start(const Scenario& s, const FitOptions& options);

// Whether the scenario's initial energies lie within 1e-3 .. 1e3 of the data's first ones (brought
// to 3D by the observed degrees of freedom; an energy the data do not measure, or measure as zero,
// is not checked): the refinement runs no ensemble where they do not.
bool plausible_initial_energies(const Scenario& s, const MeasuredData& data);

// The scenario a data file describes: from the config when given (its [data] ignored), else from
// the data header with the paper's rubber defaults; the walls made of the spheres' material.
Scenario fit_scenario(const MeasuredData& data, const std::optional<Scenario>& config);

// The weighted least-squares fit of `effects` on top of the scenario's contact law. For
// model "edmd" or "dem" the theory's fit is refined by output space mapping until the particle
// ensemble (run.realizations runs) itself fits.
FitResult fit(const Scenario& scenario, const MeasuredData& data, const std::vector<std::string>& effects,
              const FitOptions& options);
Diagnosis diagnose(const Scenario& scenario, const MeasuredData& data, const FitOptions& options);

// DIR/diagnosis.json (keys: baseline, candidates, selected_effects, error_before, error_after,
// residual_structure_before, residual_structure_after, model_choice, ties, rejected_effects,
// unexplained_residual (true or false) with unexplained_residual_details where true,
// partial_effects and partial_fit, closure_bias
// for the theory), DIR/report.md (warnings_text first) and the plots.
void write_diagnosis(const Diagnosis& d, const MeasuredData& data, const std::string& directory,
                     const std::string& python);

// What the user must not miss, one paragraph each: an unexplained residual, ties, effects not
// selected because they leave the fit worse, the theory's closure bias (empty where none).
std::string warnings_text(const Diagnosis& d);

// `fit --list-effects`: the library with each effect's parameters and source.
std::string effect_library_text();

}  // namespace roughgas::compare
