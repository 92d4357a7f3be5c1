#include "compare/diagnosis.hpp"

#include "compare/comparison.hpp"

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.hpp"
#include "dem/engine.hpp"
#include "edmd/engine.hpp"
#include "kinetic_theory/box_model.hpp"

namespace roughgas::compare {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Setting a dotted key of the scenario struct.
void set_key(Scenario& s, const std::string& key, double v) {
  if (key == "contact.normal_restitution") s.contact.normal_restitution = v;
  else if (key == "contact.tangential_restitution") s.contact.tangential_restitution = v;
  else if (key == "contact.friction_coefficient") s.contact.friction_coefficient = v;
  else if (key == "wall.normal_restitution") s.wall.normal_restitution = v;
  else if (key == "wall.tangential_restitution") s.wall.tangential_restitution = v;
  else if (key == "wall.friction_coefficient") s.wall.friction_coefficient = v;
  else if (key == "initial.translational_energy") s.initial.translational_energy = v;
  else if (key == "initial.rotational_energy") s.initial.rotational_energy = v;
  else if (key.rfind("effects.", 0) == 0) {
    const auto dot = key.find('.', 8);
    const std::string name = key.substr(8, dot - 8), param = key.substr(dot + 1);
    for (auto& e : s.effects)
      if (e.name == name && e.parameters.count(param)) {
        e.parameters[param] = v;
        return;
      }
    throw InputError(fmt::format("--fix {}: no such parameter of an active effect", key));
  } else {
    throw InputError(fmt::format("--fix {}: not a fit parameter; allowed contact.normal_restitution, "
                                 "contact.tangential_restitution, contact.friction_coefficient, wall.*, "
                                 "initial.translational_energy, initial.rotational_energy, effects.NAME.PARAM",
                                 key));
  }
}

bool walls_follow_contact(const Scenario& s) { return s.effect("wall_dissipation") == nullptr; }

// The walls of the paper's DEM are of the spheres' material; wall_dissipation gives them their own.
void apply(Scenario& s, const std::vector<FittedParameter>& p, const FitOptions& o) {
  for (const auto& [k, v] : o.fixed)
    if (k.rfind("effects.", 0) != 0 || s.effect(k.substr(8, k.find('.', 8) - 8))) set_key(s, k, v);
  for (const auto& x : p) set_key(s, x.key, x.value);
  if (walls_follow_contact(s)) {
    const ContactLaw keep = s.wall;
    s.wall = s.contact;
    for (const char* k : {"normal_restitution", "tangential_restitution", "friction_coefficient"})
      if (o.fixed.count(std::string("wall.") + k)) set_key(s, std::string("wall.") + k, o.fixed.at(std::string("wall.") + k));
    s.wall.youngs_modulus = keep.youngs_modulus;
    s.wall.poisson_ratio = keep.poisson_ratio;
  } else {
    const EffectSpec& w = *s.effect("wall_dissipation");
    s.wall.normal_restitution = w["normal_restitution"];
    s.wall.tangential = TangentialModel::coulomb;
    s.wall.tangential_restitution = w["tangential_restitution"];
    s.wall.friction_coefficient = w["friction_coefficient"];
  }
}

// Bounded parameters enter the solver through smooth maps of the real line.
double to_internal(const FittedParameter& p, double v) {
  if (std::isinf(p.upper)) return std::log(v - p.lower + 1e-300);
  const double u = std::clamp((v - p.lower) / (p.upper - p.lower), 1e-9, 1 - 1e-9);
  return std::log(u / (1 - u));
}
double to_external(const FittedParameter& p, double x) {
  if (std::isinf(p.upper)) return p.lower + std::exp(x);
  return p.lower + (p.upper - p.lower) / (1 + std::exp(-x));
}
double derivative(const FittedParameter& p, double x) {
  if (std::isinf(p.upper)) return std::exp(x);
  const double s = 1 / (1 + std::exp(-x));
  return (p.upper - p.lower) * s * (1 - s);
}

struct Observed {
  std::string name;
  std::vector<double> value, sigma;
};

std::vector<Observed> observables(const MeasuredData& d) {
  std::vector<Observed> out;
  for (const char* name : {"translational_energy", "rotational_energy"}) {
    if (!d.has(name)) continue;
    Observed o{name, d[name], {}};
    const std::string s = std::string(name) + "_sigma";
    o.sigma = d.has(s) ? d[s] : std::vector<double>(o.value.size(), 0.0);
    if (!d.has(s))  // no sigma column: 5 % of the value
      for (std::size_t i = 0; i < o.value.size(); ++i) o.sigma[i] = 0.05 * o.value[i];
    out.push_back(std::move(o));
  }
  for (const char* name : {"collisions_particle", "collisions_wall"}) {
    if (!d.has(name)) continue;
    // Counts per particle over N particles: Poisson, sigma = sqrt((count + 1)/N).
    Observed o{name, d[name], {}};
    for (double v : o.value) o.sigma.push_back(std::sqrt((v + 1.0) / d.particles));
    out.push_back(std::move(o));
  }
  return out;
}

// The model's prediction of each observable at the data's times.
std::map<std::string, std::vector<double>> predict(const Scenario& s, const MeasuredData& d, const std::string& model) {
  Series series;
  if (model == "theory") {
    series = kinetic_theory::run(s, d.time());
  } else {
    // Particle models: an ensemble of run.realizations on a linear grid, interpolated.
    Scenario sc = s;
    sc.run.duration = d.time().back();
    sc.run.spacing = SampleSpacing::linear;
    sc.run.samples = 200;
    sc.output.histogram_times.clear();
    sc.output.collision_log = false;
    sc.output.snapshots = 0;
    const int r = std::max(1, sc.run.realizations);
    for (int k = 0; k < r; ++k) {
      const Series one = model == "dem" ? dem::run(sc, k).series : edmd::run(sc, k);
      if (k == 0) series = one;
      else
        for (std::size_t i = 0; i < one.time.size(); ++i) {
          series.translational_energy_components[i] += one.translational_energy_components[i];
          series.rotational_energy_components[i] += one.rotational_energy_components[i];
          series.collisions_particle[i] += one.collisions_particle[i];
          series.collisions_wall[i] += one.collisions_wall[i];
        }
    }
    for (std::size_t i = 0; i < series.time.size(); ++i) {
      series.translational_energy_components[i] /= r;
      series.rotational_energy_components[i] /= r;
      series.collisions_particle[i] /= r;
      series.collisions_wall[i] /= r;
    }
  }
  auto at = [&](const std::vector<double>& y, double t) { return interpolate(series.time, y, t); };
  std::map<std::string, std::vector<double>> out;
  for (auto [name, axes, comps] :
       {std::tuple{std::string("translational_energy"), d.translational_axes(), &series.translational_energy_components},
        {std::string("rotational_energy"), d.rotational_axes(), &series.rotational_energy_components}}) {
    std::vector<double> y(series.time.size(), 0.0);
    for (std::size_t i = 0; i < y.size(); ++i)
      for (int a : axes) y[i] += (*comps)[i][a];
    for (double t : d.time()) out[name].push_back(at(y, t));
  }
  for (double t : d.time()) {
    out["collisions_particle"].push_back(at(series.collisions_particle, t));
    out["collisions_wall"].push_back(at(series.collisions_wall, t));
  }
  return out;
}

ResidualStructure structure_of(const std::string& name, const std::vector<double>& r,
                               const std::vector<double>& model, const std::vector<double>& data,
                               const std::vector<double>& time) {
  ResidualStructure s;
  s.observable = name;
  s.points = static_cast<int>(r.size());
  int plus = 0, minus = 0, runs = 0;
  int last = 0;
  for (double x : r) {
    const int sign = x > 0 ? 1 : (x < 0 ? -1 : 0);
    if (sign == 0) continue;
    (sign > 0 ? plus : minus)++;
    if (sign != last) ++runs;
    last = sign;
  }
  const double n = plus + minus;
  if (plus > 0 && minus > 0 && n > 1) {
    const double mu = 2.0 * plus * minus / n + 1.0;
    const double var = (mu - 1.0) * (mu - 2.0) / (n - 1.0);
    s.runs_z = var > 0 ? (runs - mu) / std::sqrt(var) : 0.0;
  } else {
    s.runs_z = -std::sqrt(n);  // all on one side: as systematic as it gets
  }
  double num = 0, den = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    den += r[i] * r[i];
    if (i + 1 < r.size()) num += r[i] * r[i + 1];
  }
  s.lag1_autocorrelation = den > 0 ? num / den : 0.0;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] > 0 && data[i] > 0 && model[i] > 0) {
      x.push_back(std::log(time[i]));
      y.push_back(std::log(model[i] / data[i]));
    }
  if (x.size() > 3) {
    const double m = x.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx), intercept = (sy - slope * sx) / m;
    double rss = 0;
    for (std::size_t i = 0; i < x.size(); ++i) rss += std::pow(y[i] - intercept - slope * x[i], 2);
    const double se = std::sqrt(rss / (m - 2) / (sxx - sx * sx / m));
    s.log_trend_slope = slope;
    s.log_trend_t = se > 0 ? slope / se : (slope != 0 ? kInf : 0.0);
  }
  s.systematic = std::abs(s.runs_z) > 2.0 || s.lag1_autocorrelation > 2.0 / std::sqrt(std::max(1.0, n)) ||
                 std::abs(s.log_trend_t) > 3.0;
  return s;
}

