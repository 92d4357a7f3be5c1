#include "compare/measured_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string_view>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/h5md.hpp"
#include "compare/observables.hpp"

namespace roughgas::compare {

const std::vector<std::string>& measured_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> out = {"time"};
    for (const ObservableInfo& o : observable_library()) {
      out.push_back(o.name);
      out.push_back(o.sigma_column());
    }
    return out;
  }();
  return columns;
}

namespace {

const std::vector<std::string> kRequiredKeys = {
    "N",     "box", "diameter", "mass", "moment_of_inertia", "observed_translational_dof", "observed_rotational_dof",
    "source"};

constexpr std::string_view kFirstLine = "# roughgas measured-data v1";

std::string_view trim(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string_view::npos) return {};
  const auto b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// A finite decimal number and nothing else (a leading '+' allowed).
bool parse_number(std::string_view text, double& out) {
  std::string_view t = trim(text);
  if (t.size() > 1 && t.front() == '+' && t[1] != '-') t.remove_prefix(1);
  if (t.empty()) return false;
  const auto [end, error] = std::from_chars(t.data(), t.data() + t.size(), out);
  return error == std::errc() && end == t.data() + t.size() && std::isfinite(out);
}

// The header values: numbers, an integer count, a box [x, y, z].
void interpret_header(MeasuredData& d, const std::string& where_prefix) {
  for (const auto& key : kRequiredKeys)
    if (!d.header.count(key))
      throw InputError(fmt::format("{}: missing header key '{}' (expected a line '# {}: ...'; required keys: {})",
                                   where_prefix, key, key, fmt::format("{}", fmt::join(kRequiredKeys, ", "))));
  auto number = [&](const std::string& key, bool positive) {
    double x;
    if (!parse_number(d.header.at(key), x) || (positive && !(x > 0)))
      throw InputError(fmt::format("{}: header '{}: {}' is not {}", where_prefix, key, d.header.at(key),
                                   positive ? "a positive number" : "a number"));
    return x;
  };
  auto integer = [&](const std::string& key, int lo, int hi) {
    const double x = number(key, false);
    if (x != std::floor(x) || x < lo || x > hi)
      throw InputError(fmt::format("{}: header '{}: {}' is not an integer in [{}, {}]", where_prefix, key,
                                   d.header.at(key), lo, hi));
    return static_cast<int>(x);
  };
  d.particles = integer("N", 1, 1 << 30);
  d.diameter = number("diameter", true);
  d.mass = number("mass", true);
  d.moment_of_inertia = number("moment_of_inertia", true);
  d.observed_translational_dof = integer("observed_translational_dof", 1, 3);
  d.observed_rotational_dof = integer("observed_rotational_dof", 1, 3);
  d.source = d.header.at("source");
  const std::string box(trim(d.header.at("box")));
  if (box.size() < 2 || box.front() != '[' || box.back() != ']')
    throw InputError(fmt::format("{}: header 'box: {}' is not of the form [x, y, z] (m)", where_prefix, box));
  std::stringstream ss(box.substr(1, box.size() - 2));
  std::string item;
  int k = 0;
  while (std::getline(ss, item, ',')) {
    double x;
    if (k >= 3 || !parse_number(item, x) || !(x > 0))
      throw InputError(fmt::format("{}: header 'box: {}' is not of the form [x, y, z] with three positive lengths (m)",
                                   where_prefix, box));
    d.box[k++] = x;
  }
  if (k != 3)
    throw InputError(fmt::format("{}: header 'box: {}' needs three lengths [x, y, z] (m)", where_prefix, box));
  if (d.header.count("observed_axes")) {
    d.observed_axes = trim(d.header.at("observed_axes"));
    const int dof = std::max(d.observed_translational_dof, d.observed_rotational_dof);
    if (static_cast<int>(d.observed_axes.size()) != dof ||
        d.observed_axes.find_first_not_of("xyz") != std::string::npos)
      throw InputError(fmt::format("{}: header 'observed_axes: {}' must name {} of the axes x, y, z (e.g. 'xz')",
                                   where_prefix, d.observed_axes, dof));
  }
}

InputError too_many_rows(const std::string& path) {
  return InputError(fmt::format("{}: more than {} data rows; allowed at most {} (average neighbouring rows first)",
                                path, kMaxDataRows, kMaxDataRows));
}

// The times start at 0 or later and increase; `line_of(row)` says where a row came from.
template <class LineOf>
void check_times(const std::vector<double>& t, const std::string& path, LineOf line_of) {
  if (t.empty()) throw InputError(fmt::format("{}: no data rows", path));
  if (t.size() > kMaxDataRows) throw too_many_rows(path);
  if (!(t[0] >= 0))
    throw InputError(
        fmt::format("{}{}: time = {} is negative; expected times >= 0 that strictly increase", path, line_of(0), t[0]));
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(
          fmt::format("{}{}: time = {} does not increase (previous row: {}); expected strictly "
                      "increasing times",
                      path, line_of(i), t[i], t[i - 1]));
}

// A running count (an observable's `cumulative`) never decreases.
template <class LineOf>
void check_cumulative(const MeasuredData& d, const std::string& path, LineOf line_of) {
  for (const ObservableInfo& o : observable_library()) {
    if (!o.cumulative || !d.has(o.name)) continue;
    const std::vector<double>& v = d[o.name];
    for (std::size_t i = 1; i < v.size(); ++i)
      if (v[i] < v[i - 1])
        throw InputError(
            fmt::format("{}{}: {} = {} decreases (previous row: {}); expected a cumulative count that "
                        "never decreases",
                        path, line_of(i), o.name, v[i], v[i - 1]));
  }
}

// Row-level checks shared by CSV and HDF5 input; `line_of(row)` says where a row came from.
template <class LineOf>
void check_values(const MeasuredData& d, const std::string& path, LineOf line_of) {
  check_times(d.time(), path, line_of);
  for (const auto& [name, values] : d.columns) {
    if (name == "time") continue;
    for (std::size_t i = 0; i < values.size(); ++i) {
      const bool sigma = name.size() > 6 && name.compare(name.size() - 6, 6, "_sigma") == 0;
      if (values[i] < 0 || (sigma && values[i] == 0))
        throw InputError(fmt::format("{}{}: {} = {} is {}; expected {}", path, line_of(i), name, values[i],
                                     values[i] < 0 ? "negative" : "zero",
                                     sigma ? "a positive uncertainty" : "a value >= 0"));
    }
  }
  check_cumulative(d, path, line_of);
  for (const ObservableInfo& o : observable_library())
    if (d.has(o.sigma_column()) && !d.has(o.name))
      throw InputError(fmt::format("{}: column '{}_sigma' without the column '{}'", path, o.name, o.name));
}

// A line '# key: value' of the header.
void read_header_line(MeasuredData& d, std::string_view line, const std::string& path, int number) {
  const auto colon = line.find(':');
  if (colon == std::string_view::npos)
    throw InputError(fmt::format("{}:{}: header line '{}' is not of the form '# key: value'", path, number, line));
  d.header[std::string(trim(line.substr(1, colon - 1)))] = std::string(trim(line.substr(colon + 1)));
}

// The column line: known names, each once, time among them; the columns made in `d`.
std::vector<std::string> read_column_line(MeasuredData& d, std::string_view line, const std::string& path, int number) {
  std::vector<std::string> names;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    names.emplace_back(trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (const auto& n : names) {
    if (std::find(measured_columns().begin(), measured_columns().end(), n) == measured_columns().end())
      throw InputError(fmt::format("{}:{}: unknown column '{}'; allowed columns: {}", path, number, n,
                                   fmt::format("{}", fmt::join(measured_columns(), ", "))));
    if (d.columns.count(n)) throw InputError(fmt::format("{}:{}: column '{}' appears twice", path, number, n));
    d.columns[n];
  }
  if (!d.columns.count("time"))
    throw InputError(fmt::format("{}:{}: the columns lack 'time' (s), the one required column", path, number));
  return names;
}

// One data row: as many numbers as the column line has names.
void read_row(std::string_view line, const std::vector<std::vector<double>*>& columns,
              const std::vector<std::string>& names, const std::string& path, int number) {
  const std::size_t cells = static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  if (cells != columns.size())
    throw InputError(fmt::format("{}:{}: {} cells where the column line has {} ({})", path, number, cells,
                                 columns.size(), fmt::format("{}", fmt::join(names, ","))));
  std::size_t start = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t comma = std::min(line.find(',', start), line.size());
    const std::string_view cell = trim(line.substr(start, comma - start));
    double x;
    if (!parse_number(cell, x))
      throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", path, number, names[c], cell));
    columns[c]->push_back(x);
    start = comma + 1;
  }
}

MeasuredData read_csv(const std::string& path) {
  const std::string text = read_text_file(path, "measured data file");
  const std::string_view all(text);
  MeasuredData d;
  d.path = path;
  std::vector<std::vector<double>*> columns;
  std::vector<std::string> names;
  std::vector<int> row_line;
  int number = 0;
  for (std::size_t pos = 0; pos < all.size() || number == 0;) {
    const std::size_t end = std::min(all.find('\n', pos), all.size());
    const std::string_view line = trim(all.substr(pos, end - pos));
    pos = end + 1;
    if (++number == 1) {
      if (line != kFirstLine)
        throw InputError(fmt::format("{}:1: expected the first line '{}', found '{}'", path, kFirstLine, line));
    } else if (line.empty()) {
      continue;
    } else if (line[0] == '#') {
      if (!columns.empty())
        throw InputError(
            fmt::format("{}:{}: header line after the column line; header lines come first", path, number));
      read_header_line(d, line, path, number);
    } else if (columns.empty()) {
      interpret_header(d, path);
      names = read_column_line(d, line, path, number);
      for (const auto& n : names) columns.push_back(&d.columns.at(n));
    } else {
      if (row_line.size() == kMaxDataRows) throw too_many_rows(path);
      read_row(line, columns, names, path, number);
      row_line.push_back(number);
    }
  }
  if (columns.empty()) {
    interpret_header(d, path);
    throw InputError(fmt::format("{}: no column line (expected e.g. 'time,translational_energy,...')", path));
  }
  check_values(d, path, [&](std::size_t row) { return fmt::format(":{}", row_line[row]); });
  return d;
}

// The columns of `d` once its header is read: known names, time among them, all of one length,
// then the row-level checks. `object` is how a column is named ("dataset '/", "column '").
void check_columns(const MeasuredData& d, const std::string& object) {
  for (const auto& [name, values] : d.columns)
    if (std::find(measured_columns().begin(), measured_columns().end(), name) == measured_columns().end())
      throw InputError(fmt::format("{}: unknown {}{}'; allowed columns: {}", d.path, object, name,
                                   fmt::format("{}", fmt::join(measured_columns(), ", "))));
  if (!d.has("time")) throw InputError(fmt::format("{}: no {}time' (s), the one required column", d.path, object));
  for (const auto& [name, values] : d.columns)
    if (values.size() != d.time().size())
      throw InputError(fmt::format("{}: {}{}' has {} values where {}time' has {}", d.path, object, name, values.size(),
                                   object, d.time().size()));
  check_values(d, d.path, [](std::size_t row) { return fmt::format(" (row {})", row); });
}

MeasuredData read_hdf5(const std::string& path) {
  MeasuredData d;
  d.path = path;
  std::vector<std::string> keys = kRequiredKeys;
  keys.push_back("observed_axes");
  for (const auto& key : keys) {
    try {
      d.header[key] = h5md::read_string_attribute(path, "/", key);
    } catch (const InputError&) {
      // absent: interpret_header names the missing required ones
    }
  }
  const std::string version = [&] {
    try {
      return h5md::read_string_attribute(path, "/", "format");
    } catch (const InputError&) {
      return std::string();
    }
  }();
  if (version != kFirstLine.substr(2))
    throw InputError(fmt::format("{}: expected the root attribute format = '{}'", path, kFirstLine.substr(2)));
  interpret_header(d, path);
  for (const auto& name : measured_columns())
    if (h5md::has_object(path, "/" + name)) d.columns[name] = h5md::read_double_dataset(path, "/" + name);
  check_columns(d, "dataset '/");
  return d;
}

std::vector<int> axes(const std::string& named, int dof) {
  std::vector<int> out;
  if (named.empty()) {
    for (int a = 0; a < dof; ++a) out.push_back(a);
  } else {
    for (int a = 0; a < dof; ++a) out.push_back(named[a] - 'x');
  }
  return out;
}

}  // namespace

