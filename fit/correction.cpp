#include "fit/correction.hpp"

#include <algorithm>
#include <cmath>

#include "compare/comparison.hpp"
#include "core/effects.hpp"
#include "dem/impact.hpp"
#include "kinetic_theory/box_model.hpp"

namespace roughgas::fit {

using compare::ModelResult;
using compare::named_observables;
using compare::run_model;

Curves theory_curves(const Scenario& s, const MeasuredData& d) {
  const Series series = kinetic_theory::run(dem::with_dem_contact_face(s), d.time());
  return curves_at(named_observables(series, &d), series.time, d);
}

Ensemble ensemble_curves(const Scenario& s, const MeasuredData& d, Model model) {
  Scenario sc = s;
  sc.run.duration = d.time().back();
  sc.run.spacing = SampleSpacing::linear;
  sc.run.samples = std::max<int>(200, 4 * static_cast<int>(d.time().size()));
  sc.output.histogram_times.clear();
  sc.output.collision_log = false;
  sc.output.snapshots = 0;
  const ModelResult r = run_model(sc, model, std::max(1, sc.run.realizations), &d, false);
  Ensemble e;
  e.steps = r.steps;
  e.mean = curves_at(r.mean, r.time, d);
  std::vector<Curves> runs;
  for (const auto& run : r.runs) runs.push_back(curves_at(run, r.time, d));
  std::vector<double> mean;
  std::vector<std::pair<std::string, std::size_t>> point;
  for (const auto& o : observables(d))
    for (std::size_t i = 0; i < o.value.size(); ++i) {
      mean.push_back(e.mean.at(o.name)[i]);
      point.emplace_back(o.name, i);
    }
  const Eigen::Index n = static_cast<Eigen::Index>(point.size()), m = static_cast<Eigen::Index>(runs.size());
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(m, n);  // deviations from the mean
  e.noise_spread.assign(point.size(), 0.0);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index k = 0; k < m; ++k) x(k, j) = runs[k].at(point[j].first)[point[j].second] - mean[j];
    e.noise_spread[j] = m > 1 ? std::sqrt(x.col(j).squaredNorm() / static_cast<double>(m - 1)) : 0.0;
  }
  e.noise_correlation = shrunk_correlation(x);
  return e;
}

// The scenario without the effects `model` has no face for, or cannot run beside the others (the
// EDMD's conflicts: the last switched on goes): a correction computed from it leaves those
// effects to the theory alone.
Scenario with_faces_of(const Scenario& s, Model model) {
  Scenario out = s;
  std::erase_if(out.effects, [&](const EffectSpec& e) { return !has_face(*find_effect(e.name), model); });
  while (model == Model::edmd && !edmd_conflict(edmd_settings(out)).empty()) out.effects.pop_back();
  return out;
}

// Output space mapping (Bandler et al., IEEE Trans. MTT 52, 337 (2004)): the particle model
// at parameters p is the theory at p times a correction c(t) = particle/theory measured at a
// nearby p0. The theory carries the parameter dependence smoothly, the ensemble its bias
// (Maxwellian closure, walls, finite N); ln c is smoothed by a least-squares polynomial in
// ln(1 + t/t1), t1 the data's first time step, so the ensemble's noise does not enter the fit: a
// cubic, or of higher degree where the cubic's bias exceeds the ensemble's noise (smoothing_polynomial).
EnsembleCorrection correction(const Scenario& s, const MeasuredData& d, Model model) {
  const Scenario faced = with_faces_of(s, model);
  const Ensemble ensemble = ensemble_curves(faced, d, model);
  const Curves& particle = ensemble.mean;
  const Curves theory = theory_curves(faced, d);
  const std::vector<double>& time = d.time();
  const double t1 = time.size() > 1 ? std::max(time[1] - time[0], 1e-12) : 1.0;
  EnsembleCorrection out;
  out.noise_correlation = ensemble.noise_correlation;
  out.noise_spread = ensemble.noise_spread;
  out.realizations = std::max(1, s.run.realizations);
  out.steps = ensemble.steps;
  std::map<std::string, std::size_t> first_point;  // where each observable's points begin in noise_spread
  std::size_t offset = 0;
  for (const auto& o : observables(d)) {
    first_point[o.name] = offset;
    offset += o.value.size();
  }
  for (const auto& [name, th] : theory) {
    const std::vector<double>& pa = particle.at(name);
    const auto first = first_point.find(name);
    const bool has_noise = first != first_point.end() && !ensemble.noise_spread.empty();
    std::vector<double> x, y, noise;
    for (std::size_t i = 0; i < th.size(); ++i)
      if (th[i] > 0 && pa[i] > 0) {
        x.push_back(std::log1p(time[i] / t1));
        y.push_back(std::log(pa[i] / th[i]));
        // The standard error of ln(ensemble mean): one realization's spread over sqrt(R).
        noise.push_back(has_noise ? ensemble.noise_spread[first->second + i] /
                                        (std::sqrt(static_cast<double>(out.realizations)) * pa[i])
                                  : 0.0);
      }
    const auto [degree, coef] = smoothing_polynomial(x, y, noise);
    for (double t : time) {
      double ln_c = 0;
      for (int k = 0; k <= degree; ++k) ln_c += coef[k] * std::pow(std::log1p(t / t1), k);
      out.factor[name].push_back(std::exp(ln_c));
    }
  }
  return out;
}

double secant_position(const EnsembleCorrection::Secant& secant, const Scenario& s) {
  double along = 0, length = 0;
  for (std::size_t k = 0; k < secant.from.size(); ++k) {
    const FittedParameter& q = secant.from[k];
    const double x0 = to_internal(q, q.value), d = to_internal(q, secant.to[k].value) - x0;
    along += (to_internal(q, fit_parameter(s, q.key)) - x0) * d;
    length += d * d;
  }
  return length > 0 ? std::clamp(along / length, -1.0, 2.0) : 0.0;
}

// The model's prediction: the theory, times the particle model's correction when one is given.
Curves predict(const Scenario& s, const MeasuredData& d, const EnsembleCorrection* correction) {
  Curves out = theory_curves(s, d);
  if (!correction) return out;
  const double u = correction->secant ? secant_position(*correction->secant, s) : 0.0;
  for (auto& [name, y] : out) {
    const std::vector<double>& factor = correction->factor.at(name);
    const std::vector<double>* slope = correction->secant ? &correction->secant->log_ratio.at(name) : nullptr;
    for (std::size_t i = 0; i < y.size(); ++i) {
      y[i] *= factor[i];
      if (slope) y[i] *= std::exp(u * (*slope)[i]);
    }
  }
  return out;
}

// ln(a/b), point by point, of two corrections' factors.
std::map<std::string, std::vector<double>> log_ratio(const EnsembleCorrection& a, const EnsembleCorrection& b) {
  std::map<std::string, std::vector<double>> out;
  for (const auto& [name, f] : a.factor) {
    const std::vector<double>& g = b.factor.at(name);
    for (std::size_t i = 0; i < f.size(); ++i) out[name].push_back(std::log(f[i] / g[i]));
  }
  return out;
}

}  // namespace roughgas::fit
