#include "sensors/sensor_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/h5md.hpp"

namespace roughgas::sensors {

namespace {

constexpr const char* kGroup = "/sensor_log";
constexpr std::array<const char*, 7> kColumns{"time", "a_x", "a_y", "a_z", "omega_x", "omega_y", "omega_z"};
constexpr std::array<const char*, 7> kHeaderKeys{"particle", "mass",   "diameter",          "rate",
                                                 "units",    "source", "acceleration_range"};
constexpr std::size_t kRequiredKeys = 5;  // the first five; the others are optional
constexpr double kRateTolerance = 0.01;   // relative: time-stamp jitter, not a missing sample
constexpr int kDigits = std::numeric_limits<double>::max_digits10;

// Where a value sits, for messages: "file:line" in a CSV, "file: object" in HDF5.
using Where = std::function<std::string(std::size_t row)>;

struct HeaderEntry {
  std::string value;
  std::string where;
};
using HeaderText = std::map<std::string, HeaderEntry>;

[[noreturn]] void refuse(const std::string& where, const std::string& field, const std::string& value,
                         const std::string& allowed) {
  throw InputError(fmt::format("{}: {} = '{}' is refused: allowed {}", where, field, value, allowed));
}

std::string_view trimmed(std::string_view s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string_view::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::optional<double> finite_number(std::string_view text) {
  const std::string_view t = trimmed(text);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

double positive_number(const HeaderEntry& e, const std::string& key, const std::string& unit) {
  const auto x = finite_number(e.value);
  if (!x || *x <= 0.0) refuse(e.where, key, e.value, fmt::format("a number > 0 in {}", unit));
  return *x;
}

LogHeader parse_header(const HeaderText& h, const std::string& where) {
  for (std::size_t k = 0; k < kRequiredKeys; ++k)
    if (!h.contains(kHeaderKeys[k]))
      throw InputError(fmt::format("{}: missing header key '{}': a sensor log's header holds {} (and optionally {})",
                                   where, kHeaderKeys[k],
                                   fmt::join(kHeaderKeys.begin(), kHeaderKeys.begin() + kRequiredKeys, ", "),
                                   fmt::join(kHeaderKeys.begin() + kRequiredKeys, kHeaderKeys.end(), ", ")));
  LogHeader out;
  const HeaderEntry& id = h.at("particle");
  const auto p = finite_number(id.value);
  if (!p || *p < 0 || *p != std::floor(*p) || *p > std::numeric_limits<int>::max())
    refuse(id.where, "particle", id.value, "an integer particle index >= 0");
  out.particle = static_cast<int>(*p);
  out.mass = positive_number(h.at("mass"), "mass", "kg");
  out.diameter = positive_number(h.at("diameter"), "diameter", "m");
  out.rate = positive_number(h.at("rate"), "rate", "Hz");
  const HeaderEntry& units = h.at("units");
  if (trimmed(units.value) != kLogUnits)
    refuse(units.where, "units", units.value, fmt::format("'{}' (time, acceleration, angular velocity)", kLogUnits));
  if (const auto s = h.find("source"); s != h.end()) out.source = s->second.value;
  if (const auto r = h.find("acceleration_range"); r != h.end())
    out.acceleration_range = positive_number(r->second, "acceleration_range", "m/s^2");
  return out;
}

// Times strictly increasing, one sample period 1/rate apart (within kRateTolerance).
void check_times(const std::vector<double>& time, double rate, const Where& where) {
  for (std::size_t k = 1; k < time.size(); ++k) {
    const double dt = time[k] - time[k - 1];
    if (!(dt > 0.0))
      refuse(where(k), "time", fmt::format("{}", time[k]),
             fmt::format("a time after the previous sample's {} s (times increase)", time[k - 1]));
    if (std::abs(dt * rate - 1.0) > kRateTolerance)
      refuse(where(k), "time", fmt::format("{}", time[k]),
             fmt::format("{} s after the previous sample's {} s: the header's rate = {} Hz gives 1/rate = {} s "
                         "within {} % (a missing sample or a wrong rate)",
                         time[k - 1] + 1.0 / rate, time[k - 1], rate, 1.0 / rate, 100 * kRateTolerance));
  }
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trimmed(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

// "# key: value" with key a lowercase word; other "#" lines are comments.
std::optional<std::pair<std::string, std::string>> header_line(std::string_view line) {
  const std::string_view body = trimmed(line.substr(1));
  const auto colon = body.find(':');
  if (colon == std::string_view::npos || colon == 0) return std::nullopt;
  const std::string_view key = body.substr(0, colon);
  for (char c : key)
    if (!(c == '_' || (c >= 'a' && c <= 'z'))) return std::nullopt;
  return std::pair{std::string(key), std::string(trimmed(body.substr(colon + 1)))};
}

void add_header_key(HeaderText& h, const std::string& key, const std::string& value, const std::string& where) {
  if (std::find(kHeaderKeys.begin(), kHeaderKeys.end(), key) == kHeaderKeys.end())
    refuse(where, "header key", key, fmt::format("one of {}", fmt::join(kHeaderKeys, ", ")));
  if (!h.try_emplace(key, HeaderEntry{value, where}).second)
    refuse(where, "header key", key, "each key once (given before at " + h.at(key).where + ")");
}

// The position of each of kColumns in the column line.
std::array<std::size_t, 7> column_positions(const std::vector<std::string_view>& names, const std::string& where) {
  std::array<std::size_t, 7> pos{};
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const auto it = std::find(names.begin(), names.end(), kColumns[c]);
    if (it == names.end())
      throw InputError(fmt::format("{}: missing column '{}' in '{}': a sensor log has the columns {}", where,
                                   kColumns[c], fmt::join(names, ","), fmt::join(kColumns, ",")));
    pos[c] = static_cast<std::size_t>(it - names.begin());
  }
  return pos;
}

void add_row(SensorLog& log, const std::vector<std::string_view>& fields, const std::array<std::size_t, 7>& pos,
             const std::string& where) {
  std::array<double, 7> x{};
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const auto v = finite_number(fields[pos[c]]);
    if (!v) refuse(where, kColumns[c], std::string(fields[pos[c]]), "a finite number");
    x[c] = *v;
  }
  log.time.push_back(x[0]);
  log.acceleration.emplace_back(x[1], x[2], x[3]);
  log.angular_velocity.emplace_back(x[4], x[5], x[6]);
}

SensorLog read_csv(const std::string& path) {
  std::istringstream in(read_text_file(path, "sensor log"));  // without a byte-order mark
  HeaderText header;
  SensorLog log;
  std::vector<std::size_t> lines;  // the file's line of each sample
  std::optional<std::array<std::size_t, 7>> pos;
  std::size_t columns = 0, number = 0;
  std::string line;
  while (std::getline(in, line)) {
    const std::string where = fmt::format("{}:{}", path, ++number);
    if (trimmed(line).empty()) continue;
    if (!pos && line.front() == '#') {
      if (const auto kv = header_line(line)) add_header_key(header, kv->first, kv->second, where);
      continue;
    }
    const auto fields = split(line);
    if (!pos) {
      pos = column_positions(fields, where);
      columns = fields.size();
      log.header = parse_header(header, where);
      continue;
    }
    if (fields.size() != columns)
      refuse(where, "row", line, fmt::format("{} comma-separated fields, as in the column line", columns));
    add_row(log, fields, *pos, where);
    lines.push_back(number);
  }
  if (!pos)
    throw InputError(fmt::format("{}: no column line: a sensor log has the columns {} after its '#' header", path,
                                 fmt::join(kColumns, ",")));
  check_times(log.time, log.header.rate, [&](std::size_t k) { return fmt::format("{}:{}", path, lines[k]); });
  return log;
}

SensorLog read_h5(const std::string& path) {
  HeaderText header;
  for (std::size_t k = 0; k < kHeaderKeys.size(); ++k) {
    const std::string where = fmt::format("{}: {}@{}", path, kGroup, kHeaderKeys[k]);
    try {
      header[kHeaderKeys[k]] = {h5md::read_string_attribute(path, kGroup, kHeaderKeys[k]), where};
    } catch (const InputError& e) {
      if (k < kRequiredKeys)
        throw InputError(fmt::format("{} (a sensor log's header key '{}')", e.what(), kHeaderKeys[k]));
    }
  }
  SensorLog log;
  log.header = parse_header(header, fmt::format("{}: {}", path, kGroup));
  std::array<std::vector<double>, 7> column;
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    const std::string object = fmt::format("{}/{}", kGroup, kColumns[c]);
    if (!h5md::has_object(path, object))
      throw InputError(fmt::format("{}: missing column '{}': a sensor log has the datasets {}/{{{}}}", path, object,
                                   kGroup, fmt::join(kColumns, ",")));
    std::vector<std::size_t> dims;
    column[c] = h5md::read_double_dataset(path, object, &dims);
    if (dims.size() != 1 || column[c].size() != column[0].size())
      refuse(fmt::format("{}: {}", path, object), "length", fmt::format("{}", column[c].size()),
             fmt::format("a one-dimensional dataset of {} samples, as {}/time", column[0].size(), kGroup));
    for (std::size_t k = 0; k < column[c].size(); ++k)
      if (!std::isfinite(column[c][k]))
        refuse(fmt::format("{}: {}[{}]", path, object, k), kColumns[c], fmt::format("{}", column[c][k]),
               "a finite number");
  }
  log.time = column[0];
  for (std::size_t k = 0; k < log.time.size(); ++k) {
    log.acceleration.emplace_back(column[1][k], column[2][k], column[3][k]);
    log.angular_velocity.emplace_back(column[4][k], column[5][k], column[6][k]);
  }
  check_times(log.time, log.header.rate,
              [&](std::size_t k) { return fmt::format("{}: {}/time[{}]", path, kGroup, k); });
  return log;
}

std::string number_text(double x) { return fmt::format("{:.{}g}", x, kDigits); }

std::vector<std::pair<std::string, std::string>> header_text(const LogHeader& h) {
  std::vector<std::pair<std::string, std::string>> out{{"particle", fmt::format("{}", h.particle)},
                                                       {"mass", number_text(h.mass)},
                                                       {"diameter", number_text(h.diameter)},
                                                       {"rate", number_text(h.rate)},
                                                       {"units", kLogUnits}};
  if (!h.source.empty()) out.emplace_back("source", h.source);
  if (h.acceleration_range > 0.0) out.emplace_back("acceleration_range", number_text(h.acceleration_range));
  return out;
}

void write_csv(const SensorLog& log, const std::string& path) {
  std::ostringstream out;
  out << "# roughgas sensor log (docs/user/sensor-logs.md)\n";
  for (const auto& [key, value] : header_text(log.header)) out << "# " << key << ": " << value << "\n";
  out << fmt::format("{}\n", fmt::join(kColumns, ","));
  for (std::size_t k = 0; k < log.time.size(); ++k) {
    const Eigen::Vector3d& a = log.acceleration[k];
    const Eigen::Vector3d& w = log.angular_velocity[k];
    out << fmt::format("{:.{}g},{:.{}g},{:.{}g},{:.{}g},{:.{}g},{:.{}g},{:.{}g}\n", log.time[k], kDigits, a.x(),
                       kDigits, a.y(), kDigits, a.z(), kDigits, w.x(), kDigits, w.y(), kDigits, w.z(), kDigits);
  }
  write_file(path, out.str());
}

void write_h5(const SensorLog& log, const std::string& path) {
  h5md::Writer out(path);
  const std::string g = kGroup;
  const std::array<const char*, 7> units{"s", "m s-2", "m s-2", "m s-2", "rad s-1", "rad s-1", "rad s-1"};
  for (std::size_t c = 0; c < kColumns.size(); ++c) {
    std::vector<double> column;
    for (std::size_t k = 0; k < log.time.size(); ++k)
      column.push_back(c == 0 ? log.time[k] : c < 4 ? log.acceleration[k][c - 1] : log.angular_velocity[k][c - 4]);
    out.write_dataset(g + "/" + kColumns[c], column, {}, units[c]);
  }
  for (const auto& [key, value] : header_text(log.header)) out.write_string_attribute(g, key, value);
  out.commit();
}

}  // namespace

LogFormat format_of(const std::string& path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  return ext == ".h5" || ext == ".hdf5" ? LogFormat::h5 : LogFormat::csv;
}

std::string extension(LogFormat format) { return format == LogFormat::h5 ? ".h5" : ".csv"; }

void write_sensor_log(const SensorLog& log, const std::string& path, LogFormat format) {
  if (format == LogFormat::h5)
    write_h5(log, path);
  else
    write_csv(log, path);
}

SensorLog read_sensor_log(const std::string& path) {
  return format_of(path) == LogFormat::h5 ? read_h5(path) : read_csv(path);
}

}  // namespace roughgas::sensors
