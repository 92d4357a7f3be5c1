#pragma once
// Time-driven soft-sphere DEM: Hertzian (or linear) contacts composed from sub-models
// (dem/contact_model.hpp), hard planar walls as contacts with their own material, body forces
// from the effect library, velocity Verlet for translation and rotation, the orientation
// quaternions of the spheres that carry a sensor, a Verlet neighbour list built through a cell grid. A collision is
// counted once per contact, from first touch to separation, so the collision counts mean what they mean in EDMD.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/checkpoint.hpp"
#include "core/drive.hpp"
#include "core/initial_state.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"
#include "core/watchdog.hpp"
#include "dem/contact_model.hpp"

namespace roughgas {
class Progress;
}

namespace roughgas::dem {

struct ContactRecord {
  double start_time;           // s
  double duration;             // s
  std::int32_t first, second;  // second = -1 - w for wall w, as in the EDMD collision log
  double max_overlap;          // m
};

// What an ideal IMU inside a sphere records: proper acceleration (contact and drag forces over
// the mass; a residual field acts on the whole body and shows only through the contacts it
// causes) and angular velocity, both in the particle frame and each the mean over the sample
// period ending at `time`, as an integrating, anti-aliased front end reads them: a sample period
// is as long as a Hertz contact of rubber spheres (about 1 ms), and an instantaneous sample
// would land anywhere on its pulse.
struct SensorTrack {
  int particle;
  std::vector<double> time;
  std::vector<Eigen::Vector3d> acceleration;      // m/s^2
  std::vector<Eigen::Vector3d> angular_velocity;  // rad/s
};

struct Statistics {
  std::uint64_t steps = 0;
  std::uint64_t pair_contacts = 0;
  std::uint64_t wall_contacts = 0;
  double time_step = 0.0;            // s
  double contact_time = 0.0;         // Hertz contact duration at the design impact speed, s
  double design_impact_speed = 0.0;  // m/s
  double drive_work = 0.0;           // J: done on the spheres by the driven walls ([drive])
  // J: done by the contact forces and torques on the contacts' relative motion (a wall's in its
  // frame, without the driven walls' work); minus it, less the elastic energy stored now, is the
  // energy the contacts dissipated.
  double contact_work = 0.0;
};

struct Output {
  Series series;
  std::vector<ContactRecord> contacts;
  std::vector<SensorTrack> sensors;
  Statistics statistics;
};

// The largest impact speed of a run started from `initial`, which sets the time step:
// dem.max_impact_speed when given, else twice the fastest contact point at the start (a cooling
// gas never exceeds it unless something drives it). Throws InputError when a given speed is below
// the fastest sphere's at the start.
double design_impact_speed(const Scenario& scenario, const ParticleState& initial);

class Simulation {
 public:
  Simulation(const Scenario& scenario, const ParticleState& initial, std::uint64_t seed);

  // Advances to end_time, sampling on the way (recorder may be null). Runs in slices continue
  // bit for bit.
  void run(double end_time, Recorder* recorder = nullptr, Progress* progress = nullptr);

  // The whole state under /checkpoint/dem/ (positions to open contacts' springs, the jitter's
  // generator, the finished contacts and sensor tracks), and a simulation continued from it.
  void write_checkpoint(h5md::Writer& out) const;
  static Simulation from_checkpoint(const Scenario& scenario, const std::string& file, std::uint64_t seed);
  double time() const { return time_; }
  double time_step() const { return dt_; }

  ParticleState state() const;
  double translational_energy() const;  // J, whole system
  double rotational_energy() const;
  double elastic_energy() const;  // J, stored in the open contacts after the last step
  // The watchdogs at time() (core/watchdog.hpp), between slices of work: a non-finite position,
  // velocity or spin, a contact deeper than kOverlapFactor times the deepest overlap of an impact
  // at the design speed, a kinetic energy above the last check's plus the work done on the gas
  // since and the energy its contacts then held. Returns what was seen, or "".
  std::string watch();
  const Statistics& statistics() const { return stats_; }
  const std::vector<ContactRecord>& contacts() const { return finished_; }
  void close_contacts();  // ends every open contact now (at the end of a run)
  const std::vector<SensorTrack>& sensors() const { return sensors_; }
  std::size_t bytes_per_particle() const;
  int threads() const { return threads_; }  // that the passes over the spheres run on

