#include "sensors/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"

namespace roughgas::sensors {

namespace fs = std::filesystem;

namespace {

constexpr int kSurvivalPoints = 24;  // the summary's P(dt >= t) table, log-spaced

nlohmann::json number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

std::vector<double> pooled_intervals(const std::vector<LogAnalysis>& a) {
  std::vector<double> out;
  for (const auto& x : a) {
    const auto dt = intervals(x.collisions);
    out.insert(out.end(), dt.begin(), dt.end());
  }
  return out;
}

// Log-spaced times from the dead time to the longest interval.
std::vector<double> survival_grid(const std::vector<double>& dt, double dead_time) {
  if (dt.empty()) return {};
  const double lo = std::max(dead_time, 1e-6), hi = std::max(lo, *std::max_element(dt.begin(), dt.end()));
  std::vector<double> t;
  for (int k = 0; k < kSurvivalPoints; ++k) t.push_back(lo * std::pow(hi / lo, k / (kSurvivalPoints - 1.0)));
  return t;
}

double mean(const std::vector<double>& x) {
  return x.empty() ? std::nan("") : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

// |omega| of the quiet stretches (each collision's stretch after it, and the first one's before)
// and the changes across collisions where both sides have one.
struct Spin {
  std::vector<double> quiet, change;
};

Spin spin_of(const std::vector<Collision>& c) {
  Spin s;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i == 0 && std::isfinite(c[i].omega_before)) s.quiet.push_back(c[i].omega_before);
    if (std::isfinite(c[i].omega_after)) s.quiet.push_back(c[i].omega_after);
    if (std::isfinite(c[i].omega_before) && std::isfinite(c[i].omega_after))
      s.change.push_back(c[i].omega_after - c[i].omega_before);
  }
  return s;
}

nlohmann::json statistics(std::vector<double> x) {
  if (x.empty()) return {{"count", 0}};
  std::sort(x.begin(), x.end());
  double rms = 0.0;
  for (double v : x) rms += v * v;
  return {{"count", x.size()}, {"mean", mean(x)}, {"median", x[x.size() / 2]},
          {"min", x.front()},  {"max", x.back()}, {"rms", std::sqrt(rms / static_cast<double>(x.size()))}};
}

std::string collisions_csv(const LogAnalysis& a) {
  std::ostringstream out;
  out << fmt::format(
      "# collisions of particle {} in {}: time (s), peak |a| (m/s^2), clipped, samples above the "
      "threshold, median |omega| of the quiet stretch before and after and their change (rad/s)\n",
      a.header.particle, a.file);
  out << "time,peak,clipped,samples,omega_before,omega_after,delta_omega\n";
  for (const Collision& c : a.collisions)
    out << fmt::format("{:.9g},{:.6g},{},{},{:.6g},{:.6g},{:.6g}\n", c.time, c.peak, c.clipped ? 1 : 0, c.samples,
                       c.omega_before, c.omega_after, c.omega_after - c.omega_before);
  return out.str();
}

std::string survival_csv(std::vector<double> dt) {
  std::sort(dt.begin(), dt.end());
  std::ostringstream out;
  out << "# P(dt >= t) of the intervals between collisions, pooled over the logs (s, 1)\nt,P\n";
  for (std::size_t i = 0; i < dt.size(); ++i)
    if (i == 0 || dt[i] != dt[i - 1])
      out << fmt::format("{:.9g},{:.9g}\n", dt[i], static_cast<double>(dt.size() - i) / static_cast<double>(dt.size()));
  return out.str();
}

nlohmann::json log_json(const LogAnalysis& a, const std::vector<double>& grid) {
  const auto dt = intervals(a.collisions);
  const Spin s = spin_of(a.collisions);
  const auto clipped =
      std::count_if(a.collisions.begin(), a.collisions.end(), [](const Collision& c) { return c.clipped; });
  return {{"file", a.file},
          {"particle", a.header.particle},
          {"rate", a.header.rate},
          {"duration", a.duration},
          {"collisions", a.collisions.size()},
          {"clipped_collisions", clipped},
          {"collision_rate", number(a.duration > 0 ? a.collisions.size() / a.duration : std::nan(""))},
          {"interval_mean", number(mean(dt))},
          {"survival", survival(dt, grid)},
          {"omega_quiet", statistics(s.quiet)},
          {"omega_change", statistics(s.change)}};
}

nlohmann::json summary_json(const std::vector<LogAnalysis>& all, const DetectorOptions& o) {
  const auto dt = pooled_intervals(all);
  const auto grid = survival_grid(dt, o.dead_time);
  Spin spin;
  std::size_t count = 0;
  double rates = 0.0;
  nlohmann::json logs = nlohmann::json::array();
  for (const auto& a : all) {
    const Spin s = spin_of(a.collisions);
    spin.quiet.insert(spin.quiet.end(), s.quiet.begin(), s.quiet.end());
    spin.change.insert(spin.change.end(), s.change.begin(), s.change.end());
    count += a.collisions.size();
    rates += a.duration > 0 ? a.collisions.size() / a.duration : 0.0;
    logs.push_back(log_json(a, grid));
  }
  return {{"options", {{"threshold", o.threshold}, {"threshold_unit", "m/s^2"}, {"dead_time", o.dead_time}}},
          {"logs", logs},
          {"pooled",
           {{"logs", all.size()},
            {"collisions", count},
            {"intervals", dt.size()},
            {"mean_collision_rate_per_particle", rates / static_cast<double>(all.size())},
            {"interval_mean", number(mean(dt))},
            {"survival", {{"t", grid}, {"P", survival(dt, grid)}}},
            {"omega_quiet", statistics(spin.quiet)},
            {"omega_change", statistics(spin.change)}}}};
}

}  // namespace

LogAnalysis analyze(const std::string& file, const SensorLog& log, const DetectorOptions& options) {
  return {file, log.header, log.time.empty() ? 0.0 : log.time.back() - log.time.front() + 1.0 / log.header.rate,
          detect_collisions(log, options)};
}

void write_sensor_report(const std::vector<std::string>& logs, const DetectorOptions& options,
                         const std::string& directory, const std::string& python) {
  std::vector<InputPath> inputs;
  for (const auto& f : logs) inputs.push_back({"the input log", f});
  check_output("-o", directory, OutputKind::directory, inputs);
  std::vector<LogAnalysis> all;
  for (const auto& f : logs) {
    all.push_back(analyze(f, read_sensor_log(f), options));
    for (std::size_t k = 0; k + 1 < all.size(); ++k)
      if (all[k].header.particle == all.back().header.particle)
        throw InputError(
            fmt::format("sensors: '{}' and '{}' are both logs of particle {}: allowed one log per "
                        "particle (one parabola per call)",
                        all[k].file, f, all.back().header.particle));
  }
  fs::create_directories(directory);
  const fs::path dir(directory);
  for (const auto& a : all)
    write_file((dir / fmt::format("collisions_{}.csv", a.header.particle)).string(), collisions_csv(a));
  write_file((dir / "survival.csv").string(), survival_csv(pooled_intervals(all)));
  write_file((dir / "summary.json").string(), summary_json(all, options).dump(2) + "\n");
  const fs::path script = fs::path(ROUGHGAS_SOURCE_DIR) / "sensors" / "sensor_plots.py";
  run_plot_script(python, script.string(), dir.string());
}

}  // namespace roughgas::sensors
