#include "core/scenario.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "core/error.hpp"

namespace roughgas {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();
// Above this the cell lists and the random placement stop working; well below random close packing.
constexpr double kMaxPackingFraction = 0.6;

using Keys = std::vector<std::string_view>;

const Keys kTopLevelKeys = {"box",  "particles", "contact", "wall", "initial", "run",    "output",
                            "edmd", "dem",       "effects", "data", "theory",  "compare"};
// Tables reserved for later models: accepted as they are so that old binaries can read new files.
const Keys kLawKeys = {"normal_restitution",
                       "tangential",
                       "tangential_restitution",
                       "friction_coefficient",
                       "youngs_modulus",
                       "poisson_ratio",
                       "damping",
                       "rolling_friction",
                       "twisting_friction",
                       "tangential_stiffness_ratio",
                       "normal_model",
                       "tangential_damping",
                       "tangential_model"};

std::string fmt_number(double x) { return fmt::format("{}", x); }

struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  // Written so that NaN is outside every range.
  bool contains(double x) const {
    const bool above_lo = lo_open ? x > lo : x >= lo;
    const bool below_hi = hi_open ? x < hi : x <= hi;
    return above_lo && below_hi;
  }
  std::string describe() const {
    if (std::isfinite(lo) && std::isfinite(hi))
      return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', fmt_number(lo), fmt_number(hi), hi_open ? ')' : ']');
    if (std::isfinite(lo)) return fmt::format("{} {}", lo_open ? ">" : ">=", fmt_number(lo));
    if (std::isfinite(hi)) return fmt::format("{} {}", hi_open ? "<" : "<=", fmt_number(hi));
    return "any number";
  }
};

Range closed(double lo, double hi) { return {lo, hi, false, false}; }
Range positive() { return {0.0, kInf, true, false}; }
Range non_negative() { return {0.0, kInf, false, false}; }

std::string join_quoted(const Keys& items, char quote) {
  std::string out;
  for (auto item : items) {
    if (!out.empty()) out += ", ";
    out += quote;
    out += item;
    out += quote;
  }
  return out;
}

// Floats as the user would write them (shortest round-trip form): toml++'s own printer uses
// 17 significant digits, which turns 1.3 into 1.3000000000000000444 in a message.
std::string render(const toml::node& n) {
  if (auto f = n.as_floating_point()) {
    std::string text = fmt_number(f->get());
    // Keep "57.0" a float in the message, or "expected an integer" would read as nonsense.
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  if (auto i = n.as_integer()) return fmt::format("{}", i->get());
  if (auto a = n.as_array()) {
    std::string out = "[";
    for (std::size_t k = 0; k < a->size(); ++k) out += (k ? ", " : "") + render((*a)[k]);
    return out + "]";
  }
  if (n.is_table()) return "{...}";
  std::ostringstream os;
  os << toml::toml_formatter{n};
  return os.str();
}

std::string render_vector(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", fmt_number(v.x()), fmt_number(v.y()), fmt_number(v.z()));
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

// Where each value came from, so that every message can point at a file line or at the --set.
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}

  void mark_override(const std::string& dotted, const std::string& override_text) {
    overrides_[dotted] = override_text;
  }

  std::string where(std::string_view dotted, const toml::node* n) const {
    // The longest overridden prefix wins: a --set of a whole table covers its keys.
    std::string_view key = dotted;
    while (!key.empty()) {
      if (auto it = overrides_.find(std::string(key)); it != overrides_.end())
        return fmt::format("{}: --set {}", source_, it->second);
      const auto dot = key.rfind('.');
      if (dot == std::string_view::npos) break;
      key = key.substr(0, dot);
    }
    if (n != nullptr && n->source().begin.line > 0) return fmt::format("{}:{}", source_, n->source().begin.line);
    return source_;
  }

  [[noreturn]] void fail(std::string_view dotted, const toml::node* n, const std::string& msg) const {
    throw InputError(where(dotted, n) + ": " + msg);
  }

 private:
  std::string source_;
  std::map<std::string, std::string> overrides_;
};

// A table of the scenario with its dotted name; `table` is null when the file omits it.
struct Section {
  const Context* ctx;
  std::string name;
  const toml::table* table;

  std::string dotted(std::string_view key) const {
    return name.empty() ? std::string(key) : name + "." + std::string(key);
  }
  const toml::node* get(std::string_view key) const { return table ? table->get(key) : nullptr; }
  bool has(std::string_view key) const { return get(key) != nullptr; }