struct Problem {
  Scenario base;
  const MeasuredData* data;
  FitOptions options;
  std::vector<FittedParameter> params;
  std::vector<Observed> obs;
  std::size_t residual_count = 0;
};

std::vector<FittedParameter> with_values(const Problem& p, const gsl_vector* x) {
  std::vector<FittedParameter> out = p.params;
  for (std::size_t k = 0; k < out.size(); ++k) out[k].value = to_external(out[k], gsl_vector_get(x, k));
  return out;
}

int residual_function(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto& p = *static_cast<const Problem*>(params);
  Scenario s = p.base;
  apply(s, with_values(p, x), p.options);
  std::map<std::string, std::vector<double>> pred;
  try {
    pred = predict(s, *p.data, p.options.model);
  } catch (const std::exception&) {
    return GSL_EDOM;
  }
  std::size_t k = 0;
  for (const auto& o : p.obs)
    for (std::size_t i = 0; i < o.value.size(); ++i) gsl_vector_set(f, k++, (pred[o.name][i] - o.value[i]) / o.sigma[i]);
  return GSL_SUCCESS;
}

FitResult evaluate(const Problem& p, const std::vector<FittedParameter>& fitted) {
  FitResult r;
  r.model = p.options.model;
  r.fitted = fitted;
  r.scenario = p.base;
  apply(r.scenario, fitted, p.options);
  r.prediction = predict(r.scenario, *p.data, p.options.model);
  double sum_rel = 0;
  int n_rel = 0;
  for (const auto& o : p.obs) {
    auto& res = r.residual[o.name];
    for (std::size_t i = 0; i < o.value.size(); ++i) {
      res.push_back((r.prediction[o.name][i] - o.value[i]) / o.sigma[i]);
      r.chi2 += res.back() * res.back();
      if (o.value[i] > 0) {
        sum_rel += std::pow(r.prediction[o.name][i] / o.value[i] - 1.0, 2);
        ++n_rel;
      }
    }
    r.structure.push_back(structure_of(o.name, res, r.prediction[o.name], o.value, p.data->time()));
  }
  r.points = static_cast<int>(p.residual_count);
  const int k = static_cast<int>(fitted.size());
  r.chi2_per_dof = r.chi2 / std::max(1, r.points - k);
  r.rms_relative_error = n_rel ? std::sqrt(sum_rel / n_rel) : 0.0;
  r.bic = r.chi2 + k * std::log(static_cast<double>(r.points));
  return r;
}

