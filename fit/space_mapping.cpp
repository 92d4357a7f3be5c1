#include "fit/space_mapping.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "fit/gauss_newton.hpp"

namespace roughgas::fit {

// The particle model at `values`: the corrected theory with the correction measured there, so
// the prediction is the smoothed ensemble itself (the sigmas are those `values` carry).
FitResult particle_fit_at(const Scenario& around, const std::vector<FittedParameter>& values, const MeasuredData& data,
                          const FitOptions& options) {
  Scenario s = around;
  apply(s, values, options);
  const EnsembleCorrection c = correction(s, data, *options.model);
  return evaluate(make_problem(s, data, options, &c), values);
}

// A refinement's trial: the particle model at `values`, or nothing where the theory fails there
// (an impact average that does not converge), where a watchdog stops a realization (a sphere
// resting on a wall of e_w = 1e-9 under a field), where an EDMD realization takes more than
// kTrialEvents times the events of one at `around`, or, without running its ensemble, where the
// initial energies lie decades from the data's (Stokes drag at four times the test's strength
// proposed e = 1.2e-10 and E_R(0) = 1e27 J, a DEM ensemble that had not ended after 20 min).
std::optional<FitResult> particle_trial(const FitResult& around, const std::vector<FittedParameter>& values,
                                        const MeasuredData& data, const FitOptions& options) {
  constexpr double kTrialEvents = 100.0;
  Scenario at = around.scenario;
  apply(at, values, options);
  if (!plausible_initial_energies(at, data)) return std::nullopt;
  Scenario budgeted = around.scenario;
  if (options.model == Model::edmd && around.correction.steps > 0)
    budgeted.edmd.max_events = static_cast<std::int64_t>(std::ceil(kTrialEvents * around.correction.steps));
  try {
    FitResult r = particle_fit_at(budgeted, values, data, options);
    r.scenario.edmd.max_events = around.scenario.edmd.max_events;
    return r;
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

namespace {

// The corrected theory's proposal from `current`, its parameters in `current`'s order. A
// parameter of the theory alone (a closure of its face) moves the surrogate and not the particle
// model, so a proposal that used it would promise what no trial delivers: it is held where the
// theory put it, and the proposal moves the others.
FitResult propose(const FitResult& current, const ContactLaw& declared, const MeasuredData& data,
                  const std::vector<std::string>& effects, const FitOptions& options) {
  FitOptions held = options;
  for (const auto& q : current.fitted)
    if (surrogate_only(q.key)) held.fixed[q.key] = q.value;
  FitResult proposal =
      fit_from_both(current.scenario, declared, data, effects, held, &current.correction, Estimator::weighted);
  std::vector<FittedParameter> aligned = current.fitted;
  for (auto& q : aligned)
    for (const auto& r : proposal.fitted)
      if (r.key == q.key) q = r;
  proposal.fitted = std::move(aligned);
  return proposal;
}

// The trial point a fraction `length` of the way to the proposal, and how far the proposal lies
// (the largest move of a parameter in its sigmas, and which).
struct Trial {
  std::vector<FittedParameter> values;
  double moved = 0;
  std::size_t farthest = 0;
};
Trial trial_along(const FitResult& current, const FitResult& proposal, double length) {
  Trial t{current.fitted};
  for (std::size_t k = 0; k < t.values.size(); ++k) {
    const FittedParameter& to = proposal.fitted[k];
    t.values[k].sigma = to.sigma;
    // In units of sigma scaled by sqrt(chi2/dof) where the fit is poor (then the covariance
    // understates how well the data fix a parameter); at a bound, where there is no sigma, a
    // move of 1e-4 of the value counts as one.
    const double scale = std::max(1.0, std::sqrt(proposal.chi2_per_dof));
    const double span = std::isinf(to.upper) ? std::abs(to.value) : to.upper - to.lower;
    const double distance = std::abs(to.value - t.values[k].value) /
                            std::max({scale * to.sigma, 1e-4 * (std::abs(to.value) + span), 1e-300});
    if (distance > t.moved) {
      t.moved = distance;
      t.farthest = k;
    }
    // Along the line in the bounded maps' coordinates, so every trial stays in range.
    const double x0 = to_internal(t.values[k], t.values[k].value), x1 = to_internal(to, to.value);
    t.values[k].value = to_external(t.values[k], x0 + length * (x1 - x0));
  }
  return t;
}

}  // namespace

Scenario with_fresh_seeds(const Scenario& s, int m) {
  Scenario fresh = s;
  fresh.initial.seed += 7919 * static_cast<std::uint64_t>(m);
  return fresh;
}

double FreshBic::mean() const {
  double sum = 0.0;
  for (double b : bic) sum += b;
  return sum / static_cast<double>(bic.size());
}

FreshBic fresh_bic(const FitResult& r, const MeasuredData& data, const FitOptions& options, int ensembles) {
  FreshBic out;
  for (int m = 1; m <= ensembles; ++m) {
    try {
      out.bic.push_back(particle_fit_at(with_fresh_seeds(r.scenario, m), r.fitted, data, options).bic);
    } catch (const std::runtime_error&) {  // as refine's verification: a point only its own seeds bear out
      out.bic.push_back(kInf);
    }
  }
  return out;
}

// Paired, ensemble by ensemble: the same seeds draw both fits' initial states alike, so the noise
// the two records share drops out of the difference. An ensemble neither fit can evaluate says
// nothing; one that only one can decides against the other.
BicGap paired_gap(const FreshBic& a, const FreshBic& b) {
  std::vector<double> d;
  for (std::size_t m = 0; m < std::min(a.bic.size(), b.bic.size()); ++m)
    if (std::isfinite(a.bic[m]) || std::isfinite(b.bic[m])) d.push_back(b.bic[m] - a.bic[m]);
  if (d.size() < 2) return {0.0, kInf};
  BicGap gap;
  for (double x : d) gap.mean += x / static_cast<double>(d.size());
  if (!std::isfinite(gap.mean)) return {gap.mean, 0.0};
  double variance = 0.0;
  for (double x : d) variance += (x - gap.mean) * (x - gap.mean) / static_cast<double>(d.size() - 1);
  gap.standard_error = std::sqrt(variance / static_cast<double>(d.size()));
  return gap;
}

// Trust-region output space mapping (Bakr, Bandler, Biernacki, Chen & Madsen, IEEE Trans. MTT
// 46, 2412 (1998)): the corrected theory proposes a step, the particle ensemble at the trial
// point decides. A trial is accepted only if the particle model itself fits better there, else
// the step is shortened; an accepted step lets the next one grow, up to 1.5 proposals (where the
// theory's face of a parameter is stronger than the particle model's the proposals fall short). So the
// particle model's chi2 falls monotonically and cannot run away as a zero-order iteration can
// where the theory's parameter dependence differs from the ensemble's. The ensembles keep the
// scenario's seeds (common random numbers: the same initial states at every trial; the chaotic
// dynamics still decorrelate them, so near the optimum trials differ by noise). Each proposal is
// the corrected theory's fit from the current point and from the declared contact law. Ends when a
// proposal moves no parameter by more than a third of its sigma and promises less than the
// significance threshold in chi2 (`end` converged), or the step has shrunk below 1/16 or the
// ensembles are spent (`end` stuck where every trial was rejected, short where some were not).
FitResult space_map(FitResult current, const ContactLaw& declared, const MeasuredData& data,
                    const std::vector<std::string>& effects, const FitOptions& options, MappingEnd& end) {
  constexpr int kEnsembles = 10;
  double length = 1.0;  // the trial step as a fraction of the proposal's
  bool moved_once = false, converged = false;
  std::optional<FitResult> proposal;
  for (int ensembles = 1; ensembles < kEnsembles; ++ensembles) {
    if (!proposal) proposal = propose(current, declared, data, effects, options);
    const auto [trial, moved, farthest] = trial_along(current, *proposal, length);
    // The scaled distance alone would stop a poor fit whose proposal, from the declared contact
    // law, lies in a basin far better than the current point's: a promised gain above the
    // significance threshold is always tried.
    const double promised = current.chi2 - proposal->chi2;
    if (moved < 1.0 / 3.0 && promised < options.significance_bic) {
      for (std::size_t k = 0; k < current.fitted.size(); ++k) current.fitted[k].sigma = proposal->fitted[k].sigma;
      converged = true;
      break;
    }
    // Before its ensemble, so that a trial whose ensemble does not end shows where it is.
    if (options.progress) {
      std::string at;
      for (const auto& q : trial) at += fmt::format(" {}={:.4g}", q.key, q.value);
      fmt::print(stderr, "  {} space mapping [{}] ensemble {} at{}\n", *options.model, fmt::join(effects, ", "),
                 ensembles + 1, at);
    }
    std::optional<FitResult> next = particle_trial(current, trial, data, options);  // rejected where none
    // On the weighted chi2, the surrogate's objective (the generalized chi2's noise model comes
    // from each ensemble and would differ between trials).
    const bool accepted = next && next->chi2 < current.chi2;
    if (options.progress)
      fmt::print(stderr,
                 "  {} space mapping [{}] ensemble {}: step {:.3g} of a proposal {:.2f} sigma away ({} {:.4g} -> "
                 "{:.4g}), chi2/dof {:.2f} -> {:.2f}{}\n",
                 *options.model, fmt::join(effects, ", "), ensembles + 1, length, moved, current.fitted[farthest].key,
                 current.fitted[farthest].value, proposal->fitted[farthest].value, current.chi2_per_dof,
                 next ? next->chi2_per_dof : kInf, accepted ? "" : " (rejected)");
    if (accepted) {
      moved_once = true;
      // Where a secant was in force its information is kept: one through the new point and the last.
      std::optional<EnsembleCorrection::Secant> back;
      if (current.correction.secant)
        back =
            EnsembleCorrection::Secant{next->fitted, current.fitted, log_ratio(current.correction, next->correction)};
      current = std::move(*next);
      current.correction.secant = std::move(back);
      proposal.reset();
      // Up to 1.5: for a quadratic chi2 any step below twice the proposal's still descends.
      length = std::min(2 * length, 1.5);
    } else if (next && next->chi2 > 2 * current.chi2 + options.significance_bic) {
      // An ensemble far worse than the current point's where the surrogate promised better: the
      // particle model's dependence along the step is not the theory's (walls of their own at four
      // times the test's strength: a proposal 45 sigma away in e_w, trials at chi2/dof 52.8, 54.5
      // and 30.3 against 4.20). The correction takes a secant through the two ensembles, a rank-one
      // update of its parameter dependence as in Broyden's method (Bakr et al. 1998, above), and
      // the proposal is made again on it.
      current.correction.secant =
          EnsembleCorrection::Secant{current.fitted, trial, log_ratio(next->correction, current.correction)};
      if (options.progress)
        fmt::print(stderr, "  {} space mapping [{}]: the correction takes the secant through this trial\n",
                   *options.model, fmt::join(effects, ", "));
      proposal.reset();
      length = std::min(length, 1.0) / 2;
    } else {
      length = std::min(length, 1.0) / 4;
    }
    if (length < 1.0 / 16) break;
  }
  end = converged ? MappingEnd::converged : moved_once ? MappingEnd::short_of_it : MappingEnd::stuck;
  current.correction.secant.reset();  // the refinement's alone: what follows compares on the correction measured here
  return current;
}

// The space mapping from the best of `start` and `also_from` as the particle model judges them,
// and from the next best where it is stuck (rolling resistance at twice the test's strength: from
// the theory's own optimum, chi2/dof 10.7, every trial on the line to the corrected theory's
// proposal was rejected, where from the corrected optimum, 20.6, the refinement reached 0.48); the
// best result is kept; where its space mapping did not converge, a Gauss-Newton fit of the
// particle model goes on (particle_gauss_newton): stuck from every start, or stopped short at a
// fit the noise cannot explain (chi2/dof above 2), where the corrected theory's proposals kept
// promising what their trials did not deliver (g-jitter at four times the test's strength:
// chi2/dof 53.97 -> 19.36 -> 19.06, then every trial along a proposal 29 sigma away in mu fit
// worse, down to a sixteenth of it, and the next round took walls of their own for the rest; with
// this, 19.06 -> 1.39 and nothing more is selected). Below that a short stop is within the noise
// (Newton drag at the test's strength stopped short at 0.21, and Gauss-Newton found nothing
// better). A fresh ensemble (other seeds) at the result verifies it (FitResult::verification).
FitResult refine(const FitResult& start, const ContactLaw& declared, const MeasuredData& data,
                 const std::vector<std::string>& effects, const FitOptions& options,
                 const std::vector<AlternativeStart>& also_from) {
  struct Start {
    FitResult at;
    std::vector<std::string> held_first;  // AlternativeStart's
  };
  std::vector<Start> starts = {{particle_fit_at(start.scenario, start.fitted, data, options), {}}};
  for (const AlternativeStart& a : also_from) {
    std::vector<FittedParameter> values = starts.front().at.fitted;
    for (auto& q : values)
      for (const auto& r : a.values)
        if (r.key == q.key) q.value = r.value;
    std::optional<FitResult> other;
    try {
      other = particle_fit_at(start.scenario, values, data, options);
    } catch (const std::runtime_error&) {  // the theory fails there (rejected as a trial would be)
    }
    if (options.progress)
      fmt::print(stderr, "  {} space mapping [{}]: chi2/dof {:.2f} at the surrogate's optimum, {:.2f} at the {}\n",
                 *options.model, fmt::join(effects, ", "), starts.front().at.chi2_per_dof,
                 other ? other->chi2_per_dof : kInf, a.label);
    if (other) starts.push_back({std::move(*other), a.held_first});
  }
  std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.at.chi2 < b.at.chi2; });
  std::optional<FitResult> current;
  MappingEnd kept = MappingEnd::stuck;  // how the kept result's space mapping ended
  for (std::size_t k = 0; k < starts.size(); ++k) {
    if (k > 0 && options.progress)
      fmt::print(stderr, "  {} space mapping [{}]: stuck; from the next start, chi2/dof {:.2f}\n", *options.model,
                 fmt::join(effects, ", "), starts[k].at.chi2_per_dof);
    FitResult r = std::move(starts[k].at);
    const std::vector<std::string>& held = starts[k].held_first;
    // With the start's hypothesis held first: from the declared spheres with every parameter
    // free, the corrected theory proposed the swapped basin again (DEM hidden-effect data, seed
    // 206: e = 1, mu = 1.16 at every trial, all rejected), and the fit ended with walls short of
    // the truth's (e_w 0.90 against 0.95, rms 0.052 against the halving bound 0.046).
    MappingEnd first = MappingEnd::stuck;
    if (!held.empty()) {
      FitOptions holding = options;
      for (const auto& q : r.fitted)
        if (std::find(held.begin(), held.end(), q.key) != held.end()) holding.fixed[q.key] = q.value;
      r = space_map(std::move(r), declared, data, effects, holding, first);
      if (options.progress)
        fmt::print(stderr, "  {} space mapping [{}]: with {} held, chi2/dof {:.2f}; every parameter freed\n",
                   *options.model, fmt::join(effects, ", "), fmt::join(held, ", "), r.chi2_per_dof);
    }
    MappingEnd end = MappingEnd::stuck;
    r = space_map(std::move(r), declared, data, effects, options, end);
    if (end == MappingEnd::stuck && first != MappingEnd::stuck) end = MappingEnd::short_of_it;
    if (!current || r.chi2 < current->chi2) {
      current = std::move(r);
      kept = end;
    }
    if (end != MappingEnd::stuck) break;
  }
  // For data of R realizations fitted with ensembles of 4R, chi2/dof of noise alone is about 1.25
  // and, over the 40-200 degrees of freedom of these records, below 2 at three standard deviations.
  constexpr double kPoorFit = 2.0;
  // With cheap ensembles a mapping that stopped short always goes on: the baseline and the
  // candidates are then refined alike (a drawn effect-free control selected rolling resistance
  // where the baseline had stopped short at chi2/dof 1.99 and the candidate went on from 2.24,
  // seed 11594132085133571087).
  if (kept == MappingEnd::stuck ||
      (kept == MappingEnd::short_of_it && (cheap_ensembles(options) || current->chi2_per_dof > kPoorFit))) {
    if (options.progress)
      fmt::print(stderr, "  {} space mapping [{}]: {}; Gauss-Newton on the particle model from chi2/dof {:.2f}\n",
                 *options.model, fmt::join(effects, ", "),
                 kept == MappingEnd::stuck ? "stuck from every start" : "stopped short of convergence",
                 current->chi2_per_dof);
    current = particle_gauss_newton(std::move(*current), data, effects, options);
  }
  const Scenario fresh = with_fresh_seeds(current->scenario, 1);
  // Other seeds can reach a point the theory cannot describe where the fit's could (a DEM fit's
  // walls driven to e_w = 7e-6: another first realization sets another time step, and the wall
  // impact behind the contact face's beta(chi) never ends): a fit no ensemble but its own bears
  // out is verified as fitting nothing.
  try {
    const FitResult check = particle_fit_at(fresh, current->fitted, data, options);
    current->verification = Verification{true, check.chi2_per_dof, check.rms_relative_error};
  } catch (const std::runtime_error& e) {
    if (options.progress) fmt::print(stderr, "  {} fresh ensemble: {}\n", *options.model, e.what());
    current->verification = Verification{true, kInf, kInf};
  }
  return *current;
}

}  // namespace roughgas::fit
