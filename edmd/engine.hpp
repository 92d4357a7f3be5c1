#pragma once
// Event-driven molecular dynamics of inelastic rough hard spheres in a walled or periodic box.
//
// Hot-path layout (after Smallenburg, Eur. Phys. J. E 45, 22 (2022)): particle data in
// contiguous cache-line records, positions advanced lazily (each record holds the position at
// its own time), one pending event per particle in a calendar queue, cell lists with cell
// crossings as events, and lazy invalidation: an event stores its partner's collision counter
// and is discarded on pop when the partner has collided since. The records are kept in the
// order of their cells along a Morton curve, renumbered at the start and every kSortEvents events
// per sphere, so that a sphere's neighbours lie near it in memory; every output, and every choice
// that decides a result's bits (which sphere of a pair comes first), goes by the scenario's
// particle numbers, so the renumbering changes no result.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/initial_state.hpp"
#include "core/checkpoint.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"
#include "core/collision_rules.hpp"
#include "core/drive.hpp"
#include "core/watchdog.hpp"
#include "edmd/calendar_queue.hpp"
#include "edmd/free_flight.hpp"

namespace roughgas {
class Progress;
namespace h5md {
class Writer;
}
}  // namespace roughgas

namespace roughgas::edmd {

struct Statistics {
  std::uint64_t events = 0;  // every popped event
  std::uint64_t pair_collisions = 0;
  std::uint64_t wall_collisions = 0;
  std::uint64_t cell_crossings = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t elastic_by_collapse_protection = 0;
  double drive_work = 0.0;  // J: done on the spheres by the driven walls ([drive])
  double dissipated = 0.0;  // J: kinetic energy lost in the collisions (a wall's in its own frame)
};

class Simulation {
 public:
  // Throws InputError if the initial spheres overlap or lie outside the box. `seed` drives the
  // container's jitter, where an effect makes one.
  Simulation(const Scenario& scenario, const ParticleState& initial, std::uint64_t seed = 0);

  // Processes every event up to end_time, recording the samples the recorder asks for on the
  // way (recorder may be null). Ends with all particles' clocks still lazy; time() = end_time.
  // Stops early, at the time of the last event processed, after max_events events; returns
  // whether end_time was reached.
  bool run(double end_time, Recorder* recorder = nullptr, Progress* progress = nullptr,
           std::uint64_t max_events = UINT64_MAX);

  // The exact engine state (records with their own clocks, counters, statistics) under
  // /checkpoint/edmd; restoring it and running on gives the same bits as never stopping.
  void write_checkpoint(h5md::Writer& out) const;
  static Simulation from_checkpoint(const Scenario& scenario, const std::string& file);

  // Multiplies every velocity and spin by `factor` at time() and predicts all events anew: a
  // velocity-rescaling thermostat for driven or benchmark runs.
  void scale_velocities(double factor);

  double time() const { return now_; }
  std::size_t size() const { return particles_.size(); }
  ParticleState state() const;          // positions at time()
  double translational_energy() const;  // J, whole system
  double rotational_energy() const;     // J, whole system
  // Smallest surface gap (distance - diameter) between neighbouring spheres, and between a
  // sphere and a wall, at time(); negative means overlap.
  double min_gap() const { return closest_gap().gap; }
  // The watchdogs at time() (core/watchdog.hpp), between slices of work: a non-finite record, an
  // overlap beyond 1e-9 of a diameter, an energy above the last check's plus the work done on the
  // gas since, a clock that stalls. Returns what was seen, or "".
  std::string watch();
  const Statistics& statistics() const { return stats_; }
  double collapse_time() const { return collapse_time_; }
  std::size_t bytes_per_particle() const;
  // Renumbers the records in the Morton order of their cells (ties by particle number), with
  // every per-record array, partner, cell list and the calendar's elements; the lists and the
  // calendar's bins keep their order, so a renumbering at any moment changes no result. run()
  // does it every kSortEvents events per sphere.
  void sort_records();

 private:
  static constexpr std::int32_t kCrossing = -7;  // partner codes -1..-6 are the six walls
  // A driven wall's search stopped short of a contact at the event's time: predicted anew there.
  static constexpr std::int32_t kRecheck = -8;

  // What a neighbour's scan reads, in one cache line: the flight, the next record of the cell's
  // list and the particle number that orders a pair.
  struct alignas(64) Particle {
    Eigen::Vector3d position;  // at time `time`
    double time;
    Eigen::Vector3d velocity;
    std::int32_t next;  // the next record in its cell's list, -1 at the end
    std::int32_t id;    // its particle number in the scenario
  };
  // The rest of a record, read for the sphere of an event rather than for its neighbours.
  struct Book {
    std::int32_t cell;
    std::int32_t prev;         // the record before it in its cell's list, -1 at the head
    std::uint32_t collisions;  // counter that invalidates events predicted with the old trajectory
  };
  struct Event {
    double time;
    std::int32_t partner;  // particle, -1 - w for wall w
    std::uint32_t partner_collisions;
  };
  struct Crossing {
    double time;
    std::int32_t axis_direction;  // 2 * axis + (direction > 0)
  };

