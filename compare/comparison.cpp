#include "compare/comparison.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "compare/models.hpp"
#include "compare/observables.hpp"
#include "core/ensemble.hpp"
#include "core/error.hpp"
#include "core/observables.hpp"
#include "core/species.hpp"
#include "core/stop.hpp"
#include "core/watchdog.hpp"

namespace roughgas::compare {

std::map<std::string, std::vector<double>> named_observables(const Series& s, const MeasuredData* data) {
  std::map<std::string, std::vector<double>> o;
  for (const ObservableInfo& ob : observable_library()) {
    o[ob.name] = s.*ob.total;
    if (!ob.components) continue;
    for (int a = 0; a < 3; ++a) {
      auto& part = o[ob.component_name(a)];
      for (const Eigen::Vector3d& c : s.*ob.components) part.push_back(c[a]);
    }
    if (!data) continue;
    // The model's energy in the components the experiment observed.
    std::vector<double> sum(s.time.size(), 0.0);
    for (int a : (data->*ob.observed_axes)())
      for (std::size_t i = 0; i < sum.size(); ++i) sum[i] += o[ob.component_name(a)][i];
    o[ob.observed_name()] = sum;
  }
  return o;
}

namespace {

// The DEM's sensor particles' intervals, detected and true, over the realizations.
SensorIntervals sensor_intervals(const Scenario& s, const std::vector<Series>& runs,
                                 const std::vector<std::vector<ParticleCollision>>& detected) {
  IntervalSelection selection = interval_selection(s);
  selection.particles = sensor_particles(s);
  SensorIntervals out;
  out.particles = static_cast<int>(selection.particles.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::vector<ParticleCollision> truth = particle_collisions(runs[k].collision_log);
    const auto d = collision_intervals(detected[k], s.particles.count, selection);
    const auto t = collision_intervals(truth, s.particles.count, selection);
    out.detected.insert(out.detected.end(), d.begin(), d.end());
    out.truth.insert(out.truth.end(), t.begin(), t.end());
    out.detected_collisions += selected_collisions(detected[k], selection);
    out.true_collisions += selected_collisions(truth, selection);
  }
  return out;
}

double interpolate_loglog(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (x <= t.front()) return y.front();
  if (x >= t.back()) return y.back();
  const std::size_t k = std::upper_bound(t.begin(), t.end(), x) - t.begin();
  const double t0 = t[k - 1], t1 = t[k];
  if (t0 > 0 && y[k - 1] > 0 && y[k] > 0) {
    const double w = std::log(x / t0) / std::log(t1 / t0);
    return std::exp((1 - w) * std::log(y[k - 1]) + w * std::log(y[k]));
  }
  const double w = (x - t0) / (t1 - t0);
  return (1 - w) * y[k - 1] + w * y[k];
}

}  // namespace

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (x <= t.front()) return y.front();
  if (x >= t.back()) return y.back();
  const std::size_t k = std::upper_bound(t.begin(), t.end(), x) - t.begin();
  const double w = (x - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - w) * y[k - 1] + w * y[k];
}

Ensemble run_ensemble(const Scenario& s, Model model, int realizations, bool show_progress) {
  const int count = model_info(model).deterministic ? 1 : realizations;
  // A realization's bytes: its series, then whether its sensors' collisions follow and those.
  auto work = [&](int k) {
    ModelRun run = model_runner(model).run(s, {.realization = static_cast<std::uint64_t>(k), .checkpoint = {}});
    ensemble::Packer p;
    pack_series(p, run.series);
    const bool sensed = s.compare.compares_intervals() && run.sensor_collisions;
    p.put<char>(sensed);
    if (sensed)
      for (const ParticleCollision& c : run.sensor_collisions()) {
        p.put(c.time);
        p.put(c.particle);
      }
    return p.take();
  };
  const auto start = std::chrono::steady_clock::now();
  const std::vector<ensemble::Outcome> outcomes =
      ensemble::run(count, work, fmt::format("{} {} ({} realizations)", model, s.name, count), show_progress);
  throw_if_stop_requested();  // a signal cuts the realizations at different samples: no ensemble of them
  Ensemble e;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const ensemble::Outcome& o = outcomes[k];
    if (o.alarmed) throw WatchdogAlarm(fmt::format("{} on '{}', realization {}: {}", model, s.source, k, o.error), {});
    if (!o.error.empty()) throw InputError(fmt::format("{} on '{}': {}", model, s.source, o.error));
    ensemble::Unpacker u(o.result);
    e.series.push_back(unpack_series(u));
    std::vector<ParticleCollision>& detected = e.detected.emplace_back();
    e.sensed = u.get<char>() != 0;  // every realization alike: a scenario's sensors do not depend on it
    while (e.sensed && !u.done()) detected.push_back({u.get<double>(), u.get<int>()});
  }
  e.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