  // Pair and wall contact models as built from the scenario (for tests and reports).
  // Kinds index particle_kinds() (core/species.hpp); kind 0 is [particles].
  const ContactModel& pair_model(std::size_t a = 0, std::size_t b = 0) const {
    return pair_[a * kind_mass_.size() + b];
  }
  const ContactModel& wall_model(std::size_t kind = 0) const { return wall_[kind]; }

 private:
  // An open contact's history, kept by its lower-index sphere i: the partner j > i, or -1 - w for
  // wall w; `touched` marks it as found again in this step's force pass.
  struct OpenContact {
    Eigen::Vector3d spring = Eigen::Vector3d::Zero();
    double start_time = 0.0;
    double max_overlap = 0.0;
    double overlap = 0.0;  // m, in the last step
    std::int32_t partner = 0;
    bool touched = false;
  };
  // What a contact of this step exerts, left by the force pass for the gather pass when the passes
  // run on several threads (load_[k] for next_open_[k]).
  struct ContactLoad {
    Eigen::Vector3d force;           // on i, N (the partner sphere: -force)
    Eigen::Vector3d torque;          // on i, N m
    Eigen::Vector3d partner_torque;  // on the partner sphere, N m
  };
  // One sphere's touching partners of this step, with the place at which the cell scan meets each.
  struct Touching {
    std::uint64_t order;
    std::uint32_t slot;  // in neighbour_
    Eigen::Vector3d dr;
    Touching() {}  // left unset: find_touching writes each before it reads it
    Touching(std::uint64_t o, std::uint32_t s, const Eigen::Vector3d& d) : order(o), slot(s), dr(d) {}
  };
  // What a block of spheres adds to the run's totals in a pass over the spheres, merged in block
  // order (for_each_block_in_order), and the block's scratch.
  struct Tally {
    std::uint64_t pair_contacts = 0, wall_contacts = 0;
    std::vector<ContactRecord> ended;
    std::vector<double> wall_work;  // J: each driven-wall contact's F.u dt
    std::vector<double> power;      // W: the spheres' contact powers at the full step
    std::vector<Touching> touching;
    double speed2 = 0.0;  // m^2/s^2: the largest squared speed of the block's drift
  };
  // The first half kick and the drift of one sphere, which wraps its position into a periodic box;
  // returns its squared speed.
  struct Drift {
    Eigen::Vector3d *x, *v, *w;
    const std::uint8_t* kind;
    const double *half_kick, *half_spin_kick;
    double dt;  // s
    bool periodic;
    Eigen::Vector3d box;
    void kick(int i, const Eigen::Vector3d& f, const Eigen::Vector3d& m) const {
      v[i] += half_kick[kind[i]] * f;
      w[i] += half_spin_kick[kind[i]] * m;
    }
    double operator()(int i, const Eigen::Vector3d& f, const Eigen::Vector3d& m) const;
    double drift(int i) const;  // without the kick
  };
  enum class Pass { forces, kick, kick_and_drift };  // of gather_forces

  template <class Body, class Merge>
  void for_each_block_in_order(Body&& body, Merge&& merge);
  void drift();  // every sphere's first half kick and drift
  Drift drift_rule();
  void compute_forces();            // each open contact's force and torques
  double gather_forces(Pass pass);  // each sphere's force and torque, and the kicks of `pass`
  template <Pass pass>
  double gather_block(int begin, int end, std::vector<double>& power);
  void after_drift(double largest_speed2);
  void contact_sums(int k, Eigen::Vector3d& f, Eigen::Vector3d& m);
  void add_body_forces(int k, Eigen::Vector3d& f, Eigen::Vector3d& m);
  std::uint32_t touch(int i, std::int32_t partner, double overlap, std::uint64_t& counter);
  void find_touching(std::uint32_t first, std::uint32_t last, std::vector<Touching>& touching);
  void pair_contacts(int i, Touching* first, Touching* last, Tally& tally);  // i's with partners j > i
  static constexpr std::ptrdiff_t kPrefetchedContacts = 4;                   // touching pairs ahead of the one in hand
  void prefetch_partner(std::uint32_t slot) const;
  void pair_contact(int i, std::uint32_t slot, const Eigen::Vector3d& dr, Tally& tally);
  void add_load(std::uint32_t k, int i, int partner, const ContactLoad& load);
  std::uint64_t scan_order(int i, int j) const;
  void build_neighbour_list();
  void wall_contacts(int i, Tally& tally);
  void place_walls();                                // the walls' positions and velocities at time_
  void update_field();                               // the residual field at the step's end
  void end_untouched_contacts(int i, Tally& tally);  // those of i's open contacts the step did not touch
  void end_contact(int i, const OpenContact& a, std::vector<ContactRecord>& ended) const;
  void merge(Tally& tally);
  bool sort_due() const;
  void sort_spheres();
  void reorder(const std::vector<std::int32_t>& from);
  std::vector<Eigen::Vector3d> by_particle(const std::vector<Eigen::Vector3d>& a) const;
  void set_open_contacts(std::vector<std::pair<std::uint64_t, OpenContact>> owned);
  void restore_open_contacts(const std::vector<std::uint64_t>& key, const std::vector<Eigen::Vector3d>& spring,
                             const std::vector<double>& start, const std::vector<double>& max_overlap,
                             const std::vector<double>& overlap);
  void record_sensors();  // adds the last step to each sensor's window, emits the samples due
  bool sample_due(const Recorder& recorder) const;
  void sample(Recorder& recorder);
  void turn_sensors();    // advances the sensor spheres' orientations by a step of their spins
  void add_field_work();  // the residual field's work in the step, after its second half kick
  // The watchdogs' parts (watch), each "" or what it saw; start_watch sets what they compare with.
  void start_watch();
  std::string non_finite() const;
  std::string overlap();
  std::string deep_contact(int i, std::int32_t partner, double overlap, double start) const;
  std::string energy_growth();

