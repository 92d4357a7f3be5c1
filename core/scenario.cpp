#include "core/scenario.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/scenario_reader.hpp"

namespace roughgas {

using namespace scenario_reader;

namespace {

constexpr double kPi = 3.14159265358979323846;
// Above this the cell lists and the random placement stop working; well below random close packing.
constexpr double kMaxPackingFraction = 0.6;

// Parses `--set` values as TOML; a bare word that is not TOML is taken as a string so that
// `--set box.boundary=periodic` needs no shell quoting.
toml::table parse_override_value(const std::string& override_text, const std::string& value) {
  try {
    toml::table t = toml::parse("v = " + value, std::string_view("--set"));
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error& e) {
    if (value.find_first_of("\"'") != std::string::npos)
      throw InputError(
          fmt::format("--set {}: the value is not a valid TOML value: {}", override_text, e.description()));
  }
  if (value.find_first_of("\"'") != std::string::npos)
    throw InputError(fmt::format("--set {}: the value is not a single TOML value", override_text));
  toml::table t;
  t.insert("v", value);
  return t;
}

void apply_override(toml::table& root, Context& ctx, const std::string& override_text) {
  const auto eq = override_text.find('=');
  if (eq == std::string::npos) throw InputError(fmt::format("--set {}: expected 'dotted.key=value'", override_text));
  const std::string key = trim(std::string_view(override_text).substr(0, eq));
  const std::string value = trim(std::string_view(override_text).substr(eq + 1));
  if (key.empty())
    throw InputError(fmt::format("--set {}: the key is empty; expected 'dotted.key=value'", override_text));

  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(
        trim(std::string_view(key).substr(start, dot == std::string::npos ? std::string::npos : dot - start)));
    if (parts.back().empty())
      throw InputError(fmt::format("--set {}: the key '{}' has an empty component", override_text, key));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }

  toml::table parsed = parse_override_value(override_text, value);
  toml::table* cur = &root;
  std::string prefix;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    prefix += (i ? "." : "") + parts[i];
    toml::node* n = cur->get(parts[i]);
    if (!n) n = &cur->insert(parts[i], toml::table{}).first->second;
    cur = n->as_table();
    if (!cur) throw InputError(fmt::format("--set {}: '{}' is not a table", override_text, prefix));
  }
  const std::string canonical = fmt::format("{}={}", key, value);
  parsed.get("v")->visit([&](auto&& v) { cur->insert_or_assign(parts.back(), std::move(v)); });
  std::string dotted;
  for (const auto& p : parts) dotted += (dotted.empty() ? "" : ".") + p;
  ctx.mark_override(dotted, canonical);
}

// The table as given (so forward tables survive) with every key of the schema written out, so
// the text re-parses to the same Scenario and documents what actually ran.
std::string resolve(toml::table t, const Scenario& s) {
  write_tables(t, s);
  std::ostringstream os;
  os << t;
  return os.str();
}

// A relative data path: from the working directory, else from the scenario's folder and then
// each folder above it (so "data/measured/x.csv" works from data/scenarios/ in the project).
std::string find_data_file(const std::string& file, const std::string& source_name) {
  namespace fs = std::filesystem;
  if (file.empty() || !fs::path(file).is_relative() || fs::exists(file)) return file;
  for (fs::path dir = fs::absolute(source_name).parent_path(); !dir.empty(); dir = dir.parent_path()) {
    if (fs::exists(dir / file)) return (dir / file).lexically_normal().string();
    if (dir == dir.root_path()) break;
  }
  return file;
}

}  // namespace