  [[noreturn]] void wrong_type(std::string_view key, const toml::node& n, std::string_view expected) const {
    ctx->fail(dotted(key), &n,
              fmt::format("{} = {} has the wrong type: expected {}", dotted(key), render(n), expected));
  }
  [[noreturn]] void out_of_range(std::string_view key, const toml::node& n, const std::string& allowed) const {
    ctx->fail(dotted(key), &n, fmt::format("{} = {} is out of range: allowed {}", dotted(key), render(n), allowed));
  }
  [[noreturn]] void missing(std::string_view key, std::string_view what) const {
    ctx->fail(name, table, fmt::format("missing required key '{}' ({})", dotted(key), what));
  }

  void check_keys(const Keys& allowed) const {
    if (!table) return;
    for (const auto& [k, v] : *table) {
      const std::string_view key = k.str();
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string_view best;
      std::size_t best_distance = std::numeric_limits<std::size_t>::max();
      for (auto candidate : allowed) {
        const std::size_t d = edit_distance(key, candidate);
        if (d < best_distance) {
          best_distance = d;
          best = candidate;
        }
      }
      // A "suggestion" that rewrites the whole key is noise, hence the length condition.
      const std::string hint = best_distance <= 3 && best_distance < key.size()
                                   ? fmt::format("did you mean '{}'?", best)
                                   : fmt::format("allowed keys: {}", join_quoted(allowed, '\''));
      const std::string full = dotted(key);
      ctx->fail(full, &v, fmt::format("unknown key '{}'; {}", full, hint));
    }
  }

  Section sub(std::string_view key) const {
    const toml::node* n = get(key);
    if (n != nullptr && !n->is_table()) wrong_type(key, *n, "a table");
    return Section{ctx, dotted(key), n ? n->as_table() : nullptr};
  }

  std::optional<double> number(std::string_view key, const Range& range) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    double x = 0.0;
    if (auto i = n->as_integer())
      x = static_cast<double>(i->get());
    else if (auto f = n->as_floating_point())
      x = f->get();
    else
      wrong_type(key, *n, "a number");
    if (!range.contains(x)) out_of_range(key, *n, range.describe());
    return x;
  }

  std::optional<std::int64_t> integer(std::string_view key, std::int64_t lo, std::int64_t hi) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto i = n->as_integer();
    if (!i) wrong_type(key, *n, "an integer");
    const std::int64_t x = i->get();
    if (x < lo || x > hi) {
      // Only a value past the storage limit needs to hear about that limit.
      const bool open_ended = hi == kIntMax || hi == kInt64Max;
      out_of_range(key, *n,
                   !open_ended ? fmt::format("[{}, {}]", lo, hi)
                   : x < lo    ? fmt::format(">= {}", lo)
                               : fmt::format("[{}, {}]", lo, hi));
    }
    return x;
  }

  std::optional<std::string> choice(std::string_view key, const Keys& options) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto s = n->as_string();
    if (!s) wrong_type(key, *n, fmt::format("a string, one of {}", join_quoted(options, '"')));
    if (std::find(options.begin(), options.end(), std::string_view(s->get())) == options.end())
      ctx->fail(dotted(key), n,
                fmt::format("{} = {} is not allowed: expected one of {}", dotted(key), render(*n),
                            join_quoted(options, '"')));
    return s->get();
  }

  std::optional<bool> boolean(std::string_view key) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto b = n->as_boolean();
    if (!b) wrong_type(key, *n, "a boolean (true or false)");
    return b->get();
  }

  std::optional<std::vector<double>> numbers(std::string_view key, const Range& range, std::size_t required_size = 0,
                                             std::string_view what = "an array of numbers") const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    auto arr = n->as_array();
    if (!arr) wrong_type(key, *n, what);
    if (required_size != 0 && arr->size() != required_size)
      ctx->fail(dotted(key), n,
                fmt::format("{} = {} has {} elements: expected {}", dotted(key), render(*n), arr->size(), what));
    std::vector<double> out;
    for (std::size_t i = 0; i < arr->size(); ++i) {
      const toml::node& e = (*arr)[i];
      double x = 0.0;
      if (auto iv = e.as_integer())
        x = static_cast<double>(iv->get());
      else if (auto fv = e.as_floating_point())
        x = fv->get();
      else
        ctx->fail(dotted(key), &e,
                  fmt::format("{}[{}] = {} has the wrong type: expected a number", dotted(key), i, render(e)));
      if (!range.contains(x))
        ctx->fail(dotted(key), &e,
                  fmt::format("{}[{}] = {} is out of range: allowed {}", dotted(key), i, render(e), range.describe()));
      out.push_back(x);
    }
    return out;
  }

  template <class T>
  T required(std::optional<T> v, std::string_view key, std::string_view what) const {
    if (!v) missing(key, what);
    return *v;
  }
};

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

