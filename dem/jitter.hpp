#pragma once
// The container's Ornstein-Uhlenbeck acceleration of [effects.residual_acceleration] as the DEM
// draws it: a stationary start, then one exact step of dt per force evaluation, a' = d a + N(0,
// (a_rms^2/3)(1 - d^2)) on each axis with d = exp(-dt/t_j) (Gillespie, Phys. Rev. E 54, 2084
// (1996)), from a generator of its own seeded by the realization's seed. The LAMMPS export draws
// the same sequence from the same seed.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

namespace roughgas::dem {

inline std::mt19937_64 jitter_generator(std::uint64_t seed) { return std::mt19937_64(seed ^ 0xD1B54A32D192ED03ULL); }

// Three normal draws of deviation `deviation`, one per axis.
inline Eigen::Vector3d normal_draws(double deviation, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, deviation);
  return Eigen::Vector3d(g(rng), g(rng), g(rng));
}

// The stationary law: each axis N(0, a_rms^2/3).
inline Eigen::Vector3d jitter_start(double rms, std::mt19937_64& rng) {
  return normal_draws(rms / std::sqrt(3.0), rng);
}

// The field one step of dt later, of correlation time t_j.
inline Eigen::Vector3d jitter_step(const Eigen::Vector3d& field, double rms, double correlation_time, double dt,
                                   std::mt19937_64& rng) {
  const double decay = std::exp(-dt / correlation_time);
  return decay * field + normal_draws(rms / std::sqrt(3.0) * std::sqrt(1.0 - decay * decay), rng);
}

}  // namespace roughgas::dem
