#pragma once
// Checkpoint and resume of a particle run (EDMD, DEM): the state written at wall-clock
// intervals beside the samples so far, atomically (h5md::Writer renames a finished file), and a
// resumed run that continues bit for bit.
#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/h5md.hpp"
#include "core/observables.hpp"
#include "core/range.hpp"
#include "core/scenario.hpp"

namespace roughgas {

struct CheckpointOptions {
  std::string path;
  double interval = 300.0;  // s of wall-clock
  std::string resume;
  std::uint64_t work_per_slice = 1u << 20;  // events (EDMD) or particle-steps (DEM) between looks at the clock
};

// A checkpoint continues only the run it was written for: the same scenario and overrides.
inline void require_same_scenario(const std::string& checkpoint, const Scenario& scenario) {
  const std::string stored = h5md::read_string_attribute(checkpoint, "/parameters", "scenario_toml");
  if (stored != scenario.resolved_toml)
    throw InputError(
        fmt::format("checkpoint '{}' was written for a different scenario than '{}' "
                    "(with the --set overrides given); resume with the same ones",
                    checkpoint, scenario.source));
}

// A checkpoint's datasets under one group, read with the sizes and values an engine can continue
// from. Any other is InputError "checkpoint 'FILE' is corrupt: DATASET[i] = VALUE: allowed ...",
// so that no value of a damaged file reaches an engine as a NaN cell index or a negative count.
class CheckpointReader {
 public:
  static constexpr std::size_t kAnyCount = std::numeric_limits<std::size_t>::max();
  // Every integer up to this is a double: counts are written as int64 and read as doubles.
  static constexpr std::int64_t kMaxExactInteger = std::int64_t{1} << 53;

  // `group` ends with '/': "/checkpoint/edmd/".
  CheckpointReader(std::string file, std::string group) : file_(std::move(file)), group_(std::move(group)) {}

  // `count` numbers (kAnyCount: any number of them), each in `allowed`.
  std::vector<double> numbers(const std::string& name, std::size_t count, const scenario_reader::Range& allowed) const {
    return checked(name, count, allowed, false);
  }
  double number(const std::string& name, const scenario_reader::Range& allowed) const {
    return numbers(name, 1, allowed)[0];
  }
  // `count` rows of three finite numbers.
  std::vector<Eigen::Vector3d> vectors(const std::string& name, std::size_t count) const;
  // `count` integers in [lo, hi], a range within T's and within kMaxExactInteger.
  template <class T>
  std::vector<T> integers(const std::string& name, std::size_t count, std::int64_t lo, std::int64_t hi) const {
    const std::vector<double> v = checked(name, count, scenario_reader::closed(double(lo), double(hi)), true);
    return std::vector<T>(v.begin(), v.end());
  }
  // Element `index` of dataset `name`, already read, held to `allowed`.
  void check(const std::string& name, std::size_t index, double value, const scenario_reader::Range& allowed,
             bool integer = false) const;
  std::string string_attribute(const std::string& name) const;  // of the group
  [[noreturn]] void corrupt(const std::string& what) const;

 private:
  std::vector<double> checked(const std::string& name, std::size_t count, const scenario_reader::Range& allowed,
                              bool integer) const;
  std::string file_, group_;
};

// Between slices of a run: the samples so far and the engine's state (Simulation::write_checkpoint)
// to options.path once options.interval of wall-clock has passed since the last write.
class CheckpointWriter {
 public:
  explicit CheckpointWriter(const CheckpointOptions& options)
      : options_(options), last_(std::chrono::steady_clock::now()) {}
  template <class Simulation>
  void maybe_write(const Simulation& simulation, const Recorder& recorder, const Scenario& scenario) {
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < options_.interval) return;
    write(simulation, recorder, scenario);
  }
  // Now, whatever the clock says (a run asked to stop); nothing without a checkpoint path. A
  // checkpoint that cannot be written (a full disk) does not end the run: the previous one stays as
  // it was (core/files.hpp write_file), a warning says why, and the next is tried an interval later.
  template <class Simulation>
  void write(const Simulation& simulation, const Recorder& recorder, const Scenario& scenario) {
    if (options_.path.empty()) return;
    try {
      h5md::Writer out(options_.path);
      write_series(out, recorder.series(), scenario);
      simulation.write_checkpoint(out);
      out.commit();
    } catch (const InputError& e) {
      warn_not_written(e.what());
    }
    last_ = std::chrono::steady_clock::now();
  }

 private:
  void warn_not_written(const std::string& reason) const;
  const CheckpointOptions& options_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace roughgas
