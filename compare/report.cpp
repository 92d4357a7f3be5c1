// The comparison's output: results.h5, summary.json, report.md/.html and the plots.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "compare/comparison.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/h5md.hpp"

namespace roughgas::compare {

namespace {

namespace fs = std::filesystem;

constexpr const char* kSteadyNote =
    "Steady state: time averages over the window, per particle, ensemble mean +- standard error; the drive's power "
    "is the driven walls' work over the window, the dissipation the energy the collisions took (EDMD: each "
    "collision's loss, a wall's in its frame; DEM: the contacts' work less the elastic energy they hold), the "
    "theory's both at its balance; T_axis/T_other is the drive axis's translational energy over the mean of the "
    "other two; the density is n(x)/n_mean over the snapshots in the window.";

constexpr const char* kIntervalsNote =
    "Intervals between consecutive collisions of one particle (partners and walls), both inside the window, pooled "
    "over the particles and realizations; the DEM's from its contacts' start times and, as dem (sensors), from the "
    "collisions the default detector finds in its sensor particles' emulated IMU logs; the theory's P(dt >= t) is the "
    "Maxwellian speed mixture E[lambda exp(-lambda t)]/E[lambda] over the speeds of the mean sphere (at walls an "
    "approximation: a wall "
    "is not met as a Poisson process) beside the single-speed exponential of the same mean rate; KS: "
    "Kolmogorov-Smirnov distance.";

nlohmann::json to_json(const Summary& s) {
  nlohmann::json j;
  j["tau"] = s.haff.tau;
  j["tau_sigma"] = s.haff.tau_sigma;
  j["E0"] = s.haff.initial_energy;
  j["E0_sigma"] = s.haff.initial_energy_sigma;
  j["haff_chi2_per_dof"] = s.haff.chi2_per_dof;
  j["ratio_times"] = s.ratio_times;
  j["ratio_rot_trans"] = s.ratio_rot_trans;
  j["collision_ratio"] = s.collision_ratio;
  j["collisions_particle_coefficient"] = s.collisions_particle_coefficient;
  j["collisions_wall_coefficient"] = s.collisions_wall_coefficient;
  j["window"] = {s.window_start, s.window_end};
  if (s.tau_deviation) {
    nlohmann::json d;
    d["tau"] = *s.tau_deviation;
    d["ratio_rot_trans"] = s.ratio_deviation;
    if (s.collision_ratio_deviation) d["collision_ratio"] = *s.collision_ratio_deviation;
    if (s.rms_relative_error) d["rms_relative_error"] = *s.rms_relative_error;
    j["deviation_from_data"] = d;
  }
  return j;
}

std::string axis_name(int axis) { return std::string(1, "xyz"[axis]); }

std::string temperature_source(const IntervalTheory& t) {
  return t.from_steady_state ? "steady_state" : "series_mean_over_window";
}

nlohmann::json finite(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json to_json(const IntervalDistribution& d, const IntervalComparison& c) {
  return {{"count", d.count},
          {"mean_s", finite(d.mean)},
          {"t_s", c.grid},
          {"P", d.survival},
          {"ks_distance_to_theory", finite(d.ks_to_theory)}};
}

// A model's part of compare's intervals (null where it has none).
nlohmann::json intervals_json(const IntervalComparison& c, Model m) {
  nlohmann::json j;
  if (const auto it = c.models.find(m); it != c.models.end()) j = to_json(it->second, c);
  if (m == Model::theory && c.theory) {
    const IntervalTheory& th = *c.theory;
    j = {{"temperature_source", temperature_source(th)},
         {"translational_temperature_J", th.translational_temperature},
         {"rate_per_s", th.rate},
         {"mean_s", 1.0 / th.rate},
         {"t_s", c.grid},
         {"P", th.mixture},
         {"P_exponential", th.exponential}};
  }
  if (m == Model::dem && c.dem_sensors) {
    j["sensors"] = to_json(*c.dem_sensors, c);
    j["sensors"]["ks_distance_to_true"] = finite(c.ks_true_to_sensors);
    j["sensors"]["collisions_per_particle"] = {{"true", c.true_collisions_per_sensor},
                                               {"detected", c.detected_collisions_per_sensor}};
  }
  if (j.is_null()) return j;
  j["window_s"] = {c.window_start, c.window_end};
  j["particles"] = c.particles;
  j["particle_count"] = c.particle_count;
  return j;
}

nlohmann::json to_json(const Estimate& e) { return {{"mean", e.mean}, {"standard_error", e.standard_error}}; }

nlohmann::json to_json(const SteadyState& s) {
  nlohmann::json j;
  j["window_s"] = {s.window_start, s.window_end};
  j["drive_axis"] = axis_name(s.drive_axis);
  j["homogeneous"] = s.homogeneous;
  j["translational_energy_J"] = to_json(s.translational_energy);
  j["rotational_energy_J"] = to_json(s.rotational_energy);
  j["rotational_over_translational"] = to_json(s.ratio);
  j["anisotropy_drive_over_other"] = to_json(s.anisotropy);
  j["drive_power_W"] = to_json(s.drive_power);
  j["dissipation_rate_W"] = to_json(s.dissipation_rate);
  j["drive_power_minus_dissipation_W"] = to_json(s.imbalance);
  j["density_profile"] = {{"bin_edges_m", s.profile_edges},
                          {"density_over_mean", s.profile},
                          {"standard_error", s.profile_standard_error},
                          {"snapshots_per_realization", s.profile_snapshots}};
  return j;
}

std::string percent(double x) { return fmt::format("{:+.1f} %", 100.0 * x); }

std::string ratios(const std::vector<double>& r) {
  std::string out;
  for (std::size_t k = 0; k < r.size(); ++k) out += fmt::format("{}{:.3f}", k ? " / " : "", r[k]);
  return out.empty() ? "-" : out;
}

// A paragraph written from the numbers: where each model agrees with the data and where not.
std::string verdict(const ScenarioComparison& c) {
  std::ostringstream p;
  if (!c.data_summary) {
    p << "No measured data: the models are compared with each other only.";
    return p.str();
  }
  const Summary& d = *c.data_summary;
  p << fmt::format("The data give tau = {:.3f} +- {:.3f} s. ", d.haff.tau, d.haff.tau_sigma);
  std::string best_tau, best_rot;
  double best_tau_dev = 1e300, best_rot_dev = 1e300;
  for (const auto& m : c.models) {
    const Summary& s = c.summaries.at(m.model);
    if (!s.haff.converged || !d.haff.converged) {
      p << fmt::format("{}: no Haff time to compare ({} not cool by Haff's law over the window). ", m.model,
                       s.haff.converged ? "the data do" : "it does");
      continue;
    }
    const double dt = s.haff.tau - d.haff.tau;
    const double combined = std::hypot(s.haff.tau_sigma, d.haff.tau_sigma);
    p << fmt::format("{} cools with tau = {:.3f} s ({} from the data, {} the combined uncertainty of {:.3f} s)",
                     m.model, s.haff.tau, percent(*s.tau_deviation),
                     std::abs(dt) <= 2 * combined ? "within twice" : "beyond twice", combined);
    if (!s.ratio_deviation.empty()) {
      double worst = 0.0;
      for (double x : s.ratio_deviation) worst = std::max(worst, std::abs(x));
      p << fmt::format("; its E_R/E_T ({}) departs from the data's ({}) by up to {:.0f} %", ratios(s.ratio_rot_trans),
                       ratios(d.ratio_rot_trans), 100 * worst);
      if (worst < best_rot_dev) best_rot_dev = worst, best_rot = model_name(m.model);
    }
    if (s.collision_ratio_deviation)
      p << fmt::format("; N_pp/N_wall = {:.2f} against {:.2f} ({})", s.collision_ratio, d.collision_ratio,
                       percent(*s.collision_ratio_deviation));
    if (s.rms_relative_error) p << fmt::format("; rms relative error of the energies {:.2f}", *s.rms_relative_error);
    p << ". ";
    if (std::abs(*s.tau_deviation) < best_tau_dev)
      best_tau_dev = std::abs(*s.tau_deviation), best_tau = model_name(m.model);
  }
  if (!best_tau.empty())
    p << fmt::format("Closest in the translational cooling: {} ({}). ", best_tau, percent(best_tau_dev));
  if (!best_rot.empty())
    p << fmt::format("Closest in the rotational share: {} (within {:.0f} %).", best_rot, 100 * best_rot_dev);
  return p.str();
}

std::string table(const ScenarioComparison& c) {
  std::ostringstream t;
  std::string times;
  for (std::size_t k = 0; k < c.scenario.compare.ratio_times.size(); ++k)
    times += fmt::format("{}{:g}", k ? " / " : "", c.scenario.compare.ratio_times[k]);
  t << fmt::format(
      "| | tau (s) | E0 (J) | E_R/E_T at {} s | N_pp/N_wall | N_pp, N_wall x ln(1+t/tau) | deviation of tau | rms rel. "
      "error |\n",
      times);
  t << "|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const Summary& s) {
    t << fmt::format(
        "| {} | {} | {} | {} | {:.2f} | {:.2f}, {:.2f} | {} | {} |\n", name,
        s.haff.converged ? fmt::format("{:.3f} +- {:.3f}", s.haff.tau, s.haff.tau_sigma) : "no Haff law",
        s.haff.converged ? fmt::format("{:.3e} +- {:.1e}", s.haff.initial_energy, s.haff.initial_energy_sigma) : "-",
        ratios(s.ratio_rot_trans), s.collision_ratio, s.collisions_particle_coefficient, s.collisions_wall_coefficient,
        s.tau_deviation ? percent(*s.tau_deviation) : "-",
        s.rms_relative_error ? fmt::format("{:.3f}", *s.rms_relative_error) : "-");
  };
  for (const auto& m : c.models)
    row(fmt::format("{} ({} realization{})", m.model, m.realizations, m.realizations > 1 ? "s" : ""),
        c.summaries.at(m.model));
  if (c.data_summary) row("data", *c.data_summary);
  return t.str();
}

std::string with_error(const Estimate& e, const char* format) {
  if (!std::isfinite(e.mean)) return "-";
  const std::string mean = fmt::format(fmt::runtime(format), e.mean);
  return e.standard_error > 0 ? mean + " +- " + fmt::format("{:.1e}", e.standard_error) : mean;
}

// The steady state of each model over its window (empty when the scenario is not driven throughout).
std::string steady_table(const ScenarioComparison& c) {
  std::ostringstream t;
  for (const auto& m : c.models) {
    if (!m.steady_state) continue;
    const SteadyState& s = *m.steady_state;
    if (t.tellp() == 0) {
      t << fmt::format(
          "| steady state, {:g}-{:g} s | E_T (J) | E_R (J) | E_R/E_T | T_{}/T_other | drive power (W) | "
          "dissipation (W) | density along {}, min / max |\n",
          s.window_start, s.window_end, axis_name(s.drive_axis), axis_name(s.drive_axis));
      t << "|---|---|---|---|---|---|---|---|\n";
    }
    const auto [lo, hi] = std::minmax_element(s.profile.begin(), s.profile.end());
    t << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", m.model,
                     with_error(s.translational_energy, "{:.4e}"), with_error(s.rotational_energy, "{:.4e}"),
                     with_error(s.ratio, "{:.3f}"), with_error(s.anisotropy, "{:.3f}"),
                     with_error(s.drive_power, "{:.4e}"), with_error(s.dissipation_rate, "{:.4e}"),
                     s.homogeneous ? "uniform (homogeneous theory)" : fmt::format("{:.2f} / {:.2f}", *lo, *hi));
  }
  return t.str();
}

// P(dt >= t) per model at a quarter, half and three quarters of the grid (empty without compare's intervals).
std::string intervals_table(const ScenarioComparison& c) {
  if (!c.intervals) return "";
  const IntervalComparison& iv = *c.intervals;
  const std::vector<std::size_t> at = {iv.grid.size() / 4, iv.grid.size() / 2, 3 * iv.grid.size() / 4};
  std::ostringstream t;
  t << fmt::format(
      "| P(dt >= t), {:g}-{:g} s, particles: {} ({}) | intervals | mean (s) | P at t = {:.3g} / {:.3g} / "
      "{:.3g} s | KS to theory |\n|---|---|---|---|---|\n",
      iv.window_start, iv.window_end, iv.particles, iv.particle_count, iv.grid[at[0]], iv.grid[at[1]], iv.grid[at[2]]);
  auto row = [&](const std::string& name, const std::string& count, double mean, const std::vector<double>& p,
                 double ks) {
    t << fmt::format("| {} | {} | {:.4g} | {:.3f} / {:.3f} / {:.3f} | {} |\n", name, count, mean, p[at[0]], p[at[1]],
                     p[at[2]], std::isfinite(ks) ? fmt::format("{:.3f}", ks) : "-");
  };
  for (const auto& [m, d] : iv.models)
    row(model_name(m), fmt::format("{}", d.count), d.mean, d.survival, d.ks_to_theory);
  if (iv.dem_sensors)
    row(fmt::format("{} (sensors; KS to its true intervals {:.3f})", Model::dem, iv.ks_true_to_sensors),
        fmt::format("{}", iv.dem_sensors->count), iv.dem_sensors->mean, iv.dem_sensors->survival,
        iv.dem_sensors->ks_to_theory);
  if (iv.theory) {
    const IntervalTheory& th = *iv.theory;
    row(fmt::format("theory, speed mixture at T_t = {:.3e} J ({})", th.translational_temperature,
                    th.from_steady_state ? "driven steady state" : "mean over the window"),
        "-", 1.0 / th.rate, th.mixture, std::nan(""));
    row("theory, single speed exp(-rate t)", "-", 1.0 / th.rate, th.exponential, std::nan(""));
  }
  return t.str();
}

// A markdown table as an HTML table.
std::string html_table(const std::string& markdown) {
  std::ostringstream html;
  std::istringstream rows(markdown);
  std::string line;
  html << "<table>\n";
  int r = 0;
  while (std::getline(rows, line)) {
    if (r++ == 1) continue;  // the |---| separator
    html << "<tr>";
    std::istringstream cells(line.substr(1));
    std::string cell;
    while (std::getline(cells, cell, '|')) html << (r == 1 ? "<th>" : "<td>") << cell << (r == 1 ? "</th>" : "</td>");
    html << "</tr>\n";
  }
  html << "</table>\n";
  return html.str();
}

void write_steady_state(h5md::Writer& out, const std::string& group, const SteadyState& s) {
  const std::string g = group + "/steady_state/density_profile/";
  out.write_dataset(g + "bin_edges", s.profile_edges, {}, "m");
  out.write_dataset(g + "value", s.profile);
  out.write_dataset(g + "standard_error", s.profile_standard_error);
  out.write_string_attribute(group + "/steady_state", "drive_axis", axis_name(s.drive_axis));
}

// The theory's P(dt >= t) on the common grid, under its model's group.
void write_theory_intervals(h5md::Writer& out, const std::string& base, const IntervalComparison& c) {
  const IntervalTheory& th = *c.theory;
  const std::string g = base + "/models/" + model_name(Model::theory) + "/collision_interval_survival";
  out.write_dataset(g + "/t", c.grid, {}, "s");
  out.write_dataset(g + "/mixture", th.mixture);
  out.write_dataset(g + "/exponential", th.exponential);
  out.write_double_attribute(g, "translational_temperature_J", th.translational_temperature);
  out.write_double_attribute(g, "rate_per_s", th.rate);
  out.write_string_attribute(g, "temperature_source", temperature_source(th));
}

void write_results(const std::vector<ScenarioComparison>& comparisons, const fs::path& file) {
  h5md::Writer out(file.string());
  for (const auto& c : comparisons) {
    const std::string base = "/scenarios/" + c.scenario.name;
    out.write_string_attribute(base, "scenario_toml", c.scenario.resolved_toml);
    for (const auto& m : c.models) {
      const std::string g = base + "/models/" + model_name(m.model);
      out.write_double_attribute(g, "realizations", m.realizations);
      std::vector<std::int64_t> step(m.time.size());
      for (std::size_t k = 0; k < step.size(); ++k) step[k] = static_cast<std::int64_t>(k);  // sample index
      for (const auto& [name, mean] : m.mean) {
        out.write_dataset(g + "/observables/" + name + "/step", step);
        out.write_dataset(g + "/observables/" + name + "/time", m.time, {}, "s");
        out.write_dataset(g + "/observables/" + name + "/value", mean);
        out.write_dataset(g + "/observables/" + name + "/standard_error", m.standard_error.at(name));
      }
      if (!m.collision_intervals.empty()) out.write_dataset(g + "/collision_intervals", m.collision_intervals, {}, "s");
      if (m.steady_state) write_steady_state(out, g, *m.steady_state);
      if (c.intervals && m.sensor_intervals && !m.sensor_intervals->detected.empty())
        out.write_dataset(g + "/sensor_collision_intervals", m.sensor_intervals->detected, {}, "s");
    }
    if (c.intervals && c.intervals->theory) write_theory_intervals(out, base, *c.intervals);
    if (c.data) {
      for (const auto& [name, values] : c.data->columns) out.write_dataset(base + "/data/" + name, values);
      out.write_string_attribute(base + "/data", "source", c.data->source);
      out.write_string_attribute(base + "/data", "file", c.data->path);
    }
  }
  out.commit();
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += {table[v >> 18], table[(v >> 12) & 63], table[(v >> 6) & 63], table[v & 63]};
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += {table[v >> 18], table[(v >> 12) & 63], i + 1 < bytes.size() ? table[(v >> 6) & 63] : '=', '='};
  }
  return out;
}

}  // namespace