std::vector<int> MeasuredData::translational_axes() const { return axes(observed_axes, observed_translational_dof); }
std::vector<int> MeasuredData::rotational_axes() const { return axes(observed_axes, observed_rotational_dof); }

MeasuredData read_measured_data(const std::string& path) {
  const bool hdf5 = path.size() > 3 && (path.compare(path.size() - 3, 3, ".h5") == 0 ||
                                        (path.size() > 5 && path.compare(path.size() - 5, 5, ".hdf5") == 0));
  return hdf5 ? read_hdf5(path) : read_csv(path);
}

MeasuredData measured_data(const std::string& name, std::map<std::string, std::string> header,
                           std::map<std::string, std::vector<double>> columns) {
  MeasuredData d;
  d.path = name;
  d.header = std::move(header);
  interpret_header(d, name);
  d.columns = std::move(columns);
  check_columns(d, "column '");
  return d;
}

void check_same_gas(const MeasuredData& d, const Scenario& s) {
  if (d.particles != s.particles.count)
    throw InputError(fmt::format("{}: header N = {}, particles.count = {} in '{}': allowed data of the scenario's gas",
                                 d.path, d.particles, s.particles.count, s.source));
  for (int axis = 0; axis < 3; ++axis)
    if (std::abs(d.box[axis] - s.box.size[axis]) > 1e-9 * s.box.size[axis])
      throw InputError(
          fmt::format("{}: header box = [{}, {}, {}] m, box.size = [{}, {}, {}] m in '{}': allowed data "
                      "of the scenario's box",
                      d.path, d.box[0], d.box[1], d.box[2], s.box.size[0], s.box.size[1], s.box.size[2], s.source));
}

