#pragma once
// Initial positions, velocities and spins for the particle engines.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/scenario.hpp"

namespace roughgas {

struct ParticleState {
  std::vector<Eigen::Vector3d> position;          // m
  std::vector<Eigen::Vector3d> velocity;          // m/s
  std::vector<Eigen::Vector3d> angular_velocity;  // rad/s
};

// Independent, reproducible seed for realization k of a scenario seed (SplitMix64 mixing).
std::uint64_t realization_seed(std::uint64_t seed, std::uint64_t realization);

// Non-overlapping spheres in the region their centres may reach, uniformly at random (random
// sequential insertion) or on a shuffled simple-cubic lattice; Gaussian velocity and spin
// components with zero mean, scaled so the energies per particle are exactly the requested
// ones. Throws InputError when the spheres do not fit.
ParticleState initial_state(const Scenario& scenario, std::uint64_t seed);

}  // namespace roughgas