nlohmann::json summary_json(const std::vector<ScenarioComparison>& comparisons) {
  nlohmann::json summary;
  for (const auto& c : comparisons) {
    nlohmann::json& sc = summary["scenarios"][c.scenario.name];
    for (const auto& m : c.models) {
      nlohmann::json& model = sc["models"][model_name(m.model)];
      model = to_json(c.summaries.at(m.model));
      model["realizations"] = m.realizations;
      if (m.steady_state) model["steady_state"] = to_json(*m.steady_state);
      if (c.intervals) model["collision_intervals"] = intervals_json(*c.intervals, m.model);
    }
    if (c.data_summary) {
      sc["data"] = to_json(*c.data_summary);
      sc["data"]["file"] = c.data->path;
      sc["data"]["source"] = c.data->source;
    }
  }
  return summary;
}

void write_report(const std::vector<ScenarioComparison>& comparisons, const std::string& directory,
                  const std::string& python) {
  const fs::path dir(directory);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("cannot create output directory '{}': {}", directory, ec.message()));
  write_results(comparisons, dir / "results.h5");
  write_file((dir / "summary.json").string(), summary_json(comparisons).dump(2) + "\n");

  // Plots from results.h5 and summary.json (matplotlib, Agg backend).
  const fs::path script = fs::path(ROUGHGAS_SOURCE_DIR) / "compare" / "plots.py";
  run_plot_script(python, script.string(), dir.string());

  std::ostringstream md, html;
  md << "# roughgas model comparison\n\n";
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>roughgas model comparison</title>"
          "<style>body{font-family:sans-serif;max-width:70em;margin:auto}table{border-collapse:collapse}"
          "td,th{border:1px solid #999;padding:3px 6px}</style></head><body><h1>roughgas model comparison</h1>\n";
  for (const auto& c : comparisons) {
    md << "## " << c.scenario.name << "\n\n";
    if (c.data) md << "Data: `" << c.data->path << "` (" << c.data->source << ")\n\n";
    const std::string steady = steady_table(c);
    md << table(c) << "\n" << verdict(c) << "\n\n";
    if (!steady.empty()) md << steady << "\n" << kSteadyNote << "\n\n";
    const std::string intervals = intervals_table(c);
    if (!intervals.empty()) md << intervals << "\n" << kIntervalsNote << "\n\n";
    md << "![" << c.scenario.name << "](" << c.scenario.name << ".png)\n\n";
    html << "<h2>" << c.scenario.name << "</h2>\n";
    if (c.data) html << "<p>Data: <code>" << c.data->path << "</code> (" << c.data->source << ")</p>\n";
    html << html_table(table(c)) << "<p>" << verdict(c) << "</p>\n";
    if (!steady.empty()) html << html_table(steady) << "<p>" << kSteadyNote << "</p>\n";
    if (!intervals.empty()) html << html_table(intervals) << "<p>" << kIntervalsNote << "</p>\n";
    std::ifstream png(dir / (c.scenario.name + ".png"), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
    html << "<img alt=\"" << c.scenario.name << "\" style=\"max-width:100%\" src=\"data:image/png;base64,"
         << base64(bytes) << "\">\n";
  }
  md << "Energies are J per particle over the observed degrees of freedom; tau from a weighted fit of "
        "E(t) = E0/(1 + t/tau)^2 over the data's time window (ensemble standard errors as weights for the "
        "particle models); E_R/E_T at the listed times; N_pp/N_wall at the end of the window.\n";
  html << "</body></html>\n";
  write_file((dir / "report.md").string(), md.str());
  write_file((dir / "report.html").string(), html.str());
}

}  // namespace roughgas::compare
