// roughgas: one CLI over the models. Subcommands are thin: they parse options, load the
// scenario and hand it to a model's run().
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <new>
#include <limits>
#include <string>
#include <vector>

#include "compare/comparison.hpp"
#include "compare/models.hpp"
#include "compare/observables.hpp"
#include "compare/synthetic.hpp"
#include "core/ensemble.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/h5md.hpp"
#include "core/model.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"
#include "core/schema.hpp"
#include "core/species.hpp"
#include "core/stop.hpp"
#include "core/watchdog.hpp"
#include "fit/observed.hpp"
#include "fit/report.hpp"
#include "lammps/deck.hpp"
#include "lammps/import.hpp"
#include "lammps/run.hpp"
#include "sensors/report.hpp"
#include "sensors/sensor_model.hpp"

namespace {

// `fit --model` beside the models' names: the inner model default_inner_model chooses.
constexpr const char* kAutoModel = "auto";

struct RunOptions {
  std::string model = roughgas::model_name(roughgas::Model::edmd);
  std::string scenario;
  std::string output;
  std::vector<std::string> overrides;
  std::uint64_t realization = 0;
  bool quiet = false;
  roughgas::CheckpointOptions checkpoint;
  std::string sensor_logs;  // directory of the sensor logs (DEM only); empty: none
  std::string sensor_format = "csv";
};

// The sensor-log options of `run`, checked before a long run.
roughgas::sensors::LogFormat sensor_log_format(const RunOptions& o, const roughgas::Scenario& s) {
  if (o.sensor_format != "csv" && o.sensor_format != "h5")
    throw roughgas::InputError(fmt::format("--sensor-format {}: allowed csv, h5", o.sensor_format));
  if (o.sensor_logs.empty()) return roughgas::sensors::LogFormat::csv;
  const std::string dem = roughgas::model_name(roughgas::Model::dem);
  if (o.model != dem)
    throw roughgas::InputError(
        fmt::format("--sensor-logs {}: --model {} has no sensors; allowed with --model {} (and dem.sensor_particles)",
                    o.sensor_logs, o.model, dem));
  if (roughgas::sensor_particles(s).empty())
    throw roughgas::InputError(fmt::format(
        "--sensor-logs {}: no particle carries a sensor in '{}': allowed with dem.sensor_particles (e.g. --set "
        "dem.sensor_particles=[0,1,2]) or a species with sensors = true",
        o.sensor_logs, s.source));
  return o.sensor_format == "h5" ? roughgas::sensors::LogFormat::h5 : roughgas::sensors::LogFormat::csv;
}

// An integer option's allowed values, named in its message (CLI11's own ranges print the bounds
// of a double in full, 309 digits).
CLI::Validator integer_range(std::int64_t lo, std::int64_t hi) {
  const std::string allowed = hi == std::numeric_limits<std::int64_t>::max()
                                  ? fmt::format("an integer >= {}", lo)
                                  : fmt::format("an integer in [{}, {}]", lo, hi);
  return CLI::Validator(
      [lo, hi, allowed](std::string& input) {
        std::int64_t v = 0;
        const char* end = input.data() + input.size();
        const auto [last, error] = std::from_chars(input.data(), end, v);
        if (error == std::errc() && last == end && v >= lo && v <= hi) return std::string();
        return fmt::format("{}: allowed {}", input, allowed);
      },
      allowed);
}

// An observable's column heading: its symbol and, unless it is a count, its unit.
std::string heading(roughgas::compare::Observable id) {
  const roughgas::compare::ObservableInfo& o = roughgas::compare::observable(id);
  return o.unit == "1" ? o.symbol : o.symbol + "/" + o.unit;
}

void print_series(const roughgas::Series& s) {
  using roughgas::compare::Observable;
  const std::string ratio = roughgas::compare::observable(Observable::rotational_energy).symbol + "/" +
                            roughgas::compare::observable(Observable::translational_energy).symbol;
  fmt::print("{:>10} {:>14} {:>14} {:>8} {:>10} {:>10}\n", "time/s", heading(Observable::translational_energy),
             heading(Observable::rotational_energy), ratio, heading(Observable::collisions_particle),
             heading(Observable::collisions_wall));
  const std::size_t n = s.time.size();
  const std::size_t rows = std::min<std::size_t>(n, 8);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t k = rows == 1 ? 0 : r * (n - 1) / (rows - 1);
    fmt::print("{:>10.4g} {:>14.6e} {:>14.6e} {:>8.4f} {:>10.4f} {:>10.4f}\n", s.time[k], s.translational_energy[k],
               s.rotational_energy[k], s.rotational_energy[k] / s.translational_energy[k], s.collisions_particle[k],
               s.collisions_wall[k]);
  }
}