ModelResult run_model(const Scenario& s, Model model, int realizations, const MeasuredData* data, bool show_progress,
                      bool steady_state) {
  const Ensemble e = run_ensemble(s, model, realizations, show_progress);
  const std::vector<Series>& runs = e.series;
  const int count = static_cast<int>(runs.size());
  ModelResult r;
  r.model = model;
  r.realizations = count;
  r.time = runs.front().time;
  r.wall_seconds = e.wall_seconds;
  for (const auto& run : runs) r.steps += run.step.empty() ? 0.0 : static_cast<double>(run.step.back()) / count;
  std::vector<std::map<std::string, std::vector<double>>> obs;
  const IntervalSelection selection = interval_selection(s);
  for (const auto& run : runs) {
    obs.push_back(named_observables(run, data));
    const auto iv = collision_intervals(particle_collisions(run.collision_log), s.particles.count, selection);
    r.collision_intervals.insert(r.collision_intervals.end(), iv.begin(), iv.end());
  }
  if (e.sensed) r.sensor_intervals = sensor_intervals(s, runs, e.detected);
  for (const auto& [name, first] : obs.front()) {
    std::vector<const std::vector<double>*> values;
    for (const auto& o : obs) values.push_back(&o.at(name));
    ensemble::Statistics st = ensemble::statistics(values);
    r.mean[name] = std::move(st.mean);
    r.standard_error[name] = std::move(st.standard_error);
  }
  r.runs = std::move(obs);
  if (steady_state) r.steady_state = model_runner(model).steady_state(s, runs);
  return r;
}

Summary summarize(const std::vector<double>& time, const std::vector<double>& translational,
                  const std::vector<double>& translational_sigma, const std::vector<double>& rotational,
                  const std::vector<double>& collisions_particle, const std::vector<double>& collisions_wall,
                  const std::vector<double>& ratio_times, double window_start, double window_end) {
  Summary out;
  out.window_start = window_start;
  out.window_end = window_end;
  try {
    out.haff = fit_haff(time, translational, translational_sigma, window_start, window_end);
  } catch (const InputError&) {
    // A gas off Haff's law (heated by g-jitter; viscoelastic DEM spheres at a dissipation time of
    // 1.2e-3 s) has no Haff time: null in the summary, left out of the plots; the rest stands.
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    out.haff.initial_energy = out.haff.tau = out.haff.initial_energy_sigma = out.haff.tau_sigma = nan;
    out.haff.chi2_per_dof = nan;
    out.haff.weighted = !translational_sigma.empty();
    out.haff.converged = false;
  }
  out.ratio_times = ratio_times;
  if (!rotational.empty())
    for (double t : ratio_times)
      out.ratio_rot_trans.push_back(interpolate(time, rotational, t) / interpolate(time, translational, t));
  if (!collisions_particle.empty() && !collisions_wall.empty()) {
    const double wall = interpolate(time, collisions_wall, window_end);
    out.collision_ratio = wall > 0 ? interpolate(time, collisions_particle, window_end) / wall : 0.0;
    out.collisions_particle_coefficient =
        fit_log_law(time, collisions_particle, out.haff.tau, window_start, window_end);
    out.collisions_wall_coefficient = fit_log_law(time, collisions_wall, out.haff.tau, window_start, window_end);
  }
  return out;
}

namespace {

// The comparison window: the data's time range, or the whole run.
std::pair<double, double> window(const Scenario& s, const MeasuredData* data) {
  if (data) return {data->time().front(), std::min(data->time().back(), s.run.duration)};
  return {0.0, s.run.duration};
}

}  // namespace

