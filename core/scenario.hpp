#pragma once
// The scenario: one box of spheres, their material, an initial state and a run schedule,
// parsed from TOML (SI units throughout) and validated. Every model consumes this struct.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/contact/submodel.hpp"
#include "core/effects.hpp"

namespace roughgas {

class SoftTangentialRestitution;

enum class Boundary { walls, periodic };
enum class TangentialModel { constant, coulomb };
enum class SampleSpacing { log, linear };
enum class InitialPositions { random, lattice };
// Where the samples' t = 0 lies: the run's start, or the end of the drive ([drive]), where the
// drop tower's cooling and its measurements begin.
enum class TimeOrigin { start, drive_end };

struct BoxSpec {
  Eigen::Vector3d size{0.30, 0.30, 0.40};  // m, edge lengths along x, y, z
  Boundary boundary = Boundary::walls;
};

struct ParticleSpec {
  int count = 0;
  double diameter = 0.0;           // m
  double mass = 0.0;               // kg
  double moment_of_inertia = 0.0;  // kg m^2
  double radius() const { return 0.5 * diameter; }
  // q = 4 I / (m sigma^2): 2/5 for a solid sphere, 2/3 for a thin shell (theory notes §0).
  double reduced_inertia() const { return 4.0 * moment_of_inertia / (mass * diameter * diameter); }
};

// [species.NAME]: the last `count` spheres of particles.count are of another kind, of the same
// diameter (the paper's Smart Particles: lighter TPU shells with their own wall restitution and an
// IMU each). Pairs of any kinds collide by [contact]; each kind meets the walls by [wall] with its
// own normal restitution.
struct SpeciesSpec {
  std::string name;
  int count = 0;
  double mass = 0.0;                                                   // kg
  double moment_of_inertia = 0.0;                                      // kg m^2
  double wall_restitution = std::numeric_limits<double>::quiet_NaN();  // NaN: [wall]'s
  bool sensors = false;  // every sphere of the species carries an IMU (as dem.sensor_particles)
};

// A contact's material law, for particle-particle ([contact]) or particle-wall ([wall]).
struct ContactLaw {
  double normal_restitution = 1.0;  // e, in [0, 1]
  TangentialModel tangential = TangentialModel::constant;
  double tangential_restitution = -1.0;  // beta (constant model) or beta_0 (sticking value, coulomb), in [-1, 1]
  double friction_coefficient = 0.0;     // mu, coulomb model only, >= 0
  double youngs_modulus = 50e6;          // Pa; Hertz contact time (collapse protection, DEM)
  double poisson_ratio = 0.45;           // Hertz effective modulus, in [-1, 0.5)
  // Soft-sphere (DEM) sub-models by role key ("normal_model" -> "hertz") and their coefficients
  // ("rolling_friction" -> mu_r), core/contact/; the hard-sphere models ignore these.
  std::map<std::string, std::string> submodels = contact::default_submodels();
  std::map<std::string, double> coefficients = contact::default_coefficients();
  // Not read from a scenario file: the DEM contact's beta(chi), measured by single impacts when
  // [theory] dem_contact_face is set; it replaces Walton's rule of a coulomb law in the theory
  // (core/soft_tangential.hpp). The particle models ignore it.
  std::shared_ptr<const SoftTangentialRestitution> soft_tangential;
};

struct InitialSpec {
  double translational_energy = 0.0;  // J per particle, (1/N) sum m v^2 / 2
  double rotational_energy = 0.0;     // J per particle, (1/N) sum I w^2 / 2
  std::uint64_t seed = 1;
  InitialPositions positions = InitialPositions::random;
};

// The largest schedules a scenario may ask for. A sample of drop57 takes about 300 bytes of H5MD
// and of memory per realization, so 10^6 samples stay below 300 MB; the ensembles of compare and
// fit hold every realization's series; a histogram is written at each of output.histogram_times.
// The snapshots hold 9 numbers per sphere each (position, velocity, spin): at most 2.5e8, 2 GB.
inline constexpr int kMaxSamples = 1'000'000;
inline constexpr double kMaxSnapshotValues = 2.5e8;
inline constexpr int kMaxRealizations = 100'000;
inline constexpr int kMaxHistogramBins = 100'000;

struct RunSpec {
  double duration = 0.0;  // s
  int samples = 200;      // sample times including t = 0
  SampleSpacing spacing = SampleSpacing::log;
  double first_sample = 0.0;  // s; first nonzero time of a log schedule, 0 = duration * 1e-3
  int realizations = 1;
  TimeOrigin origin = TimeOrigin::start;  // the samples run over [origin, origin + duration]
};

struct OutputSpec {
  int snapshots = 2;  // particle snapshots, evenly spread over the samples (first and last included)
  std::vector<double> histogram_times{};  // s; velocity/spin histograms at these times
  int histogram_bins = 40;
  bool collision_log = true;  // every collision's time and partners (for interval statistics)
};

struct DemSpec {
  double time_step_safety = 0.02;       // time step over the Hertz contact time at the largest impact speed
  double max_impact_speed = 0.0;        // m/s; 0: twice the largest initial contact speed
  double neighbour_skin = 0.2;          // diameters: the Verlet list's shell beyond contact
  int sort_interval = 1000;             // steps between the spheres' reorderings in memory; 0: never
  std::vector<int> sensor_particles{};  // particles carrying an embedded IMU
  double sensor_rate = 1600.0;          // Hz
  // The sensor model of `roughgas run --sensor-logs` (sensors/sensor_model.hpp).
  double sensor_noise = 0.1;          // m/s^2, accelerometer white noise, rms per axis
  double sensor_gyro_noise = 3e-3;    // rad/s, gyroscope white noise, rms per axis
  double sensor_clip = 490.3325;      // m/s^2, accelerometer full scale per axis (50 g)
  double sensor_gyro_range = 34.907;  // rad/s, gyroscope full scale per axis (2000 deg/s)
  double sensor_bandwidth = 0.0;      // Hz, Butterworth cutoff; 0: the sample-period mean alone
};

struct DataSpec {
  // Measured data (CSV or HDF5): relative to the working directory, else to the scenario's
  // folder or the first folder above it that holds it.
  std::string file;
};

// compare.interval_particles: every particle, or those of sensor_particles() (core/species.hpp).
enum class IntervalParticles { all, sensors };

struct CompareSpec {
  std::vector<double> ratio_times{1.0, 2.5, 4.5};  // s, where E_R/E_T is reported
  // s: the permanently driven gas's steady window starts here and ends with the run; < 0: at
  // half of run.duration.
  double steady_start = -1.0;
  double steady_window_start(double duration) const { return steady_start >= 0.0 ? steady_start : 0.5 * duration; }
  // s, on the series' clock: both collisions of an interval lie in [start, end]; none: every
  // logged collision (the whole run).
  std::optional<std::array<double, 2>> interval_window;
  // Whose intervals compare collects; none: every particle's.
  std::optional<IntervalParticles> interval_particles;
  // Either key given: compare reports the intervals against the theory (compare/intervals.hpp).
  bool compares_intervals() const { return interval_window || interval_particles; }
};

struct TheorySpec {
  // Finite-box corrections of the collision rates: pair rate x (1 - A sigma/(4V)) for the
  // partners a wall cuts off, wall rate x (1 + 4 phi chi) for the contact density at a hard wall.
  bool box_corrections = true;
  double relative_tolerance = 1e-10;  // GSL odeiv2 error control
  // Coulomb laws with the DEM contact's measured beta(chi) in place of Walton's beta_0
  // (ContactLaw::soft_tangential, attached by dem::with_dem_contact_face in roughgas run/compare).
  bool dem_contact_face = false;
};

// [drive]: walls oscillating along their normals (the wall kinematics: core/drive.hpp).
struct DriveSpec {
  std::vector<int> walls;          // driven walls, 2 axis + (1 for the far side): "x-" 0, "x+" 1, ..., "z+" 5
  double amplitude = 0.0;          // m
  double frequency = 0.0;          // Hz
  std::vector<double> phase{0.0};  // rad: one for every driven wall, or one per wall of `walls`
  double start = 0.0;              // s
  double end = std::numeric_limits<double>::infinity();  // s
  bool active() const { return !walls.empty(); }
};

struct EdmdSpec {
  double collapse_time = -1.0;  // s; TC-model time (Luding & McNamara 1998); < 0: Hertz contact time of [contact]
  std::int64_t max_events = 0;  // events a realization may take before it stops as a watchdog does; 0: no limit
};

struct Scenario {
  std::string name;    // file stem, e.g. "drop57"
  std::string source;  // file path, or "<string>"
  BoxSpec box;
  ParticleSpec particles;
  ContactLaw contact;
  ContactLaw wall;
  InitialSpec initial;
  RunSpec run;
  OutputSpec output;
  EdmdSpec edmd;
  TheorySpec theory;
  DemSpec dem;
  DataSpec data;
  CompareSpec compare;
  DriveSpec drive;
  std::vector<SpeciesSpec> species;  // besides [particles], in file order (core/species.hpp)
  std::vector<EffectSpec> effects;
  std::vector<std::string> given_keys;  // dotted keys present in the file or set by --set  // switched on by
                                        // [effects.NAME] tables, parameters resolved
  std::string resolved_toml;

  const EffectSpec* effect(std::string_view name) const {
    for (const auto& e : effects)
      if (e.name == name) return &e;
    return nullptr;
  }  // the scenario after --set overrides and defaults, as TOML text
};

// Parses and validates. `overrides` are "dotted.key=value" strings, the value read as a TOML
// value (e.g. "box.size=[1.2,1.2,1.2]"). Throws InputError naming the file, line, key, value
// and what is allowed, for syntax errors, unknown keys (typos), wrong types and impossible values.
Scenario parse_scenario(const std::string& toml_text, const std::string& source_name,
                        const std::vector<std::string>& overrides = {});
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The keys the user wrote that match any of `patterns` (a dotted key, or a table name that
// covers all its keys); each model lists what it does not use, so it can say so.
std::vector<std::string> given_keys_matching(const Scenario& s, const std::vector<std::string>& patterns);

// Centres of spheres in a walled box reach [R, L - R] per axis; theory notes §7.
double accessible_volume(const Scenario& s);
double accessible_area(const Scenario& s);
// A_i/A: one wall normal to axis i over all six walls' accessible area (0 in a periodic box).
double wall_area_share(const Scenario& s, int axis);
double packing_fraction(const Scenario& s);

}  // namespace roughgas