  explicit Simulation(const Scenario& scenario,
                      std::uint64_t seed = 0);  // parameters only; the callers fill the records
  // Cell lists from the records' cells, then the calendar: with first predictions, or with the
  // pending event times of a checkpoint (whose events are already in candidate_/crossing_).
  void start(const std::vector<double>* pending_times = nullptr);
  void choose_cells();  // grid dimensions from the box and the particle count
  Eigen::Vector3i cell_coords(std::int32_t cell) const;
  std::int32_t cell_index(const Eigen::Vector3i& c) const { return (c[2] * cells_[1] + c[1]) * cells_[0] + c[0]; }
  void cell_insert(std::int32_t i, std::int32_t cell);
  void cell_remove(std::int32_t i);
  void renumber(const std::vector<std::int32_t>& order);  // record order[k] becomes record k

  // The pair's next collision; a search that is not closed form stops at `horizon`.
  double pair_time(const Particle& a, const Particle& b, const Eigen::Vector3d& image, double horizon) const;
  double flight_pair_time(const Particle& a, const Particle& b, const Eigen::Vector3d& image, double horizon) const;
  // Scans the cells at offsets lo..hi (per axis, relative to i's cell) for the earliest pair event.
  void scan_cells(std::int32_t i, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, Event& best) const;
  // The earliest wall event; a driven wall is searched up to `horizon` (the sphere's next cell
  // crossing), beyond which the event is a kRecheck.
  Event wall_event(const Particle& p, double horizon) const;
  struct WallSearch {
    double time;   // of the contact, or where the search stopped (inf: never)
    bool contact;  // false: no contact before `time`
  };
  double wall_position(int wall, double t) const;  // the wall's coordinate along its axis at t
  // When p reaches `wall` standing at its rest position + offset, from `from` on (inf: never).
  double standing_wall_time(const Particle& p, int wall, double offset, double from) const;
  Event driven_wall_event(const Particle& p, double horizon) const;
  WallSearch driven_wall_time(const Particle& p, int wall, double from, double until) const;
  WallSearch oscillating_wall_search(const Particle& p, int wall, double from, double until) const;
  double flight_acceleration_bound(const Particle& p) const;  // |x''| of p's free flight, m/s^2
  Crossing crossing_event(std::int32_t i) const;
  Event flight_wall_event(const Particle& p) const;  // the same two under the effects' free flight
  Crossing flight_crossing_event(std::int32_t i) const;
  void predict(std::int32_t i);
  void predict_after_crossing(std::int32_t i, int axis, int direction);
  void predict_after_field_step(std::int32_t i);
  void schedule(std::int32_t i);

  const ContactLaw& law_at(const ContactLaw& law, ContactLaw& scratch, double impact_speed, double delta_scale) const;
  // A sphere's kinetic energy m v^2/2 + I w^2/2, J.
  static double kinetic_energy(const BodyInertia& body, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
    return 0.5 * (body.mass * v.squaredNorm() + body.moment_of_inertia * w.squaredNorm());
  }
  void process_pair(std::int32_t i, std::int32_t j, Recorder* recorder);
  void process_wall(std::int32_t i, int wall, Recorder* recorder);
  void process_crossing(std::int32_t i);
  // The jitter's next piecewise-constant field: every record is brought to now and predicted anew.
  void step_field();
  // When the jitter's field next changes (inf without one): every prediction is made anew then,
  // so a wall or cell face beyond it needs no search.
  double next_field_step() const { return static_cast<double>(field_steps_ + 1) * field_step_; }
  Eigen::Vector3d jitter_sample(std::uint64_t step) const;  // N(0, 1) per axis, from (seed, step) alone
  void advance_particle(std::int32_t i);
  void sample(double t, Recorder& recorder);

  // The closest pair (partner j > i) or sphere and wall (partner -1 - w) at time().
  struct Gap {
    double gap;  // m, negative for an overlap
    std::int32_t i, partner;
  };
  Gap closest_gap() const;
  // The watchdogs' parts (watch), each "" or what it saw; start_watch sets what they compare with.
  void start_watch();
  void mark_clock();  // the stall watchdog's mark at now
  std::string non_finite() const;
  std::string overlap() const;
  std::string energy_growth();
  std::string stall();
  std::string resting() const;
  std::string over_budget() const;
  std::string most_colliding() const;
  double field_work() const;  // J: the field's work on the spheres since the start, up to time()