// The baseline's free parameters for the scenario's contact law, minus the fixed ones.
std::vector<FittedParameter> baseline_parameters(const Scenario& s, const FitOptions& o) {
  std::vector<FittedParameter> p;
  auto add = [&](const std::string& key, double value, double lo, double hi) {
    if (!o.fixed.count(key)) p.push_back({key, value, 0.0, lo, hi});
  };
  add("contact.normal_restitution", std::clamp(s.contact.normal_restitution, 0.05, 0.99), 0.0, 1.0);
  if (s.contact.tangential == TangentialModel::coulomb)
    add("contact.friction_coefficient", std::max(s.contact.friction_coefficient, 0.05), 0.0, 5.0);
  else
    add("contact.tangential_restitution", std::clamp(s.contact.tangential_restitution, -0.95, 0.95), -1.0, 1.0);
  add("initial.translational_energy", s.initial.translational_energy, 0.0, kInf);
  add("initial.rotational_energy", std::max(s.initial.rotational_energy, 1e-3 * s.initial.translational_energy), 0.0, kInf);
  return p;
}

// Which parameters of an effect the fit frees: its strengths; the others (an air density beside
// a drag coefficient, a correlation time) would only make the problem degenerate.
bool is_free(const std::string& effect, const std::string& parameter) {
  static const std::map<std::string, std::vector<std::string>> strengths = {
      {"air_drag_linear", {"viscosity"}},
      {"air_drag_quadratic", {"drag_coefficient", "moment_coefficient"}},
      {"rolling_resistance", {"coefficient"}},
      {"torsional_friction", {"coefficient"}},
      {"velocity_dependent_restitution", {"dissipation_time"}},
      {"wall_dissipation", {"normal_restitution", "friction_coefficient"}},
      {"residual_acceleration", {"acceleration"}},
      {"clustering", {"density_variance"}}};
  const auto it = strengths.find(effect);
  return it != strengths.end() && std::find(it->second.begin(), it->second.end(), parameter) != it->second.end();
}

}  // namespace

