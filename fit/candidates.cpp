#include "fit/candidates.hpp"

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"

namespace roughgas::fit {

// The scenario with a candidate effect switched on at a starting point worth fitting from: the
// best of the effect's start grid, or of a log-spaced scan of its strength (its first free
// parameter) over the allowed range beside every combination of the values the other parameters'
// start_scan give, the rest at their fit starts. Without it a default far off (1e-6 g for the
// residual acceleration, whose rates go as a^2) leaves the solver where the gradient vanishes.
Scenario with_candidate(const Scenario& current, const std::string& name, const MeasuredData& d,
                        const EnsembleCorrection* correction, Estimator estimator) {
  Scenario s = current;
  if (s.effect(name)) return s;
  const EffectInfo& info = *find_effect(name);
  EffectSpec spec{name, {}};
  for (const auto& par : info.parameters)
    spec.parameters[par.name] = std::isnan(par.fit_start) ? par.default_value : par.fit_start;
  s.effects.push_back(spec);
  auto set = [&](const std::map<std::string, double>& values) {
    for (const auto& [key, value] : values) s.effects.back().parameters[key] = value;
  };
  if (info.start_grid) {
    const std::vector<std::map<std::string, double>> grid = info.start_grid(s);
    double best = kInf;
    std::size_t best_point = 0;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      set(grid[k]);
      const double c = chi2_of(s, d, correction, estimator);
      if (c < best) best = c, best_point = k;
    }
    if (!grid.empty()) set(grid[best_point]);
    return s;
  }
  const EffectParameter* strength = nullptr;
  for (const auto& par : info.parameters)
    if (!strength && par.fit != FitRole::held) strength = &par;
  if (!strength) return s;
  // Every combination of the scanned values, in the order of the parameters (the last fastest).
  std::vector<std::map<std::string, double>> combinations = {{}};
  for (const auto& par : info.parameters) {
    if (par.start_scan.empty()) continue;
    std::vector<std::map<std::string, double>> longer;
    for (const auto& c : combinations)
      for (double v : par.start_scan) {
        longer.push_back(c);
        longer.back()[par.name] = v;
      }
    combinations = std::move(longer);
  }
  const double top = std::isinf(strength->maximum) ? 1e6 * strength->default_value : strength->maximum;
  double best = chi2_of(s, d, correction, estimator);
  std::map<std::string, double> best_point = combinations.front();  // where the default strength wins
  best_point[strength->name] = strength->default_value;
  for (const auto& c : combinations) {
    set(c);
    for (int k = 0; k <= 16; ++k) {
      const double v = top * std::pow(10.0, -0.5 * k);
      if (v <= strength->minimum) break;
      s.effects.back().parameters[strength->name] = v;
      const double chi2 = chi2_of(s, d, correction, estimator);
      if (chi2 < best) {
        best = chi2;
        best_point = c;
        best_point[strength->name] = v;
      }
    }
  }
  set(best_point);
  return s;
}

bool strength_significant(const FitResult& r, const std::string& effect, const MeasuredData& data,
                          const FitOptions& options) {
  if (find_effect(effect)->gives_walls_their_own_law) return true;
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

std::vector<FittedParameter> walls_of_the_spheres(const FitResult& candidate, const std::string& effect,
                                                  const FitResult& current) {
  const std::string walls = "effects." + effect + ".";
  std::vector<FittedParameter> out = candidate.fitted;
  for (auto& p : out) {
    for (const auto& q : current.fitted)
      if (q.key == p.key) p.value = q.value;
    if (p.key == walls + "normal_restitution") p.value = current.scenario.contact.normal_restitution;
    if (p.key == walls + "friction_coefficient") p.value = current.scenario.contact.friction_coefficient;
  }
  return out;
}

// The start of a candidate that gives the walls their own law: the spheres of the declared contact
// law held, the walls and the initial energies fitted alone (the corrected theory on `current`'s
// correction): the hypothesis the effect stands for, spheres as declared and walls of their own. The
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
