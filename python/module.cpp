// The Python module `roughgas`: the CLI's library from Python (docs/user/python.md). Scenarios
// through the CLI's parser, runs and ensembles of the models as NumPy arrays, compare's
// summary.json and fit's diagnosis.json as Python objects, the H5MD files of `roughgas run`.
// The engines run with the GIL released; errors a user can fix are roughgas.InputError.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <optional>

#include "compare/models.hpp"
#include "core/effects.hpp"
#include "core/error.hpp"
#include "core/h5md.hpp"
#include "core/model.hpp"
#include "core/schema.hpp"
#include "core/watchdog.hpp"
#include "fit/diagnosis.hpp"
#include "fit/observed.hpp"
#include "fit/parameters.hpp"
#include "fit/report.hpp"
#include "lammps/run.hpp"
#include "python/binding.hpp"

namespace roughgas::python {

namespace {

// `fit`'s model beside the models' names: default_inner_model's choice (as `roughgas fit --model auto`).
constexpr const char* kAutoModel = "auto";

py::object run(py::handle scenario_object, const std::string& model, std::int64_t realization) {
  const Scenario scenario = scenario_of(scenario_object);
  if (realization < 0) throw InputError(fmt::format("realization = {}: allowed an integer >= 0", realization));
  const compare::ModelRunner& runner = compare::model_runner(parse_model(model));
  compare::ModelRun result;
  {
    py::gil_scoped_release release;
    result = runner.run(scenario, {static_cast<std::uint64_t>(realization), false, {}});
  }
  py::object out = series_result(std::move(result.series), scenario);
  out.attr("model") = model;
  out.attr("realization") = realization;
  out.attr("ignored_keys") = runner.ignored_keys(scenario);
  return out;
}

int realizations_of(const Scenario& s, std::optional<int> realizations) {
  const int r = realizations.value_or(s.run.realizations);
  if (r < 1 || r > kMaxRealizations)
    throw InputError(fmt::format("realizations = {}: allowed an integer in [1, {}]", r, kMaxRealizations));
  return r;
}

py::object ensemble(py::handle scenario_object, const std::string& model, std::optional<int> realizations) {
  const Scenario scenario = scenario_of(scenario_object);
  const Model m = parse_model(model);
  const int r = realizations_of(scenario, realizations);
  compare::ModelResult result;
  {
    py::gil_scoped_release release;
    result = compare::run_model(scenario, m, r, nullptr, false);
  }
  return ensemble_result(std::move(result));
}

// compare's models: by default the project's own, as `roughgas compare` without --models; LAMMPS's
// lmp looked for before any model runs, where the lammps model is asked for.
std::vector<Model> models_of(const std::optional<std::vector<std::string>>& names) {
  std::vector<Model> out;
  for (const std::string& name : names.value_or(own_model_names())) out.push_back(parse_model(name));
  if (std::find(out.begin(), out.end(), Model::lammps) != out.end()) lammps::find_lmp();
  return out;
}

py::object compare_models(py::handle scenario_object, const std::optional<std::vector<std::string>>& models,
                          std::optional<int> realizations, py::handle data, py::handle header) {
  const Scenario scenario = scenario_of(scenario_object);
  const std::vector<Model> ms = models_of(models);
  const int r = realizations_of(scenario, realizations);
  std::optional<compare::MeasuredData> measured;
  if (!data.is_none()) measured = measured_data(data, header);
  std::vector<compare::ScenarioComparison> comparisons(1);
  {
    py::gil_scoped_release release;
    comparisons[0] = data.is_none() ? compare::compare_scenario(scenario, ms, r, false)
                                    : compare::compare_scenario(scenario, ms, r, false, std::move(measured));
  }
  return to_python(compare::summary_json(comparisons));
}

// `roughgas fit`'s options from Python's: the model, --fix KEY=VALUE (each value checked as the
// CLI checks it), --free, --candidates, --max-effects.
fit::FitOptions fit_options(const std::string& model, const py::dict& fix, const std::vector<std::string>& free,
                            const std::vector<std::string>& candidates, int max_effects) {
  fit::FitOptions options;
  if (model != kAutoModel) options.model = parse_model(model);
  if (max_effects < 0 || max_effects > 6)
    throw InputError(fmt::format("max_effects = {}: allowed an integer in [0, 6]", max_effects));
  options.max_effects = max_effects;
  for (const std::string& c : candidates)
    if (!find_effect(c)) {
      std::vector<std::string> names;
      for (const EffectInfo& e : effect_library()) names.push_back(e.name);
      throw InputError(
          fmt::format("candidates: '{}' is not an effect of the library; allowed: {}", c, fmt::join(names, ", ")));
    }
  options.candidates = candidates;
  for (const auto& [key_object, value_object] : fix) {
    const std::string key = py::str(key_object);
    // A number as it is; anything else read as the CLI reads the text after '='.
    if (py::isinstance<py::float_>(value_object) || py::isinstance<py::int_>(value_object)) {
      const double value = value_object.cast<double>();
      check_fit_value(key, value);
      options.fixed[key] = value;
    } else {
      options.fixed[key] = parse_fit_value(key, py::str(value_object));
    }
  }
  options.freed.insert(free.begin(), free.end());
  return options;
}

py::object fit_data(py::handle data, py::handle header, py::handle config, py::handle set, const std::string& model,
                    const py::dict& fix, const std::vector<std::string>& free,
                    const std::vector<std::string>& candidates, int max_effects) {
  const compare::MeasuredData rows = measured_data(data, header);
  std::optional<Scenario> scenario_config;
  if (!config.is_none()) scenario_config = scenario_of(config, set);
  const fit::FitOptions options = fit_options(model, fix, free, candidates, max_effects);
  fit::Diagnosis d;
  {
    py::gil_scoped_release release;
    d = fit::diagnose(fit::fit_scenario(rows, scenario_config), fit::binned_for_fit(rows), options);
  }
  return to_python(fit::diagnosis_json(d));
}

// The standard errors `roughgas ensemble` writes beside the means of the observables `names`, and its count of
// realizations.
void add_ensemble_errors(py::object& out, const std::string& path, const std::vector<std::string>& names) {
  py::dict errors;
  for (const std::string& name : names) {
    const std::string dataset = fmt::format("/observables/{}/standard_error", name);
    if (!h5md::has_object(path, dataset)) continue;
    std::vector<std::size_t> dims;
    std::vector<double> values = h5md::read_double_dataset(path, dataset, &dims);
    std::vector<py::ssize_t> shape(dims.begin(), dims.end());
    errors[name.c_str()] = owning_array(std::move(values), shape);
  }
  int realizations = 0;
  while (h5md::has_object(path, fmt::format("/realizations/{}", realizations))) ++realizations;
  out.attr("standard_error") = errors;
  out.attr("realizations") = realizations;
}

// A file of `roughgas run` (one realization's series) or of `roughgas ensemble` (the means in the
// series' fields, with standard_error and realizations); other HDF5 files are refused by name.
py::object read(py::handle path_object) {
  const std::string path = py::str(py::module_::import("os").attr("fspath")(path_object));
  if (!h5md::has_object(path, "/observables/translational_energy") || !h5md::has_object(path, "/parameters"))
    throw InputError(
        fmt::format("HDF5 file '{}': no /observables/translational_energy and /parameters; read() "
                    "reads the files of `roughgas run` and `roughgas ensemble` (compare's results.h5: "
                    "docs/user/outputs.md, with h5py)",
                    path));
  Series series = read_series(path);
  const std::vector<std::string> names = sampled_observable_names(series);
  py::object scenario = make_scenario(h5md::read_string_attribute(path, "/parameters", "scenario_toml"), path);
  py::object out = series_result(std::move(series), scenario_of(scenario));
  out.attr("model") = h5md::read_string_attribute(path, "/parameters", "model");
  out.attr("scenario") = scenario;
  if (h5md::has_object(path, "/realizations")) add_ensemble_errors(out, path, names);
  return out;
}

}  // namespace

}  // namespace roughgas::python

