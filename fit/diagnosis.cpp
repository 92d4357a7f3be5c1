#include "fit/diagnosis.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"
#include "fit/candidates.hpp"
#include "fit/space_mapping.hpp"

namespace roughgas::fit {

bool is_particle_model(const FitOptions& o) { return o.model && model_info(*o.model).particle; }

namespace {

// The scenario as the fit's surrogate sees it: [theory] dem_contact_face puts the DEM contact's
// beta(chi) in place of Walton's rule; the EDMD's collisions are Walton's rule itself, so its
// surrogate keeps that whatever the flag says.
Scenario for_inner_model(const Scenario& s, const FitOptions& o) {
  Scenario out = s;
  if (o.model == Model::edmd) out.theory.dem_contact_face = false;
  return out;
}

// The scenario and options a fit runs with: the inner model chosen, the surrogate's law set for
// it, Walton's beta_0 held unless freed. The default EDMD's ensembles have at least
// kDefaultEdmdRealizations runs: fewer (the paper's DEM averaged 4) carry the data's own noise
// again into the comparison, and EDMD ensembles of a few hundred spheres take milliseconds.
constexpr int kDefaultEdmdRealizations = 16;
std::pair<Scenario, FitOptions> prepared(const Scenario& declared, const FitOptions& given) {
  const FitOptions resolved = with_inner_model(declared, given);
  Scenario scenario = for_inner_model(declared, resolved);
  if (!given.model && resolved.model == Model::edmd)
    scenario.run.realizations = std::max(scenario.run.realizations, kDefaultEdmdRealizations);
  FitOptions options = holding_sticking_restitution(scenario, resolved);
  return {std::move(scenario), std::move(options)};
}

}  // namespace

FitOptions theory_of(const FitOptions& o) {
  FitOptions t = o;
  t.model = Model::theory;
  return t;
}

FitResult fit_effects(const Scenario& declared, const MeasuredData& data, const std::vector<std::string>& effects,
                      const FitOptions& given) {
  const auto [scenario, options] = prepared(declared, given);
  if (!is_particle_model(options)) return fit_surrogate(scenario, data, effects, options, nullptr);
  FitResult start = fit_surrogate(scenario, data, effects, theory_of(options), nullptr);
  return refine(start, scenario.contact, data, effects, options);
}

FitOptions holding_sticking_restitution(const Scenario& s, const FitOptions& given) {
  FitOptions o = with_inner_model(s, given);
  const std::string sticking = "contact.tangential_restitution";
  for (const auto& key : o.freed)
    if (key != sticking)
      throw InputError(fmt::format("--free {}: not a parameter held by default; allowed {} (Walton's sticking beta_0)",
                                   key, sticking));
  if (s.contact.tangential != TangentialModel::coulomb) return o;  // the constant model's beta: fitted anyway
  if (!o.freed.count(sticking)) {
    if (!o.fixed.count(sticking)) o.fixed[sticking] = s.contact.tangential_restitution;
    return o;
  }
  if (o.fixed.count(sticking)) throw InputError(fmt::format("--free {0} and --fix {0}: choose one", sticking));
  if (o.model == Model::dem || (o.model == Model::theory && s.theory.dem_contact_face))
    throw InputError(
        fmt::format("--free {}: the {} does not read Walton's beta_0 (the DEM's tangential spring has none, and "
                    "[theory] dem_contact_face puts its beta(chi) in place of Walton's rule); allowed with "
                    "--model edmd, or theory without dem_contact_face",
                    sticking, o.model == Model::dem ? "DEM" : "theory with dem_contact_face"));
  return o;
}

Scenario second_contact_start(const Scenario& s, const FitOptions& options) {
  Scenario other = s;
  other.contact.normal_restitution = s.contact.normal_restitution > 0.85 ? 0.7 : 0.95;
  other.contact.friction_coefficient = s.contact.friction_coefficient > 0.3 ? 0.15 : 0.8;
  if (!holding_sticking_restitution(s, options).fixed.count("contact.tangential_restitution"))
    other.contact.tangential_restitution = s.contact.tangential_restitution > 0.0 ? -0.3 : 0.5;
  return other;
}

std::pair<Model, std::string> default_inner_model(const Scenario& s) {
  if (s.theory.dem_contact_face)
    return {Model::theory,
            "the declared law is the DEM contact's beta(chi) ([theory] dem_contact_face), which the EDMD does "
            "not run; --model dem fits the DEM itself"};
  if (s.particles.count > kAutoEdmdParticles)
    return {Model::theory,
            fmt::format("{} spheres, more than the {} an EDMD ensemble fit runs by default; --model edmd fits "
                        "them anyway",
                        s.particles.count, kAutoEdmdParticles)};
  return {Model::edmd, fmt::format("the exact hard-sphere model of the declared {} law at N = {}",
                                   s.contact.tangential == TangentialModel::coulomb ? "Coulomb (Walton)"
                                                                                    : "constant tangential restitution",
                                   s.particles.count)};
}

FitOptions with_inner_model(const Scenario& s, const FitOptions& given) {
  FitOptions o = given;
  if (!o.model) o.model = default_inner_model(s).first;
  return o;
}

namespace {

// The measure the user reads of a fit, and of the fit it is compared with (fits_better).
struct Judged {
  double chi2_per_dof, rms;
};
std::pair<Judged, Judged> judged(const FitResult& a, const FitResult& b) {
  const bool fresh = a.verification.done && b.verification.done;
  const auto of = [&](const FitResult& r) {
    return fresh ? Judged{r.verification.chi2_per_dof, r.verification.rms_relative_error}
                 : Judged{r.chi2_per_dof, r.rms_relative_error};
  };
  return {of(a), of(b)};
}

RejectedEffect rejection(const std::string& effect, const FitResult& with, const FitResult& without) {
  const auto [w, wo] = judged(with, without);
  return {effect, wo.chi2_per_dof, w.chi2_per_dof, wo.rms, w.rms};
}

}  // namespace

Separation separation(const FitResult& a, const FitResult& b, double threshold) {
  Separation out;
  for (const auto& [observable, za] : a.residual) {
    const std::vector<double>& zb = b.residual.at(observable);
    double sum = 0.0;
    for (std::size_t i = 0; i < za.size(); ++i) sum += (za[i] - zb[i]) * (za[i] - zb[i]);
    out.chi2 += sum;
    if (sum > out.observable_chi2) out.observable_chi2 = sum, out.observable = observable;
  }
  out.more_data = out.chi2 > 0.0 ? std::max(1.0, threshold / out.chi2) : std::numeric_limits<double>::infinity();
  return out;
}

bool fits_better(const FitResult& with, const FitResult& without) {
  const auto [w, wo] = judged(with, without);
  return w.chi2_per_dof < wo.chi2_per_dof && w.rms <= wo.rms;
}

namespace {

// What a diagnosis carries from one step to the next.
struct Search {
  const Scenario& scenario;  // prepared for the inner model
  const MeasuredData& data;
  const FitOptions& options;
  bool particles;                   // the inner model is a particle model
  std::vector<std::string> chosen;  // the effects in the current model
  FitResult current;
};

// --candidates, else every effect of the library the cooling curves can tell apart
// (EffectInfo::default_candidate).
std::vector<std::string> candidate_effects(const FitOptions& options) {
  std::vector<std::string> candidates = options.candidates;
  if (candidates.empty())
    for (const auto& e : effect_library())
      if (e.default_candidate) candidates.push_back(e.name);
  return candidates;
}

// The baseline: the theory from the declared contact law and from a second start (e and mu trade
// off), the better refined into a particle-model fit where the inner model is one, from the
// declared values themselves too where their ensemble fits better than the theory's optimum's
// (an effect-free drawn control: from the theory's optimum the mapping ended at e = 0.907 against
// the true 0.874, a fresh ensemble at chi2/dof 2.62, and Newton drag made up the difference).
FitResult baseline_fit(const Scenario& scenario, const MeasuredData& data, const FitOptions& options) {
  const FitOptions theory = theory_of(options);
  FitResult start = fit_surrogate(scenario, data, {}, theory, nullptr);
  if (!options.fixed.count("contact.normal_restitution") || !options.fixed.count("contact.friction_coefficient")) {
    FitResult second = fit_surrogate(second_contact_start(scenario, options), data, {}, theory, nullptr);
    if (second.chi2 < start.chi2) start = std::move(second);
  }
  if (!is_particle_model(options)) return start;
  return refine(start, scenario.contact, data, {}, options,
                {{baseline_parameters(scenario, options), "declared values"}});
}

// A round's candidates ranked against the model without them.
struct Ranking {
  FitResult reference;
  std::optional<FitResult> best;
  std::string best_name;
  Tie tie;  // the candidates as good as the best within the threshold, each significant on its own
  // The other candidates, best first (the surrogate's BIC), with their effects.
  std::vector<std::pair<std::string, FitResult>> runners_up;
  std::optional<FreshBic> fresh;  // the refined best's, once a refined runner-up is compared with it
  bool tie_refined = false;       // `tie` is between refined fits (against_refined_runner_up)
};

// For a particle model the candidates are fitted on the current correction (each effect by its
// theory face) and measured against the current model refitted on that same correction, so that
// what a candidate gains is its own and not the correction's shift between nearby parameters; the
// winner is then refined with its particle face and compared in full. Judging every candidate by
// an ensemble at its own fitted point instead fails: the surrogate's optimum is not the particle
// model's to the precision of a BIC difference of 10, so nested candidates come out worse than the
// model without them. Both are fitted by the generalized chi2 the BIC ranks them by (Aitken):
// fitted by the weighted one, walls of their own gain in it and end above the model without them
// in the BIC.
Ranking rank_candidates(const Search& s, const std::vector<std::string>& candidates, bool first_round, Diagnosis& d) {
  const Estimator ranking = s.particles ? Estimator::generalized : Estimator::weighted;
  Ranking out{s.particles
                  ? fit_surrogate(s.current.scenario, s.data, s.chosen, s.options, &s.current.correction, ranking)
                  : s.current,
              std::nullopt,
              {},
              {},
              {},
              std::nullopt,
              false};
  std::vector<std::pair<std::string, FitResult>> ranked;
  for (const auto& name : candidates) {
    if (std::find(s.chosen.begin(), s.chosen.end(), name) != s.chosen.end()) continue;
    std::vector<std::string> with = s.chosen;
    with.push_back(name);
    // From the current best fit and from the declared contact law (fit_from_both).
    const EnsembleCorrection* on = s.particles ? &s.current.correction : nullptr;
    FitResult r = fit_from_both(s.current.scenario, s.scenario.contact, s.data, with, s.options, on, ranking,
                                "candidate " + name);
    if (s.options.progress)
      fmt::print(stderr, "  candidate {}: BIC {:.1f} (reference {:.1f})\n", name, r.bic, out.reference.bic);
    if (first_round) {
      d.candidates.push_back(r);
      d.candidate_effects.push_back(name);
      d.candidate_reference_bic = out.reference.bic;
    }
    if (!out.best || r.bic < out.best->bic) {
      out.best = r;
      out.best_name = name;
    }
    ranked.emplace_back(name, std::move(r));
  }
  const std::optional<FitResult>& best = out.best;
  out.tie = Tie{{out.best_name},
                {best ? best->bic : 0.0},
                {best ? best->rms_relative_error : 0.0},
                out.reference.bic,
                "ranking",
                {}};
  for (const auto& [name, r] : ranked)
    if (name != out.best_name && r.bic - best->bic <= s.options.significance_bic &&
        out.reference.bic - r.bic > s.options.significance_bic) {
      out.tie.effects.push_back(name);
      out.tie.bic.push_back(r.bic);
      out.tie.rms_relative_error.push_back(r.rms_relative_error);
      out.tie.separations.push_back(separation(*best, r, s.options.significance_bic));
      out.tie.separations.back().effect = name;
    }
  for (auto& entry : ranked)
    if (entry.first != out.best_name) out.runners_up.push_back(std::move(entry));
  std::stable_sort(out.runners_up.begin(), out.runners_up.end(),
                   [](const auto& a, const auto& b) { return a.second.bic < b.second.bic; });
  return out;
}

// The refined fit with an effect against the current one without it, both particle-model fits.
bool directly_significant(const FitResult& with, const FitResult& without, const FitOptions& o) {
  return without.bic - with.bic > o.significance_bic && fits_better(with, without);
}

// Where the paired comparison finds a winner not significant and the direct one finds it is, the
// current fit may be a refinement that stopped short, and the winner's refinement took the rest
// of the way: the model without the effect is refined again from the winner's point (the effect
// removed) and from its own, and the better of the two stands for it (a steady field hidden in
// drawn EDMD data, seed 2166225768670309946: the field refined to BIC 175.6, viscoelastic spheres
// beside it to 107.0, yet 96.1 against 104.6 without them on their own correction; refined again
// without them, 106.2). Done where ensembles are cheap (cheap_ensembles): elsewhere refine itself
// goes past a mapping that stopped short only from a poor fit.
void settle_without(Search& s, const Ranking& r) {
  Scenario from = r.best->scenario;
  std::erase_if(from.effects, [&](const EffectSpec& e) { return e.name == r.best_name; });
  const FitResult there = fit_surrogate(from, s.data, s.chosen, s.options, &r.best->correction, Estimator::generalized);
  FitResult again = refine(there, s.scenario.contact, s.data, s.chosen, s.options,
                           {{s.current.fitted, "current fit without " + r.best_name}});
  if (s.options.progress)
    fmt::print(stderr, "  without {} refined again: BIC {:.1f} (chi2/dof {:.2f}) against {:.1f} before\n", r.best_name,
               again.bic, again.chi2_per_dof, s.current.bic);
  if (again.bic < s.current.bic && fits_better(again, s.current)) s.current = std::move(again);
}

// A particle model's round winner refined with its particle face (into r.best), and whether it is
// still significant against the model without it (which may be refined further: settle_without).
bool refined_winner_significant(Search& s, Ranking& r) {
  const Estimator ranking = Estimator::generalized;
  std::vector<std::string> with = s.chosen;
  with.push_back(r.best_name);
  // Walls of their own start also from walls of the spheres' material (the current fit's values),
  // where the candidate nests the model without it: the theory's Walton walls and the DEM's
  // Hertz-Mindlin walls differ most where the walls differ from the spheres, and the surrogate's
  // optimum can lie farther from the particle model's than the model without walls.
  std::vector<AlternativeStart> starts;
  if (find_effect(r.best_name)->gives_walls_their_own_law) {
    starts.push_back({walls_of_the_spheres(*r.best, r.best_name, s.current), "nested start"});
    if (std::optional<AlternativeStart> a =
            walls_apart_from_declared_spheres(s.current, s.scenario.contact, s.data, with, s.options))
      starts.push_back(std::move(*a));
  }
  // And from the uncorrected theory's own fit with the effect: the correction was measured at the
  // model without it, which can lie far from the data (Stokes drag at twice the test's strength:
  // the baseline at rms 0.55, e near 0) where the particle model departs from the theory in ways
  // that do not carry over to the truth; the theory alone, close to the particle model there,
  // lands near it (DEM chi2/dof 1.20 there against 677 at the corrected optimum; 1.08 against
  // 49.3 at the test's strength).
  starts.push_back({fit_from_both(s.current.scenario, s.scenario.contact, s.data, with, theory_of(s.options), nullptr,
                                  Estimator::weighted)
                        .fitted,
                    "theory's own optimum"});
  r.best = refine(*r.best, s.scenario.contact, s.data, with, s.options, starts);
  // Paired: the model without the effect refitted on the winner's own correction, so that the
  // comparison does not see the ensemble noise between two corrections. Both refitted there, as
  // in the ranking: the particle model at the refined point against a refitted model without the
  // effect would charge the effect with the refinement's last rejected trials (walls of their
  // own, hidden-effect data by the CLI: 84.3 at the refined point against 81.6 without them; both
  // refitted, 50.2 against 70.5).
  const FitResult paired = fit_surrogate(s.current.scenario, s.data, s.chosen, s.options, &r.best->correction, ranking);
  const FitResult own = fit_surrogate(r.best->scenario, s.data, with, s.options, &r.best->correction, ranking);
  if (s.options.progress)
    fmt::print(stderr,
               "  {} refined: BIC {:.1f} ({:.1f} refitted on its correction) against {:.1f} without it on the same "
               "correction\n",
               r.best_name, r.best->bic, own.bic, paired.bic);
  // Where the two corrections disagree, the particle model's own ensembles decide: the refined fits
  // with and without the effect, each at its optimum, and the fresh ensembles at both. An effect
  // whose theory face is weaker than its particle face leaves the rest in the winner's correction,
  // and the model without it refitted there fits as well (walls of their own hidden in drawn EDMD
  // data, seed 289684761325861145: 77.0 against 78.3 on the winner's correction, while the EDMD
  // itself went from chi2/dof 1.52 to 0.31, BIC 143.7 -> 79.1). Direct comparison is the
  // conservative one (rank_candidates) where the fit without the effect went as far as the fit
  // with it; settle_without makes sure of that.
  const bool paired_significant = paired.bic - own.bic > s.options.significance_bic;
  if (!paired_significant && directly_significant(*r.best, s.current, s.options) && cheap_ensembles(s.options))
    settle_without(s, r);
  return (paired_significant || directly_significant(*r.best, s.current, s.options)) &&
         strength_significant(*r.best, r.best_name, s.data, s.options);
}

// A winner whose refinement leaves a poor fit (chi2/dof above kUnexplainedChi2) was ranked on the
// correction of a model far from the data, where the theory's faces of two sinks can swap places:
// the runner-up is refined too and kept where it is significant and fits better (Newton drag
// hidden in drawn EDMD data, baseline at chi2/dof 143: rolling resistance ranked first by 53 in
// BIC and refined to 11.7, an unexplained residual); the two are then reported as a tie. Where
// ensembles are cheap (the EDMD) every candidate ranked within kCloseRunnerUp thresholds of the
// winner (in the surrogate's BIC) is refined too, in rank order, however well the winner fits: a
// Newton drag hidden in drawn EDMD data (seed 12131450973476110669, baseline at chi2/dof 89)
// ranked 14.6 behind rolling resistance, which refined to 2.11 and was selected, with no word of
// the drag; a rolling resistance (seed 4207872203560817119) ranked third, 10.4 behind Stokes
// drag. There the particle model settles each against the one kept so far where their BICs on
// kFreshEnsembles fresh ensembles differ by more than the threshold and twice the difference's
// standard error, and they are a tie where they do not, the lower of the two kept. Not on the
// refinements' own ensembles: each refinement keeps the luckiest of its trials' common-seed
// ensembles, and a chaotic gas decorrelates them at steps of a few thousandths (the seed above:
// Stokes drag refined to BIC 36.6 and rolling resistance to 48.8 with the exact rolling loss in
// the theory, 49.5 and 46.3 on eight fresh ensembles, their paired difference -3.2 +- 2.8).
constexpr double kCloseRunnerUp = 3.0;
constexpr int kFreshEnsembles = 8;
Ranking against_refined_runner_up(Search& s, Ranking r, std::pair<std::string, FitResult> runner_up,
                                  double ranked_gap) {
  const double threshold = s.options.significance_bic;
  const bool poor = verified_chi2_per_dof(*r.best) > kUnexplainedChi2;
  Ranking other = r;
  other.best = std::move(runner_up.second);
  other.best_name = std::move(runner_up.first);
  if (s.options.progress)
    fmt::print(stderr, "  {} refined to chi2/dof {:.2f}: the runner-up {}, ranked {:.1f} behind, refined too\n",
               r.best_name, verified_chi2_per_dof(*r.best), other.best_name, ranked_gap);
  if (!refined_winner_significant(s, other)) return r;
  bool better = fits_better(*other.best, *r.best);
  double r_bic = r.best->bic, other_bic = other.best->bic;
  BicGap gap{other_bic - r_bic, 0.0};
  if (cheap_ensembles(s.options)) {
    if (!r.fresh) r.fresh = fresh_bic(*r.best, s.data, s.options, kFreshEnsembles);
    other.fresh = fresh_bic(*other.best, s.data, s.options, kFreshEnsembles);
    gap = paired_gap(*r.fresh, *other.fresh);
    r_bic = r.fresh->mean();
    other_bic = other.fresh->mean();
    better = gap.mean < 0;  // eight fresh ensembles judge better than the one of the verification
    if (s.options.progress)
      fmt::print(stderr, "  on {} fresh ensembles: {} BIC {:.1f}, {} {:.1f}, paired difference {:.1f} +- {:.1f}\n",
                 kFreshEnsembles, r.best_name, r_bic, other.best_name, other_bic, gap.mean, gap.standard_error);
  }
  if (!poor && std::abs(gap.mean) > threshold + 2 * gap.standard_error) {  // the particle model settles them
    if (!better || gap.mean > 0) return r;
    other.tie =
        Tie{{other.best_name}, {other_bic}, {other.best->rms_relative_error}, r.tie.reference_bic, r.tie.where, {}};
    return other;
  }
  if (poor && !better) return r;
  // The two as a tie, the better fit first: the correction ranked the one and the particle model
  // prefers the other, or cannot tell them apart, so these data do not settle them (a drawn rolling
  // resistance ranked first by 48 in BIC and refined to a poor fit, Newton drag kept in its place,
  // and no word of it; the Newton drag above refined to BIC 106.2 against rolling resistance's 106.1).
  // A winner that stays keeps the runners-up it tied with before; one that takes its place ties
  // with it alone (the others were compared with the fit it displaced).
  Ranking& kept = better ? other : r;
  const Ranking& beside = better ? r : other;
  Separation apart = separation(*kept.best, *beside.best, threshold);
  apart.effect = beside.best_name;
  if (better || !r.tie_refined)
    kept.tie = Tie{{kept.best_name},
                   {better ? other_bic : r_bic},
                   {kept.best->rms_relative_error},
                   r.tie.reference_bic,
                   r.tie.where,
                   {}};
  kept.tie.effects.push_back(beside.best_name);
  kept.tie.bic.push_back(better ? r_bic : other_bic);
  kept.tie.rms_relative_error.push_back(beside.best->rms_relative_error);
  kept.tie.separations.push_back(std::move(apart));
  kept.tie_refined = true;
  return std::move(kept);
}

// `ranked_bic`: the winner's BIC in the ranking, before its refinement.
Ranking better_refined_runner_up(Search& s, Ranking r, double ranked_bic) {
  std::vector<std::pair<std::string, FitResult>> runners_up = std::move(r.runners_up);
  r.runners_up.clear();
  for (std::size_t k = 0; k < runners_up.size(); ++k) {
    const double gap = runners_up[k].second.bic - ranked_bic;
    const bool poor = k == 0 && verified_chi2_per_dof(*r.best) > kUnexplainedChi2;
    if (!poor && !(cheap_ensembles(s.options) && gap <= kCloseRunnerUp * s.options.significance_bic)) break;
    r = against_refined_runner_up(s, std::move(r), std::move(runners_up[k]), gap);
  }
  return r;
}

// One round of forward selection; whether an effect was added and the residual still has
// structure (the search goes on).
bool selection_round(Search& s, const std::vector<std::string>& candidates, int round, Diagnosis& d) {
  Ranking r = rank_candidates(s, candidates, round == 0, d);
  // Selected only if significant: BIC lower by more than the threshold, strength non-zero.
  if (!r.best || r.reference.bic - r.best->bic <= s.options.significance_bic ||
      !strength_significant(*r.best, r.best_name, s.data, s.options))
    return false;
  const double ranked_bic = r.best->bic;  // before the winner's refinement
  if (s.particles && !refined_winner_significant(s, r)) return false;
  if (s.particles) r = better_refined_runner_up(s, std::move(r), ranked_bic);
  // Never what leaves the fit worse than the model without it: the BIC of a particle model is
  // judged on a shared correction, and what the user reads is a fresh ensemble (viscoelastic
  // spheres selected beside a hidden rolling resistance took chi2/dof 0.49 -> 0.88).
  if (!fits_better(*r.best, s.current)) {
    d.rejected.push_back(rejection(r.best_name, *r.best, s.current));
    if (s.options.progress)
      fmt::print(stderr,
                 "  {} not selected: the fit with it is not better (chi2/dof {:.2f} -> {:.2f}, rms {:.3f} -> {:.3f})\n",
                 r.best_name, d.rejected.back().chi2_per_dof_without, d.rejected.back().chi2_per_dof_with,
                 d.rejected.back().rms_without, d.rejected.back().rms_with);
    return false;
  }
  if (r.tie.effects.size() > 1) d.ties.push_back(std::move(r.tie));
  s.chosen.push_back(r.best_name);
  d.selected_effects.push_back(r.best_name);
  s.current = *r.best;
  // Stop when the residual has no structure left.
  return std::any_of(s.current.structure.begin(), s.current.structure.end(),
                     [](const auto& structure) { return structure.systematic; });
}

// Backward elimination (stepwise selection, Efroymson 1960): with a later effect in, an earlier
// one must still earn its place, refitted without it on the same correction. Two sinks that look
// alike (Stokes drag and rolling resistance both drain translation and spin) can let the wrong
// one in first and the right one second.
void backward_elimination(Search& s, Diagnosis& d) {
  for (std::size_t k = 0; s.chosen.size() >= 2 && k + 1 < s.chosen.size(); ++k) {
    const std::string name = s.chosen[k];
    std::vector<std::string> without = s.chosen;
    without.erase(without.begin() + static_cast<std::ptrdiff_t>(k));
    Scenario reduced_scenario = s.current.scenario;
    std::erase_if(reduced_scenario.effects, [&](const EffectSpec& e) { return e.name == name; });
    const FitResult reduced =
        fit_surrogate(reduced_scenario, s.data, without, s.options, s.particles ? &s.current.correction : nullptr);
    if (s.options.progress)
      fmt::print(stderr, "  without {}: BIC {:.1f} against {:.1f} with it\n", name, reduced.bic, s.current.bic);
    if (reduced.bic - s.current.bic > s.options.significance_bic) continue;
    // Degenerate on these data: the effects kept explain what this one did.
    std::vector<std::string> tied = without;
    tied.push_back(name);
    Separation apart = separation(s.current, reduced, s.options.significance_bic);
    apart.effect = name;
    d.ties.push_back({std::move(tied),
                      {reduced.bic, s.current.bic},
                      {reduced.rms_relative_error, s.current.rms_relative_error},
                      s.current.bic,
                      "elimination",
                      {std::move(apart)}});
    s.chosen = without;
    std::erase(d.selected_effects, name);
    s.current = s.particles ? refine(reduced, s.scenario.contact, s.data, s.chosen, s.options) : reduced;
    k = static_cast<std::size_t>(-1);  // from the first again (the loop's ++k)
  }
}

// Exchange (the swap step of stepwise selection, Miller, Subset Selection in Regression (2002)
// section 3.3): with two or more effects in, each is replaced by every other candidate, refitted
// on the same correction. Forward selection ranks the first effect without the second, where two
// sinks can swap places (a steady field hidden with Stokes drag: rolling resistance enters first,
// the field second, final chi2/dof 0.29, and the drag is not tried beside the field). A swap
// that lowers the BIC by more than the threshold is taken where, refined, it fits better (the
// fresh-ensemble check); one within the threshold, or not better once refined, is a tie.
void exchange(Search& s, const std::vector<std::string>& candidates, Diagnosis& d) {
  if (s.chosen.size() < 2) return;
  // The current model refitted on its own correction, as the swaps are (rank_candidates).
  const auto reference_bic = [&] {
    return s.particles ? fit_surrogate(s.current.scenario, s.data, s.chosen, s.options, &s.current.correction,
                                       Estimator::generalized)
                             .bic
                       : s.current.bic;
  };
  double reference = reference_bic();
  for (std::size_t k = 0; k < s.chosen.size(); ++k)
    for (const std::string& other : candidates) {
      if (std::find(s.chosen.begin(), s.chosen.end(), other) != s.chosen.end()) continue;
      const std::string name = s.chosen[k];
      std::vector<std::string> swapped = s.chosen;
      swapped[k] = other;
      Scenario start = s.current.scenario;
      std::erase_if(start.effects, [&](const EffectSpec& e) { return e.name == name; });
      const FitResult r = fit_from_both(start, s.scenario.contact, s.data, swapped, s.options,
                                        s.particles ? &s.current.correction : nullptr, Estimator::generalized,
                                        "exchange " + name + " -> " + other);
      if (s.options.progress)
        fmt::print(stderr, "  {} in place of {}: BIC {:.1f} against {:.1f}\n", other, name, r.bic, reference);
      if (r.bic - reference > s.options.significance_bic) continue;
      if (reference - r.bic > s.options.significance_bic) {
        FitResult taken = s.particles ? refine(r, s.scenario.contact, s.data, swapped, s.options) : r;
        if (fits_better(taken, s.current)) {
          s.chosen = swapped;
          std::replace(d.selected_effects.begin(), d.selected_effects.end(), name, other);
          s.current = std::move(taken);
          reference = reference_bic();
          continue;
        }
      }
      Separation apart = separation(s.current, r, s.options.significance_bic);
      apart.effect = other;
      d.ties.push_back({{name, other},
                        {reference, r.bic},
                        {s.current.rms_relative_error, r.rms_relative_error},
                        reference,
                        "exchange",
                        {std::move(apart)}});
    }
}

// Each effect that was significant alone in the first round, is not selected and is tied with no
// selected effect, fitted beside the selected ones on the same correction: where it lowers the
// BIC, but by no more than the threshold, the data cannot tell whether it acts too, and it is
// reported as a tie "beside" (Stokes drag hidden with rolling resistance in drawn EDMD data: alone
// it lowered the BIC to 104.3 from 2006.1, beside the rolling resistance to 46.4 from 49.4; the
// fit at chi2/dof 1.22 with the rolling resistance alone said nothing of the drag).
void undecided_beside(const Search& s, Diagnosis& d) {
  if (s.chosen.empty()) return;
  const Estimator ranking = s.particles ? Estimator::generalized : Estimator::weighted;
  const EnsembleCorrection* on = s.particles ? &s.current.correction : nullptr;
  const FitResult reference =
      s.particles ? fit_surrogate(s.current.scenario, s.data, s.chosen, s.options, on, ranking) : s.current;
  const auto tied_with_chosen = [&](const std::string& name) {
    return std::any_of(d.ties.begin(), d.ties.end(), [&](const Tie& t) {
      return std::count(t.effects.begin(), t.effects.end(), name) &&
             std::any_of(s.chosen.begin(), s.chosen.end(),
                         [&](const std::string& c) { return std::count(t.effects.begin(), t.effects.end(), c); });
    });
  };
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    const std::string& name = d.candidate_effects[i];
    if (std::count(s.chosen.begin(), s.chosen.end(), name) || tied_with_chosen(name) ||
        d.candidate_reference_bic - d.candidates[i].bic <= s.options.significance_bic)
      continue;
    std::vector<std::string> with = s.chosen;
    with.push_back(name);
    const FitResult r =
        fit_from_both(s.current.scenario, s.scenario.contact, s.data, with, s.options, on, ranking, "beside " + name);
    if (s.options.progress)
      fmt::print(stderr, "  {} beside the selected: BIC {:.1f} against {:.1f}\n", name, r.bic, reference.bic);
    // Undecided where the data lean toward it without deciding: a BIC lower than without it, by no
    // more than the threshold (one no lower took a strength the data do not ask for).
    const double gain = reference.bic - r.bic;
    if (gain <= 0.0 || gain > s.options.significance_bic) continue;
    Separation apart = separation(r, reference, s.options.significance_bic);
    apart.effect = name;
    d.ties.push_back({with,
                      {reference.bic, r.bic},
                      {reference.rms_relative_error, r.rms_relative_error},
                      d.candidate_reference_bic,
                      "beside",
                      {std::move(apart)}});
  }
}

// The final model: the baseline where the selection leaves the fit no better than it, or where
// the residual stays unexplained (the effects then reported as partial: what does not explain
// the data is not a finding).
void conclude(FitResult current, const MeasuredData& data, Diagnosis& d) {
  if (!d.selected_effects.empty() && !fits_better(current, d.baseline)) {
    for (const auto& name : d.selected_effects) d.rejected.push_back(rejection(name, current, d.baseline));
    d.selected_effects.clear();
    d.ties.clear();
    current = d.baseline;
  }
  d.unexplained = unexplained_residual(current, data);
  if (d.unexplained && !d.selected_effects.empty()) {
    d.partial_effects = std::exchange(d.selected_effects, {});
    d.partial_fit = std::move(current);
    d.ties.clear();
    current = d.baseline;
  }
  d.final_fit = current;
}

}  // namespace

Diagnosis diagnose(const Scenario& declared, const MeasuredData& data, const FitOptions& given) {
  const auto [scenario, options] = prepared(declared, given);
  Diagnosis d;
  d.model_choice =
      given.model ? "--model " + model_name(*options.model) : "the default: " + default_inner_model(declared).second;
  if (is_particle_model(options))
    d.model_choice += fmt::format("; ensembles of {} realizations", scenario.run.realizations);
  d.declared_wall_restitution = scenario.wall.normal_restitution;
  const std::vector<std::string> candidates = candidate_effects(options);
  d.baseline = baseline_fit(scenario, data, options);
  Search search{scenario, data, options, is_particle_model(options), {}, d.baseline};
  for (int round = 0; round < options.max_effects; ++round)
    if (!selection_round(search, candidates, round, d)) break;
  backward_elimination(search, d);
  exchange(search, candidates, d);
  conclude(search.current, data, d);
  if (!d.selected_effects.empty()) undecided_beside(search, d);  // what the final model may leave out
  if (!search.particles) d.closure_bias = closure_bias(d.baseline, data);
  return d;
}

}  // namespace roughgas::fit