struct LawResult {
  ContactLaw law;
  bool friction_given = false;
};

LawResult parse_law(const Section& s, const LawResult* inherit) {
  s.check_keys(kLawKeys);
  LawResult r;
  if (inherit) r = *inherit;
  auto e = s.number("normal_restitution", closed(0.0, 1.0));
  if (!inherit)
    r.law.normal_restitution = s.required(e, "normal_restitution", "a number in [0, 1]");
  else if (e)
    r.law.normal_restitution = *e;
  if (auto t = s.choice("tangential", {"constant", "coulomb"}))
    r.law.tangential = *t == "coulomb" ? TangentialModel::coulomb : TangentialModel::constant;
  if (auto b = s.number("tangential_restitution", closed(-1.0, 1.0))) r.law.tangential_restitution = *b;
  if (auto mu = s.number("friction_coefficient", non_negative())) {
    r.law.friction_coefficient = *mu;
    r.friction_given = true;
  }
  if (auto y = s.number("youngs_modulus", positive())) r.law.youngs_modulus = *y;
  if (auto nu = s.number("poisson_ratio", Range{-1.0, 0.5, true, true})) r.law.poisson_ratio = *nu;
  // Soft-sphere sub-models (DEM only).
  if (auto d = s.choice("damping", {"constant_restitution", "viscoelastic"}))
    r.law.damping = *d == "viscoelastic" ? DampingModel::viscoelastic : DampingModel::constant_restitution;
  if (auto m = s.choice("normal_model", {"hertz", "linear"}))
    r.law.normal_model = *m == "linear" ? NormalForceModel::linear : NormalForceModel::hertz;
  if (auto m = s.choice("tangential_model", {"spring", "viscous"}))
    r.law.tangential_model = *m == "viscous" ? TangentialForceModel::viscous : TangentialForceModel::spring;
  if (auto x = s.number("rolling_friction", non_negative())) r.law.rolling_friction = *x;
  if (auto x = s.number("twisting_friction", non_negative())) r.law.twisting_friction = *x;
  if (auto x = s.number("tangential_stiffness_ratio", positive())) r.law.tangential_stiffness_ratio = *x;
  if (auto x = s.number("tangential_damping", non_negative())) r.law.tangential_damping = *x;

  if (r.law.tangential == TangentialModel::coulomb && !r.friction_given) {
    const toml::node* t = s.get("tangential");
    const std::string msg =
        inherit
            ? fmt::format(
                  "{} is required for the coulomb model ({}.tangential = \"coulomb\"); [contact] gives none to inherit",
                  s.dotted("friction_coefficient"), s.name)
            : fmt::format("{} is required for the coulomb model ({}.tangential = \"coulomb\")",
                          s.dotted("friction_coefficient"), s.name);
    s.ctx->fail(t ? s.dotted("tangential") : s.name, t ? t : s.table, msg);
  }
  return r;
}

const char* name_of(Boundary b) { return b == Boundary::periodic ? "periodic" : "walls"; }
const char* name_of(TangentialModel t) { return t == TangentialModel::coulomb ? "coulomb" : "constant"; }
const char* name_of(SampleSpacing s) { return s == SampleSpacing::linear ? "linear" : "log"; }
const char* name_of(InitialPositions p) { return p == InitialPositions::lattice ? "lattice" : "random"; }

toml::table& ensure_table(toml::table& parent, std::string_view key) {
  toml::node* n = parent.get(key);
  if (!n) n = &parent.insert(key, toml::table{}).first->second;
  return *n->as_table();
}

