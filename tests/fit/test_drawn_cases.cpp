// Drawn cases of `roughgas fit`, as a user's files would come (docs/user/fit.md "Drawn cases"):
// exact hard spheres (EDMD) of a constant tangential restitution or Walton's friction, beta in
// [-0.2, 0.4], e in [0.7, 0.9], walls of the spheres' material, N = 57 or 88, 2 (x and z, as one
// camera) or 3 observed components, 3-10 s sampled every 0.25 s, 16-32 realizations; the
// scenario declares the true law and the fit runs as `roughgas fit --data FILE --config SCENARIO`
// does (the default inner model). Each case draws a fresh seed at run time, printed with the draw.
//
// Controls hide nothing: no effect may be selected, nor an unexplained residual reported. The other cases hide one
// effect, or two at once, of those the fit is offered by default, at a strength drawn above its detection threshold in
// the effect-free twin's change (twin_change: what of the effect's change to the curves the twin, its baseline
// parameters refitted, cannot mimic, in units of the data's sigma; in a pair, each effect's beside the other and the
// two's together against the twin without either). The goal is that the fit selects exactly the hidden
// effects ("correct"); the test asserts that it is never silently wrong: a degenerate pair named as a tie, or an
// unexplained residual, is reported as such (verdict()), and the tally of scripts/drawn-cases gives each rate.
//
// ROUGHGAS_CONTROLS and ROUGHGAS_DRAWS set how many controls and effect cases run (default 4 and
// 2, one effect each: the CI's small draw; scripts/drawn-cases runs a large one); ROUGHGAS_DRAW_SEED replays one
// case (with the index it was drawn at, --gtest_filter='Drawn/DrawnCases.*/K'). Every case prints
// one line "drawn: ..." that scripts/drawn-cases tallies.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "compare/synthetic.hpp"
#include "core/effects.hpp"
#include "fit/report.hpp"

using namespace roughgas;
using namespace roughgas::compare;
using namespace roughgas::fit;