  // The spheres lie in an order of their own (sort_spheres): slot s holds particle particle_[s],
  // particle p lies in slot slot_[p]. The arrays below are by slot; the outputs, checkpoints and
  // messages by particle.
  std::vector<std::int32_t> particle_, slot_;
  bool reordered_ = false;  // particle_ is not the identity
  int sort_interval_;       // steps between sorts (dem.sort_interval); 0: never

  ParticleSpec species_;                          // the diameter every kind shares
  std::vector<std::uint8_t> kind_;                // each sphere's kind (core/species.hpp)
  std::vector<double> kind_mass_, kind_inertia_;  // kg, kg m^2
  // pair_[k1 * kinds + k2] for spheres of kinds k1 and k2, wall_[k] at the walls.
  std::vector<ContactModel> pair_, wall_;
  // Each kind's half kicks dt/(2m) and dt/(2I), s/kg and s/(kg m^2).
  std::vector<double> kind_half_kick_, kind_half_spin_kick_;
  double mass(std::size_t i) const { return kind_mass_[kind_[i]]; }
  bool periodic_;
  Eigen::Vector3d box_;
  std::array<WallMotion, 6> wall_motion_{};                  // [drive]: each wall's motion along its normal
  std::array<double, 6> wall_position_{}, wall_velocity_{};  // at time_ (place_walls, once per step)
  double dt_;
  double time_ = 0.0;
  std::uint64_t step_ = 0;

  // force_ and torque_ hold every force and torque on each sphere. With body forces (drag, a
  // residual field) contact_force_ holds what an accelerometer feels, the contacts' and the
  // drag's; without, force_ does (felt_force()).
  std::vector<Eigen::Vector3d> x_, v_, w_, force_, torque_, contact_force_;
  // On one thread: each sphere's contact force and torque, added by the force pass as it goes,
  // read and zeroed by the gather pass (contact_sums).
  std::vector<Eigen::Vector3d> sum_force_, sum_torque_;
  bool body_forces_ = false;
  const std::vector<Eigen::Vector3d>& felt_force() const { return body_forces_ ? contact_force_ : force_; }
  // The grid of cells of at least a diameter whose scan orders each sphere's contacts (scan_order).
  Eigen::Vector3i cells_;
  Eigen::Vector3d cell_size_;
  // Verlet list (Verlet, Phys. Rev. 159, 98 (1967)): sphere i's partners j > i closer than a
  // diameter plus the skin at the last build are neighbour_[neighbour_begin_[i], neighbour_begin_[i + 1]),
  // found through a linked-cell grid of cells of at least that reach; rebuilt once a sphere has
  // moved half the skin since, so no pair comes into contact unlisted (list_stale_, set by
  // after_drift).
  double skin_;  // m
  Eigen::Vector3i list_cells_;
  Eigen::Vector3d list_cell_size_;
  std::vector<std::int32_t> cell_head_, cell_next_;
  std::vector<std::int32_t> neighbour_, owner_;  // owner_[s]: the sphere i of slot s
  std::vector<std::uint32_t> neighbour_begin_;
  // The list transposed: the slots of neighbour_ that hold sphere j are
  // incoming_[incoming_begin_[j], incoming_begin_[j + 1]), by ascending owner.
  std::vector<std::uint32_t> incoming_, incoming_begin_;
  // pulled_[j]: a lower-index sphere touches j in this step (set by the force pass, cleared as
  // j's force is summed), so the spheres without such a contact skip their incoming slots.
  std::vector<std::uint8_t> pulled_;
  std::vector<Eigen::Vector3d> x_at_build_;
  bool list_stale_ = true;    // no list for the current positions (start, checkpoint, a sphere moved far)
  double drift_bound_ = 0.0;  // m: no sphere has moved farther since the build (after_drift)
  bool drifted_ = false;      // the next step's first half kick and drift are done (run)

