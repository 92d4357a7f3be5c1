#pragma once
// Reading a scenario's TOML with messages that name the file line (or the --set), the dotted key,
// the value and what is allowed: the primitives the scenario schema (core/schema.cpp) reads with.
#include <fmt/format.h>

#include <toml++/toml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/range.hpp"

namespace roughgas {
struct Scenario;
}

namespace roughgas::scenario_reader {

inline constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
inline constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

using Keys = std::vector<std::string_view>;

inline std::string join_quoted(const Keys& items, char quote) {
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
inline std::string render(const toml::node& n) {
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

inline std::string render_vector(const Eigen::Vector3d& v) {
  return fmt::format("[{}, {}, {}]", fmt_number(v.x()), fmt_number(v.y()), fmt_number(v.z()));
}

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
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

inline std::string trim(std::string_view s) {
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

// The schema's reading and writing of every table (core/schema.cpp): `root` is the whole file.
void read_tables(const Section& root, Scenario& s);
void write_tables(toml::table& root, const Scenario& s);

}  // namespace roughgas::scenario_reader
