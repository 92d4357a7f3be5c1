#pragma once
// The pieces of the Python module (module.cpp): conversions between the library's values and
// Python's, the Scenario class, the results of the models as NumPy arrays, measured data from
// Python. docs/user/python.md describes what Python sees.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <toml++/toml.h>

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "compare/comparison.hpp"
#include "compare/measured_data.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"

namespace roughgas::python {

namespace py = pybind11;

// A NumPy array over the vector's own memory: the vector is moved into a capsule the array
// owns, so nothing is copied. `shape` empty: 1-D of the vector's length.
template <class T>
py::array_t<T> owning_array(std::vector<T>&& values, std::vector<py::ssize_t> shape = {}) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  if (shape.empty()) shape = {static_cast<py::ssize_t>(owned->size())};
  return py::array_t<T>(shape, owned->data(), owner);
}

// Vectors of three as an (n, 3) array over their own memory (Eigen::Vector3d holds three
// contiguous doubles, as the H5MD writer's flatten reads them).
py::array_t<double> owning_array(std::vector<Eigen::Vector3d>&& vectors);

// JSON (summary.json, diagnosis.json) as Python's json.load reads the file: objects as dicts,
// arrays as lists, numbers that are not finite (written as null) as None.
py::object to_python(const nlohmann::json& j);

// Whether `value` is a list, a tuple or an array of at least one dimension (not a str, not a
// NumPy scalar), and its items (an array's as Python numbers).
bool is_sequence(py::handle value);
py::list items_of(py::handle value);

// A TOML value as a Python value (tables as dicts, arrays as lists).
py::object to_python(const toml::node& n);

// A Python value as the TOML text of a --set value: bool, int, float, str, a sequence as an
// array, a mapping as an inline table. InputError naming `key` for anything else.
std::string toml_value_text(const std::string& key, py::handle value);

// "key=value" overrides (the CLI's --set) from a mapping of dotted keys to Python values; a
// nested mapping stands for its keys' dotted names, an empty one for an empty table.
std::vector<std::string> set_overrides(py::handle mapping, const std::string& prefix = "");

// The Scenario class, with attribute access to every key of the schema.
void bind_scenario(py::module_& m);
// The scenario of a roughgas.Scenario or of a scenario file's path, with `set`'s overrides.
Scenario scenario_of(py::handle scenario, py::handle set = py::none());
// A Python Scenario over the TOML text `text` read from `source`.
py::object make_scenario(const std::string& text, const std::string& source);

// One run's series as a types.SimpleNamespace of arrays; intervals from the scenario's selection.
py::object series_result(Series&& series, const Scenario& scenario);
// An ensemble's means and standard errors.
py::object ensemble_result(compare::ModelResult&& result);

// Measured data from a path or from a mapping of columns with a mapping of header keys.
compare::MeasuredData measured_data(py::handle data, py::handle header);

}  // namespace roughgas::python
