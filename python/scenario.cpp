// roughgas.Scenario: a scenario parsed by the CLI's parser (core/scenario.hpp) from its TOML text
// and the CLI's --set overrides. Attributes read the resolved TOML (every key of the schema, the
// defaults filled in); setting one adds a --set override and parses again, so a value is checked,
// and refused, with the CLI's message.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/schema.hpp"
#include "python/binding.hpp"

namespace roughgas::python {

namespace {

struct PyScenario {
  std::string text;                    // the TOML as given (a file's, or empty for a dict's)
  std::string source;                  // the path or "<dict>", as messages name it
  std::vector<std::string> overrides;  // "dotted.key=value", the CLI's --set
  std::string name;                    // empty: the parser's, the source's stem
  Scenario scenario;
  toml::table resolved;  // scenario.resolved_toml, read by the attributes

  void parse() {
    scenario = parse_scenario(text, source, overrides);
    if (!name.empty()) scenario.name = name;
    resolved = toml::parse(scenario.resolved_toml);
  }
};
using ScenarioPtr = std::shared_ptr<PyScenario>;

// A table of a scenario ("contact", "effects.rolling_resistance"): attribute access to its keys.
struct TableView {
  ScenarioPtr owner;
  std::string prefix;
};

std::string dotted(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::vector<std::string> split(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
  return parts;
}

// Whether `parts` begins with `want`, a component NAME of a schema key (species.NAME.count)
// standing for any name.
bool begins_with(const std::vector<std::string>& parts, const std::vector<std::string>& want) {
  if (parts.size() < want.size()) return false;
  for (std::size_t i = 0; i < want.size(); ++i)
    if (parts[i] != want[i] && parts[i] != "NAME") return false;
  return true;
}

// The names directly under `prefix` in the schema and in the scenario's resolved TOML.
std::vector<std::string> children(const PyScenario& s, const std::string& prefix) {
  std::vector<std::string> out;
  const std::vector<std::string> want = prefix.empty() ? std::vector<std::string>{} : split(prefix);
  for (const ScenarioKey& k : scenario_keys()) {
    const std::vector<std::string> parts = split(k.key);
    if (parts.size() > want.size() && begins_with(parts, want) && parts[want.size()] != "NAME")
      out.push_back(parts[want.size()]);
  }
  const toml::node* here = prefix.empty() ? &s.resolved : s.resolved.at_path(prefix).node();
  if (here && here->is_table())
    for (const auto& [key, value] : *here->as_table()) out.emplace_back(key.str());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool is_schema_key(const std::string& key) {
  const std::vector<std::string> want = split(key);
  for (const ScenarioKey& k : scenario_keys())
    if (const std::vector<std::string> parts = split(k.key); parts.size() == want.size() && begins_with(parts, want))
      return true;
  return false;
}

// A key's value, a table's view, None for a key of the schema the scenario leaves unset.
py::object lookup(const ScenarioPtr& s, const std::string& key) {
  if (const toml::node* n = s->resolved.at_path(key).node()) {
    if (n->is_table()) return py::cast(TableView{s, key});
    return to_python(*n);
  }
  if (!children(*s, key).empty()) return py::cast(TableView{s, key});
  if (is_schema_key(key)) return py::none();
  const std::string parent = key.find('.') == std::string::npos ? "" : key.substr(0, key.rfind('.'));
  throw py::attribute_error(fmt::format("{}: unknown key '{}'; allowed keys{}: {}", s->source, key,
                                        parent.empty() ? "" : " of [" + parent + "]",
                                        fmt::join(children(*s, parent), ", ")));
}

// Sets `key` by a --set override; the scenario is left as it was when the parser refuses it.
void assign(const ScenarioPtr& s, const std::string& key, py::handle value) {
  PyScenario trial = *s;
  trial.overrides.push_back(key + "=" + toml_value_text(key, value));
  trial.parse();
  *s = std::move(trial);
}

ScenarioPtr parsed(std::string text, std::string source, std::vector<std::string> overrides, std::string name = "") {
  auto s = std::make_shared<PyScenario>();
  s->text = std::move(text);
  s->source = std::move(source);
  s->overrides = std::move(overrides);
  s->name = std::move(name);
  s->parse();
  return s;
}

std::string fspath(py::handle path) { return py::str(py::module_::import("os").attr("fspath")(path)); }

ScenarioPtr copy_with(const PyScenario& s, py::handle set) {
  auto copy = std::make_shared<PyScenario>(s);
  for (std::string& o : set_overrides(set)) copy->overrides.push_back(std::move(o));
  copy->parse();
  return copy;
}

ScenarioPtr load(py::handle path, py::handle set) {
  const std::string file = fspath(path);
  return parsed(read_text_file(file, "scenario file"), file, set_overrides(set));
}

}  // namespace

Scenario scenario_of(py::handle scenario, py::handle set) {
  if (py::isinstance<py::str>(scenario) || py::hasattr(scenario, "__fspath__")) return load(scenario, set)->scenario;
  if (!py::isinstance<PyScenario>(scenario))
    throw InputError(fmt::format("scenario = {}: expected a roughgas.Scenario or a scenario file's path",
                                 py::repr(scenario).cast<std::string>()));
  const ScenarioPtr given = scenario.cast<ScenarioPtr>();
  return set.is_none() ? given->scenario : copy_with(*given, set)->scenario;
}

py::object make_scenario(const std::string& text, const std::string& source) {
  return py::cast(parsed(text, source, {}));
}

void bind_scenario(py::module_& m) {
  py::class_<PyScenario, ScenarioPtr>(m, "Scenario",
                                      "A scenario (box, spheres, contact law, initial state, run schedule), parsed "
                                      "and checked by the CLI's parser. Attributes are the schema's tables and keys.")
      .def_static("load", &load, py::arg("path"), py::kw_only(), py::arg("set") = py::none(),
                  "Reads a scenario file; `set` maps dotted keys to values, as the CLI's --set.")
      .def_static(
          "from_dict",
          [](py::handle tables, const std::string& name) { return parsed("", "<dict>", set_overrides(tables), name); },
          py::arg("tables"), py::kw_only(), py::arg("name") = "scenario",
          "A scenario from nested dicts of tables and keys (as to_dict() gives).")
      .def_static(
          "from_toml", [](const std::string& text, const std::string& source) { return parsed(text, source, {}); },
          py::arg("text"), py::kw_only(), py::arg("source") = "<string>", "A scenario from TOML text.")
      .def(
          "copy", [](const ScenarioPtr& s, py::handle set) { return copy_with(*s, set); }, py::kw_only(),
          py::arg("set") = py::none(), "A copy, with further --set overrides.")
      .def(
          "to_toml", [](const ScenarioPtr& s) { return s->scenario.resolved_toml; },
          "The resolved TOML: every key with its value, as `roughgas run` writes into parameters/scenario_toml.")
      .def("to_dict", [](const ScenarioPtr& s) { return to_python(s->resolved); })
      .def_property_readonly("name", [](const ScenarioPtr& s) { return s->scenario.name; })
      .def_property_readonly("source", [](const ScenarioPtr& s) { return s->source; })
      .def_property_readonly("overrides", [](const ScenarioPtr& s) { return s->overrides; })
      .def("__getattr__", [](const ScenarioPtr& s, const std::string& key) { return lookup(s, key); })
      .def("__setattr__", [](const ScenarioPtr& s, const std::string& key, py::handle v) { assign(s, key, v); })
      .def("__dir__", [](const ScenarioPtr& s) { return children(*s, ""); })
      .def("__repr__", [](const ScenarioPtr& s) {
        return fmt::format("roughgas.Scenario('{}', source='{}', N = {})", s->scenario.name, s->source,
                           s->scenario.particles.count);
      });

  py::class_<TableView>(m, "ScenarioTable", "A table of a scenario: its keys as attributes.")
      .def("__getattr__",
           [](const TableView& t, const std::string& key) { return lookup(t.owner, dotted(t.prefix, key)); })
      .def("__setattr__",
           [](const TableView& t, const std::string& key, py::handle v) { assign(t.owner, dotted(t.prefix, key), v); })
      .def("__dir__", [](const TableView& t) { return children(*t.owner, t.prefix); })
      .def("to_dict",
           [](const TableView& t) {
             const toml::node* n = t.owner->resolved.at_path(t.prefix).node();
             return n ? to_python(*n) : py::object(py::dict());
           })
      .def("__repr__", [](const TableView& t) {
        const toml::node* n = t.owner->resolved.at_path(t.prefix).node();
        return fmt::format("[{}] {}", t.prefix, n ? py::repr(to_python(*n)).cast<std::string>() : "{}");
      });
}

}  // namespace roughgas::python
