#include "fit/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "compare/comparison.hpp"
#include "core/effects.hpp"
#include "core/files.hpp"

namespace roughgas::fit {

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

// What the library says of an effect's fitted parameter (EffectParameter::plausibility).
std::string effect_note(const std::string& effect, const std::string& parameter, double value, const Scenario& s) {
  const EffectSpec* spec = s.effect(effect);
  if (const EffectInfo* info = find_effect(effect); info && spec)
    for (const auto& par : info->parameters)
      if (par.name == parameter && par.plausibility) return par.plausibility(value, *spec, s);
  return {};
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
      else if (const auto [effect, parameter] = effect_key(p.key); !effect.empty())
        note = effect_note(effect, parameter, v, r->scenario);
      if (!note.empty()) out << fmt::format("- {} {} = {:.4g}: {}\n", which, p.key, v, note);
    }
  }
  const std::string text = out.str();
  return text.empty() ? "Nothing to remark.\n" : text;
}

nlohmann::json ties_json(const Diagnosis& d) {
  nlohmann::json j = nlohmann::json::array();
  for (const Tie& t : d.ties) {
    nlohmann::json apart = nlohmann::json::array();
    for (const Separation& p : t.separations)
      apart.push_back({{"effect", p.effect},
                       {"chi2", p.chi2},
                       {"observable", p.observable},
                       {"observable_chi2", p.observable_chi2},
                       {"more_data", p.more_data}});
    j.push_back({{"effects", t.effects},
                 {"bic", t.bic},
                 {"rms_relative_error", t.rms_relative_error},
                 {"reference_bic", t.reference_bic},
                 {"where", t.where},
                 {"separations", apart}});
  }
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

// The BIC of an effect's first-round fit alone on top of the baseline.
double alone_bic(const Diagnosis& d, const std::string& effect) {
  const auto at = std::find(d.candidate_effects.begin(), d.candidate_effects.end(), effect);
  return d.candidates.at(static_cast<std::size_t>(at - d.candidate_effects.begin())).bic;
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
    const std::vector<std::string> others(t.effects.begin(), t.effects.end() - 1);
    std::vector<std::string> each;
    for (std::size_t i = 0; i < t.effects.size(); ++i)
      each.push_back(t.where == "ranking"
                         ? fmt::format("{} (BIC {:.1f}, rms {:.3f})", t.effects[i], t.bic[i], t.rms_relative_error[i])
                         : t.effects[i]);
    if (t.where == "ranking")
      out << fmt::format("TIE: the data cannot tell apart {} (the model without them: BIC {:.1f}); {} is kept\n",
                         fmt::join(each, ", "), t.reference_bic, t.effects.front());
    else if (t.where == "exchange")
      out << fmt::format(
          "TIE: {} in place of {} fits the data as well (BIC {:.1f} against {:.1f}); the data cannot tell them "
          "apart; {} is kept\n",
          t.effects[1], t.effects[0], t.bic[1], t.bic[0], t.effects[0]);
    else if (t.where == "beside")
      out << fmt::format(
          "TIE: the data cannot tell whether {} acts beside {}: alone it lowered the BIC to {:.1f} from {:.1f}, "
          "beside {} only to {:.1f} from {:.1f}\n",
          t.effects.back(), fmt::join(others, ", "), alone_bic(d, t.effects.back()), t.reference_bic,
          others.size() == 1 ? "it" : "them", t.bic[1], t.bic[0]);
    else
      out << fmt::format(
          "TIE: {} was selected, but beside {} it does not earn its place (BIC {:.1f} without it, {:.1f} "
          "with it); the data cannot tell them apart\n",
          t.effects.back(), fmt::join(others, ", "), t.bic[0], t.bic[1]);
    for (const Separation& p : t.separations)
      out << fmt::format(
          "  {} against {}: their fits differ by chi2 {:.1f} over the data's sigmas, most in {} ({:.1f}); {}\n",
          t.where == "beside" ? "without it" : t.effects.front(), t.where == "beside" ? "with it" : p.effect, p.chi2,
          p.observable, p.observable_chi2,
          p.more_data > 1.0
              ? fmt::format("about {:.1f} times the realizations would tell them apart", p.more_data)
              : std::string("more than the selection threshold, yet they fit the data alike: where they part, "
                            "the data lie between them"));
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

nlohmann::json diagnosis_json(const Diagnosis& d) {
  nlohmann::json j;
  j["baseline"] = {{"model", model_name(d.baseline.model)},
                   {"fitted", fitted_json(d.baseline)},
                   {"chi2_per_dof", d.baseline.chi2_per_dof},
                   {"rms_relative_error", d.baseline.rms_relative_error}};
  j["candidate_reference_bic"] = d.candidate_reference_bic;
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
  return j;
}

namespace {

// curves.json's content: data, baseline and final model, residuals, for the plots.
nlohmann::json curves_json(const Diagnosis& d, const MeasuredData& data) {
  nlohmann::json curves;
  curves["time"] = data.time();
  for (const auto& [name, values] : data.columns) curves["data"][name] = values;
  curves["baseline"] = d.baseline.prediction;
  curves["final"] = d.final_fit.prediction;
  curves["residual_before"] = d.baseline.residual;
  curves["residual_after"] = d.final_fit.residual;
  curves["selected_effects"] = d.selected_effects;
  return curves;
}

// report.md: the warnings first, the fits' table, the residual tests, the plausibility notes.
std::string report_markdown(const Diagnosis& d, const MeasuredData& data) {
  std::ostringstream md;
  md << "# roughgas fit: " << data.path << "\n\n";
  if (const std::string w = warnings_text(d); !w.empty()) md << "```\n" << w << "```\n\n";
  md << "Source: " << data.source << "\n\n";
  md << "Model: " << model_name(d.baseline.model) << " (" << d.model_choice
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
  return md.str();
}

}  // namespace

void write_diagnosis(const Diagnosis& d, const MeasuredData& data, const std::string& directory,
                     const std::string& python) {
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  write_file((fs::path(directory) / "diagnosis.json").string(), diagnosis_json(d).dump(2) + "\n");
  write_file((fs::path(directory) / "curves.json").string(), curves_json(d, data).dump() + "\n");
  const std::string script = (fs::path(ROUGHGAS_SOURCE_DIR) / "fit" / "fit_plots.py").string();
  run_plot_script(python, script, directory);
  write_file((fs::path(directory) / "report.md").string(), report_markdown(d, data));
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

}  // namespace roughgas::fit