Scenario fit_scenario(const MeasuredData& d, const std::optional<Scenario>& config) {
  Scenario s;
  if (config) {
    s = *config;
  } else {
    // The paper's rubber and contact law as a starting point (data/scenarios/drop57.toml).
    s.name = std::filesystem::path(d.path).stem().string();
    s.source = d.path;
    s.box.size = d.box;
    s.particles = {d.particles, d.diameter, d.mass, d.moment_of_inertia};
    s.contact.normal_restitution = 0.8;
    s.contact.tangential = TangentialModel::coulomb;
    s.contact.tangential_restitution = 0.4;
    s.contact.friction_coefficient = 0.5;
    s.run.realizations = 4;
  }
  s.data.file.clear();
  // The data's first energies, brought to 3D by the observed degrees of freedom.
  const double t_dof = d.observed_translational_dof, r_dof = d.observed_rotational_dof;
  if (d.has("translational_energy")) s.initial.translational_energy = d["translational_energy"].front() * 3.0 / t_dof;
  if (d.has("rotational_energy")) s.initial.rotational_energy = d["rotational_energy"].front() * 3.0 / r_dof;
  s.run.duration = d.time().back();
  return s;
}

FitResult fit(const Scenario& scenario, const MeasuredData& data, const std::vector<std::string>& effects,
              const FitOptions& options) {
  Problem p;
  p.base = scenario;
  p.data = &data;
  p.options = options;
  p.obs = observables(data);
  for (const auto& o : p.obs) p.residual_count += o.value.size();
  p.params = baseline_parameters(scenario, options);
  for (const auto& name : effects) {
    const EffectInfo* info = find_effect(name);
    if (!info) throw InputError(fmt::format("unknown effect '{}'", name));
    if (!p.base.effect(name)) {
      EffectSpec spec{name, {}};
      for (const auto& par : info->parameters) spec.parameters[par.name] = par.default_value;
      if (name == "wall_dissipation") {
        // Start from walls of the spheres' material, the baseline's, so the candidate nests it.
        spec.parameters["normal_restitution"] = std::clamp(p.base.contact.normal_restitution, 0.01, 0.99);
        spec.parameters["tangential_restitution"] = p.base.contact.tangential_restitution;
        spec.parameters["friction_coefficient"] = std::max(p.base.contact.friction_coefficient, 1e-3);
      }
      p.base.effects.push_back(spec);
    }
    for (const auto& par : info->parameters) {
      const std::string key = "effects." + name + "." + par.name;
      if (options.fixed.count(key) || !is_free(name, par.name)) continue;
      p.params.push_back({key, (*p.base.effect(name))[par.name], 0.0, par.minimum, par.maximum});
    }
  }
  const std::size_t n = p.residual_count, k = p.params.size();
  if (n <= k) throw InputError(fmt::format("{}: {} data points cannot fix {} parameters", data.path, n, k));
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residual_function;
  fdf.df = nullptr;  // forward differences
  fdf.n = n;
  fdf.p = k;
  fdf.params = &p;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.h_df = 1e-5;
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, k);
  gsl_vector* x0 = gsl_vector_alloc(k);
  for (std::size_t i = 0; i < k; ++i) gsl_vector_set(x0, i, to_internal(p.params[i], p.params[i].value));
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_multifit_nlinear_init(x0, &fdf, w);
  int info = 0;
  gsl_multifit_nlinear_driver(60, 1e-6, 1e-6, 1e-8, nullptr, nullptr, &info, w);
  gsl_matrix* cov = gsl_matrix_alloc(k, k);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 1e-10, cov);
  gsl_set_error_handler(old);
  std::vector<FittedParameter> fitted = with_values(p, gsl_multifit_nlinear_position(w));
  for (std::size_t i = 0; i < k; ++i) {
    // sigma of the external value by the chain rule through the bounding map.
    fitted[i].sigma = std::sqrt(std::max(0.0, gsl_matrix_get(cov, i, i))) *
                      derivative(fitted[i], gsl_vector_get(gsl_multifit_nlinear_position(w), i));
  }
  gsl_matrix_free(cov);
  gsl_vector_free(x0);
  gsl_multifit_nlinear_free(w);
  return evaluate(p, fitted);
}