PYBIND11_MODULE(roughgas, m) {
  namespace py = pybind11;
  namespace rp = roughgas::python;
  m.doc() = "roughgas: granular gases of inelastic rough spheres (EDMD, DEM, kinetic theory) from Python";
  m.attr("__version__") = ROUGHGAS_VERSION;
  py::register_exception<roughgas::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<roughgas::WatchdogAlarm>(m, "WatchdogAlarm", PyExc_RuntimeError);
  rp::bind_scenario(m);
  m.def(
      "models", [] { return roughgas::model_names(); },
      "Every model's name; compare runs the project's own (all but lammps) unless told which.");
  m.def("run", &rp::run, py::arg("scenario"), py::kw_only(), py::arg("model") = "edmd", py::arg("realization") = 0,
        "One realization of a scenario through one model (as `roughgas run`): NumPy arrays.");
  m.def("ensemble", &rp::ensemble, py::arg("scenario"), py::arg("model") = "edmd", py::kw_only(),
        py::arg("realizations") = py::none(),
        "Realizations of seeds derived from initial.seed (default run.realizations) on all cores: the "
        "observables' means and standard errors.");
  m.def("compare", &rp::compare_models, py::arg("scenario"), py::kw_only(), py::arg("models") = py::none(),
        py::arg("realizations") = py::none(), py::arg("data") = py::none(), py::arg("header") = py::none(),
        "The scenario through the models against measured data (default the scenario's data.file): "
        "summary.json's content.");
  m.def("fit", &rp::fit_data, py::arg("data"), py::kw_only(), py::arg("header") = py::none(),
        py::arg("config") = py::none(), py::arg("set") = py::none(), py::arg("model") = rp::kAutoModel,
        py::arg("fix") = py::dict(), py::arg("free") = std::vector<std::string>{},
        py::arg("candidates") = std::vector<std::string>{}, py::arg("max_effects") = 2,
        "Fits a model to measured data and diagnoses the missing effect (as `roughgas fit`): "
        "diagnosis.json's content.");
  m.def("read", &rp::read, py::arg("path"),
        "The series of an H5MD file `roughgas run` wrote, as run() returns it; of a file of `roughgas ensemble`, "
        "the means, with standard_error and realizations.");
}
