// Conversions between the library's values (JSON, TOML, vectors) and Python's.
#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/scenario_reader.hpp"
#include "python/binding.hpp"

namespace roughgas::python {

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d holds three contiguous doubles");

py::array_t<double> owning_array(std::vector<Eigen::Vector3d>&& vectors) {
  auto* owned = new std::vector<Eigen::Vector3d>(std::move(vectors));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<Eigen::Vector3d>*>(p); });
  const double* first = owned->empty() ? nullptr : owned->front().data();
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size()), py::ssize_t{3}}, first, owner);
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [key, value] : j.items()) d[py::str(key)] = to_python(value);
      return d;
    }
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& value : j) l.append(to_python(value));
      return l;
    }
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double x = j.get<double>();
      return std::isfinite(x) ? py::object(py::float_(x)) : py::object(py::none());  // dump() writes null
    }
    default:
      return py::none();
  }
}

bool is_sequence(py::handle value) {
  if (py::isinstance<py::str>(value)) return false;
  if (py::hasattr(value, "ndim")) return value.attr("ndim").cast<int>() > 0;
  return py::isinstance<py::sequence>(value);
}

py::list items_of(py::handle value) {
  const py::object items =
      py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
  return py::list(items);
}

py::object to_python(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    py::dict d;
    for (const auto& [key, value] : *t) d[py::str(std::string(key.str()))] = to_python(value);
    return d;
  }
  if (const auto* a = n.as_array()) {
    py::list l;
    for (const auto& value : *a) l.append(to_python(value));
    return l;
  }
  if (const auto* s = n.as_string()) return py::str(s->get());
  if (const auto* b = n.as_boolean()) return py::bool_(b->get());
  if (const auto* i = n.as_integer()) return py::int_(i->get());
  if (const auto* f = n.as_floating_point()) return py::float_(f->get());
  return py::str(scenario_reader::render(n));  // dates and times, as TOML writes them
}

namespace {

bool is_mapping(py::handle value) { return py::hasattr(value, "keys") && py::hasattr(value, "items"); }

// A TOML basic string, as a user writes one on the command line ("walls").
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\')
      out += std::string("\\") + c;
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      out += fmt::format("\\u{:04X}", static_cast<unsigned char>(c));
    else
      out += c;
  }
  return out + "\"";
}

// A key as TOML writes it: bare where it may be, else quoted.
std::string toml_key(const std::string& key) {
  const bool bare = !key.empty() && key.find_first_not_of(
                                        "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-") == std::string::npos;
  return bare ? key : quoted(key);
}

}  // namespace

std::string toml_value_text(const std::string& key, py::handle value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return quoted(value.cast<std::string>());
  if (py::hasattr(value, "__index__"))  // int and NumPy's integers
    return fmt::format("{}", value.cast<std::int64_t>());
  if (py::isinstance<py::float_>(value) || py::hasattr(value, "__float__"))
    return scenario_reader::render(toml::value<double>(value.cast<double>()));
  if (is_mapping(value)) {
    std::string out;
    for (const auto item : value.attr("items")()) {
      const auto pair = item.cast<py::tuple>();
      const std::string name = py::str(pair[0]).cast<std::string>();
      out +=
          fmt::format("{}{} = {}", out.empty() ? "" : ", ", toml_key(name), toml_value_text(key + "." + name, pair[1]));
    }
    return "{" + out + "}";
  }
  if (is_sequence(value)) {
    const py::list items = items_of(value);
    std::string out;
    for (std::size_t i = 0; i < items.size(); ++i)
      out += (i ? ", " : "") + toml_value_text(fmt::format("{}[{}]", key, i), items[i]);
    return "[" + out + "]";
  }
  throw InputError(fmt::format("{} = {}: a Python {} has no TOML form; allowed bool, int, float, str, a list or a dict",
                               key, py::repr(value).cast<std::string>(),
                               py::str(value.get_type().attr("__name__")).cast<std::string>()));
}

std::vector<std::string> set_overrides(py::handle mapping, const std::string& prefix) {
  std::vector<std::string> out;
  if (mapping.is_none()) return out;
  if (!is_mapping(mapping))
    throw InputError(fmt::format("set = {}: expected a dict of dotted keys and values, e.g. {{\"run.duration\": 1.0}}",
                                 py::repr(mapping).cast<std::string>()));
  for (const auto item : mapping.attr("items")()) {
    const auto pair = item.cast<py::tuple>();
    const std::string key = prefix + py::str(pair[0]).cast<std::string>();
    const bool table = is_mapping(pair[1]);
    // An empty table of the top level ([edmd], [effects]) says nothing its absence does not;
    // deeper down it may ([effects.NAME] switches an effect on).
    if (table && py::len(pair[1]) == 0 && prefix.empty()) continue;
    if (table && py::len(pair[1]) > 0) {
      for (std::string& o : set_overrides(pair[1], key + ".")) out.push_back(std::move(o));
    } else {
      out.push_back(key + "=" + toml_value_text(key, pair[1]));
    }
  }
  return out;
}

}  // namespace roughgas::python