Diagnosis diagnose(const Scenario& scenario, const MeasuredData& data, const FitOptions& options) {
  Diagnosis d;
  std::vector<std::string> candidates = options.candidates;
  if (candidates.empty())
    for (const auto& e : effect_library())
      if (e.name != "torsional_friction" && e.name != "clustering") candidates.push_back(e.name);
  std::vector<std::string> chosen;
  d.baseline = fit(scenario, data, chosen, options);
  // A second start for the contact law, on the other side of the usual values: the cooling
  // curves of e and mu trade off, and one start can end in a side minimum.
  Scenario other = scenario;
  other.contact.normal_restitution = scenario.contact.normal_restitution > 0.85 ? 0.7 : 0.95;
  other.contact.friction_coefficient = scenario.contact.friction_coefficient > 0.3 ? 0.15 : 0.8;
  other.contact.tangential_restitution = scenario.contact.tangential_restitution > 0.0 ? -0.3 : 0.5;
  if (!options.fixed.count("contact.normal_restitution") || !options.fixed.count("contact.friction_coefficient")) {
    FitResult second = fit(other, data, chosen, options);
    if (second.chi2 < d.baseline.chi2) d.baseline = std::move(second);
  }
  FitResult current = d.baseline;
  for (int round = 0; round < options.max_effects; ++round) {
    std::optional<FitResult> best;
    std::string best_name;
    for (const auto& name : candidates) {
      if (std::find(chosen.begin(), chosen.end(), name) != chosen.end()) continue;
      std::vector<std::string> with = chosen;
      with.push_back(name);
      // From the current best fit: the candidate starts where the baseline ended.
      FitResult r = fit(current.scenario, data, with, options);
      if (round == 0) {
        d.candidates.push_back(r);
        d.candidate_effects.push_back(name);
      }
      if (!best || r.bic < best->bic) {
        best = r;
        best_name = name;
      }
    }
    // Selected only if significant: BIC lower by more than the threshold.
    if (!best || current.bic - best->bic <= options.significance_bic) break;
    chosen.push_back(best_name);
    d.selected_effects.push_back(best_name);
    current = *best;
    // Stop when the residual has no structure left.
    if (std::none_of(current.structure.begin(), current.structure.end(), [](const auto& s) { return s.systematic; })) break;
  }
  d.final_fit = current;
  return d;
}

namespace {

nlohmann::json fitted_json(const FitResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : r.fitted) j[p.key] = {{"value", p.value}, {"sigma", p.sigma}};
  return j;
}

nlohmann::json structure_json(const FitResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& s : r.structure)
    j[s.observable] = {{"points", s.points},
                       {"runs_z", s.runs_z},
                       {"lag1_autocorrelation", s.lag1_autocorrelation},
                       {"log_trend_slope", s.log_trend_slope},
                       {"log_trend_t", s.log_trend_t},
                       {"systematic", s.systematic}};
  return j;
}


}  // namespace

