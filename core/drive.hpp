#pragma once
// Walls driven along their normals ([drive]). A driven wall's displacement along its axis is
// u(t) = A sin(2 pi f (tau - start) + phi) with tau = t clamped to [start, end]: it oscillates over
// the drive and stands where the drive leaves it before and after (the actuator starts and
// stops; the position stays continuous, so no sphere is overrun).
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>

#include "core/scenario.hpp"

namespace roughgas {

// Wall w = 2 axis + (1 for the far side, at box.size[axis]).
inline constexpr std::array<std::string_view, 6> kWallNames{"x-", "x+", "y-", "y+", "z-", "z+"};

struct WallMotion {
  double amplitude = 0.0;          // A, m; 0: a wall at rest
  double angular_frequency = 0.0;  // 2 pi f, 1/s
  double phase = 0.0;              // phi, rad
  double start = 0.0, end = 0.0;   // s

  bool moves() const { return amplitude > 0.0; }
  double phase_at(double t) const { return angular_frequency * (std::clamp(t, start, end) - start) + phase; }
  double displacement(double t) const { return amplitude * std::sin(phase_at(t)); }  // m, along +axis
  // m/s, along +axis; at the instant the drive starts, the velocity it starts with.
  double velocity(double t) const {
    return t >= start && t < end ? amplitude * angular_frequency * std::cos(phase_at(t)) : 0.0;
  }
  double max_speed() const { return amplitude * angular_frequency; }
  double max_acceleration() const { return amplitude * angular_frequency * angular_frequency; }
};

// The six walls' motions ([drive]), at rest where not driven.
std::array<WallMotion, 6> wall_motions(const Scenario& s);

// Wall w's coordinate along its axis at t: its rest position in a box of edges `box`, displaced.
inline double wall_coordinate(const Eigen::Vector3d& box, int wall, const WallMotion& m, double t) {
  return (wall % 2 == 1 ? box[wall / 2] : 0.0) + (m.moves() ? m.displacement(t) : 0.0);
}

// The engines' time of the samples' t = 0 (run.origin: 0, or drive.end), and of the run's end.
inline double time_origin(const Scenario& s) { return s.run.origin == TimeOrigin::drive_end ? s.drive.end : 0.0; }
inline double run_end_time(const Scenario& s) { return time_origin(s) + s.run.duration; }

}  // namespace roughgas