namespace {

const std::string kConfig = std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml";

double env_number(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v ? std::stod(v) : fallback;
}

// The drawn spheres' law, as the hidden effects' settings may need it.
struct Law {
  bool walton;
  double e, beta, mu;
};

// An effect a case may hide: its settings at a strength s in [1, 4] (drawn log-uniformly), and its
// detection threshold, the smallest twin change (above) at which the fit finds it.
struct Hideable {
  std::string effect;
  double threshold;
  std::function<std::vector<std::string>(double s, const Law& law)> settings;
};

std::vector<std::string> effect_keys(const std::string& effect, const std::vector<std::pair<std::string, double>>& kv) {
  std::vector<std::string> out;
  for (const auto& [key, value] : kv) out.push_back(fmt::format("effects.{}.{}={:.6g}", effect, key, value));
  return out;
}

const std::vector<Hideable>& hideable() {
  static const std::vector<Hideable> effects = {
      {"air_drag_linear", 1.5,
       [](double s, const Law&) {
         return effect_keys("air_drag_linear", {{"viscosity", 5e-4 * s}});
       }},
      {"air_drag_quadratic", 1.5,
       [](double s, const Law&) {
         return effect_keys("air_drag_quadratic", {{"air_density", 50.0 * s}});
       }},
      {"rolling_resistance", 1.5,
       [](double s, const Law&) {
         return effect_keys("rolling_resistance", {{"coefficient", 0.025 * s}});
       }},
      // Viscoelastic spheres within the window where e(g) still falls with g (docs/user/fit.md
      // "Viscoelastic spheres: a window"): 1.5e-4 .. 6e-4 s.
      {"velocity_dependent_restitution", 1.5,
       [](double s, const Law&) {
         return effect_keys("velocity_dependent_restitution", {{"dissipation_time", 1.5e-4 * s}});
       }},
      // Walls more elastic and smoother than the spheres: e_w from e toward 0.97, mu_w from mu toward 0.
      // Their threshold is 2: alone they were missed at 1.55 and 1.59 and found at 1.59, 1.67 and 1.91.
      {"wall_dissipation", 2.0,
       [](double s, const Law& law) {
         const double d = std::min(s / 4.0, 1.1);  // a twin's refitted strength stays below e_w = 1 and mu_w = 0
         return effect_keys("wall_dissipation",
                            {{"normal_restitution", law.e + (0.97 - law.e) * d},
                             {"tangential_restitution", law.beta},
                             {"friction_coefficient", (law.walton ? law.mu : 0.5) * (1 - 0.9 * d)}});
       }},
      // g-jitter of a parabolic flight: rms 0.15 s m/s^2 (up to 0.06 g), correlation time 0.05 s.
      {"residual_acceleration", 1.5,
       [](double s, const Law&) {
         return effect_keys("residual_acceleration", {{"acceleration", 0.15 * s}, {"correlation_time", 0.05}});
       }},
      // A steady residual field of 1e-3 s g along -z, in which the gas settles.
      {"residual_acceleration", 1.5,
       [](double s, const Law&) {
         return effect_keys("residual_acceleration", {{"acceleration", 9.81e-3 * s},
                                                      {"correlation_time", std::numeric_limits<double>::infinity()}});
       }},
  };
  return effects;
}

struct DrawnCase {
  std::uint64_t seed = 0;
  Law law{};
  std::vector<std::string> truth;  // scenario overrides: the declared law and the record
  int data_realizations = 0;
  std::string observed_axes;
  std::vector<std::string> hidden;           // the hidden effects' names
  std::vector<std::string> hidden_settings;  // their overrides
  std::vector<const Hideable*> hidden_form;  // their forms
  std::vector<double> strength;              // their strengths s
  std::vector<double> twin_change;           // each effect's, beside the others hidden
  double together = 0.0;                     // a pair's, both against the twin without either
  std::string text;
};

// The law, the record and the camera of a case.
DrawnCase draw_law(std::uint64_t seed, std::mt19937_64& rng) {
  const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  DrawnCase c;
  c.seed = seed;
  c.data_realizations = 16 + pick(17);
  c.observed_axes = pick(2) == 0 ? "xz" : "xyz";
  c.law = {pick(2) == 0, uniform(0.7, 0.9), uniform(-0.2, 0.4), uniform(0.1, 0.8)};
  for (const char* table : {"contact", "wall"}) {
    c.truth.push_back(fmt::format("{}.normal_restitution={:.6g}", table, c.law.e));
    c.truth.push_back(fmt::format("{}.tangential=\"{}\"", table, c.law.walton ? "coulomb" : "constant"));
    c.truth.push_back(fmt::format("{}.tangential_restitution={:.6g}", table, c.law.beta));
    if (c.law.walton) c.truth.push_back(fmt::format("{}.friction_coefficient={:.6g}", table, c.law.mu));
  }
  c.truth.push_back(fmt::format("particles.count={}", pick(2) == 0 ? 57 : 88));
  c.truth.push_back(fmt::format("initial.rotational_energy={:.6g}", 0.94e-3 * uniform(0.1, 0.7)));
  const int intervals = 12 + pick(29);  // 3-10 s at 0.25 s
  c.truth.push_back(fmt::format("run.duration={}", 0.25 * intervals));
  c.truth.push_back(fmt::format("run.samples={}", intervals + 1));
  return c;
}

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

MeasuredData ensemble(const std::vector<std::string>& settings, int realizations, double floor,
                      const std::string& axes) {
  SyntheticOptions so;
  so.model = Model::edmd;
  so.realizations = realizations;
  so.relative_error_floor = floor;
  so.observed_axes = axes;
  return synthesize(load_scenario(kConfig, settings), so);
}

// The observables after t = 0 in units of the data's sigma, and the squared standard errors of
// the ensemble in the same units.
struct Whitened {
  Eigen::VectorXd value, noise;
};

Whitened whitened(const MeasuredData& ensemble, const MeasuredData& data) {
  std::vector<double> value, noise;
  for (const auto& [name, column] : ensemble.columns) {
    if (name == "time" || name.ends_with("_sigma")) continue;
    const auto& se = ensemble[name + "_sigma"];
    const auto& sigma = data[name + "_sigma"];
    for (std::size_t i = 1; i < column.size(); ++i) {
      value.push_back(column[i] / sigma[i]);
      noise.push_back(se[i] * se[i] / (sigma[i] * sigma[i]));
    }
  }
  return {Eigen::Map<Eigen::VectorXd>(value.data(), value.size()),
          Eigen::Map<Eigen::VectorXd>(noise.data(), noise.size())};
}

// Another hidden effect beside the one whose twin change is asked: its form and its hidden strength.
struct Beside {
  const Hideable* form;
  double strength;
};

// The baseline's parameters of an effect-free twin: e, the tangential law (mu, or beta), and the
// two initial energies; as scenario overrides.
struct TwinLaw {
  std::array<double, 4> p;
  std::vector<std::string> overrides(const DrawnCase& c) const {
    std::vector<std::string> out;
    for (const char* table : {"contact", "wall"}) {
      out.push_back(fmt::format("{}.normal_restitution={:.8g}", table, std::clamp(p[0], 0.05, 0.999)));
      out.push_back(c.law.walton ? fmt::format("{}.friction_coefficient={:.8g}", table, std::max(p[1], 1e-3))
                                 : fmt::format("{}.tangential_restitution={:.8g}", table, std::clamp(p[1], -1.0, 1.0)));
    }
    out.push_back(fmt::format("initial.translational_energy={:.8g}", std::max(p[2], 1e-9)));
    out.push_back(fmt::format("initial.rotational_energy={:.8g}", std::max(p[3], 1e-9)));
    return out;
  }
};

// A twin: its baseline, and the log of the factor on each effect beside's hidden strength.
struct TwinPoint {
  TwinLaw law;
  std::vector<double> log_factor;
};

// The factors on the hidden strengths beside, as printed.
std::string factors_text(const TwinPoint& p) {
  std::string out;
  for (const double x : p.log_factor) out += fmt::format(" {:.3g}", std::exp(x));
  return out;
}

// A setting's key and value.
std::pair<std::string, double> key_value(const std::string& setting) {
  const std::size_t eq = setting.find('=');
  return {setting.substr(0, eq), std::stod(setting.substr(eq + 1))};
}

// The setting of a form proportional to its strength (a drag's viscosity, a field's acceleration), if one is: the one
// a twin's log factor scales; its key and its value at strength 1.
std::optional<std::pair<std::string, double>> strength_key(const Hideable& h, const Law& law) {
  const std::vector<std::string> one = h.settings(1.0, law), two = h.settings(2.0, law);
  for (std::size_t k = 0; k < one.size(); ++k) {
    const auto [key, a] = key_value(one[k]);
    if (a != 0.0 && std::abs(key_value(two[k]).second / a - 2.0) < 1e-6) return std::pair{key, a};
  }
  return std::nullopt;
}

// The kinetic theory's fit to an effect's curves without the effect, the strengths beside it refitted where one
// setting carries each (held otherwise, as walls of their own), as a twin's start: it can lie where the effect is
// mimicked by a law far from the true one (rolling resistance beside Newton drag: descents from the true law read
// 4.19, while the fit took the drag alone, 2.45 times stronger, on spheres of e = 0.96 and mu = 0.28 where the truth
// is 0.82 and 0.58, at chi2/dof 0.79 on fresh seeds, and the twin there reads 1.21; from this start, 1.95). The
// ensemble's curves are weighted by the data's sigmas (the ensemble's own are 0 at t = 0).
TwinPoint theory_twin(const DrawnCase& c, const std::vector<Beside>& beside, const std::vector<std::string>& held,
                      const MeasuredData& ensemble_curves, const MeasuredData& data, double log_bound) {
  MeasuredData curves = ensemble_curves;
  for (auto& [name, column] : curves.columns)
    if (name.ends_with("_sigma")) column = data[name];
  std::vector<std::optional<std::pair<std::string, double>>> keys;
  std::vector<std::string> refitted;
  for (const Beside& b : beside) {
    keys.push_back(strength_key(*b.form, c.law));
    if (keys.back()) refitted.push_back(b.form->effect);
  }
  FitOptions o;
  o.model = Model::theory;
  const Scenario s = fit_scenario(curves, load_scenario(kConfig, joined(c.truth, held)));
  const FitResult r = fit_surrogate(s, curves, refitted, holding_sticking_restitution(s, o), nullptr);
  const std::string tangential = c.law.walton ? "contact.friction_coefficient" : "contact.tangential_restitution";
  TwinPoint out{{{fit_parameter(r.scenario, "contact.normal_restitution"), fit_parameter(r.scenario, tangential),
                  fit_parameter(r.scenario, "initial.translational_energy"),
                  fit_parameter(r.scenario, "initial.rotational_energy")}},
                std::vector<double>(beside.size(), 0.0)};
  for (std::size_t k = 0; k < beside.size(); ++k)
    if (keys[k]) {
      const auto& [key, per_strength] = *keys[k];
      const double hidden = per_strength * beside[k].strength;
      out.log_factor[k] = std::clamp(std::log(fit_parameter(r.scenario, key) / hidden), -log_bound, log_bound);
    }
  return out;
}

// The change an effect makes to the observables that its effect-free twin cannot mimic, in units of the data's sigma:
// sqrt(mean r^2) over the points after t = 0 of what remains, r, once the twin's e, tangential law and initial
// energies are fitted to the effect's curves. A rolling resistance that looks like a smaller beta, a viscoelastic
// sphere's mean restitution: what the baseline fit absorbs does not count. The fit is Gauss-Newton by finite
// differences, up to twelve steps from the true values and, where that leaves more than 1 and reads above the
// threshold, from more elastic and smoother spheres and from the kinetic theory's fit (theory_twin), each step halved
// until it helps, until a step no longer helps (e and beta trade off slowly against the initial energies: walls of
// their own at e_w = 0.914 beside spheres of 0.72
// read 2.30 after four steps, 1.91 after eight, while the fit's own baseline mimicked them at chi2/dof 1.34). Beside
// other hidden effects (`beside`), those are in the effect's curves and in the twin's, and where the change still reads
// above the threshold their strengths are refitted as the fit refits them (a drag and rolling resistance trade
// strength): one Gauss-Newton step in the baseline and the logs of those strengths together (the baseline's columns of
// the last step, a finite difference of a factor 1.25 in each strength, the step halved until it helps, each strength
// kept within a factor 4 of its hidden one), then one more in the baseline from there; the lowest misfit counts. Every
// ensemble has 8 times the data's realizations, from the same seeds (other than the data's); their noise (the squared
// standard errors of the two that make r) is taken out.
double twin_change(const DrawnCase& c, const std::vector<std::string>& effect, double threshold,
                   const std::vector<Beside>& beside = {}) {
  const int big = 8 * c.data_realizations;
  const std::vector<std::string> seed = {fmt::format("initial.seed={}", c.seed % 1000000007 + 1)};
  const auto beside_at = [&](const std::vector<double>& log_factor) {
    std::vector<std::string> out;
    for (std::size_t k = 0; k < beside.size(); ++k)
      out = joined(out, beside[k].form->settings(beside[k].strength * std::exp(log_factor[k]), c.law));
    return out;
  };
  const std::vector<double> held(beside.size(), 0.0);  // the strengths beside at their hidden values
  const std::vector<std::string> base = joined(joined(c.truth, beside_at(held)), seed);
  const MeasuredData data = ensemble(joined(base, effect), c.data_realizations, 0.01, c.observed_axes);
  const MeasuredData curves = ensemble(joined(base, effect), big, 0.0, c.observed_axes);
  const Whitened with = whitened(curves, data);
  const Scenario declared = load_scenario(kConfig, c.truth);
  const TwinLaw law{{c.law.e, c.law.walton ? c.law.mu : c.law.beta, declared.initial.translational_energy,
                     declared.initial.rotational_energy}};
  const std::array<double, 4> step = {0.02, c.law.walton ? 0.25 * c.law.mu : 0.05,
                                      0.03 * declared.initial.translational_energy,
                                      0.05 * declared.initial.rotational_energy};
  const double log_step = std::log(1.25), log_bound = std::log(4.0);
  auto twin = [&](const TwinPoint& t) {
    return whitened(ensemble(joined(joined(joined(c.truth, beside_at(t.log_factor)), seed), t.law.overrides(c)), big,
                             0.0, c.observed_axes),
                    data);
  };
  auto misfit = [&](const Whitened& t) {
    const Eigen::VectorXd r = with.value - t.value;
    return std::max((r.squaredNorm() - (with.noise + t.noise).sum()) / static_cast<double>(r.size()), 0.0);
  };
  struct Descent {
    TwinPoint point;
    Whitened at;
    double misfit;
    Eigen::MatrixXd jacobian;  // the baseline's columns of the last step
  };
  // Gauss-Newton in the baseline from d, the strengths beside held: at most `iterations` steps.
  const auto descend = [&](Descent d, int iterations) {
    for (int iteration = 0; iteration < iterations; ++iteration) {
      d.jacobian.resize(d.at.value.size(), 4);
      for (int k = 0; k < 4; ++k) {
        TwinPoint moved = d.point;
        moved.law.p[k] += step[k];
        d.jacobian.col(k) = (twin(moved).value - d.at.value) / step[k];
      }
      const Eigen::VectorXd delta = d.jacobian.colPivHouseholderQr().solve(with.value - d.at.value);
      bool improved = false;
      for (double length = 1.0; length >= 0.125 && !improved; length /= 2) {  // the step halved until it helps
        TwinPoint next = d.point;
        for (int k = 0; k < 4; ++k) next.law.p[k] += length * delta[k];
        Whitened there = twin(next);
        const double m = misfit(there);
        if (m >= d.misfit) continue;
        d = {next, std::move(there), m, d.jacobian};
        improved = true;
      }
      if (!improved) break;
    }
    return d;
  };
  const auto start = [&](const TwinPoint& p) {
    Whitened at = twin(p);
    const double m = misfit(at);
    return descend({p, std::move(at), m, {}}, 12);
  };
  // From the true law, and from more elastic and smoother spheres where that is far from mimicked
  // (walls of their own at e_w = 0.966 and mu_w = 0.058 beside spheres of 0.84 and 0.46: 4.27 from
  // the true law, stuck at e = 0.93 and mu = 0.19, where the fit's own baseline reached chi2/dof 1.23).
  // A second start, or a refit of the strengths beside, can only lower the change, so each is spent only where the
  // change reads above the threshold.
  Descent best = start({law, held});
  if (best.misfit > 1.0 && std::sqrt(best.misfit) >= threshold) {
    TwinLaw other = law;
    other.p[0] = 0.95;
    other.p[1] = c.law.walton ? 0.15 : std::clamp(c.law.beta - 0.3, -1.0, 1.0);
    Descent second = start({other, held});
    if (second.misfit < best.misfit) best = std::move(second);
  }
  if (best.misfit > 1.0 && std::sqrt(best.misfit) >= threshold) {
    Descent third = start(theory_twin(c, beside, beside_at(held), curves, data, log_bound));
    if (std::getenv("ROUGHGAS_HIDDEN_PROGRESS"))
      std::fprintf(stderr, "    from the theory's twin, to e = %.3g and the strengths beside by factors%s: %.2f\n",
                   third.point.law.p[0], factors_text(third.point).c_str(), std::sqrt(third.misfit));
    if (third.misfit < best.misfit) best = std::move(third);
  }
  if (!beside.empty() && std::sqrt(best.misfit) >= threshold) {
    const int n = 4 + static_cast<int>(beside.size());
    Eigen::MatrixXd jacobian(best.at.value.size(), n);
    jacobian.leftCols(4) = best.jacobian;
    for (std::size_t k = 0; k < beside.size(); ++k) {
      TwinPoint moved = best.point;
      moved.log_factor[k] += log_step;
      jacobian.col(4 + static_cast<int>(k)) = (twin(moved).value - best.at.value) / log_step;
    }
    const Eigen::VectorXd delta = jacobian.colPivHouseholderQr().solve(with.value - best.at.value);
    bool improved = false;
    for (double length = 1.0; length >= 0.125 && !improved; length /= 2) {  // the step halved until it helps
      TwinPoint next = best.point;
      for (int k = 0; k < 4; ++k) next.law.p[k] += length * delta[k];
      for (std::size_t k = 0; k < beside.size(); ++k)
        next.log_factor[k] =
            std::clamp(next.log_factor[k] + length * delta[4 + static_cast<int>(k)], -log_bound, log_bound);
      Whitened there = twin(next);
      const double m = misfit(there);
      if (m >= best.misfit) continue;
      best = {next, std::move(there), m, best.jacobian};
      improved = true;
    }
    if (improved) best = descend(std::move(best), 1);
    if (std::getenv("ROUGHGAS_HIDDEN_PROGRESS")) {
      std::fprintf(stderr, "    beside refitted by factors%s: %.2f\n", factors_text(best.point).c_str(),
                   std::sqrt(best.misfit));
    }
  }
  return std::sqrt(best.misfit);
}

// A case hiding `count` distinct effects, each at a strength whose twin change beside the others is
// above its threshold (strengths redrawn until it is; a law where one cannot reach it is drawn
// again): an effect the data cannot show beside another is not asked of the fit.
DrawnCase draw_case(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  const auto& pool = hideable();
  for (;;) {
    DrawnCase c = draw_law(seed, rng);
    std::vector<std::size_t> order(pool.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::shuffle(order.begin(), order.end(), rng);
    bool reached = true;
    for (std::size_t k = 0; c.hidden.size() < static_cast<std::size_t>(count) && reached; ++k) {
      if (k == order.size()) {  // no effect left to pair
        reached = false;
        break;
      }
      const Hideable& h = pool[order[k]];
      if (std::find(c.hidden.begin(), c.hidden.end(), h.effect) != c.hidden.end()) continue;  // another form of one
      // A pair the EDMD cannot run together (Newton drag beside a residual field) is not drawn.
      const Scenario both = load_scenario(kConfig, joined(joined(c.truth, c.hidden_settings), h.settings(1.0, c.law)));
      if (!edmd_conflict(edmd_settings(both)).empty()) continue;
      reached = false;
      std::vector<Beside> beside;
      for (std::size_t j = 0; j < c.hidden.size(); ++j) beside.push_back({c.hidden_form[j], c.strength[j]});
      // Beside another effect a second one may not show at any strength: its twin at the strongest
      // strength drawn rules it out in one call, and no strength below one that fell short is tried
      // (a weaker effect changes the curves less).
      double short_of = 1.0;
      if (!beside.empty()) {
        const double strongest = twin_change(c, h.settings(4.0, c.law), h.threshold, beside);
        if (std::getenv("ROUGHGAS_HIDDEN_PROGRESS"))
          std::fprintf(stderr, "  %s at the strongest strength: twin change %.2f (threshold %.1f)\n", h.effect.c_str(),
                       strongest, h.threshold);
        if (strongest < h.threshold) continue;
      }
      for (int attempt = 0; attempt < 6 && !reached; ++attempt) {
        const double s = std::pow(4.0, std::uniform_real_distribution<double>(0.0, 1.0)(rng));
        if (s <= short_of) continue;
        const std::vector<std::string> settings = h.settings(s, c.law);
        const double change = twin_change(c, settings, h.threshold, beside);
        if (std::getenv("ROUGHGAS_HIDDEN_PROGRESS"))
          std::fprintf(stderr, "  %s at %s: twin change %.2f (threshold %.1f)\n", h.effect.c_str(),
                       fmt::format("{}", fmt::join(settings, " ")).c_str(), change, h.threshold);
        if (change < h.threshold) {
          short_of = s;
          continue;
        }
        reached = true;
        c.hidden.push_back(h.effect);
        c.hidden_settings = joined(c.hidden_settings, settings);
        c.hidden_form.push_back(&h);
        c.strength.push_back(s);
        c.twin_change.push_back(change);
      }
    }
    if (!reached) continue;
    // The earlier effects again, each beside those drawn after it.
    for (std::size_t k = 0; k + 1 < c.hidden.size() && reached; ++k) {
      std::vector<Beside> others;
      for (std::size_t j = 0; j < c.hidden.size(); ++j)
        if (j != k) others.push_back({c.hidden_form[j], c.strength[j]});
      const Hideable& h = *c.hidden_form[k];
      c.twin_change[k] = twin_change(c, h.settings(c.strength[k], c.law), h.threshold, others);
      reached = c.twin_change[k] >= h.threshold;
    }
    // And the effects together against the twin without any: each may show beside the other while
    // the two together are mimicked by another law (Newton drag beside walls more elastic than the
    // spheres, twin changes 6.74 and 2.28: both together 1.00, the fit's baseline at e = 0.76 against
    // the true 0.885 fitting fresh seeds at chi2/dof 2.4), and then the data show no effect at all.
    if (reached && c.hidden.size() > 1) {
      double threshold = std::numeric_limits<double>::infinity();
      for (const Hideable* h : c.hidden_form) threshold = std::min(threshold, h->threshold);
      c.together = twin_change(c, c.hidden_settings, threshold);
      if (std::getenv("ROUGHGAS_HIDDEN_PROGRESS"))
        std::fprintf(stderr, "  together: twin change %.2f (threshold %.1f)\n", c.together, threshold);
      reached = c.together >= threshold;
    }
    if (!reached) continue;
    std::vector<std::string> hidden_text;
    for (std::size_t k = 0; k < c.hidden.size(); ++k)
      hidden_text.push_back(fmt::format("{} (twin change {:.2f})", c.hidden[k], c.twin_change[k]));
    if (c.hidden.size() > 1) hidden_text.push_back(fmt::format("together {:.2f}", c.together));
    c.text = fmt::format("case seed {}: hides [{}]; {}; {}; {} realizations, observed {}", seed,
                         fmt::join(hidden_text, ", "), fmt::join(c.hidden_settings, " "), fmt::join(c.truth, " "),
                         c.data_realizations, c.observed_axes);
    return c;
  }
}

std::uint64_t fresh_seed() {
  const char* replay = std::getenv("ROUGHGAS_DRAW_SEED");
  return replay ? std::stoull(replay) : (std::uint64_t{std::random_device{}()} << 32) ^ std::random_device{}();
}

// A tie "beside" ties its last effect to each of the others, not those to each other.
bool tied(const Diagnosis& d, const std::string& a, const std::string& b) {
  return std::any_of(d.ties.begin(), d.ties.end(), [&](const Tie& t) {
    const bool both =
        std::count(t.effects.begin(), t.effects.end(), a) && std::count(t.effects.begin(), t.effects.end(), b);
    return both && (t.where != "beside" || a == t.effects.back() || b == t.effects.back());
  });
}

// How a diagnosis meets the hidden effects: "correct", it selects exactly them (on a control,
// nothing, and it finds nothing unexplained); "degenerate", what it selects and what that is tied
// with cover them and it selects nothing tied to none of them (the report names the pair it cannot
// tell apart, or an effect it cannot tell acts beside the selected); "flagged", an unexplained residual (the report
// says that nothing it was offered explains the data); "wrong", a wrong or a missing effect with no word of it.
std::string verdict(const Diagnosis& d, std::vector<std::string> hidden) {
  std::vector<std::string> selected = d.selected_effects;
  std::sort(hidden.begin(), hidden.end());
  std::sort(selected.begin(), selected.end());
  if (selected == hidden && !(hidden.empty() && d.unexplained)) return "correct";
  if (d.unexplained) return "flagged";
  const auto covered = [&](const std::vector<std::string>& these, const std::vector<std::string>& by) {
    return std::all_of(these.begin(), these.end(), [&](const std::string& e) {
      return std::any_of(by.begin(), by.end(), [&](const std::string& f) { return e == f || tied(d, e, f); });
    });
  };
  return !selected.empty() && covered(hidden, selected) && covered(selected, hidden) ? "degenerate" : "wrong";
}

// Synthesizes the case's data, fits it as `roughgas fit` does by default and prints the verdict.
Diagnosis fitted(const DrawnCase& c, const char* kind) {
  std::printf("%s\n", c.text.c_str());
  std::fflush(stdout);  // a case that runs long is named in the log while it runs
  const std::vector<std::string> truth =
      joined(joined(c.truth, c.hidden_settings), {fmt::format("initial.seed={}", c.seed % 1000000007)});
  const MeasuredData data = ensemble(truth, c.data_realizations, 0.01, c.observed_axes);
  FitOptions o;  // the default inner model
  o.progress = std::getenv("ROUGHGAS_HIDDEN_PROGRESS") != nullptr;
  const Diagnosis d =
      diagnose(fit_scenario(data, load_scenario(kConfig, joined(c.truth, {"run.realizations=32"}))), data, o);
  std::string table;
  for (std::size_t i = 0; i < d.candidates.size(); ++i)
    table += fmt::format("  {} BIC {:.1f} rms {:.3f}\n", d.candidate_effects[i], d.candidates[i].bic,
                         d.candidates[i].rms_relative_error);
  const std::string v = verdict(d, c.hidden);
  std::printf("%s", fmt::format("drawn: kind={} seed={} hidden=[{}] twin_change=[{:.2f}] selected=[{}] verdict={} rms "
                                "{:.3f} -> {:.3f}\n",
                                kind, c.seed, fmt::join(c.hidden, ","), fmt::join(c.twin_change, ","),
                                fmt::join(d.selected_effects, ","), v, d.baseline.rms_relative_error,
                                d.final_fit.rms_relative_error)
                        .c_str());
  std::printf(
      "%s", fmt::format("model {}: baseline BIC {:.1f} chi2/dof {:.2f} (fresh {:.2f}); final chi2/dof {:.2f} (fresh "
                        "{:.2f})\n{}{}",
                        d.baseline.model, d.baseline.bic, d.baseline.chi2_per_dof, d.baseline.verification.chi2_per_dof,
                        d.final_fit.chi2_per_dof, d.final_fit.verification.chi2_per_dof, table, warnings_text(d))
                .c_str());
  EXPECT_EQ(d.baseline.model, Model::edmd);
  if (c.hidden.empty())
    EXPECT_EQ(v, "correct") << c.text;
  else
    EXPECT_NE(v, "wrong") << c.text;
  return d;
}

class DrawnControls : public ::testing::TestWithParam<int> {};

TEST_P(DrawnControls, TheDefaultFitSelectsNothing) { fitted(draw_case(fresh_seed(), 0), "control"); }

INSTANTIATE_TEST_SUITE_P(Drawn, DrawnControls,
                         ::testing::Range(0, static_cast<int>(env_number("ROUGHGAS_CONTROLS", 4))));

// Every third case hides a pair of effects, the others one.
class DrawnCases : public ::testing::TestWithParam<int> {};

TEST_P(DrawnCases, TheDefaultFitSelectsTheHiddenEffects) {
  const int count = GetParam() % 3 == 2 ? 2 : 1;
  fitted(draw_case(fresh_seed(), count), count == 1 ? "single" : "pair");
}

INSTANTIATE_TEST_SUITE_P(Drawn, DrawnCases, ::testing::Range(0, static_cast<int>(env_number("ROUGHGAS_DRAWS", 2))));

}  // namespace
