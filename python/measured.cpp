// Measured data from Python: a file path (CSV or HDF5, read as `roughgas fit --data` reads it), or
// columns (a mapping of names to NumPy arrays or lists) with the header keys as a dict, checked as
// a file's rows and header lines are (compare/measured_data.hpp).
#include <fmt/format.h>

#include "core/error.hpp"
#include "python/binding.hpp"

namespace roughgas::python {

namespace {

// The name the messages give data passed as arrays.
constexpr const char* kArrays = "<arrays>";

// A header value as a file's '# key: value' line would give it: numbers as Python prints them, a
// sequence as [x, y, z].
std::string header_text(py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (is_sequence(value)) {
    const py::list items = items_of(value);
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + py::str(items[i]).cast<std::string>();
    return "[" + out + "]";
  }
  return py::str(value);
}

std::vector<double> column(const std::string& name, py::handle values) {
  const py::array_t<double, py::array::c_style | py::array::forcecast> a =
      py::module_::import("numpy").attr("asarray")(values, "float64");
  if (a.ndim() != 1)
    throw InputError(fmt::format("{}: column '{}' has shape {}; expected a 1-D array of the rows", kArrays, name,
                                 py::str(a.attr("shape")).cast<std::string>()));
  return std::vector<double>(a.data(), a.data() + a.size());
}

}  // namespace

compare::MeasuredData measured_data(py::handle data, py::handle header) {
  if (py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__")) {
    if (!header.is_none())
      throw InputError("header: given with a data file, whose own header lines apply; allowed with columns only");
    return compare::read_measured_data(py::str(py::module_::import("os").attr("fspath")(data)));
  }
  if (!py::hasattr(data, "items"))
    throw InputError(
        fmt::format("data = {}: expected a file path or a dict of columns (time, translational_energy, "
                    "...) with header = {{...}}",
                    py::repr(data).cast<std::string>()));
  if (header.is_none() || !py::hasattr(header, "items"))
    throw InputError(
        fmt::format("header = {}: data as columns need the header keys as a dict (N, box, diameter, "
                    "mass, moment_of_inertia, observed_translational_dof, observed_rotational_dof, "
                    "source)",
                    py::repr(header).cast<std::string>()));
  std::map<std::string, std::string> keys;
  for (const auto item : header.attr("items")()) {
    const auto pair = item.cast<py::tuple>();
    keys[py::str(pair[0])] = header_text(pair[1]);
  }
  std::map<std::string, std::vector<double>> columns;
  for (const auto item : data.attr("items")()) {
    const auto pair = item.cast<py::tuple>();
    const std::string name = py::str(pair[0]);
    columns[name] = column(name, pair[1]);
  }
  return compare::measured_data(kArrays, std::move(keys), std::move(columns));
}

}  // namespace roughgas::python
