#pragma once
// Closing the loop with measured data: fit a model's free parameters to every observable of a
// data file, test the residual for structure, fit each candidate effect of the library on top,
// rank them by BIC, add the significant one, refit, and report the error before and after.
// The pieces: fit/parameters (keys, bounds), fit/observed (data and residuals), fit/noise (the
// ensembles' noise, generalized chi2), fit/correction and fit/space_mapping (particle models
// through the theory), fit/least_squares (one fit), fit/gauss_newton, fit/candidates,
// fit/residual_tests, fit/closure_bias, and fit/report (diagnosis.json, report.md, plots).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fit/closure_bias.hpp"
#include "fit/least_squares.hpp"
#include "fit/residual_tests.hpp"

namespace roughgas::fit {

// Effects the data cannot tell apart (a spin drag and rolling resistance drain translation and
// spin alike), with the evidence for each. Found in a round's "ranking": every candidate that
// lowers the BIC against the reference (the model without them) by more than the selection
// threshold and lies within it of the best; bic[i] and rms_relative_error[i] are those of the fit
// with effects[i] added, the first the one selected. Or in backward "elimination": the last of
// `effects` was selected but the others explain what it did; bic = {without it, with it}, and
// reference_bic the model with it. Or "beside": an effect that lowered the BIC by more than the
// threshold alone, in the first round, but beside the selected effects (effects: those, then it)
// by less than it (and more than nothing); bic = {without it, with it} on the final model's correction, reference_bic
// the first round's reference (its own fit there is among the candidates), and the data cannot
// tell whether it acts too.
// What would tell two tied fits apart: sum over the points of ((a - b)/sigma)^2, the chi2 one
// fit would lose against data the other describes, overall and in the observable where it is
// largest. It grows in proportion to the data's realizations, so `more_data` (the selection
// threshold over `chi2`, where that is above 1) is how many times the realizations it would take
// to tell them apart at the same record.
struct Separation {
  std::string effect;  // the tied effect, against the tie's first
  double chi2 = 0.0;
  std::string observable;
  double observable_chi2 = 0.0;
  double more_data = 1.0;
};

struct Tie {
  std::vector<std::string> effects;
  std::vector<double> bic, rms_relative_error;
  double reference_bic = 0.0;
  std::string where;
  std::vector<Separation> separations;  // the first effect's fit against each other's
};

// The separation of fits `a` and `b` of the same data (their residuals' difference).
Separation separation(const FitResult& a, const FitResult& b, double threshold);

// An effect the BIC would have selected but that leaves the fit worse by the measure the user
// reads (FitResult::verification for particle models, the fit itself for the theory).
struct RejectedEffect {
  std::string effect;
  double chi2_per_dof_without = 0.0, chi2_per_dof_with = 0.0;
  double rms_without = 0.0, rms_with = 0.0;
};

struct Diagnosis {
  std::string model_choice;  // why the inner model is the one it is
  FitResult baseline;
  std::vector<FitResult> candidates;           // one per effect, in library order
  double candidate_reference_bic = 0.0;        // the model the candidates were ranked against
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
// section 7): as the inner model it finds drag on effect-free EDMD data. Returns the model and why.
constexpr int kAutoEdmdParticles = 5000;
std::pair<Model, std::string> default_inner_model(const Scenario& s);

// The options with the inner model default_inner_model's choice where they name none.
FitOptions with_inner_model(const Scenario& s, const FitOptions& given);

bool is_particle_model(const FitOptions& o);

// The options with the theory as the inner model.
FitOptions theory_of(const FitOptions& o);

// Whether `with` fits better than `without` by what the user reads: a fresh ensemble's chi2/dof
// and rms error for particle models (FitResult::verification), the fit's own for the theory.
// Better means a lower chi2/dof and an rms error no higher.
bool fits_better(const FitResult& with, const FitResult& without);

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

// The weighted least-squares fit of `effects` on top of the scenario's contact law. For a
// particle model the theory's fit is refined by output space mapping until the particle
// ensemble (run.realizations runs) itself fits.
FitResult fit_effects(const Scenario& scenario, const MeasuredData& data, const std::vector<std::string>& effects,
                      const FitOptions& options);
Diagnosis diagnose(const Scenario& scenario, const MeasuredData& data, const FitOptions& options);

}  // namespace roughgas::fit