// The theory runs in seconds and keeps no state to resume.
void check_checkpoint_options(const RunOptions& o) {
  if (roughgas::model_info(roughgas::parse_model(o.model)).particle) return;
  for (const auto& [option, path] : {std::pair{"--checkpoint", o.checkpoint.path}, {"--resume", o.checkpoint.resume}})
    if (!path.empty())
      throw roughgas::InputError(fmt::format("{} {}: --model {} has no checkpoint; allowed with --model {}", option,
                                             path, o.model, fmt::join(roughgas::model_names(true), " or ")));
}

// Every path `run` writes, checked before the run: none replaces an input, the checkpoint or a
// device, and each lies in a writable folder.
void check_run_outputs(const RunOptions& o, const std::string& out, const roughgas::Scenario& s) {
  using roughgas::OutputKind;
  std::vector<roughgas::InputPath> inputs = {{"the scenario", o.scenario}, {"data.file", s.data.file}};
  if (!o.checkpoint.path.empty()) roughgas::check_output("--checkpoint", o.checkpoint.path, OutputKind::file, inputs);
  if (!o.sensor_logs.empty()) roughgas::check_output("--sensor-logs", o.sensor_logs, OutputKind::directory, inputs);
  inputs.push_back({"--resume", o.checkpoint.resume});
  inputs.push_back({"--checkpoint", o.checkpoint.path});
  roughgas::check_output("-o", out, OutputKind::file, inputs);
}

// A run a signal stopped: its samples so far are written; the checkpoint, where one was asked
// for, holds the state to continue from.
int stopped_run(const RunOptions& o, const std::string& out, const roughgas::Series& series, int signal) {
  const double reached = series.time.empty() ? 0.0 : series.time.back();
  fmt::print(stderr, "roughgas: stopped by {} after the sample at t = {} s: wrote {} with the samples so far\n",
             signal == SIGINT ? "SIGINT" : "SIGTERM", reached, out);
  if (!o.checkpoint.path.empty())
    fmt::print(stderr,
               "roughgas: continue with the same command and --resume {} (the checkpoint may stay the same path)\n",
               o.checkpoint.path);
  return 128 + signal;
}

// A run a watchdog stopped (core/watchdog.hpp): its samples so far are written, the checkpoint is
// not (it would continue into the same failure).
int watchdog_stopped_run(const std::string& out, const roughgas::WatchdogAlarm& alarm) {
  const roughgas::Series& samples = alarm.samples();
  fmt::print(stderr, "roughgas: watchdog: {}\n", alarm.what());
  fmt::print(stderr, "roughgas: stopped by a watchdog after the sample at t = {} s: wrote {} with the samples so far\n",
             samples.time.empty() ? 0.0 : samples.time.back(), out);
  return roughgas::kWatchdogStatus;
}