void write_measured_data(const MeasuredData& d, const std::string& path) {
  std::ostringstream out;
  out << kFirstLine << "\n";
  out << fmt::format("# N: {}\n# box: [{:.10g}, {:.10g}, {:.10g}]\n", d.particles, d.box[0], d.box[1], d.box[2]);
  out << fmt::format("# diameter: {:.10g}\n# mass: {:.10g}\n# moment_of_inertia: {:.10g}\n", d.diameter, d.mass,
                     d.moment_of_inertia);
  out << fmt::format("# observed_translational_dof: {}\n# observed_rotational_dof: {}\n", d.observed_translational_dof,
                     d.observed_rotational_dof);
  if (!d.observed_axes.empty()) out << "# observed_axes: " << d.observed_axes << "\n";
  out << "# source: " << d.source << "\n";
  std::vector<std::string> present;
  for (const auto& c : measured_columns())
    if (d.has(c)) present.push_back(c);
  out << fmt::format("{}\n", fmt::join(present, ","));
  for (std::size_t i = 0; i < d.time().size(); ++i) {
    std::vector<std::string> row;
    for (const auto& c : present) row.push_back(fmt::format("{:.10g}", d[c][i]));
    out << fmt::format("{}\n", fmt::join(row, ","));
  }
  write_file(path, out.str());
}

}  // namespace roughgas::compare