Scenario parse_scenario(const std::string& toml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source_name, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  Context ctx(source_name);
  for (const auto& o : overrides) apply_override(root, ctx, o);

  Scenario s;
  s.source = source_name;
  // Which keys the user wrote (each model reports the ones it does not use).
  std::function<void(const toml::table&, const std::string&)> collect = [&](const toml::table& t,
                                                                            const std::string& prefix) {
    for (const auto& [k, v] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const toml::table* sub = v.as_table())
        collect(*sub, key);
      else
        s.given_keys.push_back(key);
    }
  };
  collect(root, "");
  s.name = std::filesystem::path(source_name).stem().string();

  const Section top{&ctx, "", &root};
  read_tables(top, s);
  s.data.file = find_data_file(s.data.file, source_name);

  // Cross-field checks: each message names every key involved.
  const Section box = top.sub("box"), parts = top.sub("particles");
  const toml::node* size_node = box.get("size");
  const double d = s.particles.diameter;
  for (int axis = 0; axis < 3; ++axis) {
    const double edge = s.box.size[axis];
    if (!(edge > d))
      ctx.fail("box.size", size_node,
               fmt::format("box.size = {}: edge {} ({}) = {} m must exceed particles.diameter = {} m",
                           render_vector(s.box.size), axis, "xyz"[axis], fmt_number(edge), fmt_number(d)));
    // The cell lists need at least three cells per axis so that no image is counted twice.
    if (s.box.boundary == Boundary::periodic && !(edge >= 3.0 * d))
      ctx.fail("box.size", size_node,
               fmt::format("box.size = {}: edge {} ({}) = {} m is too short for box.boundary = \"periodic\": "
                           "allowed >= 3 * particles.diameter = {} m",
                           render_vector(s.box.size), axis, "xyz"[axis], fmt_number(edge), fmt_number(3.0 * d)));
  }
  if (const double phi = packing_fraction(s); !(phi < kMaxPackingFraction))
    ctx.fail(
        "particles.count", parts.get("count"),
        fmt::format("packing fraction N (pi/6) d^3 / V = {:.4g} of particles.count = {} spheres of "
                    "particles.diameter = {} m in box.size = {} m is too high: allowed < {}",
                    phi, s.particles.count, fmt_number(d), render_vector(s.box.size), fmt_number(kMaxPackingFraction)));

  // Snapshots are kept in memory to the end of a run (at most one per sample).
  if (const double values = 9.0 * std::min(s.output.snapshots, s.run.samples) * s.particles.count;
      values > kMaxSnapshotValues)
    ctx.fail("output.snapshots", top.sub("output").get("snapshots"),
             fmt::format("output.snapshots = {} of particles.count = {} spheres (run.samples = {}) hold {:.3g} "
                         "numbers: allowed at most {:.3g} (2 GB); ask for fewer snapshots",
                         s.output.snapshots, s.particles.count, s.run.samples, values, kMaxSnapshotValues));

  s.resolved_toml = resolve(std::move(root), s);
  return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scenario(read_text_file(path, "scenario file"), path, overrides);
}

std::vector<std::string> given_keys_matching(const Scenario& s, const std::vector<std::string>& patterns) {
  std::vector<std::string> out;
  for (const auto& key : s.given_keys)
    for (const auto& p : patterns)
      if (key == p || (key.size() > p.size() && key.compare(0, p.size(), p) == 0 && key[p.size()] == '.')) {
        out.push_back(key);
        break;
      }
  return out;
}

double accessible_volume(const Scenario& s) {
  if (s.box.boundary == Boundary::periodic) return s.box.size.prod();
  const Eigen::Vector3d a = s.box.size.array() - s.particles.diameter;
  return a.prod();
}

double accessible_area(const Scenario& s) {
  if (s.box.boundary == Boundary::periodic) return 0.0;
  const Eigen::Vector3d a = s.box.size.array() - s.particles.diameter;
  return 2.0 * (a.x() * a.y() + a.y() * a.z() + a.z() * a.x());
}

double wall_area_share(const Scenario& s, int axis) {
  if (s.box.boundary == Boundary::periodic) return 0.0;
  const Eigen::Vector3d a = s.box.size.array() - s.particles.diameter;
  return a.prod() / a[axis] / accessible_area(s);
}

double packing_fraction(const Scenario& s) {
  const double d = s.particles.diameter;
  return s.particles.count * (kPi / 6.0) * d * d * d / s.box.size.prod();
}

}  // namespace roughgas
