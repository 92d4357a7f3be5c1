#pragma once
// What every model reports at its sample times (the core::Series of the design sketch):
// energies per particle (total and per Cartesian component), cumulative collisions per
// particle, Sonine coefficients, velocity/spin histograms, snapshots and the collision log.
#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace roughgas {

namespace h5md {
class Writer;
}
namespace ensemble {
class Packer;
class Unpacker;
}  // namespace ensemble

// Shape of the distributions (theory notes §6): a20 = (3/5)<v^4>/<v^2>^2 - 1, a02 the same for
// the spin, a11 = <v^2 w^2>/(<v^2><w^2>) - 1 (the S1(c^2) S1(w^2) Sonine coefficient of
// Santos, Kremer & dos Santos, Phys. Fluids 23, 030604 (2011)), velocities taken relative to
// their ensemble mean.
struct KineticMoments {
  Eigen::Vector3d translational_energy_components = Eigen::Vector3d::Zero();  // J per particle
  Eigen::Vector3d rotational_energy_components = Eigen::Vector3d::Zero();     // J per particle
  double sonine_a20 = 0.0;
  double sonine_a02 = 0.0;
  double sonine_a11 = 0.0;
};
KineticMoments kinetic_moments(std::span<const Eigen::Vector3d> velocity,
                               std::span<const Eigen::Vector3d> angular_velocity, std::span<const double> mass,
                               std::span<const double> moment_of_inertia);

// Histograms of the velocity and spin components scaled by their rms value per component,
// as probability densities (a Maxwellian is the unit normal density).
struct Histogram {
  double time = 0.0;
  std::vector<double> bin_edges;
  std::vector<double> velocity_density;
  std::vector<double> angular_velocity_density;
};
Histogram component_histogram(double time, std::span<const Eigen::Vector3d> velocity,
                              std::span<const Eigen::Vector3d> angular_velocity, int bins);

struct CollisionRecord {
  double time;          // s
  std::int32_t first;   // particle index
  std::int32_t second;  // particle index, or -1 - w for wall w (0..5: -x, +x, -y, +y, -z, +z)
};

struct Snapshot {
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<Eigen::Vector3d> position, velocity, angular_velocity;
};

// The energy a particle engine's walls put into the gas and its collisions took out, J per
// particle since the engine's start (the conservation law E(t) - E(0) = drive_work - dissipated).
struct EnergyLedger {
  double drive_work = 0.0;  // done on the spheres by the driven walls ([drive])
  double dissipated = 0.0;  // lost in the collisions (pair, and wall in the wall's frame)
};

struct Series {
  std::vector<double> time;                  // s
  std::vector<std::int64_t> step;            // model-specific counter (events, time steps, sample index)
  std::vector<double> translational_energy;  // J per particle
  std::vector<double> rotational_energy;     // J per particle
  std::vector<Eigen::Vector3d> translational_energy_components;
  std::vector<Eigen::Vector3d> rotational_energy_components;
  std::vector<double> collisions_particle;  // cumulative particle-particle collisions per particle
  std::vector<double> collisions_wall;      // cumulative particle-wall collisions per particle
  std::vector<double> sonine_a20, sonine_a02, sonine_a11;
  // EnergyLedger since t = 0, J per particle (particle models; empty for the theory).
  std::vector<double> drive_work, dissipated_energy;
  std::vector<Histogram> histograms;
  std::vector<Snapshot> snapshots;
  std::vector<CollisionRecord> collision_log;
  bool collision_log_recorded = false;  // a particle model logged every collision (possibly none)
};

// Sample times: t = 0 and then `samples - 1` times up to the duration, log or linearly spaced.
std::vector<double> sample_times(const RunSpec& run);

// Drives sampling for a particle engine: it knows the schedule and which samples also need a
// snapshot or a histogram, and accumulates the Series.
class Recorder {
 public:
  explicit Recorder(const Scenario& scenario);
  bool done() const { return next_ >= times_.size(); }
  double next_time() const { return times_[next_]; }
  bool wants_positions() const;
  // Records the sample due now. `positions` may be empty unless wants_positions().
  void record(std::int64_t step, std::span<const Eigen::Vector3d> position, std::span<const Eigen::Vector3d> velocity,
              std::span<const Eigen::Vector3d> angular_velocity, double particle_collisions, double wall_collisions,
              const EnergyLedger& ledger);
  void log_collision(const CollisionRecord& c) {
    if (log_collisions_) series_.collision_log.push_back(c);
  }
  bool logs_collisions() const { return log_collisions_; }
  const Series& series() const { return series_; }
  // Continues a run from a checkpoint: the samples already taken, the schedule unchanged. Throws
  // InputError naming `checkpoint` when they are not what this recorder would have recorded (the
  // first sample times of the schedule, every observable at each, the histograms and snapshots
  // due by then, collisions of the scenario's spheres).
  void resume(Series recorded, const std::string& checkpoint);
  // The series with t = 0 at run.origin: times shifted, collision counts and the energy ledger
  // from that sample on, the collision log from then on.
  Series take();

 private:
  std::vector<double> times_;
  std::vector<char> snapshot_due_;
  std::vector<char> histogram_due_;
  std::size_t next_ = 0;
  double origin_;                                 // the engines' time of t = 0 (time_origin)
  std::vector<double> mass_, moment_of_inertia_;  // each sphere's, kg and kg m^2
  int histogram_bins_;
  bool log_collisions_;
  Series series_;
};

// Vectors as row-major (n, 3) arrays for HDF5, and back from `count` rows starting at `offset`.
std::vector<double> flatten(const std::vector<Eigen::Vector3d>& v);
std::vector<Eigen::Vector3d> unflatten(const std::vector<double>& v, std::size_t offset, std::size_t count);

// Writes a Series in the H5MD layout of the foundation issue, and reads it back.
// The snapshots as particles/all/ holds them, and as the Python module gives them: step and time
// (S), position, velocity and angular_velocity (S x N x 3, row-major).
struct SnapshotColumns {
  std::vector<std::int64_t> step;
  std::vector<double> time, position, velocity, angular_velocity;
};
SnapshotColumns snapshot_columns(const std::vector<Snapshot>& snapshots);
// The collision log as /collisions/ holds it.
struct CollisionColumns {
  std::vector<double> time;
  std::vector<std::int64_t> first, second;
};
CollisionColumns collision_columns(const std::vector<CollisionRecord>& log);

void write_series(h5md::Writer& out, const Series& series, const Scenario& scenario);
Series read_series(const std::string& file_path);

// An ensemble of a scenario's realizations in the same layout: realization k's observables under
// /realizations/<k>/observables as write_series writes /observables; under /observables each
// observable sampled at every sample time (not the histograms) as the ensemble mean (value, step
// the sample index) with its standard error (standard_error, ensemble::statistics) and the
// attribute `realizations`; the box and /parameters as write_series.
void write_ensemble(h5md::Writer& out, const std::vector<Series>& realizations, const Scenario& scenario);
// The observables of `series` that write_ensemble gives a standard error, by their names under /observables.
std::vector<std::string> sampled_observable_names(const Series& series);

// A Series as bytes for the ensemble runner (core/ensemble.hpp), every member bit for bit, and back.
void pack_series(ensemble::Packer& packer, const Series& series);
Series unpack_series(ensemble::Unpacker& unpacker);

}  // namespace roughgas