void write_law(toml::table& t, const ContactLaw& law) {
  t.insert_or_assign("normal_restitution", law.normal_restitution);
  t.insert_or_assign("tangential", name_of(law.tangential));
  t.insert_or_assign("tangential_restitution", law.tangential_restitution);
  t.insert_or_assign("friction_coefficient", law.friction_coefficient);
  t.insert_or_assign("youngs_modulus", law.youngs_modulus);
  t.insert_or_assign("poisson_ratio", law.poisson_ratio);
  t.insert_or_assign("normal_model", law.normal_model == NormalForceModel::linear ? "linear" : "hertz");
  t.insert_or_assign("damping", law.damping == DampingModel::viscoelastic ? "viscoelastic" : "constant_restitution");
  t.insert_or_assign("tangential_model", law.tangential_model == TangentialForceModel::viscous ? "viscous" : "spring");
  if (law.tangential_stiffness_ratio > 0)
    t.insert_or_assign("tangential_stiffness_ratio", law.tangential_stiffness_ratio);
  t.insert_or_assign("tangential_damping", law.tangential_damping);
  t.insert_or_assign("rolling_friction", law.rolling_friction);
  t.insert_or_assign("twisting_friction", law.twisting_friction);
}

// The table as given (so DEM-only keys and forward tables survive) with every struct field
// written out, so the text re-parses to the same Scenario and documents what actually ran.
std::string resolve(toml::table t, const Scenario& s) {
  auto& box = ensure_table(t, "box");
  box.insert_or_assign("size", toml::array{s.box.size.x(), s.box.size.y(), s.box.size.z()});
  box.insert_or_assign("boundary", name_of(s.box.boundary));

  auto& p = ensure_table(t, "particles");
  p.insert_or_assign("count", static_cast<std::int64_t>(s.particles.count));
  p.insert_or_assign("diameter", s.particles.diameter);
  p.insert_or_assign("mass", s.particles.mass);
  p.insert_or_assign("moment_of_inertia", s.particles.moment_of_inertia);

  write_law(ensure_table(t, "contact"), s.contact);
  write_law(ensure_table(t, "wall"), s.wall);

  auto& init = ensure_table(t, "initial");
  init.insert_or_assign("translational_energy", s.initial.translational_energy);
  init.insert_or_assign("rotational_energy", s.initial.rotational_energy);
  init.insert_or_assign("seed", static_cast<std::int64_t>(s.initial.seed));
  init.insert_or_assign("positions", name_of(s.initial.positions));

  auto& run = ensure_table(t, "run");
  run.insert_or_assign("duration", s.run.duration);
  run.insert_or_assign("samples", static_cast<std::int64_t>(s.run.samples));
  run.insert_or_assign("spacing", name_of(s.run.spacing));
  run.insert_or_assign("first_sample", s.run.first_sample);
  run.insert_or_assign("realizations", static_cast<std::int64_t>(s.run.realizations));

  auto& out = ensure_table(t, "output");
  out.insert_or_assign("snapshots", static_cast<std::int64_t>(s.output.snapshots));
  toml::array times;
  for (double x : s.output.histogram_times) times.push_back(x);
  out.insert_or_assign("histogram_times", std::move(times));
  out.insert_or_assign("histogram_bins", static_cast<std::int64_t>(s.output.histogram_bins));
  out.insert_or_assign("collision_log", s.output.collision_log);

  // A negative collapse time ("use the Hertz time") has no TOML spelling the schema accepts,
  // so the default stays implicit by leaving the key out.
  auto& edmd = ensure_table(t, "edmd");
  if (s.edmd.collapse_time >= 0.0) edmd.insert_or_assign("collapse_time", s.edmd.collapse_time);

  auto& dem = ensure_table(t, "dem");
  dem.insert_or_assign("time_step_safety", s.dem.time_step_safety);
  dem.insert_or_assign("max_impact_speed", s.dem.max_impact_speed);
  toml::array sensors;
  for (int i : s.dem.sensor_particles) sensors.push_back(static_cast<std::int64_t>(i));
  dem.insert_or_assign("sensor_particles", std::move(sensors));
  dem.insert_or_assign("sensor_rate", s.dem.sensor_rate);

  if (!s.data.file.empty()) ensure_table(t, "data").insert_or_assign("file", s.data.file);
  toml::array ratio_times;
  for (double x : s.compare.ratio_times) ratio_times.push_back(x);
  ensure_table(t, "compare").insert_or_assign("ratio_times", std::move(ratio_times));

  auto& theory = ensure_table(t, "theory");
  theory.insert_or_assign("box_corrections", s.theory.box_corrections);
  theory.insert_or_assign("relative_tolerance", s.theory.relative_tolerance);
  theory.insert_or_assign("dem_contact_face", s.theory.dem_contact_face);

  for (const auto& e : s.effects) {
    auto& table = ensure_table(ensure_table(t, "effects"), e.name);
    for (const auto& [k, v] : e.parameters) table.insert_or_assign(k, v);
  }

  std::ostringstream os;
  os << t;
  return os.str();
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
  top.check_keys(kTopLevelKeys);

  const Section box = top.sub("box");
  box.check_keys({"size", "boundary"});
  auto size = box.required(box.numbers("size", positive(), 3, "an array of 3 numbers > 0 (m)"), "size",
                           "an array of 3 numbers > 0, m");
  s.box.size = Eigen::Vector3d(size[0], size[1], size[2]);
  if (auto b = box.choice("boundary", {"walls", "periodic"}))
    s.box.boundary = *b == "periodic" ? Boundary::periodic : Boundary::walls;

  const Section parts = top.sub("particles");
  parts.check_keys({"count", "diameter", "mass", "moment_of_inertia"});
  s.particles.count = static_cast<int>(parts.required(parts.integer("count", 1, kIntMax), "count", "an integer >= 1"));
  s.particles.diameter = parts.required(parts.number("diameter", positive()), "diameter", "a number > 0, m");
  s.particles.mass = parts.required(parts.number("mass", positive()), "mass", "a number > 0, kg");
  s.particles.moment_of_inertia =
      parts.required(parts.number("moment_of_inertia", positive()), "moment_of_inertia", "a number > 0, kg m^2");
  if (const double q = s.particles.reduced_inertia(); !(q <= 1.0)) {
    ctx.fail("particles.moment_of_inertia", parts.get("moment_of_inertia"),
             fmt::format("particles.moment_of_inertia = {} gives a reduced moment of inertia q = 4I/(m d^2) = {:.4g} "
                         "with particles.mass = {} and particles.diameter = {}: allowed q in (0, 1] "
                         "(solid sphere 0.4, thin shell 2/3)",
                         fmt_number(s.particles.moment_of_inertia), q, fmt_number(s.particles.mass),
                         fmt_number(s.particles.diameter)));
  }

  const LawResult contact = parse_law(top.sub("contact"), nullptr);
  s.contact = contact.law;
  s.wall = parse_law(top.sub("wall"), &contact).law;

  const Section init = top.sub("initial");
  init.check_keys({"translational_energy", "rotational_energy", "seed", "positions"});
  s.initial.translational_energy = init.required(init.number("translational_energy", positive()),
                                                 "translational_energy", "a number > 0, J per particle");
  s.initial.rotational_energy = init.required(init.number("rotational_energy", non_negative()), "rotational_energy",
                                              "a number >= 0, J per particle");
  if (auto seed = init.integer("seed", 0, kInt64Max)) s.initial.seed = static_cast<std::uint64_t>(*seed);
  if (auto p = init.choice("positions", {"random", "lattice"}))
    s.initial.positions = *p == "lattice" ? InitialPositions::lattice : InitialPositions::random;

  const Section run = top.sub("run");
  run.check_keys({"duration", "samples", "spacing", "first_sample", "realizations"});
  s.run.duration = run.required(run.number("duration", positive()), "duration", "a number > 0, s");
  if (auto n = run.integer("samples", 2, kIntMax)) s.run.samples = static_cast<int>(*n);
  if (auto sp = run.choice("spacing", {"log", "linear"}))
    s.run.spacing = *sp == "linear" ? SampleSpacing::linear : SampleSpacing::log;
  if (auto f = run.number("first_sample", Range{0.0, s.run.duration, false, true})) s.run.first_sample = *f;
  if (auto r = run.integer("realizations", 1, kIntMax)) s.run.realizations = static_cast<int>(*r);

  const Section out = top.sub("output");
  out.check_keys({"snapshots", "histogram_times", "histogram_bins", "collision_log"});
  if (auto n = out.integer("snapshots", 0, kIntMax)) s.output.snapshots = static_cast<int>(*n);
  if (auto t = out.numbers("histogram_times", closed(0.0, s.run.duration), 0,
                           fmt::format("an array of times in [0, run.duration = {}] s", fmt_number(s.run.duration))))
    s.output.histogram_times = std::move(*t);
  if (auto n = out.integer("histogram_bins", 1, kIntMax)) s.output.histogram_bins = static_cast<int>(*n);
  if (auto c = out.boolean("collision_log")) s.output.collision_log = *c;

  const Section edmd = top.sub("edmd");
  edmd.check_keys({"collapse_time"});
  if (auto c = edmd.number("collapse_time", non_negative())) s.edmd.collapse_time = *c;

  const Section dem = top.sub("dem");
  dem.check_keys({"time_step_safety", "max_impact_speed", "sensor_particles", "sensor_rate"});
  if (auto x = dem.number("time_step_safety", Range{0.0, 0.5, true, false})) s.dem.time_step_safety = *x;
  if (auto x = dem.number("max_impact_speed", non_negative())) s.dem.max_impact_speed = *x;
  if (auto x = dem.number("sensor_rate", positive())) s.dem.sensor_rate = *x;
  if (auto ids = dem.numbers("sensor_particles", closed(0.0, s.particles.count - 1.0), 0,
                             fmt::format("an array of particle indices in [0, {}]", s.particles.count - 1))) {
    for (std::size_t k = 0; k < ids->size(); ++k) {
      if ((*ids)[k] != std::floor((*ids)[k]))
        ctx.fail(
            "dem.sensor_particles", dem.get("sensor_particles"),
            fmt::format("dem.sensor_particles[{}] = {} is not an integer particle index", k, fmt_number((*ids)[k])));
      s.dem.sensor_particles.push_back(static_cast<int>((*ids)[k]));
    }
  }

  const Section data = top.sub("data");
  data.check_keys({"file"});
  if (const toml::node* f = data.get("file")) {
    if (!f->is_string()) data.wrong_type("file", *f, "a string (path of a measured-data CSV or HDF5 file)");
    s.data.file = f->as_string()->get();
    namespace fs = std::filesystem;
    // A relative path: from the working directory, else from the scenario's folder and then each
    // folder above it (so "data/measured/x.csv" works from data/scenarios/ in the project).
    if (!s.data.file.empty() && fs::path(s.data.file).is_relative() && !fs::exists(s.data.file)) {
      for (fs::path dir = fs::absolute(source_name).parent_path(); !dir.empty(); dir = dir.parent_path()) {
        if (fs::exists(dir / s.data.file)) {
          s.data.file = (dir / s.data.file).lexically_normal().string();
          break;
        }
        if (dir == dir.root_path()) break;
      }
    }
  }
  const Section cmp = top.sub("compare");
  cmp.check_keys({"ratio_times"});
  if (auto t = cmp.numbers("ratio_times", non_negative())) s.compare.ratio_times = std::move(*t);

  const Section theory = top.sub("theory");
  theory.check_keys({"box_corrections", "relative_tolerance", "dem_contact_face"});
  if (auto b = theory.boolean("box_corrections")) s.theory.box_corrections = *b;
  if (auto b = theory.boolean("dem_contact_face")) s.theory.dem_contact_face = *b;
  if (auto t = theory.number("relative_tolerance", Range{0.0, 1e-2, true, false})) s.theory.relative_tolerance = *t;

  const Section effects = top.sub("effects");
  Keys effect_names;
  for (const auto& info : effect_library()) effect_names.push_back(info.name);
  effects.check_keys(effect_names);
  for (const auto& info : effect_library()) {
    const Section e = effects.sub(info.name);
    if (!e.table) continue;
    Keys parameter_names;
    for (const auto& p : info.parameters) parameter_names.push_back(p.name);
    e.check_keys(parameter_names);
    EffectSpec spec{info.name, {}};
    for (const auto& p : info.parameters)
      spec.parameters[p.name] = e.number(p.name, closed(p.minimum, p.maximum)).value_or(p.default_value);
    s.effects.push_back(std::move(spec));
  }

  // Cross-field checks: each message names every key involved.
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

  s.resolved_toml = resolve(std::move(root), s);
  return s;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("cannot read scenario file '{}': it is a directory", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read scenario file '{}': {}", path, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(fmt::format("cannot read scenario file '{}': read error", path));
  return parse_scenario(text.str(), path, overrides);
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

double packing_fraction(const Scenario& s) {
  const double d = s.particles.diameter;
  return s.particles.count * (kPi / 6.0) * d * d * d / s.box.size.prod();
}

}  // namespace roughgas