int run_command(const RunOptions& o) {
  const roughgas::Scenario scenario = roughgas::load_scenario(o.scenario, o.overrides);
  const roughgas::compare::ModelRunner& runner = roughgas::compare::model_runner(roughgas::parse_model(o.model));
  const std::string out = o.output.empty() ? fmt::format("{}_{}.h5", scenario.name, o.model) : o.output;
  const roughgas::sensors::LogFormat log_format = sensor_log_format(o, scenario);
  check_checkpoint_options(o);
  check_run_outputs(o, out, scenario);
  // A killed predecessor's temporary files go; the output's go when its writer opens.
  if (!o.checkpoint.path.empty()) roughgas::remove_stale_partials(o.checkpoint.path);
  roughgas::h5md::Writer writer(out);  // fail early on an unwritable path, before a long run
  const std::vector<std::string> ignored = runner.ignored_keys(scenario);
  if (!o.quiet && !ignored.empty())
    fmt::print(stderr, "roughgas: {} does not use: {}\n", o.model, fmt::join(ignored, ", "));
  const auto start = std::chrono::steady_clock::now();
  roughgas::compare::ModelRun run;
  std::optional<roughgas::WatchdogAlarm> alarm;
  try {
    run = runner.run(scenario, {o.realization, !o.quiet, o.checkpoint});
  } catch (const roughgas::WatchdogAlarm& a) {
    alarm = a;
    run.series = a.samples();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  roughgas::write_series(writer, run.series, scenario);
  if (run.write_extras) run.write_extras(writer);
  writer.write_string_attribute("/parameters", "model", o.model);
  writer.commit();
  if (alarm) return watchdog_stopped_run(out, *alarm);
  if (const int signal = roughgas::stop_signal(); signal != 0) return stopped_run(o, out, run.series, signal);
  if (!o.checkpoint.path.empty()) std::remove(o.checkpoint.path.c_str());  // the result supersedes it
  std::vector<std::string> logs;
  if (!o.sensor_logs.empty())
    logs = roughgas::sensors::write_sensor_logs(
        scenario, o.realization, roughgas::sensors::read_sensor_tracks(out, roughgas::sensor_particles(scenario)),
        o.sensor_logs, log_format);
  if (!o.quiet) {
    fmt::print("{} through {}: N = {}, {} s simulated\n", scenario.source, o.model, scenario.particles.count,
               scenario.run.duration);
    print_series(run.series);
    fmt::print("{}", run.statistics(wall));
    fmt::print("wrote {}\n", out);
    if (!logs.empty()) fmt::print("wrote {} sensor logs to {}\n", logs.size(), o.sensor_logs);
  }
  return 0;
}

struct SensorsOptions {
  std::vector<std::string> logs;
  std::string output;
  roughgas::sensors::DetectorOptions detector;
  bool quiet = false;
};

int sensors_command(const SensorsOptions& o) {
  if (!(o.detector.threshold > 0.0))
    throw roughgas::InputError(fmt::format("--threshold {}: allowed > 0 m/s^2", o.detector.threshold));
  if (!(o.detector.dead_time >= 0.0))
    throw roughgas::InputError(fmt::format("--dead-time {}: allowed >= 0 s", o.detector.dead_time));
  if (roughgas::ensemble::writes_outputs())
    roughgas::sensors::write_sensor_report(o.logs, o.detector, o.output, ROUGHGAS_PYTHON);
  if (!o.quiet)
    fmt::print("{} sensor logs: wrote {}/summary.json, survival.csv, collisions_*.csv, sensors.png and .pdf\n",
               o.logs.size(), o.output);
  return 0;
}

struct CompareOptions {
  std::vector<std::string> scenarios;
  std::string output = "out/compare";
  std::vector<std::string> overrides;
  std::vector<std::string> models = roughgas::own_model_names();
  int realizations = 0;
  bool quiet = false;
};

int compare_command(const CompareOptions& o) {
  std::vector<std::string> files = o.scenarios;
  if (files.empty())
    for (const char* name : {"drop57", "drop88"}) {
      const std::string local = fmt::format("data/scenarios/{}.toml", name);
      files.push_back(
          std::filesystem::exists(local) ? local : fmt::format("{}/data/scenarios/{}.toml", ROUGHGAS_SOURCE_DIR, name));
    }
  const auto start = std::chrono::steady_clock::now();
  std::vector<roughgas::Model> models;
  for (const auto& name : o.models) models.push_back(roughgas::parse_model(name));
  // Before any model runs: LAMMPS's lmp, where the lammps model is asked for.
  if (std::find(models.begin(), models.end(), roughgas::Model::lammps) != models.end()) roughgas::lammps::find_lmp();
  std::vector<roughgas::Scenario> scenarios;
  std::vector<roughgas::InputPath> inputs;
  for (const auto& f : files) {
    scenarios.push_back(roughgas::load_scenario(f, o.overrides));
    inputs.push_back({"the scenario", f});
    inputs.push_back({"data.file", scenarios.back().data.file});
  }
  roughgas::check_output("-o", o.output, roughgas::OutputKind::directory, inputs);
  std::vector<roughgas::compare::ScenarioComparison> results;
  for (const auto& s : scenarios) {
    const int r = o.realizations > 0 ? o.realizations : s.run.realizations;
    results.push_back(roughgas::compare::compare_scenario(s, models, r, !o.quiet));
  }
  roughgas::throw_if_stop_requested();
  if (roughgas::ensemble::writes_outputs()) roughgas::compare::write_report(results, o.output, ROUGHGAS_PYTHON);
  if (!o.quiet) {
    for (const auto& c : results) {
      fmt::print("{}:\n", c.scenario.name);
      for (const auto& m : c.models) {
        const auto& s = c.summaries.at(m.model);
        fmt::print("  {:>7}: tau = {:.3f} +- {:.3f} s, E_R/E_T = {:.3f} (t = {} s), N_pp/N_wall = {:.2f}{}\n", m.model,
                   s.haff.tau, s.haff.tau_sigma, s.ratio_rot_trans.empty() ? 0.0 : s.ratio_rot_trans.back(),
                   s.ratio_times.empty() ? 0.0 : s.ratio_times.back(), s.collision_ratio,
                   s.tau_deviation ? fmt::format(", tau {:+.1f} % from the data", 100 * *s.tau_deviation) : "");
      }
      if (c.data_summary)
        fmt::print("  {:>7}: tau = {:.3f} +- {:.3f} s, E_R/E_T = {:.3f}, N_pp/N_wall = {:.2f}\n", "data",
                   c.data_summary->haff.tau, c.data_summary->haff.tau_sigma,
                   c.data_summary->ratio_rot_trans.empty() ? 0.0 : c.data_summary->ratio_rot_trans.back(),
                   c.data_summary->collision_ratio);
    }
    fmt::print("wrote {}/report.md, report.html, summary.json, results.h5 and the plots ({:.1f} s)\n", o.output,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return 0;
}

struct EnsembleOptions {
  std::string scenario;
  std::string model = roughgas::model_name(roughgas::Model::edmd);
  std::string output;
  std::vector<std::string> overrides;
  int realizations = 0;  // 0: run.realizations of the scenario
  bool quiet = false;
};

int ensemble_command(const EnsembleOptions& o) {
  const roughgas::Scenario scenario = roughgas::load_scenario(o.scenario, o.overrides);
  const roughgas::Model model = roughgas::parse_model(o.model);
  const std::string out = o.output.empty() ? fmt::format("{}_{}_ensemble.h5", scenario.name, o.model) : o.output;
  roughgas::check_output("-o", out, roughgas::OutputKind::file,
                         {{"the scenario", o.scenario}, {"data.file", scenario.data.file}});
  roughgas::h5md::Writer writer(out);  // fail early on an unwritable path, before a long run
  const std::vector<std::string> ignored = roughgas::compare::model_runner(model).ignored_keys(scenario);
  if (!o.quiet && !ignored.empty())
    fmt::print(stderr, "roughgas: {} does not use: {}\n", o.model, fmt::join(ignored, ", "));
  const int asked = o.realizations > 0 ? o.realizations : scenario.run.realizations;
  const roughgas::compare::Ensemble e = roughgas::compare::run_ensemble(scenario, model, asked, !o.quiet);
  roughgas::throw_if_stop_requested();
  roughgas::write_ensemble(writer, e.series, scenario);
  writer.write_string_attribute("/parameters", "model", o.model);
  writer.commit();
  if (!o.quiet) {
    if (static_cast<int>(e.series.size()) < asked)
      fmt::print("{} is deterministic: one realization stands for {}\n", o.model, asked);
    const std::size_t count = e.series.size();
    const int ranks = roughgas::ensemble::ranks(), threads = roughgas::ensemble::process_threads();
    fmt::print("{} through {}: {} realization{} on {} process{} of up to {} thread{}, {:.1f} s\n", scenario.source,
               o.model, count, count > 1 ? "s" : "", ranks, ranks > 1 ? "es" : "", threads, threads > 1 ? "s" : "",
               e.wall_seconds);
    fmt::print("wrote {}\n", out);
  }
  return 0;
}

struct FitCommandOptions {
  std::string data;
  std::string config;
  std::string model = kAutoModel;
  std::vector<std::string> fixes;
  std::vector<std::string> frees;
  std::vector<std::string> overrides;
  std::vector<std::string> candidates;
  int max_effects = 2;
  std::string output = "out/fit";
  bool list_effects = false;
  bool quiet = false;
};

int fit_command(const FitCommandOptions& o) {
  if (o.list_effects) {
    fmt::print("{}", roughgas::fit::effect_library_text());
    return 0;
  }
  if (o.data.empty()) throw roughgas::InputError("fit: --data FILE is required (or --list-effects)");
  const roughgas::compare::MeasuredData rows = roughgas::compare::read_measured_data(o.data);
  std::optional<roughgas::Scenario> config;
  if (!o.config.empty()) config = roughgas::load_scenario(o.config, o.overrides);
  roughgas::check_output("-o", o.output, roughgas::OutputKind::directory,
                         {{"--data", o.data}, {"--config", o.config}, {"data.file", config ? config->data.file : ""}});
  const roughgas::Scenario s = roughgas::fit::fit_scenario(rows, config);
  const roughgas::compare::MeasuredData data = roughgas::fit::binned_for_fit(rows);
  if (!o.quiet && data.time().size() < rows.time().size())
    fmt::print("{}: {} rows averaged in {} bins for the fit\n", o.data, rows.time().size(), data.time().size());
  std::fflush(stdout);  // before the fit's progress on stderr
  roughgas::fit::FitOptions options;
  if (o.model != kAutoModel) options.model = roughgas::parse_model(o.model);
  options.progress = !o.quiet;
  options.max_effects = o.max_effects;
  options.candidates = o.candidates;
  for (const auto& f : o.fixes) {
    const auto eq = f.find('=');
    if (eq == std::string::npos || eq == 0)
      throw roughgas::InputError(fmt::format("--fix {}: expected KEY=VALUE, e.g. contact.normal_restitution=0.8", f));
    options.fixed[f.substr(0, eq)] = roughgas::parse_fit_value(f.substr(0, eq), f.substr(eq + 1));
  }
  options.freed.insert(o.frees.begin(), o.frees.end());
  const auto start = std::chrono::steady_clock::now();
  const roughgas::fit::Diagnosis d = roughgas::fit::diagnose(s, data, options);
  roughgas::throw_if_stop_requested();
  if (roughgas::ensemble::writes_outputs()) roughgas::fit::write_diagnosis(d, data, o.output, ROUGHGAS_PYTHON);
  if (!o.quiet) {
    fmt::print("inner model: {} ({})\n", d.baseline.model, d.model_choice);
    fmt::print("baseline ({}): chi2/dof = {:.2f}, rms relative error = {:.3f}\n", d.baseline.model,
               d.baseline.chi2_per_dof, d.baseline.rms_relative_error);
    for (const auto& p : d.baseline.fitted) fmt::print("  {} = {:.4g} +- {:.2g}\n", p.key, p.value, p.sigma);
    if (d.baseline.verification.done)
      fmt::print(
          "  fresh {} ensemble at these values: chi2/dof = {:.2f}, rms = {:.3f}; generalized chi2 {:.1f} (weighted "
          "{:.1f})\n",
          d.baseline.model, d.baseline.verification.chi2_per_dof, d.baseline.verification.rms_relative_error,
          d.baseline.generalized_chi2, d.baseline.chi2);
    for (std::size_t i = 0; i < d.candidates.size(); ++i)
      fmt::print("  + {:<32} BIC {:9.1f} (baseline {:.1f}), rms {:.3f}\n", d.candidate_effects[i], d.candidates[i].bic,
                 d.baseline.bic, d.candidates[i].rms_relative_error);
    if (!d.selected_effects.empty()) {
      fmt::print("final fit with {}: chi2/dof = {:.2f}\n", fmt::join(d.selected_effects, ", "),
                 d.final_fit.chi2_per_dof);
      for (const auto& p : d.final_fit.fitted) fmt::print("  {} = {:.4g} +- {:.2g}\n", p.key, p.value, p.sigma);
    }
    fmt::print(
        "selected: {}; error before {:.3f}, after {:.3f}; wrote {}/diagnosis.json, report.md, fit.png ({:.0f} s)\n",
        d.selected_effects.empty() ? std::string("none") : fmt::format("{}", fmt::join(d.selected_effects, ", ")),
        d.baseline.rms_relative_error, d.final_fit.rms_relative_error, o.output,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  // Printed even with --quiet: "selected: none" must not read as "the model fits".
  fmt::print("{}", roughgas::fit::warnings_text(d));
  return 0;
}

struct SynthesizeOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  roughgas::compare::SyntheticOptions synthetic;
  std::string model = roughgas::model_name(synthetic.model);
  std::string output;
  bool quiet = false;
};

int synthesize_command(const SynthesizeOptions& o) {
  const roughgas::Scenario s = roughgas::load_scenario(o.scenario, o.overrides);
  if (o.output.empty()) throw roughgas::InputError("synthesize: -o FILE.csv is required");
  roughgas::check_output("-o", o.output, roughgas::OutputKind::file,
                         {{"the scenario", o.scenario}, {"data.file", s.data.file}});
  roughgas::compare::SyntheticOptions options = o.synthetic;
  options.model = roughgas::parse_model(o.model);
  const auto start = std::chrono::steady_clock::now();
  const roughgas::compare::MeasuredData d = roughgas::compare::synthesize(s, options);
  roughgas::throw_if_stop_requested();
  roughgas::compare::write_measured_data(d, o.output);
  if (!o.quiet)
    fmt::print("{} ensemble of {} realizations of {}, {} sample times: wrote {} ({:.1f} s)\n", options.model,
               o.synthetic.realizations, s.source, d.time().size(), o.output,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}

struct ExportOptions {
  std::string scenario;
  std::string output;
  std::vector<std::string> overrides;
  std::uint64_t realization = 0;
  bool quiet = false;
};

int export_command(const ExportOptions& o) {
  const roughgas::Scenario s = roughgas::load_scenario(o.scenario, o.overrides);
  roughgas::check_output("-o", o.output, roughgas::OutputKind::directory, {{"the scenario", o.scenario}});
  roughgas::lammps::write_deck(roughgas::lammps::export_deck(s, o.realization), o.output);
  if (!o.quiet)
    fmt::print("wrote {}/{} and its files (realization {}); run it there as: lmp -in {}\n", o.output,
               roughgas::lammps::kDeckFile, o.realization, roughgas::lammps::kDeckFile);
  return 0;
}

struct ImportOptions {
  std::string folder;
  std::string output;
  bool quiet = false;
};

int import_command(const ImportOptions& o) {
  roughgas::check_output("-o", o.output, roughgas::OutputKind::file, {});
  roughgas::lammps::write_import(o.folder, o.output);
  if (!o.quiet) fmt::print("wrote {} from the LAMMPS run in {}\n", o.output, o.folder);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const roughgas::ensemble::Session mpi(argc, argv);
  roughgas::install_stop_handlers();
  CLI::App app{
      "roughgas: granular gases of inelastic rough spheres through event-driven MD, "
      "kinetic theory and DEM"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("roughgas ") + ROUGHGAS_VERSION);

  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "Run one scenario through one model and write H5MD output");
  run_cmd->add_option("scenario", run.scenario, "Scenario file (TOML, SI units)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--model", run.model, "Model to run")
      ->check(CLI::IsMember(roughgas::model_names()))
      ->capture_default_str();
  run_cmd->add_option("-o,--output", run.output, "Output file (H5MD/HDF5); default <scenario>_<model>.h5");
  run_cmd->add_option("--set", run.overrides,
                      "Override a scenario key, the value read as TOML: --set particles.count=4000 "
                      "--set box.size=[1.2,1.2,1.2] (repeatable)");
  run_cmd
      ->add_option("--realization", run.realization,
                   "Realization index: the initial state uses a seed derived from initial.seed and this")
      ->check(integer_range(0, std::numeric_limits<std::int64_t>::max()))
      ->capture_default_str();
  run_cmd->add_flag("-q,--quiet", run.quiet, "No progress bar and no summary");
  run_cmd->add_option("--checkpoint", run.checkpoint.path,
                      "Write the run's state to this file at intervals (atomically), for --resume after a crash");
  run_cmd->add_option("--checkpoint-interval", run.checkpoint.interval, "Seconds of wall-clock between checkpoints")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  run_cmd
      ->add_option("--resume", run.checkpoint.resume,
                   "Continue from a checkpoint written by --checkpoint for the same scenario and --set options")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--sensor-logs", run.sensor_logs,
                      "DEM only: write one sensor log per dem.sensor_particles into this directory, through the "
                      "sensor model of dem.sensor_* (docs/user/sensor-logs.md)");
  run_cmd->add_option("--sensor-format", run.sensor_format, "Format of the sensor logs: csv or h5")
      ->capture_default_str();

  CompareOptions cmp;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare",
      "Run scenarios through EDMD, DEM and kinetic theory, lay them over measured data, write plots and a report");
  compare_cmd->add_option("scenarios", cmp.scenarios, "Scenario files; default the paper's drop57 and drop88")
      ->check(CLI::ExistingFile);
  compare_cmd->add_option("-o,--output", cmp.output, "Output directory")->capture_default_str();
  compare_cmd->add_option("--set", cmp.overrides, "Override a scenario key in every scenario (repeatable)");
  compare_cmd->add_option("--models", cmp.models, "Models to run")
      ->delimiter(',')
      ->check(CLI::IsMember(roughgas::model_names()))
      ->capture_default_str();
  compare_cmd
      ->add_option("--realizations", cmp.realizations,
                   "Realizations per particle model (default: run.realizations of each scenario)")
      ->check(integer_range(1, roughgas::kMaxRealizations));
  compare_cmd->add_flag("-q,--quiet", cmp.quiet, "No progress bars and no summary");

  EnsembleOptions ens;
  CLI::App* ensemble_cmd = app.add_subcommand(
      "ensemble",
      "Run realizations of one scenario through one model, on all cores and over the ranks under mpirun; write "
      "each realization's observables and their ensemble mean and standard error (H5MD)");
  ensemble_cmd->add_option("scenario", ens.scenario, "Scenario file (TOML, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  ensemble_cmd->add_option("--model", ens.model, "Model to run")
      ->check(CLI::IsMember(roughgas::model_names()))
      ->capture_default_str();
  ensemble_cmd
      ->add_option("--realizations", ens.realizations,
                   "Realizations, k = 0..R-1 as `run --realization k` (default: run.realizations of the scenario)")
      ->check(integer_range(1, roughgas::kMaxRealizations));
  ensemble_cmd->add_option("-o,--output", ens.output,
                           "Output file (H5MD/HDF5); default <scenario>_<model>_ensemble.h5");
  ensemble_cmd->add_option("--set", ens.overrides, "Override a scenario key, the value read as TOML (repeatable)");
  ensemble_cmd->add_flag("-q,--quiet", ens.quiet, "No progress bar and no summary");

  FitCommandOptions fitopt;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit", "Fit a model to measured data, test the residual, diagnose the missing effect, report before/after");
  fit_cmd->add_option("--data", fitopt.data, "Measured data (CSV or HDF5, the roughgas measured-data format)")
      ->check(CLI::ExistingFile);
  fit_cmd
      ->add_option("--config", fitopt.config,
                   "Scenario giving the box, spheres and contact law (default: the data header)")
      ->check(CLI::ExistingFile);
  std::vector<std::string> fit_models = roughgas::own_model_names();
  fit_models.insert(fit_models.begin(), kAutoModel);
  fit_cmd
      ->add_option("--model", fitopt.model,
                   "Inner model of the fit; auto: the EDMD where it runs the declared law (up to 5000 spheres), "
                   "else the theory")
      ->check(CLI::IsMember(fit_models))
      ->capture_default_str();
  fit_cmd->add_option("--fix", fitopt.fixes, "Hold a parameter: --fix contact.normal_restitution=0.8 (repeatable)");
  fit_cmd->add_option(
      "--free", fitopt.frees,
      "Fit a parameter held by default: --free contact.tangential_restitution (Walton's sticking beta_0; "
      "edmd, or theory without dem_contact_face)");
  fit_cmd->add_option("--set", fitopt.overrides, "Override a key of the --config scenario (repeatable)");
  std::vector<std::string> effect_names;
  for (const auto& e : roughgas::effect_library()) effect_names.push_back(e.name);
  fit_cmd
      ->add_option("--candidates", fitopt.candidates,
                   "Effects the diagnosis tries (repeatable; default the library's, see --list-effects)")
      ->check(CLI::IsMember(effect_names));
  fit_cmd->add_option("--max-effects", fitopt.max_effects, "Effects the diagnosis may add (0: the baseline only)")
      ->check(CLI::Range(0, 6))
      ->capture_default_str();
  fit_cmd->add_option("-o,--output", fitopt.output, "Output directory")->capture_default_str();
  fit_cmd->add_flag("--list-effects", fitopt.list_effects, "Print the effect library with parameters and sources");
  fit_cmd->add_flag("-q,--quiet", fitopt.quiet, "No summary");

  SynthesizeOptions syn;
  CLI::App* syn_cmd = app.add_subcommand(
      "synthesize",
      "Write measured-like data (the measured-data CSV format) from an ensemble of particle simulations; "
      "the scenario's effects act but are not written into the file");
  syn_cmd
      ->add_option("scenario", syn.scenario,
                   "Scenario file (TOML, SI units); its [run] schedule gives the sample times")
      ->required()
      ->check(CLI::ExistingFile);
  syn_cmd->add_option("--model", syn.model, "Particle model")
      ->check(CLI::IsMember(roughgas::model_names(true)))
      ->capture_default_str();
  syn_cmd->add_option("--realizations", syn.synthetic.realizations, "Realizations averaged (at least 2)")
      ->check(CLI::Range(2, roughgas::kMaxRealizations))
      ->capture_default_str();
  syn_cmd
      ->add_option("--relative-error-floor", syn.synthetic.relative_error_floor,
                   "Smallest sigma as a fraction of the value")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
  syn_cmd
      ->add_option("--observed-axes", syn.synthetic.observed_axes,
                   "Components the energies are summed over, as a camera sees them (xz: two of each)")
      ->check(CLI::IsMember({"x", "y", "z", "xy", "xz", "yz", "xyz"}))
      ->capture_default_str();
  syn_cmd->add_option(
      "--set", syn.overrides,
      "Override a scenario key: --set effects.rolling_resistance.coefficient=0.05 --set initial.seed=3 (repeatable)");
  syn_cmd->add_option("-o,--output", syn.output, "Output CSV file")->required();
  syn_cmd->add_flag("-q,--quiet", syn.quiet, "No summary");

  SensorsOptions sens;
  CLI::App* sensors_cmd = app.add_subcommand(
      "sensors",
      "Detect collisions in Smart-Particle sensor logs; write their times, P(dt >= t) of the intervals, the spin "
      "between collisions, plots and a summary");
  sensors_cmd->add_option("logs", sens.logs, "Sensor logs (CSV or HDF5, docs/user/sensor-logs.md)")->required();
  sensors_cmd->add_option("-o,--output", sens.output, "Output directory")->required();
  sensors_cmd
      ->add_option("--threshold", sens.detector.threshold,
                   "Smallest peak of |a| that is a collision, in m/s^2 (default 2 g)")
      ->capture_default_str();
  sensors_cmd
      ->add_option("--dead-time", sens.detector.dead_time,
                   "Seconds after a collision's peak within which peaks belong to it")
      ->capture_default_str();
  sensors_cmd->add_flag("-q,--quiet", sens.quiet, "No summary");

  const std::string lammps = roughgas::model_name(roughgas::Model::lammps);
  ExportOptions exp;
  CLI::App* export_cmd = app.add_subcommand("export", "Write a scenario as another program's input: " + lammps);
  export_cmd->require_subcommand(1);
  CLI::App* export_lammps = export_cmd->add_subcommand(
      lammps,
      "A LAMMPS deck (in.roughgas, its data file of the initial state): the DEM's contacts, walls, effects and "
      "time step; run it as lmp -in in.roughgas in its folder (docs/user/lammps.md)");
  export_lammps->add_option("scenario", exp.scenario, "Scenario file (TOML, SI units)")
      ->required()
      ->check(CLI::ExistingFile);
  export_lammps->add_option("-o,--output", exp.output, "Folder of the deck (made if missing)")->required();
  export_lammps->add_option("--set", exp.overrides, "Override a scenario key, as for run (repeatable)");
  export_lammps
      ->add_option("--realization", exp.realization,
                   "Realization index: the initial state uses a seed derived from initial.seed and this")
      ->check(integer_range(0, std::numeric_limits<std::int64_t>::max()))
      ->capture_default_str();
  export_lammps->add_flag("-q,--quiet", exp.quiet, "No summary");

  ImportOptions imp;
  CLI::App* import_cmd = app.add_subcommand("import", "Read another program's run of an exported deck: " + lammps);
  import_cmd->require_subcommand(1);
  CLI::App* import_lammps = import_cmd->add_subcommand(
      lammps, "The samples and contacts an exported deck's LAMMPS run wrote, as the H5MD observables of run");
  import_lammps->add_option("folder", imp.folder, "The deck's folder, after lmp -in in.roughgas ran there")
      ->required()
      ->check(CLI::ExistingDirectory);
  import_lammps->add_option("-o,--output", imp.output, "Output file (H5MD/HDF5)")->required();
  import_lammps->add_flag("-q,--quiet", imp.quiet, "No summary");

  CLI::App* schema_cmd = app.add_subcommand(
      "schema", "Print the scenario reference (every key: type, unit, default, allowed values, models) as Markdown");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with status 0; every malformed command line is bad input.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  }
  try {
    if (run_cmd->parsed()) return run_command(run);
    if (compare_cmd->parsed()) return compare_command(cmp);
    if (ensemble_cmd->parsed()) return ensemble_command(ens);
    if (fit_cmd->parsed()) return fit_command(fitopt);
    if (syn_cmd->parsed()) return synthesize_command(syn);
    if (sensors_cmd->parsed()) return sensors_command(sens);
    if (export_lammps->parsed()) return export_command(exp);
    if (import_lammps->parsed()) return import_command(imp);
    if (schema_cmd->parsed()) fmt::print("{}", roughgas::scenario_reference());
  } catch (const roughgas::WatchdogAlarm& a) {
    std::fprintf(stderr, "roughgas: watchdog: %s: nothing written\n", a.what());
    return roughgas::kWatchdogStatus;
  } catch (const roughgas::StopRequested& s) {  // a command whose ensembles a signal cut short
    std::fprintf(stderr, "roughgas: stopped by %s before the results were complete: nothing written\n",
                 s.signal == SIGINT ? "SIGINT" : "SIGTERM");
    return 128 + s.signal;
  } catch (const roughgas::InputError& e) {
    if (const int signal = roughgas::stop_signal(); signal != 0) {  // a partial run's figures failed a check
      std::fprintf(stderr, "roughgas: stopped by %s: nothing written\n", signal == SIGINT ? "SIGINT" : "SIGTERM");
      return 128 + signal;
    }
    std::fprintf(stderr, "roughgas: error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder that cannot be made, a permission, a full disk
    std::fprintf(stderr, "roughgas: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "roughgas: error: out of memory: the run's outputs (run.samples, output.snapshots times "
                 "particles.count, output.collision_log) or realizations do not fit; ask for fewer\n");
    return 2;
  } catch (const std::exception& e) {  // not the input's fault: a defect to report
    std::fprintf(stderr, "roughgas: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
