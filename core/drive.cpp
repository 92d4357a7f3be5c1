#include "core/drive.hpp"

#include <numbers>

namespace roughgas {

std::array<WallMotion, 6> wall_motions(const Scenario& s) {
  std::array<WallMotion, 6> out{};
  const DriveSpec& d = s.drive;
  for (std::size_t k = 0; k < d.walls.size(); ++k)
    out[static_cast<std::size_t>(d.walls[k])] = {d.amplitude, 2.0 * std::numbers::pi * d.frequency,
                                                 d.phase.size() == 1 ? d.phase[0] : d.phase[k], d.start, d.end};
  return out;
}

}  // namespace roughgas