void write_diagnosis(const Diagnosis& d, const MeasuredData& data, const std::string& directory,
                     const std::string& python) {
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  nlohmann::json j;
  j["baseline"] = {{"model", d.baseline.model},
                   {"fitted", fitted_json(d.baseline)},
                   {"chi2_per_dof", d.baseline.chi2_per_dof},
                   {"rms_relative_error", d.baseline.rms_relative_error}};
  j["candidates"] = nlohmann::json::array();
  for (std::size_t i = 0; i < d.candidates.size(); ++i)
    j["candidates"].push_back({{"effect", d.candidate_effects[i]},
                               {"fitted", fitted_json(d.candidates[i])},
                               {"chi2_per_dof", d.candidates[i].chi2_per_dof},
                               {"rms_relative_error", d.candidates[i].rms_relative_error},
                               {"bic", d.candidates[i].bic}});
  j["selected_effects"] = d.selected_effects;
  j["error_before"] = {{"rms_relative_error", d.baseline.rms_relative_error}};
  j["error_after"] = {{"rms_relative_error", d.final_fit.rms_relative_error}};
  j["residual_structure_before"] = structure_json(d.baseline);
  j["residual_structure_after"] = structure_json(d.final_fit);
  write_text_file((fs::path(directory) / "diagnosis.json").string(), j.dump(2) + "\n");

  // Curves for the plots: data, baseline and final model, residuals.
  nlohmann::json curves;
  curves["time"] = data.time();
  for (const auto& [name, values] : data.columns) curves["data"][name] = values;
  curves["baseline"] = d.baseline.prediction;
  curves["final"] = d.final_fit.prediction;
  curves["residual_before"] = d.baseline.residual;
  curves["residual_after"] = d.final_fit.residual;
  curves["selected_effects"] = d.selected_effects;
  write_text_file((fs::path(directory) / "curves.json").string(), curves.dump() + "\n");
  const std::string script = (fs::path(ROUGHGAS_SOURCE_DIR) / "compare" / "fit_plots.py").string();
  const std::string command = fmt::format("'{}' '{}' '{}'", python, script, directory);
  if (std::system(command.c_str()) != 0) throw InputError(fmt::format("plotting failed: {}", command));

  std::ostringstream md;
  md << "# roughgas fit: " << data.path << "\n\nSource: " << data.source << "\n\n";
  md << "Model: " << d.baseline.model << ". Free parameters fitted by weighted least squares (GSL multifit_nlinear).\n\n";
  md << "| fit | parameters | chi2/dof | rms relative error | BIC |\n|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const FitResult& r) {
    std::string ps;
    for (const auto& p : r.fitted) ps += fmt::format("{} = {:.4g} +- {:.2g}; ", p.key, p.value, p.sigma);
    md << fmt::format("| {} | {} | {:.2f} | {:.3f} | {:.1f} |\n", name, ps, r.chi2_per_dof, r.rms_relative_error, r.bic);
  };
  row("baseline", d.baseline);
  for (std::size_t i = 0; i < d.candidates.size(); ++i) row("+ " + d.candidate_effects[i], d.candidates[i]);
  md << "\nSelected effects: " << (d.selected_effects.empty() ? std::string("none") : fmt::format("{}", fmt::join(d.selected_effects, ", ")))
     << fmt::format(". Error before: {:.3f}, after: {:.3f}.\n\n", d.baseline.rms_relative_error, d.final_fit.rms_relative_error);
  md << "| observable | runs z (before -> after) | lag-1 autocorrelation | trend d ln(model/data)/d ln t (t stat) | systematic |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < d.baseline.structure.size(); ++i) {
    const auto& b = d.baseline.structure[i];
    const auto& a = d.final_fit.structure[i];
    md << fmt::format("| {} | {:.2f} -> {:.2f} | {:.2f} -> {:.2f} | {:.3f} ({:.1f}) -> {:.3f} ({:.1f}) | {} -> {} |\n",
                      b.observable, b.runs_z, a.runs_z, b.lag1_autocorrelation, a.lag1_autocorrelation, b.log_trend_slope,
                      b.log_trend_t, a.log_trend_slope, a.log_trend_t, b.systematic ? "yes" : "no", a.systematic ? "yes" : "no");
  }
  md << "\n![fit](fit.png)\n";
  write_text_file((fs::path(directory) / "report.md").string(), md.str());
}

std::string effect_library_text() {
  std::ostringstream out;
  for (const auto& e : effect_library()) {
    out << e.name << ": " << e.summary << "\n  source: " << e.citation << "\n  theory: " << e.theory_face << "\n";
    for (const auto& p : e.parameters)
      out << fmt::format("    {} [{}] default {} in [{}, {}]: {}\n", p.name, p.unit, p.default_value, p.minimum,
                         p.maximum, p.meaning);
  }
  return out.str();
}

}  // namespace roughgas::compare
