#include "compare/diagnosis.hpp"

#include "compare/comparison.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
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
#include <numbers>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "core/error.hpp"
#include "dem/engine.hpp"
#include "dem/impact.hpp"
#include "edmd/engine.hpp"
#include "kinetic_theory/box_model.hpp"
#include "kinetic_theory/homogeneous_cooling.hpp"

namespace roughgas::compare {

Eigen::MatrixXd shrunk_correlation(const Eigen::MatrixXd& deviations) {
  const Eigen::Index m = deviations.rows(), n = deviations.cols();
  Eigen::MatrixXd out = Eigen::MatrixXd::Identity(n, n);
  if (m < 3) return out;
  const double mm = static_cast<double>(m);
  Eigen::MatrixXd x = deviations;  // standardized
  std::vector<bool> varies(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const double sd = std::sqrt(x.col(j).squaredNorm() / (mm - 1));
    varies[j] = sd > 0;  // t = 0: every realization starts alike
    if (varies[j])
      x.col(j) /= sd;
    else
      x.col(j).setZero();
  }
  const Eigen::MatrixXd corr = x.transpose() * x / (mm - 1);
  // lambda = sum Var(r_ij) / sum r_ij^2 over i != j, Var(r_ij) = m/(m-1)^3 sum_k (w_kij - mean w_ij)^2,
  // w_kij = x_ki x_kj (Schaefer & Strimmer 2005, appendix A, target D).
  double variance = 0, square = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j || !varies[i] || !varies[j]) continue;
      const Eigen::ArrayXd w = x.col(i).array() * x.col(j).array();
      variance += mm / std::pow(mm - 1, 3) * (w - w.mean()).square().sum();
      square += corr(i, j) * corr(i, j);
    }
  const double shrinkage = square > 0 ? std::clamp(variance / square, 0.0, 1.0) : 1.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j && varies[i] && varies[j]) out(i, j) = (1 - shrinkage) * corr(i, j);
  return out;
}

namespace {

// The Cholesky factor of the residuals' noise covariance S (generalized_chi2); none where there
// is no noise model (the theory alone) or S is not positive definite.
std::optional<Eigen::LLT<Eigen::MatrixXd>> noise_factor(const std::vector<double>& sigma, const EnsembleCorrection* c) {
  if (!c || c->noise_correlation.rows() != static_cast<Eigen::Index>(sigma.size())) return std::nullopt;
  Eigen::MatrixXd cov = c->noise_correlation;
  std::vector<double> ratio;  // s_i / (sqrt(R) sigma_i)
  for (std::size_t i = 0; i < sigma.size(); ++i)
    ratio.push_back(c->noise_spread[i] / (std::sqrt(static_cast<double>(std::max(1, c->realizations))) * sigma[i]));
  for (Eigen::Index i = 0; i < cov.rows(); ++i)
    for (Eigen::Index j = 0; j < cov.cols(); ++j) cov(i, j) *= 1.0 + ratio[i] * ratio[j];
  Eigen::LLT<Eigen::MatrixXd> llt(cov);
  if (llt.info() != Eigen::Success) return std::nullopt;
  return llt;
}

}  // namespace

