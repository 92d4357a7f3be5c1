#pragma once
// One scenario through several models, ensemble averaged, summarized against measured data.
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "compare/fit.hpp"
#include "compare/intervals.hpp"
#include "compare/measured_data.hpp"
#include "compare/steady_state.hpp"
#include "core/model.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"

namespace roughgas::compare {

// Ensemble means and standard errors of a model's observables on the scenario's sample times,
// by the names of compare/observables.hpp: each observable, an energy's per-axis parts
// (component_name) and, when data are given, its observed part (observed_name).
struct ModelResult {
  Model model{};
  int realizations = 1;
  std::vector<double> time;
  std::map<std::string, std::vector<double>> mean, standard_error;
  std::vector<std::map<std::string, std::vector<double>>> runs;  // each realization's observables
  std::vector<double> collision_intervals;  // s, between consecutive collisions of one particle (interval_selection)
  std::optional<SensorIntervals> sensor_intervals;  // the DEM's sensor particles', under compare's intervals
  std::optional<SteadyState> steady_state;          // of a permanently driven scenario
  double wall_seconds = 0.0;
  double steps = 0.0;  // the realizations' mean Series::step at their last sample: events (EDMD), time steps (DEM)
};

// A model's realizations of a scenario in realization order: each one's series and, where
// compare compares intervals and the model has sensors (`sensed`), the collisions its sensors
// detected. The deterministic theory runs once.
struct Ensemble {
  std::vector<Series> series;
  std::vector<std::vector<ParticleCollision>> detected;
  bool sensed = false;
  double wall_seconds = 0.0;
};

// Runs `realizations` independent initial states (seeds derived from initial.seed and the
// realization index) through the ensemble runner (core/ensemble.hpp): on all cores and, under
// MPI, over the ranks, the same ensemble whatever the scheduling. Throws InputError naming the
// model and the scenario for a failed realization, WatchdogAlarm for one a watchdog stopped.
Ensemble run_ensemble(const Scenario& scenario, Model model, int realizations, bool show_progress);

// run_ensemble's realizations reduced to their ensemble means and standard errors;
// `steady_state`: with the steady state of a permanently driven scenario.
ModelResult run_model(const Scenario& scenario, Model model, int realizations, const MeasuredData* data,
                      bool show_progress, bool steady_state = false);

// The named observables of ModelResult for one run (the observed parts when data are given).
std::map<std::string, std::vector<double>> named_observables(const Series& series, const MeasuredData* data);

// The numbers of the report's table for one model or for the data.
struct Summary {
  HaffFit haff;                         // of the (observed) translational energy
  std::vector<double> ratio_times;      // s
  std::vector<double> ratio_rot_trans;  // E_R/E_T at ratio_times
  double collision_ratio = 0.0;         // N_pp/N_wall at the end of the window
  double collisions_particle_coefficient = 0.0, collisions_wall_coefficient = 0.0;  // C of C ln(1 + t/tau)
  double window_start = 0.0, window_end = 0.0;                                      // s
  // Against the data (absent for the data itself or without data): relative deviations.
  std::optional<double> tau_deviation, collision_ratio_deviation, rms_relative_error;
  std::vector<double> ratio_deviation;
};

Summary summarize(const std::vector<double>& time, const std::vector<double>& translational,
                  const std::vector<double>& translational_sigma, const std::vector<double>& rotational,
                  const std::vector<double>& collisions_particle, const std::vector<double>& collisions_wall,
                  const std::vector<double>& ratio_times, double window_start, double window_end);
Summary summarize_model(const ModelResult& r, const Scenario& s, const MeasuredData* data);
Summary summarize_data(const MeasuredData& d, const Scenario& s);
// Fills the deviations of `model` from `data`; rms over every data point of E_T and E_R of
// (model/data - 1), the model interpolated in log-log at the data's times.
void compare_with_data(Summary& model, const Summary& data, const ModelResult& r, const MeasuredData& d);

// Linear interpolation of y(t) at x, held constant outside the range (t increasing).
double interpolate(const std::vector<double>& t, const std::vector<double>& y, double x);

struct ScenarioComparison {
  Scenario scenario;
  std::optional<MeasuredData> data;
  std::vector<ModelResult> models;
  std::map<Model, Summary> summaries;
  std::optional<Summary> data_summary;
  std::optional<IntervalComparison> intervals;  // when the scenario sets compare.interval_*
};

// Against the scenario's data.file where it names one.
ScenarioComparison compare_scenario(const Scenario& scenario, const std::vector<Model>& models, int realizations,
                                    bool show_progress);
// Against `data` (none: without data), which must be of the scenario's gas (check_same_gas).
ScenarioComparison compare_scenario(const Scenario& scenario, const std::vector<Model>& models, int realizations,
                                    bool show_progress, std::optional<MeasuredData> data);

// summary.json's content: per scenario, each model's Summary (and steady state, intervals) and the data's.
nlohmann::json summary_json(const std::vector<ScenarioComparison>& comparisons);

// Writes DIR/results.h5, DIR/summary.json, DIR/report.md, DIR/report.html and, through
// /usr/bin/python3 with matplotlib, DIR/<scenario>.png and .pdf. Each file is written under a
// temporary name and renamed when complete.
void write_report(const std::vector<ScenarioComparison>& comparisons, const std::string& directory,
                  const std::string& python);

}  // namespace roughgas::compare
