#include "fit/candidates.hpp"

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"

namespace roughgas::fit {

namespace {
constexpr double kWhiteJitterTime = 0.01;  // s: the g-jitter candidate's correlation time (with_candidate)
}  // namespace

// The scenario with a candidate effect switched on at a starting strength worth fitting from:
// the best of a log-spaced scan of its first strength over its allowed range, the rest held.
// Without it a default far off (1e-6 g for the residual acceleration, whose rates go as a^2)
// leaves the solver where the gradient vanishes.
Scenario with_candidate(const Scenario& current, const std::string& name, const MeasuredData& d,
                        const EnsembleCorrection* correction, Estimator estimator) {
  Scenario s = current;
  if (s.effect(name)) return s;
  const EffectInfo& info = *find_effect(name);
  EffectSpec spec{name, {}};
  for (const auto& par : info.parameters) spec.parameters[par.name] = par.default_value;
  if (name == "wall_dissipation") {
    // The best of a small grid that holds the walls of the spheres' material (the baseline's, so
    // the candidate nests it) and walls more elastic or smoother: from the baseline's own point
    // a compromise of e and mu shared by both contacts can sit where the walls' gradient is flat.
    spec.parameters["tangential_restitution"] = s.contact.tangential_restitution;
    s.effects.push_back(spec);
    const double e = std::clamp(s.contact.normal_restitution, 0.01, 0.99),
                 mu = std::max(s.contact.friction_coefficient, 1e-3);
    double best = kInf;
    std::pair<double, double> best_walls{e, mu};
    for (double e_w : {e, 0.5 * (e + 1.0), 0.25 * (e + 3.0)})
      for (double mu_w : {mu, 0.3 * mu, 0.1 * mu}) {
        s.effects.back().parameters["normal_restitution"] = e_w;
        s.effects.back().parameters["friction_coefficient"] = mu_w;
        const double c = chi2_of(s, d, correction, estimator);
        if (c < best) best = c, best_walls = {e_w, mu_w};
      }
    s.effects.back().parameters["normal_restitution"] = best_walls.first;
    s.effects.back().parameters["friction_coefficient"] = best_walls.second;
    return s;
  }
  // The library's default is a steady field, which a confined gas only settles in (no heating,
  // nothing to fit). Jitter faster than the wall relaxation (1/gamma_i, about 0.3 s here) and
  // the samples heats by its low-frequency power m a^2 t_j alone, so the candidate is white
  // jitter of 0.01 s and the fitted acceleration measures that power (report: "power").
  if (name == "residual_acceleration") spec.parameters["correlation_time"] = kWhiteJitterTime;
  s.effects.push_back(spec);
  const EffectParameter* strength = nullptr;
  for (const auto& par : info.parameters)
    if (is_free(name, par.name)) {
      strength = &par;
      break;
    }
  if (!strength) return s;
  // The jitter's second free parameter, the share of its heat the counter-streams dissipate, is a
  // dimensionless share the data may put anywhere in [0, 1]: scanned beside the strength, since a
  // start at its bound has no gradient.
  const std::vector<double> shares =
      name == "residual_acceleration" ? std::vector<double>{0.0, 0.4, 0.8} : std::vector<double>{};
  const double top = std::isinf(strength->maximum) ? 1e6 * strength->default_value : strength->maximum;
  double best = chi2_of(s, d, correction, estimator), best_value = strength->default_value,
         best_share = shares.empty() ? 0.0 : shares[0];
  for (std::size_t j = 0; j < std::max<std::size_t>(shares.size(), 1); ++j) {
    if (!shares.empty()) s.effects.back().parameters["stream_dissipation"] = shares[j];
    for (int k = 0; k <= 16; ++k) {
      const double v = top * std::pow(10.0, -0.5 * k);
      if (v <= strength->minimum) break;
      s.effects.back().parameters[strength->name] = v;
      const double c = chi2_of(s, d, correction, estimator);
      if (c < best) {
        best = c;
        best_value = v;
        if (!shares.empty()) best_share = shares[j];
      }
    }
  }
  s.effects.back().parameters[strength->name] = best_value;
  if (!shares.empty()) s.effects.back().parameters["stream_dissipation"] = best_share;
  return s;
}

// A selected effect must also be there: switched off at the fitted values of everything else it
// must cost more than the BIC threshold in generalized chi2. The BIC alone can pass an effect
// whose strength went to zero when a correlated residual moved the other parameters. Walls of
// their own have no off switch that keeps the rest; the BIC decides alone.
bool strength_significant(const FitResult& r, const std::string& effect, const MeasuredData& data,
                          const FitOptions& options) {
  if (effect == "wall_dissipation") return true;
  Scenario off = r.scenario;
  std::erase_if(off.effects, [&](const EffectSpec& e) { return e.name == effect; });
  const EnsembleCorrection* c = r.correction.factor.empty() ? nullptr : &r.correction;
  Curves pred;
  try {
    pred = predict(off, data, c);
  } catch (const std::exception&) {
    return true;  // the model cannot run without it
  }
  const Standardized off_residuals = standardized(pred, observables(data));
  return generalized_chi2(off_residuals.z, off_residuals.sigma, c) - r.generalized_chi2 > options.significance_bic;
}

// A wall_dissipation candidate's parameters moved to the nested point: the current fit's values,
// and the walls' own restitution and friction equal to the spheres'.
std::vector<FittedParameter> walls_of_the_spheres(const FitResult& candidate, const FitResult& current) {
  std::vector<FittedParameter> out = candidate.fitted;
  for (auto& p : out) {
    for (const auto& q : current.fitted)
      if (q.key == p.key) p.value = q.value;
    if (p.key == "effects.wall_dissipation.normal_restitution") p.value = current.scenario.contact.normal_restitution;
    if (p.key == "effects.wall_dissipation.friction_coefficient")
      p.value = current.scenario.contact.friction_coefficient;
  }
  return out;
}

// A wall_dissipation candidate's start that keeps the spheres of the declared contact law and
// fits the walls and the initial energies alone (the corrected theory on `current`'s correction):
// the hypothesis the effect stands for, spheres as declared and walls of their own. The
// refinement's first space mapping keeps the spheres held, its second frees every parameter. The
// candidate's fit from the baseline's correction can end where inelastic smooth spheres and
// elastic rough walls share the dissipation the other way round (DEM hidden-effect data, seed 206:
// e = 0.64, mu = 0.02, e_w = 1, mu_w = 1.5, DEM chi2/dof 3.4, where the truth's 0.8, 0.5, 0.95,
// 0.029 fit at 0.9). None where the contact is held.
std::optional<AlternativeStart> walls_apart_from_declared_spheres(const FitResult& current, const ContactLaw& declared,
                                                                  const MeasuredData& data,
                                                                  const std::vector<std::string>& effects,
                                                                  const FitOptions& options) {
  const std::vector<std::pair<std::string, double>> spheres = {
      {"contact.normal_restitution", declared.normal_restitution},
      {"contact.friction_coefficient", declared.friction_coefficient}};
  FitOptions held = options;
  std::vector<FittedParameter> values;
  for (const auto& [key, value] : spheres) {
    if (options.fixed.count(key)) return std::nullopt;
    held.fixed[key] = value;
    values.push_back({key, value, 0.0, 0.0, 0.0});
  }
  Scenario s = current.scenario;
  s.contact.normal_restitution = declared.normal_restitution;
  s.contact.friction_coefficient = declared.friction_coefficient;
  const FitResult walls = fit_surrogate(s, data, effects, held, &current.correction, Estimator::weighted);
  values.insert(values.end(), walls.fitted.begin(), walls.fitted.end());
  return AlternativeStart{std::move(values), "declared spheres", {spheres[0].first, spheres[1].first}};
}

}  // namespace roughgas::fit
