#pragma once
// Collisions of a Smart Particle from its sensor log (docs/user/sensor-logs.md): peaks of the
// acceleration magnitude above a threshold, one per dead time; the intervals between them and
// their distribution P(dt >= t); the spin magnitude over the quiet stretches between them.
#include <vector>

#include "sensors/sensor_log.hpp"

namespace roughgas::sensors {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2 (3rd CGPM, 1901)

struct DetectorOptions {
  double threshold = 2.0 * kStandardGravity;  // m/s^2: the paper's 2 g
  // s: longer than the longest stretch above 2 g of a Hertz contact of the paper's rubber spheres
  // (1.9 ms, at a wall at 8 cm/s, of a 2.3 ms contact; a pair's is 1.5 ms) plus one sample period
  // at 1600 Hz.
  double dead_time = 3e-3;
};

struct Collision {
  double time;                       // s: the |a|-weighted centroid of its samples' period centres
  double peak;                       // m/s^2: the largest |a| of its samples
  bool clipped;                      // a sample's component at the header's acceleration_range
  int samples;                       // above the threshold
  double omega_before, omega_after;  // rad/s: median |omega| of the quiet stretches around it (NaN: none)
};

// The collisions of one log in time order. A peak is a local maximum of |a| above the threshold
// (a plateau, as where the sensor clips, counts once, at its centre); a peak within the dead time
// after an accepted one belongs to it; each above-threshold sample belongs to the nearest
// accepted peak within the dead time.
std::vector<Collision> detect_collisions(const SensorLog& log, const DetectorOptions& options);

// Median |omega| over the samples between t0 and t1 (NaN if none).
double median_spin(const SensorLog& log, double t0, double t1);

// Intervals between consecutive collisions.
std::vector<double> intervals(const std::vector<Collision>& collisions);

// The empirical P(dt >= t) of the intervals at each t: #{dt_j >= t}/n.
std::vector<double> survival(std::vector<double> intervals, const std::vector<double>& t);

}  // namespace roughgas::sensors