double generalized_chi2(const std::vector<double>& z, const std::vector<double>& sigma, const EnsembleCorrection* c) {
  const Eigen::Map<const Eigen::VectorXd> zv(z.data(), static_cast<Eigen::Index>(z.size()));
  const auto llt = noise_factor(sigma, c);
  return llt ? zv.dot(llt->solve(zv)) : zv.squaredNorm();
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kWhiteJitterTime = 0.01;  // s: the g-jitter candidate's correlation time (with_candidate)

// "effects.NAME.PARAM" -> {NAME, PARAM}; empty names for any other key.
std::pair<std::string, std::string> effect_key(const std::string& key) {
  if (key.rfind("effects.", 0) != 0) return {};
  const auto dot = key.find('.', 8);
  return {key.substr(8, dot - 8), dot == std::string::npos ? std::string() : key.substr(dot + 1)};
}

// The scenario's value under a dotted key (S: Scenario or const Scenario).
template <class S>
auto& key_value(S& s, const std::string& key) {
  if (key == "contact.normal_restitution") return s.contact.normal_restitution;
  if (key == "contact.tangential_restitution") return s.contact.tangential_restitution;
  if (key == "contact.friction_coefficient") return s.contact.friction_coefficient;
  if (key == "wall.normal_restitution") return s.wall.normal_restitution;
  if (key == "wall.tangential_restitution") return s.wall.tangential_restitution;
  if (key == "wall.friction_coefficient") return s.wall.friction_coefficient;
  if (key == "initial.translational_energy") return s.initial.translational_energy;
  if (key == "initial.rotational_energy") return s.initial.rotational_energy;
  if (key.rfind("effects.", 0) == 0) {
    const auto [name, param] = effect_key(key);
    for (auto& e : s.effects)
      if (e.name == name)
        if (auto it = e.parameters.find(param); it != e.parameters.end()) return it->second;
    throw InputError(fmt::format("--fix {}: no such parameter of an active effect", key));
  }
  throw InputError(
      fmt::format("--fix {}: not a fit parameter; allowed contact.normal_restitution, "
                  "contact.tangential_restitution, contact.friction_coefficient, wall.*, "
                  "initial.translational_energy, initial.rotational_energy, effects.NAME.PARAM",
                  key));
}

void set_key(Scenario& s, const std::string& key, double v) { key_value(s, key) = v; }

bool walls_follow_contact(const Scenario& s) { return s.effect("wall_dissipation") == nullptr; }

// The walls of the paper's DEM are of the spheres' material; wall_dissipation gives them their
// own (every model reads them through wall_contact_law).
void apply(Scenario& s, const std::vector<FittedParameter>& p, const FitOptions& o) {
  for (const auto& [k, v] : o.fixed)
    if (k.rfind("effects.", 0) != 0 || s.effect(effect_key(k).first)) set_key(s, k, v);
  for (const auto& x : p) set_key(s, x.key, x.value);
  if (walls_follow_contact(s)) {
    const ContactLaw keep = s.wall;
    s.wall = s.contact;
    for (const char* k : {"normal_restitution", "tangential_restitution", "friction_coefficient"})
      if (o.fixed.count(std::string("wall.") + k))
        set_key(s, std::string("wall.") + k, o.fixed.at(std::string("wall.") + k));
    s.wall.youngs_modulus = keep.youngs_modulus;
    s.wall.poisson_ratio = keep.poisson_ratio;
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
    Observed o{name, d[name], {}};
    const std::string s = std::string(name) + "_sigma";
    if (d.has(s)) {
      o.sigma = d[s];
    } else {  // counts per particle over N particles: Poisson, sigma = sqrt((count + 1)/N)
      for (double v : o.value) o.sigma.push_back(std::sqrt((v + 1.0) / d.particles));
    }
    out.push_back(std::move(o));
  }
  return out;
}

// The sigmas of the weighted chi2 against a particle model's prediction: a collision count's
// variance gains the ensemble's own, s^2/R (one realization's spread s over R realizations). The
// correction's smoothing removes an energy's point-to-point noise, not a cumulative count's
// drift, one random rate per realization that every later point carries; at ensembles the size
// of the data's (EDMD recovery test, 16 and 16), count sigmas from the data alone fitted mu =
// 0.37 +- 0.02 against the true 0.5, a fresh ensemble there at chi2/dof 2.0. Only where the file
// gives the count's sigma (an ensemble's standard error, as synthesize writes): the Poisson sigma
// of a file without one is a single run's scatter over N spheres, sqrt(R) times the ensemble's
// noise already, and the fits of such files are those the README reports (with the term, the
// seed case's drop57 (a) EDMD fit chose Newton drag alone at 60 kg/m3 where it chose rolling
// resistance: about 1/R more count variance, R = 16, moves a choice that close). The generalized
// chi2 has this noise in its covariance (noise_factor) and takes the data's sigmas.
std::vector<Observed> weighted_observables(const MeasuredData& d, const EnsembleCorrection* c) {
  std::vector<Observed> out = observables(d);
  if (!c || c->noise_spread.empty()) return out;
  const double realizations = std::max(1, c->realizations);
  std::size_t k = 0;
  for (auto& o : out) {
    const bool own_sigma = o.name.rfind("collisions_", 0) == 0 && d.has(o.name + "_sigma");
    for (double& sigma : o.sigma) {
      const double s = c->noise_spread.at(k++);
      if (own_sigma) sigma = std::sqrt(sigma * sigma + s * s / realizations);
    }
  }
  return out;
}

using Curves = std::map<std::string, std::vector<double>>;  // observable -> values at the data's times

// Energies in the components the data observe, collisions as they are, at the data's times,
// from named observables (compare/comparison.hpp) sampled at `time`.
Curves curves_at(const std::map<std::string, std::vector<double>>& o, const std::vector<double>& time,
                 const MeasuredData& d) {
  Curves out;
  for (auto [name, source] : {std::pair{"translational_energy", "translational_energy_observed"},
                              {"rotational_energy", "rotational_energy_observed"},
                              {"collisions_particle", "collisions_particle"},
                              {"collisions_wall", "collisions_wall"}})
    for (double t : d.time()) out[name].push_back(interpolate(time, o.at(source), t));
  return out;
}

Curves theory_curves(const Scenario& s, const MeasuredData& d) {
  const Series series = kinetic_theory::run(dem::with_dem_contact_face(s), d.time());
  return curves_at(named_observables(series, &d), series.time, d);
}

// The ensemble mean of a particle model (run.realizations runs, all cores), sampled densely
// on a linear grid and interpolated to the data's times; and its finite-N noise, smooth in time
// (a cooling gas remembers its fluctuations): the correlation between every pair of data points
// (shrunk_correlation, observables() order) and each point's single-realization spread.
struct Ensemble {
  Curves mean;
  Eigen::MatrixXd noise_correlation;
  std::vector<double> noise_spread;
};

Ensemble ensemble_curves(const Scenario& s, const MeasuredData& d, const std::string& model) {
  Scenario sc = s;
  sc.run.duration = d.time().back();
  sc.run.spacing = SampleSpacing::linear;
  sc.run.samples = std::max<int>(200, 4 * static_cast<int>(d.time().size()));
  sc.output.histogram_times.clear();
  sc.output.collision_log = false;
  sc.output.snapshots = 0;
  const ModelResult r = run_model(sc, model, std::max(1, sc.run.realizations), &d, false);
  Ensemble e;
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

// The scenario without the effects `model` has no face for: a correction computed from it
// leaves those effects to the theory alone.
Scenario with_faces_of(const Scenario& s, const std::string& model) {
  Scenario out = s;
  std::erase_if(out.effects, [&](const EffectSpec& e) { return !has_face(*find_effect(e.name), model); });
  return out;
}

// Output space mapping (Bandler et al., IEEE Trans. MTT 52, 337 (2004)): the particle model
// at parameters p is the theory at p times a correction c(t) = particle/theory measured at a
// nearby p0. The theory carries the parameter dependence smoothly, the ensemble its bias
// (Maxwellian closure, walls, finite N); ln c is smoothed by a least-squares polynomial in
// ln(1 + t/t1), t1 the data's first time step, so the ensemble's noise does not enter the fit: a
// cubic, or of higher degree where the cubic's bias exceeds the ensemble's noise (smoothing_polynomial).
EnsembleCorrection correction(const Scenario& s, const MeasuredData& d, const std::string& model) {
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

}  // namespace

std::pair<int, Eigen::VectorXd> smoothing_polynomial(const std::vector<double>& x, const std::vector<double>& y,
                                                     const std::vector<double>& noise) {
  constexpr int kLowest = 3, kHighest = 8;
  constexpr double kBias = 4.0;
  const Eigen::Map<const Eigen::VectorXd> yv(y.data(), static_cast<Eigen::Index>(y.size()));
  const int n = static_cast<int>(x.size());
  int counted = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (noise[i] > 0) ++counted;
  int degree = std::min(kLowest, n - 1);
  Eigen::VectorXd coef = Eigen::VectorXd::Zero(std::max(degree + 1, 1));
  for (; degree >= 0; ++degree) {
    Eigen::MatrixXd a(n, degree + 1);
    for (int i = 0; i < n; ++i)
      for (int k = 0; k <= degree; ++k) a(i, k) = std::pow(x[static_cast<std::size_t>(i)], k);
    coef = a.colPivHouseholderQr().solve(yv);
    if (degree >= kHighest || degree + 2 >= counted) break;
    const Eigen::VectorXd r = yv - a * coef;
    double chi2 = 0;
    for (int i = 0; i < n; ++i)
      if (noise[static_cast<std::size_t>(i)] > 0) chi2 += std::pow(r[i] / noise[static_cast<std::size_t>(i)], 2);
    if (chi2 / (counted - degree - 1) < kBias) break;
  }
  return {std::max(degree, 0), coef};
}

DifferenceGaussNewton difference_gauss_newton(
    const Eigen::VectorXd& x0, const Eigen::VectorXd& r0,
    const std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&, const std::string&)>& residual,
    double step, int budget) {
  const Eigen::Index k = x0.size();
  DifferenceGaussNewton best{x0, r0.squaredNorm(), 0};
  Eigen::VectorXd x = x0, z = r0;
  const auto evaluate_at = [&](const Eigen::VectorXd& at, const std::string& what) {
    std::optional<Eigen::VectorXd> r = residual(at, what);
    ++best.evaluations;
    if (r && r->squaredNorm() < best.objective) {
      best.x = at;
      best.objective = r->squaredNorm();
    }
    return r;
  };
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(z.size(), k);
  for (Eigen::Index j = 0; j < k; ++j) {
    std::optional<Eigen::VectorXd> side[2];
    for (int s = 0; s < 2; ++s) {
      Eigen::VectorXd at = x0;
      at[j] += s == 0 ? step : -step;
      side[s] = evaluate_at(at, fmt::format("difference {} in parameter {}", s == 0 ? "up" : "down", j));
    }
    if (side[0] && side[1])
      jacobian.col(j) = (*side[0] - *side[1]) / (2 * step);
    else if (side[0] || side[1])
      jacobian.col(j) = side[0] ? Eigen::VectorXd((*side[0] - z) / step) : Eigen::VectorXd((z - *side[1]) / step);
  }
  double radius = 2 * step;
  while (best.evaluations < budget && radius >= step / 4) {
    // Rank-revealing: a parameter the residual does not see gets no step.
    Eigen::VectorXd d = jacobian.colPivHouseholderQr().solve(-z);
    const double longest = d.cwiseAbs().maxCoeff();
    if (!(longest > 0) || !std::isfinite(longest)) break;
    if (longest > radius) d *= radius / longest;
    std::optional<Eigen::VectorXd> r =
        evaluate_at(x + d, fmt::format("step of {:.3g} (linearized |r|^2 {:.4g})", std::min(longest, radius),
                                       (z + jacobian * d).squaredNorm()));
    if (!r) {
      radius /= 2;
      continue;
    }
    jacobian += (*r - z - jacobian * d) * d.transpose() / d.squaredNorm();
    if (r->squaredNorm() < z.squaredNorm()) {
      x += d;
      z = *r;
      radius = std::min(2 * radius, 1.0);
    } else {
      radius /= 2;
    }
  }
  return best;
}

double secant_position(const EnsembleCorrection::Secant& secant, const Scenario& s) {
  double along = 0, length = 0;
  for (std::size_t k = 0; k < secant.from.size(); ++k) {
    const FittedParameter& q = secant.from[k];
    const double x0 = to_internal(q, q.value), d = to_internal(q, secant.to[k].value) - x0;
    along += (to_internal(q, key_value(s, q.key)) - x0) * d;
    length += d * d;
  }
  return length > 0 ? std::clamp(along / length, -1.0, 2.0) : 0.0;
}

namespace {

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

// Which parameters of an effect the fit frees: its strengths; the others would only make the
// problem degenerate (a drag coefficient beside the gas density, a correlation time). For Newton
// drag the sphere's C_D and C_M are known and the residual gas's density is not (an evacuated
// drop capsule, a parabolic-flight cabin).
bool is_free(const std::string& effect, const std::string& parameter) {
  static const std::map<std::string, std::vector<std::string>> strengths = {
      {"air_drag_linear", {"viscosity"}},
      {"air_drag_quadratic", {"air_density"}},
      {"rolling_resistance", {"coefficient"}},
      {"torsional_friction", {"coefficient"}},
      {"velocity_dependent_restitution", {"dissipation_time"}},
      {"wall_dissipation", {"normal_restitution", "friction_coefficient"}},
      {"residual_acceleration", {"acceleration", "stream_dissipation"}},
      {"clustering", {"density_variance"}}};
  const auto it = strengths.find(effect);
  return it != strengths.end() && std::find(it->second.begin(), it->second.end(), parameter) != it->second.end();
}

// Parameters that only the theory's face of an effect has (closures of the surrogate), which the
// particle models do not read (dem::ignored_keys).
bool surrogate_only(const std::string& key) { return key == "effects.residual_acceleration.stream_dissipation"; }

// (model - data)/sigma at every data point in observables() order, beside the sigmas: the data's
// own (observables, the generalized chi2's) or the weighted chi2's (weighted_observables).
struct Standardized {
  std::vector<double> z, sigma;
};

Standardized standardized(const Curves& pred, const std::vector<Observed>& observed) {
  Standardized out;
  for (const auto& o : observed)
    for (std::size_t i = 0; i < o.value.size(); ++i) {
      out.z.push_back((pred.at(o.name)[i] - o.value[i]) / o.sigma[i]);
      out.sigma.push_back(o.sigma[i]);
    }
  return out;
}

// What a fit minimizes: the weighted chi2 z.z, or the generalized one z^T S^{-1} z (Aitken's
// estimator), the BIC's own measure, where a particle model's noise correlation is known.
enum class Estimator { weighted, generalized };

double chi2_of(const Scenario& s, const MeasuredData& d, const EnsembleCorrection* correction, Estimator estimator) {
  Curves pred;
  try {
    pred = predict(s, d, correction);
  } catch (const std::exception&) {
    return kInf;
  }
  double chi2 = 0;
  if (estimator == Estimator::generalized) {
    const Standardized r = standardized(pred, observables(d));
    chi2 = generalized_chi2(r.z, r.sigma, correction);
  } else {
    for (double z : standardized(pred, weighted_observables(d, correction)).z) chi2 += z * z;
  }
  return std::isfinite(chi2) ? chi2 : kInf;
}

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

ResidualStructure structure_of(const std::string& name, const std::vector<double>& r, const std::vector<double>& model,
                               const std::vector<double>& data, const std::vector<double>& time) {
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
                     const EnsembleCorrection* correction) {
  Problem p;
  p.base = scenario;
  p.data = &data;
  p.options = options;
  p.obs = weighted_observables(data, correction);
  for (const auto& o : observables(data)) p.data_sigma.insert(p.data_sigma.end(), o.sigma.begin(), o.sigma.end());
  for (const auto& o : p.obs) p.residual_count += o.value.size();
  p.correction = correction;
  return p;
}

std::vector<FittedParameter> with_values(const Problem& p, const gsl_vector* x) {
  std::vector<FittedParameter> out = p.params;
  for (std::size_t k = 0; k < out.size(); ++k) out[k].value = to_external(out[k], gsl_vector_get(x, k));
  return out;
}

constexpr double kUnrunnable = 1e8;  // residual, in sigmas, of a point where the model fails

int residual_function(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto& p = *static_cast<const Problem*>(params);
  Scenario s = p.base;
  apply(s, with_values(p, x), p.options);
  std::map<std::string, std::vector<double>> pred;
  try {
    pred = predict(s, *p.data, p.correction);
  } catch (const std::exception&) {
    // A point where the model cannot run (a DEM impact that never ends at e near 0, for the
    // contact face's beta(chi)) must read as far worse than any the model can run at, so that the
    // trust region rejects the step and shrinks: GSL_EDOM from a trial point makes GSL's driver
    // retry that same step until its iteration limit, leaving the fit at its start (Stokes drag
    // at twice the test's strength: a first step to e = 4e-9 and E_R0 = 4e17 J, 60 times).
    for (std::size_t i = 0; i < f->size; ++i) gsl_vector_set(f, i, kUnrunnable);
    return GSL_SUCCESS;
  }
  Eigen::VectorXd z(static_cast<Eigen::Index>(p.residual_count));
  Eigen::Index k = 0;
  for (const auto& o : p.obs)
    for (std::size_t i = 0; i < o.value.size(); ++i, ++k)
      z(k) = (pred[o.name][i] - o.value[i]) / (p.whitening ? p.data_sigma[static_cast<std::size_t>(k)] : o.sigma[i]);
  if (p.whitening) z = p.whitening->matrixL().solve(z);
  for (Eigen::Index i = 0; i < z.size(); ++i) gsl_vector_set(f, static_cast<std::size_t>(i), z(i));
  return GSL_SUCCESS;
}

FitResult evaluate(const Problem& p, const std::vector<FittedParameter>& fitted) {
  FitResult r;
  r.model = p.options.model;
  r.fitted = fitted;
  r.scenario = p.base;
  apply(r.scenario, fitted, p.options);
  r.prediction = predict(r.scenario, *p.data, p.correction);
  if (p.correction) r.correction = *p.correction;
  double sum_rel = 0;
  int n_rel = 0;
  std::vector<double> z, sigma;  // by the data's sigmas, for the generalized chi2
  for (const auto& o : p.obs) {
    auto& res = r.residual[o.name];
    for (std::size_t i = 0; i < o.value.size(); ++i) {
      res.push_back((r.prediction[o.name][i] - o.value[i]) / o.sigma[i]);
      sigma.push_back(p.data_sigma[z.size()]);
      z.push_back((r.prediction[o.name][i] - o.value[i]) / sigma.back());
      r.chi2 += res.back() * res.back();  // summed in this order (bit-for-bit reproducible fits)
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
  r.generalized_chi2 = generalized_chi2(z, sigma, p.correction);
  r.bic = r.generalized_chi2 + k * std::log(std::max(r.points, 2));
  return r;
}

// The baseline's free parameters for the scenario's contact law, minus the fixed ones.
std::vector<FittedParameter> baseline_parameters(const Scenario& s, const FitOptions& o) {
  std::vector<FittedParameter> p;
  auto add = [&](const std::string& key, double value, double lo, double hi) {
    if (!o.fixed.count(key)) p.push_back({key, value, 0.0, lo, hi});
  };
  // From the scenario's values (fit_surrogate starts bounded ones just inside their ranges).
  add("contact.normal_restitution", s.contact.normal_restitution, 0.0, 1.0);
  if (s.contact.tangential == TangentialModel::coulomb)
    add("contact.friction_coefficient", s.contact.friction_coefficient, 0.0, 5.0);
  // Under Coulomb friction Walton's sticking beta_0, held unless freed (holding_sticking_restitution).
  add("contact.tangential_restitution", s.contact.tangential_restitution, -1.0, 1.0);
  add("initial.translational_energy", s.initial.translational_energy, 0.0, kInf);
  add("initial.rotational_energy", std::max(s.initial.rotational_energy, 1e-3 * s.initial.translational_energy), 0.0,
      kInf);
  return p;
}

// The data's first energies, brought to 3D by the observed degrees of freedom (NaN where the
// data do not measure one).
std::pair<double, double> first_energies_3d(const MeasuredData& d) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {d.has("translational_energy") ? d["translational_energy"].front() * 3.0 / d.observed_translational_dof : nan,
          d.has("rotational_energy") ? d["rotational_energy"].front() * 3.0 / d.observed_rotational_dof : nan};
}

}  // namespace

bool plausible_initial_energies(const Scenario& s, const MeasuredData& data) {
  const auto [translational, rotational] = first_energies_3d(data);
  const auto near = [](double energy, double measured) {
    return !(std::isfinite(measured) && measured > 0) || (energy >= 1e-3 * measured && energy <= 1e3 * measured);
  };
  return near(s.initial.translational_energy, translational) && near(s.initial.rotational_energy, rotational);
}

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
  const auto [translational, rotational] = first_energies_3d(d);
  if (std::isfinite(translational)) s.initial.translational_energy = translational;
  if (std::isfinite(rotational)) s.initial.rotational_energy = rotational;
  s.run.duration = d.time().back();
  return s;
}

namespace {

// How far inside its range a bounded parameter starts: 1e-3 of the range, or of the effect's
// default where that is smaller. Of the range alone, a strength allowed over decades started far
// from where its scan put it: walls of their own (friction up to 1e6) started sticking at 1e3
// whatever their grid chose, a viscoelastic dissipation time at 1e-3 s or more.
double start_inset(const FittedParameter& q) {
  double scale = q.upper - q.lower;
  const auto [effect, parameter] = effect_key(q.key);
  if (const EffectInfo* info = effect.empty() ? nullptr : find_effect(effect))
    for (const auto& par : info->parameters)
      if (par.name == parameter && par.default_value > 0 && std::isfinite(par.default_value))
        scale = std::min(scale, par.default_value);
  return 1e-3 * scale;
}

// One least-squares fit of the theory (times `correction`, when given), by `estimator`.
FitResult fit_surrogate(const Scenario& scenario, const MeasuredData& data, const std::vector<std::string>& effects,
                        const FitOptions& options, const EnsembleCorrection* correction,
                        Estimator estimator = Estimator::weighted) {
  Problem p = make_problem(scenario, data, options, correction);
  if (estimator == Estimator::generalized) {
    p.whitening = noise_factor(p.data_sigma, correction);
  }
  p.params = baseline_parameters(scenario, options);
  for (const auto& name : effects) {
    const EffectInfo* info = find_effect(name);
    if (!info) throw InputError(fmt::format("unknown effect '{}'", name));
    if (!p.base.effect(name)) p.base = with_candidate(p.base, name, data, correction, estimator);
    for (const auto& par : info->parameters) {
      const std::string key = "effects." + name + "." + par.name;
      if (options.fixed.count(key) || !is_free(name, par.name)) continue;
      p.params.push_back({key, (*p.base.effect(name))[par.name], 0.0, par.minimum, par.maximum});
    }
  }
  // Viscoelastic spheres have no constant restitution: e(g) replaces it in every model, and a
  // free e would only be a dead parameter charged to the BIC.
  if (p.base.effect("velocity_dependent_restitution"))
    std::erase_if(p.params, [](const FittedParameter& q) { return q.key == "contact.normal_restitution"; });
  const std::size_t n = p.residual_count, k = p.params.size();
  if (n <= k) throw InputError(fmt::format("{}: {} data points cannot fix {} parameters", data.path, n, k));
  if (k == 0) return evaluate(p, {});  // every parameter held: the model as it stands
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
  // A start at a bound has no gradient through the logistic map (a baseline at e = 1 would hold a
  // candidate there): starts lie inside by start_inset.
  for (std::size_t i = 0; i < k; ++i) {
    const FittedParameter& q = p.params[i];
    const double inset = std::isinf(q.upper) ? 0.0 : start_inset(q);
    gsl_vector_set(
        x0, i, to_internal(q, std::isinf(q.upper) ? q.value : std::clamp(q.value, q.lower + inset, q.upper - inset)));
  }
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

// The fit from `s` and from `s` with the declared contact law, the better of the two: a model
// that bent e and mu to mimic an effect it lacks (e -> 1 against a heating) can hold the fit in a
// side minimum.
FitResult fit_from_both(const Scenario& s, const ContactLaw& declared, const MeasuredData& data,
                        const std::vector<std::string>& effects, const FitOptions& options,
                        const EnsembleCorrection* correction, Estimator estimator, const std::string& label = {}) {
  FitResult r = fit_surrogate(s, data, effects, options, correction, estimator);
  const ContactLaw& now = s.contact;
  if (now.normal_restitution == declared.normal_restitution &&
      now.friction_coefficient == declared.friction_coefficient &&
      now.tangential_restitution == declared.tangential_restitution)
    return r;
  Scenario from_declared = s;
  from_declared.contact = declared;
  FitResult other = fit_surrogate(from_declared, data, effects, options, correction, estimator);
  if (options.progress && !label.empty())
    fmt::print(stderr, "  {}: BIC {:.1f} from the current solution, {:.1f} from the declared contact law\n", label,
               r.bic, other.bic);
  const bool better =
      estimator == Estimator::generalized ? other.generalized_chi2 < r.generalized_chi2 : other.chi2 < r.chi2;
  return better ? other : r;
}

bool is_particle_model(const FitOptions& o) { return o.model == "edmd" || o.model == "dem"; }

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

// The particle model at `values`: the corrected theory with the correction measured there, so
// the prediction is the smoothed ensemble itself (the sigmas are those `values` carry).
FitResult particle_fit_at(const Scenario& around, const std::vector<FittedParameter>& values, const MeasuredData& data,
                          const FitOptions& options) {
  Scenario s = around;
  apply(s, values, options);
  const EnsembleCorrection c = correction(s, data, options.model);
  return evaluate(make_problem(s, data, options, &c), values);
}

// A refinement's trial: the particle model at `values`, or nothing where the theory fails there
// (an impact average that does not converge) or, without running its ensemble, where the initial
// energies lie decades from the data's (Stokes drag at four times the test's strength proposed
// e = 1.2e-10 and E_R(0) = 1e27 J, a DEM ensemble that had not ended after 20 min).
std::optional<FitResult> particle_trial(const Scenario& around, const std::vector<FittedParameter>& values,
                                        const MeasuredData& data, const FitOptions& options) {
  Scenario at = around;
  apply(at, values, options);
  if (!plausible_initial_energies(at, data)) return std::nullopt;
  try {
    return particle_fit_at(around, values, data, options);
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
}

// Another point the refinement may start from, if the particle model fits better there; the
// keys its first space mapping holds at these values (the hypothesis the start stands for),
// freed for a second.
struct AlternativeStart {
  std::vector<FittedParameter> values;
  std::string label;
  std::vector<std::string> held_first = {};
};

// ln(a/b), point by point, of two corrections' factors.
std::map<std::string, std::vector<double>> log_ratio(const EnsembleCorrection& a, const EnsembleCorrection& b) {
  std::map<std::string, std::vector<double>> out;
  for (const auto& [name, f] : a.factor) {
    const std::vector<double>& g = b.factor.at(name);
    for (std::size_t i = 0; i < f.size(); ++i) out[name].push_back(std::log(f[i] / g[i]));
  }
  return out;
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
enum class MappingEnd { converged, stuck, short_of_it };
FitResult space_map(FitResult current, const ContactLaw& declared, const MeasuredData& data,
                    const std::vector<std::string>& effects, const FitOptions& options, MappingEnd& end) {
  constexpr int kEnsembles = 10;
  double length = 1.0;  // the trial step as a fraction of the proposal's
  bool moved_once = false, converged = false;
  std::optional<FitResult> proposal;
  for (int ensembles = 1; ensembles < kEnsembles; ++ensembles) {
    if (!proposal) {
      // A parameter of the theory alone (a closure of its face) moves the surrogate and not the
      // particle model, so a proposal that used it would promise what no trial delivers: it is
      // held where the theory put it, and the proposal moves the others.
      FitOptions held = options;
      for (const auto& q : current.fitted)
        if (surrogate_only(q.key)) held.fixed[q.key] = q.value;
      proposal =
          fit_from_both(current.scenario, declared, data, effects, held, &current.correction, Estimator::weighted);
      std::vector<FittedParameter> aligned = current.fitted;
      for (auto& q : aligned)
        for (const auto& r : proposal->fitted)
          if (r.key == q.key) q = r;
      proposal->fitted = std::move(aligned);
    }
    double moved = 0;
    std::size_t farthest = 0;
    std::vector<FittedParameter> trial = current.fitted;
    for (std::size_t k = 0; k < trial.size(); ++k) {
      const FittedParameter& to = proposal->fitted[k];
      trial[k].sigma = to.sigma;
      // In units of sigma scaled by sqrt(chi2/dof) where the fit is poor (then the covariance
      // understates how well the data fix a parameter); at a bound, where there is no sigma, a
      // move of 1e-4 of the value counts as one.
      const double scale = std::max(1.0, std::sqrt(proposal->chi2_per_dof));
      const double span = std::isinf(to.upper) ? std::abs(to.value) : to.upper - to.lower;
      const double distance = std::abs(to.value - trial[k].value) /
                              std::max({scale * to.sigma, 1e-4 * (std::abs(to.value) + span), 1e-300});
      if (distance > moved) {
        moved = distance;
        farthest = k;
      }
      // Along the line in the bounded maps' coordinates, so every trial stays in range.
      const double x0 = to_internal(trial[k], trial[k].value), x1 = to_internal(to, to.value);
      trial[k].value = to_external(trial[k], x0 + length * (x1 - x0));
    }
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
      fmt::print(stderr, "  {} space mapping [{}] ensemble {} at{}\n", options.model, fmt::join(effects, ", "),
                 ensembles + 1, at);
    }
    std::optional<FitResult> next = particle_trial(current.scenario, trial, data, options);  // rejected where none
    // On the weighted chi2, the surrogate's objective (the generalized chi2's noise model comes
    // from each ensemble and would differ between trials).
    const bool accepted = next && next->chi2 < current.chi2;
    if (options.progress)
      fmt::print(stderr,
                 "  {} space mapping [{}] ensemble {}: step {:.3g} of a proposal {:.2f} sigma away ({} {:.4g} -> "
                 "{:.4g}), chi2/dof {:.2f} -> {:.2f}{}\n",
                 options.model, fmt::join(effects, ", "), ensembles + 1, length, moved, current.fitted[farthest].key,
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
                   options.model, fmt::join(effects, ", "));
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

// (model - data)/sigma at every data point, observable by observable.
Eigen::VectorXd standardized_residual(const FitResult& r) {
  std::vector<double> z;
  for (const auto& [name, res] : r.residual) z.insert(z.end(), res.begin(), res.end());
  return Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
}

// For a refinement whose space mapping did not converge (refine): difference_gauss_newton on the
// particle model itself, the theory left out, in the solver's internal coordinates with a
// difference step of 1/16 (in logit e about 0.01 near e = 0.8, which moves a 12-s record's late
// energies by several of their sigmas) and six ensembles per parameter; the same seeds at every
// point (the common random numbers of space_map). Where the particle model's dependence on the
// parameters is not the theory's, the corrected theory's proposals fail where this descends
// (DEM hidden-effect data with rolling resistance, seed 204: the baseline's every trial rejected
// from both starts at chi2/dof 42.5; with this the case ends at rms 0.228 -> 0.036 against 0.233 ->
// 0.041; Stokes drag at twice the test's strength, seed 102: stuck at 309.6, 0.505 -> 0.024).
FitResult particle_gauss_newton(FitResult current, const MeasuredData& data, const std::vector<std::string>& effects,
                                const FitOptions& options) {
  std::vector<std::size_t> free;  // the theory's own closures are not the particle model's
  for (std::size_t k = 0; k < current.fitted.size(); ++k)
    if (!surrogate_only(current.fitted[k].key)) free.push_back(k);
  const FitResult start = current;
  const auto values_at = [&](const Eigen::VectorXd& x) {
    std::vector<FittedParameter> out = start.fitted;
    for (std::size_t j = 0; j < free.size(); ++j)
      out[free[j]].value = to_external(out[free[j]], x[static_cast<Eigen::Index>(j)]);
    return out;
  };
  Eigen::VectorXd x0(static_cast<Eigen::Index>(free.size()));
  for (std::size_t j = 0; j < free.size(); ++j)
    x0[static_cast<Eigen::Index>(j)] = to_internal(start.fitted[free[j]], start.fitted[free[j]].value);
  int used = 0;
  const auto ensemble = [&](const Eigen::VectorXd& x, const std::string& what) -> std::optional<Eigen::VectorXd> {
    const std::vector<FittedParameter> values = values_at(x);
    std::optional<FitResult> r = particle_trial(start.scenario, values, data, options);
    if (options.progress) {
      std::string where;
      for (const auto& q : values) where += fmt::format(" {}={:.4g}", q.key, q.value);
      fmt::print(stderr, "  {} Gauss-Newton [{}] ensemble {}: {} at{}, chi2/dof {:.2f} -> {:.2f}{}\n", options.model,
                 fmt::join(effects, ", "), ++used, what, where, current.chi2_per_dof, r ? r->chi2_per_dof : kInf,
                 r && r->chi2 < current.chi2 ? "" : " (worse)");
    }
    if (!r) return std::nullopt;
    Eigen::VectorXd z = standardized_residual(*r);
    if (r->chi2 < current.chi2) current = std::move(*r);
    return z;
  };
  difference_gauss_newton(x0, standardized_residual(start), ensemble, 1.0 / 16, 6 * static_cast<int>(free.size()));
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
                 const std::vector<AlternativeStart>& also_from = {}) {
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
                 options.model, fmt::join(effects, ", "), starts.front().at.chi2_per_dof,
                 other ? other->chi2_per_dof : kInf, a.label);
    if (other) starts.push_back({std::move(*other), a.held_first});
  }
  std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.at.chi2 < b.at.chi2; });
  std::optional<FitResult> current;
  MappingEnd kept = MappingEnd::stuck;  // how the kept result's space mapping ended
  for (std::size_t k = 0; k < starts.size(); ++k) {
    if (k > 0 && options.progress)
      fmt::print(stderr, "  {} space mapping [{}]: stuck; from the next start, chi2/dof {:.2f}\n", options.model,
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
                   options.model, fmt::join(effects, ", "), fmt::join(held, ", "), r.chi2_per_dof);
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
  if (kept == MappingEnd::stuck || (kept == MappingEnd::short_of_it && current->chi2_per_dof > kPoorFit)) {
    if (options.progress)
      fmt::print(stderr, "  {} space mapping [{}]: {}; Gauss-Newton on the particle model from chi2/dof {:.2f}\n",
                 options.model, fmt::join(effects, ", "),
                 kept == MappingEnd::stuck ? "stuck from every start" : "stopped short of convergence",
                 current->chi2_per_dof);
    current = particle_gauss_newton(std::move(*current), data, effects, options);
  }
  Scenario fresh = current->scenario;
  fresh.initial.seed += 7919;  // other realizations than the fit's
  const FitResult check = particle_fit_at(fresh, current->fitted, data, options);
  current->verification = Verification{true, check.chi2_per_dof, check.rms_relative_error};
  return *current;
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

// The scenario as the fit's surrogate sees it: [theory] dem_contact_face puts the DEM contact's
// beta(chi) in place of Walton's rule; the EDMD's collisions are Walton's rule itself, so its
// surrogate keeps that whatever the flag says.
Scenario for_inner_model(const Scenario& s, const FitOptions& o) {
  Scenario out = s;
  if (o.model == "edmd") out.theory.dem_contact_face = false;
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
  if (given.model == "auto" && resolved.model == "edmd")
    scenario.run.realizations = std::max(scenario.run.realizations, kDefaultEdmdRealizations);
  FitOptions options = holding_sticking_restitution(scenario, resolved);
  return {std::move(scenario), std::move(options)};
}

FitOptions theory_of(const FitOptions& o) {
  FitOptions t = o;
  t.model = "theory";
  return t;
}

}  // namespace

FitResult fit(const Scenario& declared, const MeasuredData& data, const std::vector<std::string>& effects,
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
  if (o.model == "dem" || (o.model == "theory" && s.theory.dem_contact_face))
    throw InputError(
        fmt::format("--free {}: the {} does not read Walton's beta_0 (the DEM's tangential spring has none, and "
                    "[theory] dem_contact_face puts its beta(chi) in place of Walton's rule); allowed with "
                    "--model edmd, or theory without dem_contact_face",
                    sticking, o.model == "dem" ? "DEM" : "theory with dem_contact_face"));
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

std::pair<std::string, std::string> default_inner_model(const Scenario& s) {
  if (s.theory.dem_contact_face)
    return {"theory",
            "the declared law is the DEM contact's beta(chi) ([theory] dem_contact_face), which the EDMD does "
            "not run; --model dem fits the DEM itself"};
  if (s.particles.count > kAutoEdmdParticles)
    return {"theory",
            fmt::format("{} spheres, more than the {} an EDMD ensemble fit runs by default; --model edmd fits "
                        "them anyway",
                        s.particles.count, kAutoEdmdParticles)};
  return {"edmd", fmt::format("the exact hard-sphere model of the declared {} law at N = {}",
                              s.contact.tangential == TangentialModel::coulomb ? "Coulomb (Walton)"
                                                                               : "constant tangential restitution",
                              s.particles.count)};
}

FitOptions with_inner_model(const Scenario& s, const FitOptions& given) {
  FitOptions o = given;
  if (o.model == "auto") o.model = default_inner_model(s).first;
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

bool fits_better(const FitResult& with, const FitResult& without) {
  const auto [w, wo] = judged(with, without);
  return w.chi2_per_dof < wo.chi2_per_dof && w.rms <= wo.rms;
}

std::optional<UnexplainedResidual> unexplained_residual(const FitResult& r, const MeasuredData& data) {
  if (!(r.chi2_per_dof > kUnexplainedChi2)) return std::nullopt;
  UnexplainedResidual u{r.chi2_per_dof, {}};
  const std::vector<double>& time = data.time();
  for (const ResidualStructure& s : r.structure) {
    if (!s.systematic) continue;
    const std::vector<double>& z = r.residual.at(s.observable);
    ObservableExcess e{s.observable};
    for (double x : z) e.chi2_per_point += x * x / static_cast<double>(z.size());
    if (e.chi2_per_point <= 1) continue;  // structured, but within the noise
    // The run of same-signed residuals with the largest chi2: where the model misses.
    double best = 0;
    for (std::size_t i = 0; i < z.size();) {
      std::size_t j = i;
      double chi2 = 0, sum = 0;
      while (j < z.size() && z[j] != 0 && (z[j] > 0) == (z[i] > 0)) chi2 += z[j] * z[j], sum += z[j], ++j;
      if (j > i && chi2 > best) {
        best = chi2;
        e.window_start = time[i];
        e.window_end = time[j - 1];
        e.window_points = static_cast<int>(j - i);
        e.window_mean_z = sum / static_cast<double>(j - i);
      }
      i = std::max(j, i + 1);
    }
    u.observables.push_back(e);
  }
  if (u.observables.empty()) return std::nullopt;
  std::stable_sort(
      u.observables.begin(), u.observables.end(),
      [](const ObservableExcess& a, const ObservableExcess& b) { return a.chi2_per_point > b.chi2_per_point; });
  return u;
}

namespace {

// The mean free path of hard spheres, 1/(sqrt 2 pi n sigma^2 chi) (Chapman & Cowling, with the
// Enskog factor chi of Carnahan-Starling), over the smallest box edge.
double knudsen_number(const Scenario& s) {
  const double n = s.particles.count / accessible_volume(s);
  const double chi = kinetic_theory::contact_value(packing_fraction(s));
  const double free_path =
      1.0 / (std::sqrt(2.0) * std::numbers::pi * n * s.particles.diameter * s.particles.diameter * chi);
  return free_path / s.box.size.minCoeff();
}

// The theory against an EDMD ensemble at the theory's baseline (the effects the EDMD has faces
// for, as the particle fit's correction): how far the closure itself is from the exact model here.
ClosureBias closure_bias(const FitResult& baseline, const MeasuredData& data) {
  constexpr int kRealizations = 16;
  ClosureBias b;
  b.knudsen_number = knudsen_number(baseline.scenario);
  if (default_inner_model(baseline.scenario).first != "edmd") return b;
  Scenario s = with_faces_of(baseline.scenario, "edmd");
  s.run.realizations = std::max(kRealizations, s.run.realizations);
  const Curves exact = ensemble_curves(s, data, "edmd").mean;
  const Curves theory = theory_curves(s, data);
  b.realizations = s.run.realizations;
  for (const auto& [name, th] : theory) {
    const std::vector<double>& ex = exact.at(name);
    double largest = 0;
    for (std::size_t i = 0; i < th.size(); ++i)
      if (th[i] > 0 && ex[i] > 0) largest = std::max(largest, std::abs(ex[i] / th[i] - 1));
    b.largest_deviation[name] = largest;
    if (th.back() > 0) b.edmd_over_theory_at_end[name] = ex.back() / th.back();
  }
  return b;
}

}  // namespace

Diagnosis diagnose(const Scenario& declared, const MeasuredData& data, const FitOptions& given) {
  const auto [scenario, options] = prepared(declared, given);
  Diagnosis d;
  d.model_choice =
      given.model == "auto" ? "the default: " + default_inner_model(declared).second : "--model " + options.model;
  if (is_particle_model(options))
    d.model_choice += fmt::format("; ensembles of {} realizations", scenario.run.realizations);
  d.declared_wall_restitution = scenario.wall.normal_restitution;
  std::vector<std::string> candidates = options.candidates;
  if (candidates.empty())
    for (const auto& e : effect_library())
      if (e.name != "torsional_friction" && e.name != "clustering") candidates.push_back(e.name);
  std::vector<std::string> chosen;
  const FitOptions theory = theory_of(options);
  FitResult start = fit_surrogate(scenario, data, chosen, theory, nullptr);
  if (!options.fixed.count("contact.normal_restitution") || !options.fixed.count("contact.friction_coefficient")) {
    FitResult second = fit_surrogate(second_contact_start(scenario, options), data, chosen, theory, nullptr);
    if (second.chi2 < start.chi2) start = std::move(second);
  }
  const bool particles = is_particle_model(options);
  d.baseline = particles ? refine(start, scenario.contact, data, chosen, options) : start;
  FitResult current = d.baseline;
  for (int round = 0; round < options.max_effects; ++round) {
    // For a particle model the candidates are fitted on the current correction (each effect by
    // its theory face) and measured against the current model refitted on that same correction,
    // so that what a candidate gains is its own and not the correction's shift between nearby
    // parameters; the winner is then refined with its particle face and compared in full. (Judging
    // every candidate by an ensemble at its own fitted point instead was tried: the surrogate's
    // optimum is not the particle model's to the precision of a BIC difference of 10, so nested
    // candidates came out worse than the model without them.)
    // Both are fitted by the generalized chi2 the BIC ranks them by (Aitken): fitted by the weighted
    // one, walls of their own gained in it and ended above the model without them in the BIC.
    const Estimator ranking = particles ? Estimator::generalized : Estimator::weighted;
    const FitResult reference =
        particles ? fit_surrogate(current.scenario, data, chosen, options, &current.correction, ranking) : current;
    std::optional<FitResult> best;
    std::string best_name;
    std::vector<std::pair<std::string, FitResult>> ranked;  // this round's candidates
    for (const auto& name : candidates) {
      if (std::find(chosen.begin(), chosen.end(), name) != chosen.end()) continue;
      std::vector<std::string> with = chosen;
      with.push_back(name);
      // From the current best fit and from the declared contact law (fit_from_both).
      const EnsembleCorrection* on = particles ? &current.correction : nullptr;
      FitResult r =
          fit_from_both(current.scenario, scenario.contact, data, with, options, on, ranking, "candidate " + name);
      if (options.progress)
        fmt::print(stderr, "  candidate {}: BIC {:.1f} (reference {:.1f})\n", name, r.bic, reference.bic);
      if (round == 0) {
        d.candidates.push_back(r);
        d.candidate_effects.push_back(name);
      }
      if (!best || r.bic < best->bic) {
        best = r;
        best_name = name;
      }
      ranked.emplace_back(name, std::move(r));
    }
    // The candidates as good as the best within the threshold, each significant on its own.
    Tie tie{{best_name}, {best ? best->bic : 0.0}, {best ? best->rms_relative_error : 0.0}, reference.bic, "ranking"};
    for (const auto& [name, r] : ranked)
      if (name != best_name && r.bic - best->bic <= options.significance_bic &&
          reference.bic - r.bic > options.significance_bic) {
        tie.effects.push_back(name);
        tie.bic.push_back(r.bic);
        tie.rms_relative_error.push_back(r.rms_relative_error);
      }
    // Selected only if significant: BIC lower by more than the threshold, strength non-zero.
    if (!best || reference.bic - best->bic <= options.significance_bic ||
        !strength_significant(*best, best_name, data, options))
      break;
    if (particles) {
      std::vector<std::string> with = chosen;
      with.push_back(best_name);
      // Walls of their own start also from walls of the spheres' material (the current fit's
      // values), where the candidate nests the model without it: the theory's Walton walls and
      // the DEM's Hertz-Mindlin walls differ most where the walls differ from the spheres, and the
      // surrogate's optimum can lie farther from the particle model's than the model without walls.
      std::vector<AlternativeStart> starts;
      if (best_name == "wall_dissipation") {
        starts.push_back({walls_of_the_spheres(*best, current), "nested start"});
        if (std::optional<AlternativeStart> a =
                walls_apart_from_declared_spheres(current, scenario.contact, data, with, options))
          starts.push_back(std::move(*a));
      }
      // And from the uncorrected theory's own fit with the effect: the correction was measured at
      // the model without it, which can lie far from the data (Stokes drag at twice the test's
      // strength: the baseline at rms 0.55, e near 0) where the particle model departs from the
      // theory in ways that do not carry over to the truth; the theory alone, close to the
      // particle model there, lands near it (DEM chi2/dof 1.20 there against 677 at the corrected
      // optimum; 1.08 against 49.3 at the test's strength).
      starts.push_back({fit_from_both(current.scenario, scenario.contact, data, with, theory_of(options), nullptr,
                                      Estimator::weighted)
                            .fitted,
                        "theory's own optimum"});
      best = refine(*best, scenario.contact, data, with, options, starts);
      // Paired: the model without the effect refitted on the winner's own correction, so that
      // the comparison does not see the ensemble noise between two corrections.
      // Both refitted there, as in the ranking: the particle model at the refined point against a
      // refitted model without the effect would charge the effect with the refinement's last
      // rejected trials (walls of their own, hidden-effect data by the CLI: 84.3 at the refined
      // point against 81.6 without them; both refitted, 50.2 against 70.5).
      const FitResult paired = fit_surrogate(current.scenario, data, chosen, options, &best->correction, ranking);
      const FitResult own = fit_surrogate(best->scenario, data, with, options, &best->correction, ranking);
      if (options.progress)
        fmt::print(stderr,
                   "  {} refined: BIC {:.1f} ({:.1f} refitted on its correction) against {:.1f} without it on the same "
                   "correction\n",
                   best_name, best->bic, own.bic, paired.bic);
      if (paired.bic - own.bic <= options.significance_bic || !strength_significant(*best, best_name, data, options))
        break;
    }
    // Never what leaves the fit worse than the model without it: the BIC of a particle model is
    // judged on a shared correction, and what the user reads is a fresh ensemble (viscoelastic
    // spheres selected beside a hidden rolling resistance took chi2/dof 0.49 -> 0.88).
    if (!fits_better(*best, current)) {
      d.rejected.push_back(rejection(best_name, *best, current));
      if (options.progress)
        fmt::print(
            stderr,
            "  {} not selected: the fit with it is not better (chi2/dof {:.2f} -> {:.2f}, rms {:.3f} -> {:.3f})\n",
            best_name, d.rejected.back().chi2_per_dof_without, d.rejected.back().chi2_per_dof_with,
            d.rejected.back().rms_without, d.rejected.back().rms_with);
      break;
    }
    if (tie.effects.size() > 1) d.ties.push_back(std::move(tie));
    chosen.push_back(best_name);
    d.selected_effects.push_back(best_name);
    current = *best;
    // Stop when the residual has no structure left.
    if (std::none_of(current.structure.begin(), current.structure.end(), [](const auto& s) { return s.systematic; }))
      break;
  }
  // Backward elimination (stepwise selection, Efroymson 1960): with a later effect in, an earlier
  // one must still earn its place, refitted without it on the same correction. Two sinks that
  // look alike (Stokes drag and rolling resistance both drain translation and spin) can let the
  // wrong one in first and the right one second.
  for (std::size_t k = 0; chosen.size() >= 2 && k + 1 < chosen.size(); ++k) {
    const std::string name = chosen[k];
    std::vector<std::string> without = chosen;
    without.erase(without.begin() + static_cast<std::ptrdiff_t>(k));
    Scenario reduced_scenario = current.scenario;
    std::erase_if(reduced_scenario.effects, [&](const EffectSpec& e) { return e.name == name; });
    const FitResult reduced =
        fit_surrogate(reduced_scenario, data, without, options, particles ? &current.correction : nullptr);
    if (options.progress)
      fmt::print(stderr, "  without {}: BIC {:.1f} against {:.1f} with it\n", name, reduced.bic, current.bic);
    if (reduced.bic - current.bic > options.significance_bic) continue;
    // Degenerate on these data: the effects kept explain what this one did.
    std::vector<std::string> tied = without;
    tied.push_back(name);
    d.ties.push_back({std::move(tied),
                      {reduced.bic, current.bic},
                      {reduced.rms_relative_error, current.rms_relative_error},
                      current.bic,
                      "elimination"});
    chosen = without;
    std::erase(d.selected_effects, name);
    current = particles ? refine(reduced, scenario.contact, data, chosen, options) : reduced;
    k = static_cast<std::size_t>(-1);  // from the first again (the loop's ++k)
  }
  if (!d.selected_effects.empty() && !fits_better(current, d.baseline)) {
    for (const auto& name : d.selected_effects) d.rejected.push_back(rejection(name, current, d.baseline));
    d.selected_effects.clear();
    d.ties.clear();
    current = d.baseline;
  }
  d.unexplained = unexplained_residual(current, data);
  if (d.unexplained && !d.selected_effects.empty()) {
    // What does not explain the data is not a finding: reported as partial, the baseline kept.
    d.partial_effects = std::exchange(d.selected_effects, {});
    d.partial_fit = std::move(current);
    d.ties.clear();
    current = d.baseline;
  }
  d.final_fit = current;
  if (!particles) d.closure_bias = closure_bias(d.baseline, data);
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

// The fitted values against what is known of them, one line each.
std::string plausibility(const Diagnosis& d) {
  std::ostringstream out;
  for (const FitResult* r : {&d.baseline, &d.final_fit}) {
    if (r == &d.final_fit && d.selected_effects.empty()) break;
    const std::string which = r == &d.baseline ? "baseline" : "final";
    for (const auto& p : r->fitted) {
      const double v = p.value;
      std::string note;
      const double tolerance = 1e-6 * (std::isinf(p.upper) ? std::abs(v) : p.upper - p.lower);
      const bool sticking_free = std::any_of(r->fitted.begin(), r->fitted.end(), [](const FittedParameter& q) {
        return q.key == "contact.tangential_restitution";
      });
      const ContactLaw& c = r->scenario.contact;
      // Walton's rule slides only where |g_t| > K |g_n| (theory notes section 3).
      const double walton_k = c.friction_coefficient * (1 + c.normal_restitution) *
                              (1 + 1 / r->scenario.particles.reduced_inertia()) / (1 + c.tangential_restitution);
      if (p.key == "contact.friction_coefficient" && sticking_free && walton_k > 10)
        note = fmt::format(
            "with beta_0 free, K = mu(1+e)(1+1/q)/(1+beta_0) = {:.3g}: nearly every contact sticks, the tangential "
            "law is a constant beta = beta_0 = {:.3g}, and the energies hardly tell mu from beta_0",
            walton_k, c.tangential_restitution);
      else if (std::abs(v - p.upper) <= tolerance || std::abs(v - p.lower) <= tolerance)
        note = "at its bound: the data ask for more than the range allows";
      else if (p.key == "contact.normal_restitution" && walls_follow_contact(r->scenario) &&
               d.declared_wall_restitution > 0 &&
               std::abs(v - d.declared_wall_restitution) > 3 * std::max(p.sigma, 0.01))
        note = fmt::format(
            "the walls share it, but the scenario's sphere-wall restitution is {:.3g}: the walls then dissipate {}",
            d.declared_wall_restitution,
            v < d.declared_wall_restitution ? "more than that says" : "less than that says");
      else if (p.key == "effects.air_drag_linear.viscosity")
        note = fmt::format("{:.3g} times the viscosity of air at 20 C (1.81e-5 Pa s)", v / 1.81e-5);
      else if (p.key == "effects.air_drag_quadratic.air_density")
        note =
            fmt::format("{:.3g} times the density of air at 1 atm (1.2 kg/m3); a drop capsule is evacuated", v / 1.2);
      else if (p.key == "effects.residual_acceleration.acceleration")
        note = fmt::format(
            "{:.3g} g (drop towers about 1e-6 g, parabolic flights up to 1e-2 g) at a correlation time of {:.3g} s: "
            "a jitter power m a^2 t_j of {:.3g} W per sphere",
            v / 9.81, r->scenario.effect("residual_acceleration")->parameters.at("correlation_time"),
            r->scenario.particles.mass * v * v *
                r->scenario.effect("residual_acceleration")->parameters.at("correlation_time"));
      else if (p.key == "effects.rolling_resistance.coefficient")
        note = "rolling friction of rubber: of order 0.01-0.1 (theory notes: about 0.05)";
      if (!note.empty()) out << fmt::format("- {} {} = {:.4g}: {}\n", which, p.key, v, note);
    }
  }
  const std::string text = out.str();
  return text.empty() ? "Nothing to remark.\n" : text;
}

nlohmann::json ties_json(const Diagnosis& d) {
  nlohmann::json j = nlohmann::json::array();
  for (const Tie& t : d.ties)
    j.push_back({{"effects", t.effects},
                 {"bic", t.bic},
                 {"rms_relative_error", t.rms_relative_error},
                 {"reference_bic", t.reference_bic},
                 {"where", t.where}});
  return j;
}

nlohmann::json rejected_json(const Diagnosis& d) {
  nlohmann::json j = nlohmann::json::array();
  for (const RejectedEffect& r : d.rejected)
    j.push_back({{"effect", r.effect},
                 {"chi2_per_dof", {{"without", r.chi2_per_dof_without}, {"with", r.chi2_per_dof_with}}},
                 {"rms_relative_error", {{"without", r.rms_without}, {"with", r.rms_with}}}});
  return j;
}

nlohmann::json unexplained_json(const UnexplainedResidual& u) {
  nlohmann::json j = {{"chi2_per_dof", u.chi2_per_dof}, {"threshold_chi2_per_dof", kUnexplainedChi2}};
  j["observables"] = nlohmann::json::array();
  for (const ObservableExcess& e : u.observables)
    j["observables"].push_back({{"observable", e.observable},
                                {"chi2_per_point", e.chi2_per_point},
                                {"window", {e.window_start, e.window_end}},
                                {"window_points", e.window_points},
                                {"window_mean_z", e.window_mean_z}});
  return j;
}

nlohmann::json closure_bias_json(const ClosureBias& b) {
  return {{"knudsen_number", b.knudsen_number},
          {"edmd_realizations", b.realizations},
          {"edmd_over_theory_at_end", b.edmd_over_theory_at_end},
          {"largest_relative_deviation", b.largest_deviation}};
}

}  // namespace

std::string warnings_text(const Diagnosis& d) {
  std::ostringstream out;
  if (d.unexplained) {
    out << fmt::format(
        "UNEXPLAINED RESIDUAL: nothing the fit was offered explains these data; the best fit ({}) misses "
        "them at chi2/dof {:.2f}, above {:.0f}, with a systematic residual in:\n",
        d.partial_effects.empty()
            ? std::string("the baseline")
            : fmt::format("with {}, which lowered the BIC but does not explain them: not selected",
                          fmt::join(d.partial_effects, ", ")),
        d.unexplained->chi2_per_dof, kUnexplainedChi2);
    for (const ObservableExcess& e : d.unexplained->observables)
      out << fmt::format(
          "  {}: {:.1f} times the noise's chi2 per point; from {:.3g} s to {:.3g} s ({} points) the model "
          "lies {:.1f} sigma {} the data on average\n",
          e.observable, e.chi2_per_point, e.window_start, e.window_end, e.window_points, std::abs(e.window_mean_z),
          e.window_mean_z > 0 ? "above" : "below");
  }
  for (const Tie& t : d.ties) {
    std::vector<std::string> each;
    for (std::size_t i = 0; i < t.effects.size(); ++i)
      each.push_back(t.where == "ranking"
                         ? fmt::format("{} (BIC {:.1f}, rms {:.3f})", t.effects[i], t.bic[i], t.rms_relative_error[i])
                         : t.effects[i]);
    if (t.where == "ranking")
      out << fmt::format("TIE: the data cannot tell apart {} (the model without them: BIC {:.1f}); {} is kept\n",
                         fmt::join(each, ", "), t.reference_bic, t.effects.front());
    else
      out << fmt::format(
          "TIE: {} was selected, but beside {} it does not earn its place (BIC {:.1f} without it, {:.1f} "
          "with it); the data cannot tell them apart\n",
          t.effects.back(), fmt::join(std::vector<std::string>(t.effects.begin(), t.effects.end() - 1), ", "), t.bic[0],
          t.bic[1]);
  }
  for (const RejectedEffect& r : d.rejected)
    out << fmt::format(
        "NOT SELECTED: {} lowered the BIC but leaves the fit worse (chi2/dof {:.2f} -> {:.2f}, rms {:.3f} -> {:.3f})\n",
        r.effect, r.chi2_per_dof_without, r.chi2_per_dof_with, r.rms_without, r.rms_with);
  if (d.closure_bias) {
    const ClosureBias& b = *d.closure_bias;
    out << fmt::format(
        "THEORY BIAS: the kinetic theory's Maxwellian closure is biased for the rotation in a near-Knudsen box "
        "(theory notes section 7); here Kn = mean free path / smallest edge = {:.3g}",
        b.knudsen_number);
    if (b.realizations > 0) {
      std::vector<std::string> each;
      for (const auto& [name, ratio] : b.edmd_over_theory_at_end)
        each.push_back(fmt::format("{} {:+.1f} % at the end (largest {:.1f} %)", name, 100 * (ratio - 1),
                                   100 * b.largest_deviation.at(name)));
      out << fmt::format(
          ", and the exact EDMD ({} realizations) at the theory's baseline departs from it by: {}. An effect "
          "this fit selects may stand in for that bias; the default inner model, the EDMD, has no closure to be biased",
          b.realizations, fmt::join(each, "; "));
    }
    out << "\n";
  }
  return out.str();
}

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
  j["model_choice"] = d.model_choice;
  j["ties"] = ties_json(d);
  j["rejected_effects"] = rejected_json(d);
  j["unexplained_residual"] = d.unexplained.has_value();
  if (d.unexplained) j["unexplained_residual_details"] = unexplained_json(*d.unexplained);
  j["partial_effects"] = d.partial_effects;
  if (d.partial_fit)
    j["partial_fit"] = {{"fitted", fitted_json(*d.partial_fit)},
                        {"chi2_per_dof", d.partial_fit->chi2_per_dof},
                        {"rms_relative_error", d.partial_fit->rms_relative_error}};
  if (d.closure_bias) j["closure_bias"] = closure_bias_json(*d.closure_bias);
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
  md << "# roughgas fit: " << data.path << "\n\n";
  if (const std::string w = warnings_text(d); !w.empty()) md << "```\n" << w << "```\n\n";
  md << "Source: " << data.source << "\n\n";
  md << "Model: " << d.baseline.model << " (" << d.model_choice
     << "). Free parameters fitted by weighted least squares (GSL multifit_nlinear)"
     << (d.baseline.verification.done
             ? "; the candidates and the reference they are ranked against by generalized least "
               "squares on the current ensemble's correction (the BIC's own chi2)"
             : "")
     << ".\n\n";
  md << "| fit | parameters | chi2/dof | rms relative error | BIC |\n|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const FitResult& r) {
    std::string ps;
    for (const auto& p : r.fitted) ps += fmt::format("{} = {:.4g} +- {:.2g}; ", p.key, p.value, p.sigma);
    md << fmt::format("| {} | {} | {:.2f} | {:.3f} | {:.1f} |\n", name, ps, r.chi2_per_dof, r.rms_relative_error,
                      r.bic);
  };
  row("baseline", d.baseline);
  for (std::size_t i = 0; i < d.candidates.size(); ++i) row("+ " + d.candidate_effects[i], d.candidates[i]);
  md << "\nSelected effects: "
     << (d.selected_effects.empty() ? std::string("none") : fmt::format("{}", fmt::join(d.selected_effects, ", ")))
     << fmt::format(". Error before: {:.3f}, after: {:.3f}.\n\n", d.baseline.rms_relative_error,
                    d.final_fit.rms_relative_error);
  md << "| observable | runs z (before -> after) | lag-1 autocorrelation | trend d ln(model/data)/d ln t (t stat) | "
        "systematic |\n|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < d.baseline.structure.size(); ++i) {
    const auto& b = d.baseline.structure[i];
    const auto& a = d.final_fit.structure[i];
    md << fmt::format("| {} | {:.2f} -> {:.2f} | {:.2f} -> {:.2f} | {:.3f} ({:.1f}) -> {:.3f} ({:.1f}) | {} -> {} |\n",
                      b.observable, b.runs_z, a.runs_z, b.lag1_autocorrelation, a.lag1_autocorrelation,
                      b.log_trend_slope, b.log_trend_t, a.log_trend_slope, a.log_trend_t, b.systematic ? "yes" : "no",
                      a.systematic ? "yes" : "no");
  }
  if (d.baseline.verification.done)
    md << fmt::format(
        "\nThe {} fits are the kinetic theory times the ensemble's correction measured at (within a third of a "
        "sigma of) the fitted values, {} realizations (output space mapping). A fresh ensemble at the fitted "
        "values gives: baseline chi2/dof {:.2f}, rms {:.3f}; final chi2/dof {:.2f}, rms {:.3f} (its own finite-N "
        "noise added). The BIC counts the ensemble's time-correlated noise between the {} points (generalized chi2, "
        "baseline {:.1f} "
        "against its weighted chi2 {:.1f}).\n",
        d.baseline.model, d.baseline.correction.realizations, d.baseline.verification.chi2_per_dof,
        d.baseline.verification.rms_relative_error, d.final_fit.verification.chi2_per_dof,
        d.final_fit.verification.rms_relative_error, d.baseline.points, d.baseline.generalized_chi2, d.baseline.chi2);
  md << "\n## Plausibility of the fitted values\n\n" << plausibility(d) << "\n![fit](fit.png)\n";
  write_text_file((fs::path(directory) / "report.md").string(), md.str());
}

std::string effect_library_text() {
  std::ostringstream out;
  for (const auto& e : effect_library()) {
    out << e.name << ": " << e.summary << "\n  source: " << e.citation << "\n  theory: " << e.theory_face
        << "\n  dem: " << (e.dem_face.empty() ? "none" : e.dem_face)
        << "\n  edmd: " << (e.edmd_face.empty() ? "none" : e.edmd_face) << "\n";
    for (const auto& p : e.parameters)
      out << fmt::format("    {} [{}] default {} in [{}, {}]: {}\n", p.name, p.unit, p.default_value, p.minimum,
                         p.maximum, p.meaning);
  }
  return out.str();
}

}  // namespace roughgas::compare
