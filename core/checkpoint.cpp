#include "core/checkpoint.hpp"

#include <cmath>
#include <cstdio>

#include "core/observables.hpp"

namespace roughgas {

void CheckpointReader::corrupt(const std::string& what) const {
  throw InputError(fmt::format("checkpoint '{}' is corrupt: {}", file_, what));
}

std::vector<double> CheckpointReader::checked(const std::string& name, std::size_t count,
                                              const scenario_reader::Range& allowed, bool integer) const {
  const std::string path = group_ + name;
  const std::vector<double> v = h5md::read_double_dataset(file_, path);
  if (count != kAnyCount && v.size() != count)
    corrupt(fmt::format("{} holds {} numbers, expected {}", path, v.size(), count));
  for (std::size_t i = 0; i < v.size(); ++i) check(name, i, v[i], allowed, integer);
  return v;
}

void CheckpointReader::check(const std::string& name, std::size_t index, double value,
                             const scenario_reader::Range& allowed, bool integer) const {
  if (!allowed.contains(value) || (integer && value != std::floor(value)))
    corrupt(fmt::format("{}{}[{}] = {}: allowed {}{}", group_, name, index, value, integer ? "an integer in " : "",
                        allowed.describe()));
}

std::vector<Eigen::Vector3d> CheckpointReader::vectors(const std::string& name, std::size_t count) const {
  return unflatten(numbers(name, 3 * count, scenario_reader::finite()), 0, count);
}

std::string CheckpointReader::string_attribute(const std::string& name) const {
  return h5md::read_string_attribute(file_, group_, name);
}

void CheckpointWriter::warn_not_written(const std::string& reason) const {
  std::fprintf(stderr, "roughgas: warning: checkpoint not written (%s); the run goes on, the last checkpoint is kept\n",
               reason.c_str());
}

}  // namespace roughgas