  // The open contacts of sphere i are open_[open_begin_[i], open_begin_[i] + open_count_[i]); each
  // force pass writes the next step's into next_open_ and swaps the two (no allocation once their
  // capacity suffices). A block of spheres writes its contacts one after another from where the
  // earlier spheres' contacts could end at most (each has its listed partners and wall_slots_
  // walls), so the blocks write apart. slot_entry_[s] is the open contact of this step at slot s
  // of neighbour_, or -1.
  std::vector<OpenContact> open_, next_open_;
  std::vector<ContactLoad> load_;  // with several threads
  std::vector<std::uint32_t> open_begin_, open_count_, next_open_begin_, next_open_count_;
  std::vector<std::int32_t> slot_entry_;
  std::uint32_t wall_slots_;  // per sphere: 6 with walls, 0 in a periodic box
  std::vector<ContactRecord> finished_;

  // The passes over the spheres run on threads_ threads (OpenMP) in blocks of block_ spheres.
  int threads_ = 1;
  int block_ = 1;
  std::vector<Tally> tallies_;  // one per block

  // Body forces from [effects.*].
  double drag_linear_ = 0.0, drag_linear_spin_ = 0.0;        // N s/m, N m s
  double drag_quadratic_ = 0.0, drag_quadratic_spin_ = 0.0;  // N s^2/m^2, N m s^2
  double jitter_rms_ = 0.0, jitter_time_ = 0.0;              // m/s^2, s
  Eigen::Vector3d field_ = Eigen::Vector3d::Zero();          // current residual acceleration
  std::mt19937_64 rng_;

  // The integrals of a sensor's body-frame acceleration and spin over the steps since its last
  // sample, and their duration.
  struct SensorWindow {
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();      // m/s
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad
    double duration = 0.0;                                       // s
  };
  std::vector<SensorTrack> sensors_;
  std::vector<SensorWindow> sensor_window_;
  // Sensor k's sphere's orientation, body to lab frame: the sensors alone read an orientation.
  std::vector<Eigen::Quaterniond> sensor_orientation_;
  double sensor_period_ = 0.0, next_sensor_time_ = 0.0;
  Statistics stats_;
  std::vector<Eigen::Vector3d> sample_position_;
  // The watchdogs' state: times on the samples' clock (t = 0 at run.origin); the deepest overlap
  // allowed with each model of pair_ and wall_ (m); the finished contacts already looked at; the
  // residual field's work on the spheres (J), where a field acts.
  double origin_ = 0.0;
  std::vector<double> pair_overlap_limit_, wall_overlap_limit_;
  std::size_t finished_watched_ = 0;
  double field_work_ = 0.0;
  bool field_acts_ = false;
  EnergyWatch energy_watch_;
};

// A run continued from the checkpoint file `checkpoint` (run()'s CheckpointOptions::resume) of the
// realization whose seed is `seed`: the scenario check (require_same_scenario), the engine's state
// and, into `recorder`, the samples so far. Throws InputError for a checkpoint of another scenario
// or one that does not read.
Simulation resume(const Scenario& scenario, const std::string& checkpoint, std::uint64_t seed, Recorder& recorder);

Output run(const Scenario& scenario, std::uint64_t realization = 0, bool show_progress = false,
           const CheckpointOptions& checkpoint = {});

// Scenario keys the DEM does not use: the rigid-body tangential law (a soft contact's tangential
// restitution emerges from its spring), other models' tables, theory-only effect parameters.
std::vector<std::string> ignored_keys(const Scenario& scenario);

// Writes the DEM extras beside write_series(): contacts/{start_time,duration,first,second,max_overlap}
// and sensors/particle_<i>/{time,acceleration,angular_velocity}.
void write_extras(h5md::Writer& out, const Output& output);

}  // namespace roughgas::dem