Summary summarize_model(const ModelResult& r, const Scenario& s, const MeasuredData* data) {
  const auto [a, b] = window(s, data);
  auto key = [&](Observable id) { return data ? observable(id).observed_name() : observable(id).name; };
  // A deterministic model has no ensemble error: fit it unweighted.
  const std::vector<double>& se = r.standard_error.at(key(Observable::translational_energy));
  const bool weighted = r.realizations > 1 && *std::min_element(se.begin() + 1, se.end()) > 0;
  return summarize(r.time, r.mean.at(key(Observable::translational_energy)), weighted ? se : std::vector<double>{},
                   r.mean.at(key(Observable::rotational_energy)), r.mean.at(key(Observable::collisions_particle)),
                   r.mean.at(key(Observable::collisions_wall)), s.compare.ratio_times, a, b);
}

Summary summarize_data(const MeasuredData& d, const Scenario& s) {
  const auto [a, b] = window(s, &d);
  const std::vector<double> none;
  auto column = [&](const std::string& name) -> const std::vector<double>& { return d.has(name) ? d[name] : none; };
  const ObservableInfo& translational = observable(Observable::translational_energy);
  if (!d.has(translational.name))
    throw InputError(fmt::format("{}: the comparison needs the column '{}'", d.path, translational.name));
  return summarize(d.time(), d[translational.name], column(translational.sigma_column()),
                   column(observable(Observable::rotational_energy).name),
                   column(observable(Observable::collisions_particle).name),
                   column(observable(Observable::collisions_wall).name), s.compare.ratio_times, a, b);
}

void compare_with_data(Summary& m, const Summary& data, const ModelResult& r, const MeasuredData& d) {
  m.tau_deviation = m.haff.tau / data.haff.tau - 1.0;
  if (data.collision_ratio > 0) m.collision_ratio_deviation = m.collision_ratio / data.collision_ratio - 1.0;
  m.ratio_deviation.clear();
  for (std::size_t k = 0; k < data.ratio_rot_trans.size() && k < m.ratio_rot_trans.size(); ++k)
    m.ratio_deviation.push_back(m.ratio_rot_trans[k] / data.ratio_rot_trans[k] - 1.0);
  double sum = 0.0;
  int n = 0;
  for (const ObservableInfo& ob : observable_library()) {
    if (!ob.components || !d.has(ob.name)) continue;  // the energies
    const auto& model = r.mean.at(ob.observed_name());
    for (std::size_t i = 0; i < d.time().size(); ++i) {
      if (d.time()[i] > r.time.back()) continue;
      const double x = interpolate_loglog(r.time, model, d.time()[i]) / d[ob.name][i] - 1.0;
      sum += x * x;
      ++n;
    }
  }
  if (n > 0) m.rms_relative_error = std::sqrt(sum / n);
}

ScenarioComparison compare_scenario(const Scenario& s, const std::vector<Model>& models, int realizations,
                                    bool show_progress) {
  std::optional<MeasuredData> data;
  if (!s.data.file.empty()) data = read_measured_data(s.data.file);
  return compare_scenario(s, models, realizations, show_progress, std::move(data));
}

ScenarioComparison compare_scenario(const Scenario& s, const std::vector<Model>& models, int realizations,
                                    bool show_progress, std::optional<MeasuredData> measured) {
  ScenarioComparison c;
  c.scenario = s;
  c.data = std::move(measured);
  if (c.data) {
    check_same_gas(*c.data, s);
    c.data_summary = summarize_data(*c.data, s);
  }
  const MeasuredData* data = c.data ? &*c.data : nullptr;
  for (const auto& m : models) {
    c.models.push_back(run_model(s, m, realizations, data, show_progress, permanently_driven(s)));
    Summary sum = summarize_model(c.models.back(), s, data);
    if (data) compare_with_data(sum, *c.data_summary, c.models.back(), *data);
    c.summaries[m] = sum;
  }
  if (s.compare.compares_intervals()) c.intervals = compare_intervals(s, c.models);
  return c;
}

}  // namespace roughgas::compare
