#include "fit/least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>

#include "core/effects.hpp"
#include "fit/candidates.hpp"

namespace roughgas::fit {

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

namespace {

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
  // A prediction that is not a number is a point where the model cannot run (a drawn Newton
  // drag's baseline at E_R0 = 1e-10 left every candidate's BIC NaN, which never ranks).
  if (!z.allFinite()) z.setConstant(kUnrunnable);
  for (Eigen::Index i = 0; i < z.size(); ++i) gsl_vector_set(f, static_cast<std::size_t>(i), z(i));
  return GSL_SUCCESS;
}

}  // namespace

FitResult evaluate(const Problem& p, const std::vector<FittedParameter>& fitted) {
  FitResult r;
  r.model = p.options.model.value_or(Model::theory);  // options not yet resolved fit the theory alone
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
  // A fit the model cannot evaluate ranks last, not nowhere (NaN compares false both ways).
  if (!std::isfinite(r.chi2) || !std::isfinite(r.bic)) r.chi2 = r.chi2_per_dof = r.bic = kInf;
  return r;
}

// One least-squares fit of the theory (times `correction`, when given), by `estimator`.
FitResult fit_surrogate(const Scenario& scenario, const MeasuredData& data, const std::vector<std::string>& effects,
                        const FitOptions& options, const EnsembleCorrection* correction, Estimator estimator) {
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
  if (std::any_of(p.base.effects.begin(), p.base.effects.end(),
                  [](const EffectSpec& e) { return find_effect(e.name)->replaces_normal_restitution; }))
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
                        const EnsembleCorrection* correction, Estimator estimator, const std::string& label) {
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

}  // namespace roughgas::fit