  ParticleSpec species_;  // the diameter every kind shares
  // Each sphere's kind (core/species.hpp), and each kind's body and law at the walls.
  std::vector<std::uint8_t> kind_;
  std::vector<BodyInertia> body_;
  std::vector<double> kind_mass_, kind_inertia_;  // kg, kg m^2
  std::vector<ContactLaw> wall_laws_;
  ContactLaw contact_;
  ContactLaw pair_scratch_, wall_scratch_;  // law_at's copies, written per viscoelastic collision
  // [effects.velocity_dependent_restitution]: e = eps(g_n) per collision (Schwager & Poeschel
  // 1998), with the dissipation time A and the kappa of each contact type; A = 0 when off.
  double pair_delta_scale_ = 0.0, wall_delta_scale_ = 0.0;  // viscoelastic A kappa^{2/5}; 0: constant e
  // The effects' EDMD faces: free flight under drag and the container's field, angular impulses
  // against rolling and twisting (with each contact type's E* for the Hertz overlap), and the
  // jitter, an Ornstein-Uhlenbeck field held constant over steps of field_step_.
  FreeFlight flight_;
  bool straight_ = true;  // no effect acts on the flight: straight lines, constant spins (the hot path)
  SpinResistance spin_resistance_;
  double pair_modulus_ = 0.0, wall_modulus_ = 0.0;
  double jitter_rms_ = 0.0, jitter_time_ = 0.0, field_step_ = FreeFlight::kInf;
  std::uint64_t seed_ = 0, field_steps_ = 0;
  // [drive]: each wall's motion along its normal (at rest where not driven).
  std::array<WallMotion, 6> wall_motion_{};
  bool driven_ = false;
  bool periodic_;
  Eigen::Vector3d box_;
  double diameter_, diameter2_;
  double collapse_time_;

  std::vector<Particle> particles_;
  std::vector<Eigen::Vector3d> angular_velocity_;
  std::vector<Event> candidate_;  // earliest pair or wall event found by the last scan
  std::vector<Crossing> crossing_;
  std::vector<double> last_collision_;  // for collapse protection
  std::vector<Book> book_;
  std::vector<std::int32_t> cell_head_;
  std::vector<std::int32_t> slot_;  // particle k is in record slot_[k]
  static constexpr std::uint64_t kSortEvents = 16;
  std::uint64_t next_sort_ = 0;  // the event count at which the records are sorted again
  Eigen::Vector3i cells_;
  Eigen::Vector3d cell_size_;
  CalendarQueue queue_;
  double now_ = 0.0;
  Statistics stats_;
  // The watchdogs' state: times are reported on the samples' clock (t = 0 at run.origin); the
  // field's work on the records up to their own times; the least advance of the clock per
  // kStallEvents events per sphere, and its last check: the time, the statistics and the
  // collision counters then (by particle number).
  double origin_ = 0.0;
  double field_work_ = 0.0;
  EnergyWatch energy_watch_;
  std::uint64_t event_budget_ = 0;  // edmd.max_events; 0: none
  double stall_time_ = 0.0, stall_mark_time_ = 0.0;
  Statistics stall_mark_;
  std::vector<std::uint32_t> stall_collisions_;
  // The first wall collision after which the field returns the sphere to the wall within a height
  // the positions do not resolve (resting); particle < 0: none.
  struct Rest {
    std::int32_t particle = -1;
    int wall = 0;
    double time = 0.0, speed = 0.0, field = 0.0;  // s, m/s, m/s^2 (the field's normal part)
  } rest_;
  // Sampling buffers, kept to avoid reallocating at every sample.
  std::vector<Eigen::Vector3d> sample_position_, sample_velocity_, sample_spin_;
};

// Scenario keys the hard-sphere engine does not use (soft-sphere sub-models, other models'
// tables, effects and effect parameters it has no face for), from the scenario schema.
std::vector<std::string> ignored_keys(const Scenario& scenario);

// A run continued from the checkpoint file `checkpoint` (run()'s CheckpointOptions::resume): the
// scenario check (require_same_scenario), the engine's state and, into `recorder`, the samples so
// far. Throws InputError for a checkpoint of another scenario or one that does not read.
Simulation resume(const Scenario& scenario, const std::string& checkpoint, Recorder& recorder);

// Checkpointing of a long run: every `interval` seconds of wall-clock the state and the
// samples so far are written (atomically) to `path`; `resume` names a checkpoint to start from.
// One realization of a scenario through EDMD: initial state from the realization's seed, the
// run to run.duration with the scenario's sample schedule.
Series run(const Scenario& scenario, std::uint64_t realization = 0, bool show_progress = false,
           Statistics* statistics = nullptr, const CheckpointOptions& checkpoint = {});

}  // namespace roughgas::edmd
