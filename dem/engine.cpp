#include "dem/engine.hpp"

#include <fmt/format.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <numeric>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "core/cell_grid.hpp"
#include "core/error.hpp"
#include "core/h5md.hpp"
#include "core/hertz.hpp"
#include "core/progress.hpp"
#include "core/schema.hpp"
#include "core/species.hpp"
#include "core/stop.hpp"
#include "core/viscoelastic.hpp"
#include "dem/jitter.hpp"

namespace roughgas::dem {

namespace {

// Shear modulus G = E/(2(1+nu)); Mindlin's effective 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2.
double effective_shear_modulus(const ContactLaw& a, const ContactLaw& b) {
  const double g1 = a.youngs_modulus / (2.0 * (1.0 + a.poisson_ratio));
  const double g2 = b.youngs_modulus / (2.0 * (1.0 + b.poisson_ratio));
  return 1.0 / ((2.0 - a.poisson_ratio) / g1 + (2.0 - b.poisson_ratio) / g2);
}

// The contact model of one contact type. `body` and `other` are the two materials; the
// restitution, friction and sub-models come from `law` (the [contact] or [wall] table, or an
// effect), with the sub-models and coefficients the effects' DEM faces set in their place.
ContactModel build_model(const DemSettings& dem, const ContactLaw& law, const ContactLaw& body, const ContactLaw& other,
                         double effective_mass, double effective_radius, double rotational_inertia,
                         double reference_speed) {
  const contact::Setup setup{
      effective_modulus(body.youngs_modulus, body.poisson_ratio, other.youngs_modulus, other.poisson_ratio),
      effective_shear_modulus(body, other),
      effective_mass,
      effective_radius,
      rotational_inertia,
      reference_speed,
      law.normal_restitution,
      &law.coefficients,
      &dem.contact_coefficients};
  for (const auto& [key, value] : dem.contact_coefficients)
    if (!law.coefficients.contains(key)) throw std::logic_error("an effect sets '" + key + "', no contact coefficient");
  std::map<std::string, std::string> submodels = law.submodels;
  for (const auto& [role, name] : dem.contact_submodels) submodels.at(role) = name;
  return {contact::compose(setup, submodels), law.friction_coefficient, effective_radius, effective_mass,
          rotational_inertia};
}

// x wrapped into the periodic box [0, box): x - box floor(x/box), computed only for a coordinate
// outside (inside, floor(x/box) = 0).
void wrap_into_box(Eigen::Vector3d& x, const Eigen::Vector3d& box) {
  for (int a = 0; a < 3; ++a)
    if (x[a] < 0.0 || x[a] >= box[a]) x[a] -= box[a] * std::floor(x[a] / box[a]);
}

// minimum_image (core/cell_grid.hpp) of the separation of two points wrapped into the box, whose
// components lie within (-box, box): dr/box rounds to +-1 exactly where |dr| >= box/2, so the
// result is the same bit for bit without the division and the rounding.
void minimum_image_of_wrapped(Eigen::Vector3d& dr, const Eigen::Vector3d& box) {
  for (int a = 0; a < 3; ++a) {
    if (dr[a] >= 0.5 * box[a])
      dr[a] -= box[a];
    else if (dr[a] <= -0.5 * box[a])
      dr[a] += box[a];
  }
}

// From this many spheres on they are sorted in memory (dem.sort_interval): below it the arrays of
// a step fit in a core's cache and a sort gains nothing.
constexpr std::size_t kSortedSpheres = 4096;

// The threads of a run of n spheres: one unless OMP_NUM_THREADS asks for more (threads that wait
// for each other in every step slow a run down on a machine whose cores are busy), and one below
// kParallelSpheres spheres, whose steps are too short to share.
constexpr std::size_t kParallelSpheres = 2048;
int thread_count(std::size_t n) {
#ifdef _OPENMP
  return n >= kParallelSpheres && std::getenv("OMP_NUM_THREADS") ? omp_get_max_threads() : 1;
#else
  (void)n;
  return 1;
#endif
}

// The number of cells of at least `reach` along each edge of the box.
Eigen::Vector3i cell_counts(const Eigen::Vector3d& box, double reach) {
  Eigen::Vector3i cells;
  for (int a = 0; a < 3; ++a) cells[a] = std::max(1, static_cast<int>(std::floor(box[a] / reach)));
  return cells;
}

// The watchdogs' limits (watch). The time step is designed for impacts up to the design speed
// (design_impact_speed), which overlap by up to its impact_overlap: kOverlapFactor times that is
// an impact 5.7 times faster (delta ~ v^{4/5} for Hertz) or a sphere pushed into another, beyond
// what the run was designed for.
constexpr double kOverlapFactor = 4.0;
// The kinetic energy may rise by the work done on the gas and by the energy its contacts held
// (core/watchdog.hpp); what is left is the integration's error in the work of the contacts and
// the driven walls: checked every 35 steps, up to 5e-5 of the energy at dem.time_step_safety =
// 0.02 and 1e-3 at 0.2 in drop57 (also elastic and at e = 0), driven57 and parabolic120. 1e-2 is
// far above that and far below the growth of an unstable integration, which multiplies it.
constexpr double kEnergyTolerance = 1e-2;
// The clock advances by dt a step: below 2^-40 of the run's end its rounding (2^-53 of that) is
// over 1e-4 of a step, and below 2^-53 it stops.
constexpr double kLeastStep = 0x1p-40;

}  // namespace

Simulation::Simulation(const Scenario& s, const ParticleState& init, std::uint64_t seed)
    : sort_interval_(s.dem.sort_interval),
      species_(s.particles),
      periodic_(s.box.boundary == Boundary::periodic),
      box_(s.box.size),
      skin_(s.dem.neighbour_skin * s.particles.diameter),
      rng_(jitter_generator(seed)),
      origin_(time_origin(s)),
      energy_watch_(kEnergyTolerance) {
  const std::size_t n = init.position.size();
  if (n == 0 || init.velocity.size() != n || init.angular_velocity.size() != n)
    throw InputError("dem: the initial state must hold positions, velocities and spins for every particle");
  x_ = init.position;
  v_ = init.velocity;
  w_ = init.angular_velocity;
  force_.assign(n, Eigen::Vector3d::Zero());
  torque_.assign(n, Eigen::Vector3d::Zero());
  sum_force_.assign(n, Eigen::Vector3d::Zero());
  sum_torque_.assign(n, Eigen::Vector3d::Zero());
  particle_.resize(n);
  std::iota(particle_.begin(), particle_.end(), 0);
  slot_ = particle_;

  const std::vector<ParticleKind> kinds = particle_kinds(s);
  kind_ = kind_of_particles(s);
  const double r = species_.radius();
  wall_motion_ = wall_motions(s);
  stats_.design_impact_speed = design_impact_speed(s, init);
  // rms relative speed of [particles]' spheres
  const double reference = std::sqrt(4.0 * s.initial.translational_energy / kinds.front().body.mass);

  DemSettings dem;
  for (const auto& e : s.effects)
    if (const auto setup = find_effect(e.name)->dem_setup) setup(e, s, dem);
  stats_.contact_time = std::numeric_limits<double>::infinity();
  auto add = [&](std::vector<ContactModel>& models, ContactModel model) {
    stats_.contact_time = std::min(stats_.contact_time, model.duration(stats_.design_impact_speed));
    models.push_back(std::move(model));
  };
  for (const ParticleKind& a : kinds) {
    kind_mass_.push_back(a.body.mass);
    kind_inertia_.push_back(a.body.moment_of_inertia);
    add(wall_, build_model(dem, a.wall, s.contact, s.wall, a.body.mass, r, a.body.moment_of_inertia, reference));
    for (const ParticleKind& b : kinds)
      add(pair_, build_model(dem, s.contact, s.contact, s.contact, reduced(a.body.mass, b.body.mass), 0.5 * r,
                             reduced(a.body.moment_of_inertia, b.body.moment_of_inertia), reference));
  }
  dt_ = s.dem.time_step_safety * stats_.contact_time;
  stats_.time_step = dt_;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    kind_half_kick_.push_back(0.5 * dt_ / kind_mass_[k]);
    kind_half_spin_kick_.push_back(0.5 * dt_ / kind_inertia_[k]);
  }
  if (!(dt_ >= kLeastStep * run_end_time(s)))
    throw InputError(fmt::format(
        "dem: the time step, dem.time_step_safety = {} times the contact time {:.3g} s at the design speed {:.3g} m/s, "
        "is {:.3g} s: below 2^-40 of the run's end at {} s the clock cannot resolve it; allowed a softer [contact] or "
        "[wall], a lower dem.max_impact_speed or a shorter run.duration that need at most 2^40 steps",
        s.dem.time_step_safety, stats_.contact_time, stats_.design_impact_speed, dt_, run_end_time(s)));
  for (const ContactModel& m : pair_)
    pair_overlap_limit_.push_back(kOverlapFactor * m.impact_overlap(stats_.design_impact_speed));
  for (const ContactModel& m : wall_)
    wall_overlap_limit_.push_back(kOverlapFactor * m.impact_overlap(stats_.design_impact_speed));

  drag_linear_ = dem.linear_drag;
  drag_linear_spin_ = dem.linear_spin_drag;
  drag_quadratic_ = dem.quadratic_drag;
  drag_quadratic_spin_ = dem.quadratic_spin_drag;
  if (dem.container_jitter) {
    jitter_rms_ = dem.jitter_rms;
    jitter_time_ = dem.jitter_time;
    if (std::isinf(jitter_time_)) {
      field_ = Eigen::Vector3d(0.0, 0.0, -jitter_rms_);  // a steady residual field along -z (the drop axis)
    } else {
      field_ = jitter_start(jitter_rms_, rng_);
    }
  }
  body_forces_ =
      jitter_rms_ > 0.0 || drag_linear_ > 0 || drag_quadratic_ > 0 || drag_linear_spin_ > 0 || drag_quadratic_spin_ > 0;
  if (body_forces_) contact_force_.assign(n, Eigen::Vector3d::Zero());
  field_acts_ = jitter_rms_ > 0.0;

  for (int p : sensor_particles(s)) sensors_.push_back({p, {}, {}, {}});
  sensor_window_.assign(sensors_.size(), SensorWindow{});
  sensor_orientation_.assign(sensors_.size(), Eigen::Quaterniond::Identity());
  sensor_period_ = 1.0 / s.dem.sensor_rate;
  next_sensor_time_ = sensor_period_;  // the first sample closes the first full period

  cells_ = cell_counts(box_, species_.diameter);
  cell_size_ = box_.cwiseQuotient(cells_.cast<double>());
  list_cells_ = cell_counts(box_, species_.diameter + skin_);
  list_cell_size_ = box_.cwiseQuotient(list_cells_.cast<double>());
  cell_head_.assign(static_cast<std::size_t>(list_cells_.prod()), -1);
  cell_next_.assign(n, -1);
  neighbour_begin_.assign(n + 1, 0);
  incoming_begin_.assign(n + 1, 0);
  pulled_.assign(n, 0);
  for (auto* v : {&open_begin_, &open_count_, &next_open_begin_, &next_open_count_}) v->assign(n, 0);
  wall_slots_ = periodic_ ? 0 : 6;
  threads_ = thread_count(n);
  // One block per thread, the same one in every pass (for_each_block_in_order): its spheres stay in
  // its core's cache from one pass to the next.
  block_ = static_cast<int>((n + static_cast<std::size_t>(threads_) - 1) / static_cast<std::size_t>(threads_));
  tallies_.resize(static_cast<std::size_t>((static_cast<int>(n) + block_ - 1) / block_));
  if (periodic_)
    for (Eigen::Vector3d& x : x_) wrap_into_box(x, box_);
  compute_forces();
  gather_forces(Pass::forces);
  start_watch();
}

inline double Simulation::Drift::operator()(int i, const Eigen::Vector3d& f, const Eigen::Vector3d& m) const {
  kick(i, f, m);
  return drift(i);
}

inline double Simulation::Drift::drift(int i) const {
  x[i] += dt * v[i];
  if (periodic) wrap_into_box(x[i], box);
  return v[i].squaredNorm();
}

// Runs body(begin, end, tally) for the blocks [begin, end) of block_ spheres, block b on thread b
// in every pass (a block handed to the other core from one pass to the next would bring all its
// spheres' lines across: on this project's two cores that made two threads no faster than one),
// each block with its own tally, then merge(tally) for the blocks in order: what they add to the
// totals is added as by one pass over the spheres in order, whatever the number of threads.
template <class Body, class Merge>
void Simulation::for_each_block_in_order(Body&& body, Merge&& merge) {
  const int n = static_cast<int>(x_.size());
  const int blocks = static_cast<int>(tallies_.size());
  auto run_block = [&](int b) {
    body(b * block_, std::min(n, (b + 1) * block_), tallies_[static_cast<std::size_t>(b)]);
  };
  if (threads_ == 1) {  // without OpenMP's set-up, which would outlast a step of a few spheres
    for (int b = 0; b < blocks; ++b) run_block(b);
  } else {
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int b = 0; b < blocks; ++b) run_block(b);
  }
  for (Tally& tally : tallies_) merge(tally);
}

// The step's contact of i with `partner` in next_open_ (its index there): a first touch opens
// the contact and counts the collision, a continued one carries over from i's open contacts of
// the last step.
std::uint32_t Simulation::touch(int i, std::int32_t partner, double overlap, std::uint64_t& counter) {
  const auto first = open_.begin() + open_begin_[i];
  const auto last = first + open_count_[i];
  const auto found = std::find_if(first, last, [&](const OpenContact& o) { return o.partner == partner; });
  const std::uint32_t k = next_open_begin_[i] + next_open_count_[i]++;
  OpenContact& a = next_open_[k];
  if (found != last) {
    a = *found;
    found->touched = true;
  } else {
    a = OpenContact{};
    a.start_time = time_;
    a.partner = partner;
    ++counter;
  }
  a.max_overlap = std::max(a.max_overlap, overlap);
  a.overlap = overlap;
  return k;
}

// The listed pairs of slots [first, last) that touch, by ascending slot (so by owner), in one
// loop over the slots rather than one per owner. Each slot's candidate is written, and counted
// only if it touches: a branch on the separation, taken at random in a dense gas, costs more
// than the write.
void Simulation::find_touching(std::uint32_t first, std::uint32_t last, std::vector<Touching>& touching) {
  const double d2 = species_.diameter * species_.diameter;
  const Eigen::Vector3d* x = x_.data();
  const std::int32_t *owner = owner_.data(), *partner = neighbour_.data();
  std::int32_t* entry = slot_entry_.data();
  const bool periodic = periodic_, gathered = threads_ > 1;
  const Eigen::Vector3d box = box_;
  touching.resize(last - first + 1);
  Touching* out = touching.data();
  std::size_t count = 0;
  for (std::uint32_t s = first; s < last; ++s) {
    if (gathered) entry[s] = -1;
    Eigen::Vector3d dr = x[owner[s]] - x[partner[s]];
    if (periodic) minimum_image_of_wrapped(dr, box);
    out[count] = {0, s, dr};
    count += dr.squaredNorm() < d2 ? 1 : 0;
  }
  touching.resize(count);
}

// The contacts of i with its touching listed partners, in the order in which a scan of the cell
// grid meets them, so that each sphere's force sums its contributions in one fixed order.
void Simulation::pair_contacts(int i, Touching* first, Touching* last, Tally& tally) {
  if (last - first > 1) {
    for (Touching* t = first; t != last; ++t) t->order = scan_order(i, neighbour_[t->slot]);
    std::sort(first, last, [](const Touching& a, const Touching& b) { return a.order < b.order; });
  }
  for (Touching* t = first; t != last; ++t) pair_contact(i, t->slot, t->dr, tally);
}

// Where the scan of i's block of cells (for_each_neighbour_cell over the grid of cells_, then
// each cell's spheres from the highest index down) meets its touching partner j: the rank of j's
// cell in the block, then the reversed index.
std::uint64_t Simulation::scan_order(int i, int j) const {
  const Eigen::Vector3i ci = cell_of(x_[i], cells_, cell_size_);
  const Eigen::Vector3i cj = cell_of(x_[j], cells_, cell_size_);
  std::uint64_t rank = 0;
  for (int a = 2; a >= 0; --a) {
    int d = cj[a] - ci[a];
    if (periodic_ && cells_[a] >= 3) {
      if (d > 1) d -= cells_[a];
      if (d < -1) d += cells_[a];
    }
    rank = 3 * rank + static_cast<std::uint64_t>(d + 1);
  }
  const std::uint64_t n = x_.size();
  return rank * n + (n - 1 - static_cast<std::uint64_t>(j));
}

bool Simulation::sort_due() const {
  return sort_interval_ > 0 && x_.size() >= kSortedSpheres && step_ % static_cast<std::uint64_t>(sort_interval_) == 0;
}

// The spheres reordered by their cell of the list's grid (cells of a diameter and the skin, in
// linear order, x fastest), each cell's keeping their order: a sphere's listed partners then lie
// within a plane of cells of it in memory, not anywhere, as LAMMPS sorts its atoms (atom_modify
// sort). At step 0 and every dem.sort_interval steps: a function of the step and the state, so
// a run on any number of threads, and one resumed from a checkpoint, reorders where the others do.
void Simulation::sort_spheres() {
  const std::size_t n = x_.size();
  std::vector<std::uint32_t> cell(n), first(static_cast<std::size_t>(list_cells_.prod()) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell[i] = static_cast<std::uint32_t>(cell_linear_index(cell_of(x_[i], list_cells_, list_cell_size_), list_cells_));
    ++first[cell[i] + 1];
  }
  for (std::size_t c = 1; c < first.size(); ++c) first[c] += first[c - 1];
  std::vector<std::int32_t> from(n);
  for (std::size_t i = 0; i < n; ++i) from[first[cell[i]]++] = static_cast<std::int32_t>(i);
  reorder(from);
}

// Slot s takes the sphere now in slot from[s], with every array by slot and the open contacts. A
// contact stays with the pair's sphere that now comes first; where that is its partner, the pair's
// relative motion changes sign, and with it the spring (the displacement of the contact point of
// the keeper relative to the other's).
void Simulation::reorder(const std::vector<std::int32_t>& from) {
  const std::size_t n = x_.size();
  std::vector<std::int32_t> to(n);
  for (std::size_t s = 0; s < n; ++s) to[static_cast<std::size_t>(from[s])] = static_cast<std::int32_t>(s);
  auto permute = [&](auto& a) {
    const auto old = a;
    for (std::size_t s = 0; s < n; ++s) a[s] = old[static_cast<std::size_t>(from[s])];
  };
  for (auto* a : {&x_, &v_, &w_, &force_, &torque_}) permute(*a);
  if (body_forces_) permute(contact_force_);
  permute(kind_);
  permute(particle_);
  for (std::size_t s = 0; s < n; ++s) slot_[static_cast<std::size_t>(particle_[s])] = static_cast<std::int32_t>(s);
  reordered_ = false;
  for (std::size_t s = 0; s < n && !reordered_; ++s) reordered_ = particle_[s] != static_cast<std::int32_t>(s);

  std::vector<std::pair<std::uint64_t, OpenContact>> kept;  // with their new keeper
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = static_cast<std::size_t>(from[s]);
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i] + open_count_[i]; ++k) {
      OpenContact a = open_[k];
      std::int32_t keeper = static_cast<std::int32_t>(s);
      if (a.partner >= 0) {
        a.partner = to[static_cast<std::size_t>(a.partner)];
        if (a.partner < keeper) {
          std::swap(a.partner, keeper);
          a.spring = -a.spring;
        }
      }
      kept.push_back({static_cast<std::uint64_t>(keeper), a});
    }
  }
  set_open_contacts(std::move(kept));
  list_stale_ = true;
}

std::vector<Eigen::Vector3d> Simulation::by_particle(const std::vector<Eigen::Vector3d>& a) const {
  if (!reordered_) return a;
  std::vector<Eigen::Vector3d> out(a.size());
  for (std::size_t s = 0; s < a.size(); ++s) out[static_cast<std::size_t>(particle_[s])] = a[s];
  return out;
}

void Simulation::build_neighbour_list() {
  const int n = static_cast<int>(x_.size());
  std::fill(cell_head_.begin(), cell_head_.end(), -1);
  for (int i = 0; i < n; ++i) {
    const int k = cell_linear_index(cell_of(x_[i], list_cells_, list_cell_size_), list_cells_);
    cell_next_[i] = cell_head_[k];
    cell_head_[k] = i;
  }
  const double reach = species_.diameter + skin_;
  neighbour_.clear();
  owner_.clear();
  for (int i = 0; i < n; ++i) {
    neighbour_begin_[i] = static_cast<std::uint32_t>(neighbour_.size());
    for_each_neighbour_cell(cell_of(x_[i], list_cells_, list_cell_size_), list_cells_, periodic_, [&](int cell) {
      for (int j = cell_head_[cell]; j >= 0; j = cell_next_[j]) {
        if (j <= i) continue;
        Eigen::Vector3d dr = x_[i] - x_[j];
        if (periodic_) minimum_image_of_wrapped(dr, box_);
        if (dr.squaredNorm() >= reach * reach) continue;
        neighbour_.push_back(j);
        owner_.push_back(i);
      }
    });
  }
  neighbour_begin_[n] = static_cast<std::uint32_t>(neighbour_.size());
  // The transpose by a counting sort, the slots taken from the last: incoming_begin_[j] counts
  // down from the end of j's range to its beginning, each range filled by ascending owner.
  std::fill(incoming_begin_.begin(), incoming_begin_.end(), 0);
  for (std::int32_t j : neighbour_) ++incoming_begin_[static_cast<std::size_t>(j)];
  for (int j = 1; j <= n; ++j) incoming_begin_[j] += incoming_begin_[j - 1];
  incoming_.resize(neighbour_.size());
  for (std::size_t s = neighbour_.size(); s-- > 0;)
    incoming_[--incoming_begin_[static_cast<std::size_t>(neighbour_[s])]] = static_cast<std::uint32_t>(s);
  slot_entry_.resize(neighbour_.size());
  x_at_build_ = x_;
  drift_bound_ = 0.0;
  list_stale_ = false;
}

// Contact k's force and torques (of sphere i with `partner`, or a wall where partner < 0): on one
// thread added into its spheres at once (contact_sums), on several kept for the gather pass.
inline void Simulation::add_load(std::uint32_t k, int i, int partner, const ContactLoad& load) {
  if (threads_ > 1) {
    load_[k] = load;
    return;
  }
  sum_force_[i] += load.force;
  sum_torque_[i] += load.torque;
  if (partner < 0) return;
  sum_force_[partner] -= load.force;
  sum_torque_[partner] += load.partner_torque;
}

// A touching pair's partner lies anywhere within a plane of cells of its sphere in memory: its
// velocity, spin and force sums are requested a few contacts ahead of their use, so that their
// misses overlap with the contacts before.
inline void Simulation::prefetch_partner(std::uint32_t slot) const {
  const std::size_t j = static_cast<std::size_t>(neighbour_[slot]);
  __builtin_prefetch(&v_[j]);
  __builtin_prefetch(&w_[j]);
  __builtin_prefetch(&sum_force_[j], 1);
  __builtin_prefetch(&sum_torque_[j], 1);
}

void Simulation::pair_contact(int i, std::uint32_t slot, const Eigen::Vector3d& dr, Tally& tally) {
  const int j = neighbour_[slot];
  const double dist = dr.norm();
  const double r = species_.radius();
  ContactGeometry c;
  c.overlap = species_.diameter - dist;
  c.normal = dr * (1.0 / dist);  // one division, not three
  c.relative_velocity = v_[i] - v_[j] - (r * (w_[i] + w_[j])).cross(c.normal);
  c.relative_spin = w_[i] - w_[j];
  const std::uint32_t k = touch(i, j, c.overlap, tally.pair_contacts);
  if (threads_ > 1) slot_entry_[slot] = static_cast<std::int32_t>(k);
  std::atomic_ref<std::uint8_t>(pulled_[static_cast<std::size_t>(j)]).store(1, std::memory_order_relaxed);
  OpenContact& a = next_open_[k];
  const ContactForce f = contact_force(pair_[kind_[i] * kind_mass_.size() + kind_[j]], c, a.spring, dt_);
  // The tangential force acts at the contact point, -R n from i and +R n from j: both spins turn
  // the same way (as in core/collision_rules.hpp).
  const Eigen::Vector3d lever = -r * c.normal.cross(f.force);
  add_load(k, i, j, {f.force, lever + f.torque, lever - f.torque});
}

// A driven wall stands at its displacement u(t) and moves at u'(t) along its axis (place_walls):
// the contact sees the sphere's velocity relative to it, and the wall does the work F.u' dt.
void Simulation::wall_contacts(int i, Tally& tally) {
  const double r = species_.radius();
  for (int wall = 0; wall < 6; ++wall) {
    const int axis = wall / 2;
    const bool high = wall % 2 == 1;
    const double position = wall_position_[static_cast<std::size_t>(wall)];
    const double gap = high ? position - x_[i][axis] : x_[i][axis] - position;
    if (gap >= r) continue;
    ContactGeometry c;
    c.overlap = r - gap;
    c.normal = Eigen::Vector3d::Zero();
    c.normal[axis] = high ? -1.0 : 1.0;  // from the wall into the box
    Eigen::Vector3d wall_velocity = Eigen::Vector3d::Zero();
    wall_velocity[axis] = wall_velocity_[static_cast<std::size_t>(wall)];
    c.relative_velocity = v_[i] - wall_velocity - r * w_[i].cross(c.normal);
    c.relative_spin = w_[i];
    const std::uint32_t k = touch(i, -1 - wall, c.overlap, tally.wall_contacts);
    const ContactForce f = contact_force(wall_[kind_[i]], c, next_open_[k].spring, dt_);
    if (wall_velocity[axis] != 0.0) tally.wall_work.push_back(f.force.dot(wall_velocity) * dt_);
    add_load(k, i, -1, {f.force, -r * c.normal.cross(f.force) + f.torque, Eigen::Vector3d::Zero()});
  }
}

// The residual field of [effects.residual_acceleration] at the step's end.
void Simulation::update_field() {
  if (jitter_rms_ > 0.0 && std::isfinite(jitter_time_))
    field_ = jitter_step(field_, jitter_rms_, jitter_time_, dt_, rng_);
}

void Simulation::place_walls() {
  for (std::size_t w = 0; w < 6; ++w) {
    const WallMotion& m = wall_motion_[w];
    wall_position_[w] = wall_coordinate(box_, static_cast<int>(w), m, time_);
    wall_velocity_[w] = m.moves() ? m.velocity(time_) : 0.0;
  }
}

void Simulation::compute_forces() {
  place_walls();
  if (sort_due()) sort_spheres();
  if (list_stale_) build_neighbour_list();
  const std::size_t capacity = neighbour_.size() + std::size_t{wall_slots_} * x_.size();
  if (next_open_.size() < capacity) next_open_.resize(capacity);
  if (threads_ > 1 && load_.size() < capacity) load_.resize(capacity);
  for_each_block_in_order(
      [&](int begin, int end, Tally& tally) {
        find_touching(neighbour_begin_[begin], neighbour_begin_[end], tally.touching);
        Touching* t = tally.touching.data();
        Touching* const touching_end = t + tally.touching.size();
        // The block's contacts one after another from where the earlier blocks' could end at most.
        std::uint32_t next = neighbour_begin_[begin] + wall_slots_ * static_cast<std::uint32_t>(begin);
        Touching* ahead = t;  // the first touching pair whose partner's state is not yet requested
        for (int i = begin; i < end; ++i) {
          next_open_begin_[i] = next;
          next_open_count_[i] = 0;
          Touching* own_end = t;
          while (own_end != touching_end && own_end->slot < neighbour_begin_[i + 1]) ++own_end;
          for (; ahead < touching_end && ahead < own_end + kPrefetchedContacts; ++ahead) prefetch_partner(ahead->slot);
          if (own_end != t) pair_contacts(i, t, own_end, tally);
          t = own_end;
          if (!periodic_) wall_contacts(i, tally);
          if (open_count_[i] > 0) end_untouched_contacts(i, tally);
          next += next_open_count_[i];
        }
      },
      [&](Tally& tally) { merge(tally); });
  open_.swap(next_open_);
  open_begin_.swap(next_open_begin_);
  open_count_.swap(next_open_count_);
  update_field();
}

// Sphere k's contact force and torque summed as one pass over the pairs (i, j > i) in order
// would add them: the contacts with lower-index partners by ascending partner, then its own in
// the order of its open contacts (pairs in scan order, then walls). On one thread the force pass
// is that pass and has added them into sum_force_ and sum_torque_ as it went: the same sums in
// the same order, so the same bits, without storing each contact's force.
inline void Simulation::contact_sums(int k, Eigen::Vector3d& f, Eigen::Vector3d& m) {
  if (threads_ == 1) {
    f = sum_force_[k];
    m = sum_torque_[k];
    sum_force_[k].setZero();
    sum_torque_[k].setZero();
    pulled_[static_cast<std::size_t>(k)] = 0;
    return;
  }
  const ContactLoad* load = load_.data();
  const std::int32_t* entry = slot_entry_.data();
  f.setZero();
  m.setZero();
  if (pulled_[static_cast<std::size_t>(k)])
    for (std::uint32_t s = incoming_begin_[k]; s < incoming_begin_[k + 1]; ++s) {
      const std::int32_t e = entry[incoming_[s]];
      if (e < 0) continue;
      f -= load[e].force;
      m += load[e].partner_torque;
    }
  for (std::uint32_t e = open_begin_[k]; e < open_begin_[k] + open_count_[k]; ++e) {
    f += load[e].force;
    m += load[e].torque;
  }
  pulled_[static_cast<std::size_t>(k)] = 0;
}

// The field's force and the drag at the half-step velocity added to sphere k's contact force f
// and torque m; contact_force_[k] is what an accelerometer feels.
void Simulation::add_body_forces(int k, Eigen::Vector3d& f, Eigen::Vector3d& m) {
  Eigen::Vector3d felt = f;
  f += mass(k) * field_;
  if (drag_linear_ > 0 || drag_quadratic_ > 0 || drag_linear_spin_ > 0 || drag_quadratic_spin_ > 0) {
    const Eigen::Vector3d d = -(drag_linear_ + drag_quadratic_ * v_[k].norm()) * v_[k];
    f += d;
    felt += d;  // the drag, not the field
    m -= (drag_linear_spin_ + drag_quadratic_spin_ * w_[k].norm()) * w_[k];
  }
  contact_force_[k] = felt;
}

// The spheres [begin, end) of gather_forces: their contact powers in order into `power` (a
// sphere without contacts or body forces has none), and the largest squared speed of their
// drift (Pass::kick_and_drift).
template <Simulation::Pass pass>
double Simulation::gather_block(int begin, int end, std::vector<double>& power) {
  const Drift d = drift_rule();
  Eigen::Vector3d *force = force_.data(), *torque = torque_.data();
  const bool serial = threads_ == 1;
  double speed2 = 0.0, serial_power = 0.0;
  for (int k = begin; k < end; ++k) {
    // A sphere free of contacts and body forces drifts alone: its force and torque are +0, so
    // its kicks leave the velocities as they are and its power is 0.
    if constexpr (pass == Pass::kick_and_drift)
      if (!body_forces_ && open_count_[k] == 0 && !pulled_[static_cast<std::size_t>(k)]) {
        speed2 = std::max(speed2, d.drift(k));
        continue;
      }
    Eigen::Vector3d f, m;
    contact_sums(k, f, m);
    const Eigen::Vector3d contact_f = f, contact_m = m;
    if (body_forces_) add_body_forces(k, f, m);
    if constexpr (pass != Pass::kick_and_drift) {
      force[k] = f;
      torque[k] = m;
    }
    if constexpr (pass == Pass::forces) continue;
    d.kick(k, f, m);
    // One thread sums the powers as it goes, as the merge of the blocks' would (gather_forces).
    const double p = contact_f.dot(d.v[k]) + contact_m.dot(d.w[k]);
    if (serial)
      serial_power += p;
    else
      power.push_back(p);
    if constexpr (pass == Pass::kick_and_drift) speed2 = std::max(speed2, d(k, f, m));
  }
  if (serial) power.push_back(serial_power);
  return speed2;
}

// Each sphere's force and torque (contact_sums, add_body_forces), the second half kick unless
// pass is Pass::forces, and with Pass::kick_and_drift the next step's first half kick and drift
// after it (drift), the forces then not kept. Returns the contacts' power at the full step's
// velocities, sum_i (F_i.v_i + M_i.w_i) over their forces and torques in order (the terms of
// the spheres without force, +0, left out: they would not change the sum).
double Simulation::gather_forces(Pass pass) {
  double power = 0.0, speed2 = 0.0;
  for_each_block_in_order(
      [&](int begin, int end, Tally& tally) {
        std::vector<double>& p = tally.power;
        p.clear();
        tally.speed2 = pass == Pass::forces ? gather_block<Pass::forces>(begin, end, p)
                       : pass == Pass::kick ? gather_block<Pass::kick>(begin, end, p)
                                            : gather_block<Pass::kick_and_drift>(begin, end, p);
      },
      [&](Tally& tally) {
        if (pass != Pass::forces)
          for (double p : tally.power) power += p;
        speed2 = std::max(speed2, tally.speed2);
      });
  if (pass == Pass::kick_and_drift) after_drift(speed2);
  return power;
}

// The block's counts, ended contacts and driven walls' work, in order.
void Simulation::merge(Tally& tally) {
  stats_.pair_contacts += tally.pair_contacts;
  stats_.wall_contacts += tally.wall_contacts;
  tally.pair_contacts = tally.wall_contacts = 0;
  finished_.insert(finished_.end(), tally.ended.begin(), tally.ended.end());
  tally.ended.clear();
  for (double w : tally.wall_work) stats_.drive_work += w;
  tally.wall_work.clear();
}

void Simulation::close_contacts() {
  for (std::size_t i = 0; i < x_.size(); ++i)
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i] + open_count_[i]; ++k)
      end_contact(static_cast<int>(i), open_[k], finished_);
  std::fill(open_count_.begin(), open_count_.end(), 0);
}

void Simulation::end_untouched_contacts(int i, Tally& tally) {
  for (std::uint32_t k = open_begin_[i]; k < open_begin_[i] + open_count_[i]; ++k)
    if (!open_[k].touched) end_contact(i, open_[k], tally.ended);
}

// The record by particle number, the lower one first.
void Simulation::end_contact(int i, const OpenContact& a, std::vector<ContactRecord>& ended) const {
  std::int32_t first = particle_[static_cast<std::size_t>(i)], second = a.partner;
  if (second >= 0) {
    second = particle_[static_cast<std::size_t>(second)];
    if (second < first) std::swap(first, second);
  }
  ended.push_back({a.start_time, time_ - a.start_time, first, second, a.max_overlap});
}

// A sample is the mean over its window, (1/T) sum of x dt over the steps since the last one (a
// boxcar of the period T); a second sample due in the same step has an empty window and reads
// the instantaneous value.
void Simulation::record_sensors() {
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const int p = slot_[static_cast<std::size_t>(sensors_[k].particle)];
    const Eigen::Quaterniond to_body = sensor_orientation_[k].conjugate();
    SensorWindow& w = sensor_window_[k];
    w.acceleration += to_body * (felt_force()[p] / mass(p)) * dt_;
    w.angular_velocity += to_body * w_[p] * dt_;
    w.duration += dt_;
  }
  while (!sensors_.empty() && time_ + 0.5 * dt_ >= next_sensor_time_) {
    for (std::size_t k = 0; k < sensors_.size(); ++k) {
      SensorTrack& s = sensors_[k];
      SensorWindow& w = sensor_window_[k];
      const Eigen::Quaterniond to_body = sensor_orientation_[k].conjugate();
      s.time.push_back(next_sensor_time_);
      const int p = slot_[static_cast<std::size_t>(s.particle)];
      s.acceleration.push_back(w.duration > 0.0 ? Eigen::Vector3d(w.acceleration / w.duration)
                                                : Eigen::Vector3d(to_body * (felt_force()[p] / mass(p))));
      s.angular_velocity.push_back(w.duration > 0.0 ? Eigen::Vector3d(w.angular_velocity / w.duration)
                                                    : Eigen::Vector3d(to_body * w_[p]));
      w = SensorWindow{};
    }
    next_sensor_time_ += sensor_period_;
  }
}

bool Simulation::sample_due(const Recorder& recorder) const {
  return !recorder.done() && time_ + 0.5 * dt_ >= recorder.next_time();
}

void Simulation::sample(Recorder& recorder) {
  const std::size_t n = x_.size();
  while (sample_due(recorder)) {
    sample_position_.clear();
    if (recorder.wants_positions()) sample_position_ = by_particle(x_);
    recorder.record(static_cast<std::int64_t>(step_), sample_position_, by_particle(v_), by_particle(w_),
                    2.0 * static_cast<double>(stats_.pair_contacts) / n, static_cast<double>(stats_.wall_contacts) / n,
                    {stats_.drive_work / n, -(stats_.contact_work + elastic_energy()) / n});
  }
}

void Simulation::run(double end_time, Recorder* recorder, Progress* progress) {
  const std::size_t n = x_.size();
  if (recorder) sample(*recorder);
  while (time_ + 0.5 * dt_ < end_time) {
    // Velocity Verlet (Swope et al., J. Chem. Phys. 76, 637 (1982)) for translation and
    // rotation; forces evaluated with the half-step velocities, as usual in DEM. The first half
    // kick and the drift come in the pass of the last step's second half kick when nothing reads
    // the full step's state between them (drifted_).
    if (!drifted_) drift();
    turn_sensors();
    time_ += dt_;
    ++step_;
    const double drive_work = stats_.drive_work;
    compute_forces();
    // The full step's state is read by the samples, the sensors and the field's work, and after
    // the last step.
    drifted_ = time_ + 0.5 * dt_ < end_time && sensors_.empty() && !field_acts_ && !(recorder && sample_due(*recorder));
    // The two half kicks of the step's forces F change the kinetic energy by exactly F.v dt at
    // the full step's velocity v (m/2 (v+^2 - v-^2) = m (v+ + v-)/2 . (v+ - v-)): the contacts'
    // work is their power times dt, less the driven walls' part F.u dt.
    const double power = gather_forces(drifted_ ? Pass::kick_and_drift : Pass::kick);
    stats_.contact_work += power * dt_ - (stats_.drive_work - drive_work);
    ++stats_.steps;
    if (recorder) sample(*recorder);
    record_sensors();
    if (progress) progress->update(time_, static_cast<double>(stats_.steps * n));
    if (field_acts_) add_field_work();
  }
}

// The first half kick and the drift of the forces force_ and torques torque_.
void Simulation::drift() {
  const int n = static_cast<int>(x_.size());
  const Drift d = drift_rule();
  const Eigen::Vector3d *f = force_.data(), *m = torque_.data();
  double speed2 = 0.0;
  if (threads_ == 1) {
    for (int i = 0; i < n; ++i) speed2 = std::max(speed2, d(i, f[i], m[i]));
  } else {
#pragma omp parallel for num_threads(threads_) schedule(static) reduction(max : speed2)
    for (int i = 0; i < n; ++i) speed2 = std::max(speed2, d(i, f[i], m[i]));
  }
  after_drift(speed2);
}

// No sphere has moved farther from where the list was built than drift_bound_, the sum of the
// steps' largest speeds times dt (and a rounding margin); the spheres' displacements are measured
// only once that bound passes half the skin, and the list is stale once one of them does.
void Simulation::after_drift(double largest_speed2) {
  drift_bound_ += dt_ * std::sqrt(largest_speed2) + 4.0 * std::numeric_limits<double>::epsilon() * box_.maxCoeff();
  if (list_stale_ || drift_bound_ <= 0.5 * skin_) return;
  double moved2 = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    Eigen::Vector3d moved = x_[i] - x_at_build_[i];
    if (periodic_) minimum_image_of_wrapped(moved, box_);
    moved2 = std::max(moved2, moved.squaredNorm());
  }
  list_stale_ = moved2 > 0.25 * skin_ * skin_;
  drift_bound_ = std::sqrt(moved2);
}

Simulation::Drift Simulation::drift_rule() {
  return {x_.data(), v_.data(), w_.data(), kind_.data(), kind_half_kick_.data(), kind_half_spin_kick_.data(),
          dt_,       periodic_, box_};
}

// A sphere turns by the angle |w| dt about w in a step (w of the step's first half kick).
void Simulation::turn_sensors() {
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const Eigen::Vector3d& w = w_[slot_[static_cast<std::size_t>(sensors_[k].particle)]];
    const double angle = w.norm() * dt_;
    Eigen::Quaterniond& q = sensor_orientation_[k];
    if (angle > 0.0) q = (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / w.norm())) * q).normalized();
  }
}

// The field's force m g on each sphere does g.P dt in a step, P the total momentum at the full
// step's velocities (as the contacts' work in run).
void Simulation::add_field_work() {
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < x_.size(); ++i) momentum += mass(i) * v_[i];
  field_work_ += field_.dot(momentum) * dt_;
}

void Simulation::start_watch() {
  energy_watch_.start(time_ - origin_, translational_energy() + rotational_energy(), stats_.drive_work + field_work_,
                      elastic_energy());
}

std::string Simulation::watch() {
  for (std::string seen : {non_finite(), overlap(), energy_growth()})
    if (!seen.empty()) return "dem: " + seen;
  return "";
}

std::string Simulation::non_finite() const {
  std::vector<std::size_t> bad;  // particle numbers
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (!x_[i].allFinite() || !v_[i].allFinite() || !w_[i].allFinite())
      bad.push_back(static_cast<std::size_t>(particle_[i]));
  if (bad.empty()) return "";
  std::sort(bad.begin(), bad.end());
  const std::size_t i = static_cast<std::size_t>(slot_[bad.front()]);
  return fmt::format(
      "non-finite positions, velocities or spins at t = {:.9g} s: particles {} (particle {}: x = ({}, {}, {}) m, "
      "v = ({}, {}, {}) m/s, w = ({}, {}, {}) rad/s)",
      time_ - origin_, index_list(bad), bad.front(), x_[i].x(), x_[i].y(), x_[i].z(), v_[i].x(), v_[i].y(), v_[i].z(),
      w_[i].x(), w_[i].y(), w_[i].z());
}

// The open contacts and those finished since the last check.
std::string Simulation::overlap() {
  for (std::size_t i = 0; i < x_.size(); ++i)
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i] + open_count_[i]; ++k)
      if (std::string seen =
              deep_contact(particle_[i], open_[k].partner >= 0 ? particle_[open_[k].partner] : open_[k].partner,
                           open_[k].max_overlap, open_[k].start_time);
          !seen.empty())
        return seen;
  for (; finished_watched_ < finished_.size(); ++finished_watched_) {
    const ContactRecord& c = finished_[finished_watched_];
    if (std::string seen = deep_contact(c.first, c.second, c.max_overlap, c.start_time); !seen.empty()) return seen;
  }
  return "";
}

// Of particles (not slots) i and partner, or i and wall -1 - partner.
std::string Simulation::deep_contact(int i, std::int32_t partner, double overlap, double start) const {
  const std::size_t kinds = kind_mass_.size();
  const std::uint8_t kind = kind_[slot_[static_cast<std::size_t>(i)]];
  const double limit = partner >= 0
                           ? pair_overlap_limit_[kind * kinds + kind_[slot_[static_cast<std::size_t>(partner)]]]
                           : wall_overlap_limit_[kind];
  if (overlap <= limit) return "";
  const std::string other = partner >= 0 ? fmt::format("particle {}", partner)
                                         : fmt::format("wall {}", kWallNames[static_cast<std::size_t>(-1 - partner)]);
  return fmt::format(
      "particle {} overlapped {} by {:.3g} m ({:.3g} of a diameter) in the contact from t = {:.9g} s, deeper than "
      "{} times the {:.3g} m of an impact at the design speed {:.3g} m/s (seen at t = {:.9g} s): an impact over 5.7 "
      "times faster than the time step was designed for; allowed: dem.max_impact_speed as fast as the run's impacts "
      "(0: derived from the start and the drive)",
      i, other, overlap, overlap / species_.diameter, start - origin_, kOverlapFactor, limit / kOverlapFactor,
      stats_.design_impact_speed, time_ - origin_);
}

std::string Simulation::energy_growth() {
  const std::string seen = energy_watch_.check(time_ - origin_, translational_energy() + rotational_energy(),
                                               stats_.drive_work + field_work_, elastic_energy());
  if (seen.empty()) return "";
  std::size_t top = 0;
  double most = -1.0;
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (const double e = 0.5 * (mass(i) * v_[i].squaredNorm() + kind_inertia_[kind_[i]] * w_[i].squaredNorm());
        e > most)
      std::tie(top, most) = std::pair{i, e};
  return fmt::format("{}; the most energetic sphere is particle {} ({:.6g} J)", seen, particle_[top], most);
}

ParticleState Simulation::state() const { return {by_particle(x_), by_particle(v_), by_particle(w_)}; }

// Summed in the order of the force pass, which laid out open_.
double Simulation::elastic_energy() const {
  double energy = 0.0;
  const std::size_t kinds = kind_mass_.size();
  for (std::size_t i = 0; i < x_.size(); ++i)
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i] + open_count_[i]; ++k) {
      const OpenContact& a = open_[k];
      const ContactModel& m = a.partner >= 0 ? pair_[kind_[i] * kinds + kind_[a.partner]] : wall_[kind_[i]];
      energy += contact_energy(m, a.overlap, a.spring);
    }
  return energy;
}

double Simulation::translational_energy() const {
  KindWeightedSum sum(kind_mass_);
  for (std::size_t i = 0; i < v_.size(); ++i) sum.add(kind_[i], v_[i].squaredNorm());
  return sum.half_weighted();
}

double Simulation::rotational_energy() const {
  KindWeightedSum sum(kind_inertia_);
  for (std::size_t i = 0; i < w_.size(); ++i) sum.add(kind_[i], w_[i].squaredNorm());
  return sum.half_weighted();
}

std::size_t Simulation::bytes_per_particle() const {
  const std::size_t n = std::max<std::size_t>(1, x_.size());
  const std::size_t bytes =
      (x_.capacity() + v_.capacity() + w_.capacity() + force_.capacity() + torque_.capacity() +
       contact_force_.capacity() + sum_force_.capacity() + sum_torque_.capacity() + x_at_build_.capacity()) *
          sizeof(Eigen::Vector3d) +
      (cell_head_.capacity() + cell_next_.capacity() + neighbour_.capacity() + neighbour_begin_.capacity() +
       owner_.capacity() + incoming_.capacity() + incoming_begin_.capacity() + slot_entry_.capacity() +
       open_begin_.capacity() + open_count_.capacity() + next_open_begin_.capacity() + next_open_count_.capacity()) *
          sizeof(std::int32_t) +
      (open_.capacity() + next_open_.capacity()) * sizeof(OpenContact) + load_.capacity() * sizeof(ContactLoad);
  return bytes / n;
}

namespace {

constexpr const char* kCheckpoint = "/checkpoint/dem/";

// An open contact in a checkpoint: i n + j for particle i keeping its contact with j, n^2 + 6 i + w
// for particle i at wall w.
std::int64_t contact_key(std::size_t i, std::int32_t partner, std::size_t n) {
  const std::size_t key =
      partner >= 0 ? i * n + static_cast<std::size_t>(partner) : n * n + 6 * i + static_cast<std::size_t>(-1 - partner);
  return static_cast<std::int64_t>(key);
}

// The finished contacts under `group` (start_time, duration, max_overlap, first, second), in the
// output and in a checkpoint alike.
void write_contact_records(h5md::Writer& out, const std::string& group, const std::vector<ContactRecord>& contacts) {
  std::vector<double> start, duration, overlap;
  std::vector<std::int64_t> first, second;
  for (const ContactRecord& c : contacts) {
    start.push_back(c.start_time);
    duration.push_back(c.duration);
    overlap.push_back(c.max_overlap);
    first.push_back(c.first);
    second.push_back(c.second);
  }
  out.write_dataset(group + "start_time", start, {}, "s");
  out.write_dataset(group + "duration", duration, {}, "s");
  out.write_dataset(group + "max_overlap", overlap, {}, "m");
  out.write_dataset(group + "first", first);
  out.write_dataset(group + "second", second);
}

void write_sensor_track(h5md::Writer& out, const std::string& group, const SensorTrack& s) {
  out.write_dataset(group + "time", s.time, {}, "s");
  out.write_dataset(group + "acceleration", flatten(s.acceleration), {s.time.size(), 3}, "m s-2");
  out.write_dataset(group + "angular_velocity", flatten(s.angular_velocity), {s.time.size(), 3}, "rad s-1");
}

}  // namespace

void Simulation::write_checkpoint(h5md::Writer& out) const {
  const std::string g = kCheckpoint;
  const std::size_t n = x_.size();
  out.write_dataset(g + "position", flatten(by_particle(x_)), {n, 3});
  out.write_dataset(g + "velocity", flatten(by_particle(v_)), {n, 3});
  out.write_dataset(g + "angular_velocity", flatten(by_particle(w_)), {n, 3});
  // The forces of the last step, not a fresh evaluation: that would advance the springs again.
  out.write_dataset(g + "force", flatten(by_particle(force_)), {n, 3});
  out.write_dataset(g + "torque", flatten(by_particle(torque_)), {n, 3});
  out.write_dataset(g + "contact_force", flatten(by_particle(felt_force())), {n, 3});
  // The particle in each slot of memory: the sums over the spheres run in that order.
  out.write_dataset(g + "storage_order", std::vector<std::int64_t>(particle_.begin(), particle_.end()));
  out.write_dataset(g + "scalars", std::vector<double>{time_, elastic_energy(), next_sensor_time_, field_.x(),
                                                       field_.y(), field_.z(), stats_.drive_work, stats_.contact_work});
  out.write_dataset(g + "counters",
                    std::vector<std::int64_t>{static_cast<std::int64_t>(step_), static_cast<std::int64_t>(stats_.steps),
                                              static_cast<std::int64_t>(stats_.pair_contacts),
                                              static_cast<std::int64_t>(stats_.wall_contacts)});
  std::vector<std::int64_t> key;
  std::vector<Eigen::Vector3d> spring;
  std::vector<double> start, max_overlap, overlap;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i] + open_count_[i]; ++k) {
      const OpenContact& a = open_[k];
      key.push_back(
          contact_key(static_cast<std::size_t>(particle_[i]), a.partner >= 0 ? particle_[a.partner] : a.partner, n));
      spring.push_back(a.spring);
      start.push_back(a.start_time);
      max_overlap.push_back(a.max_overlap);
      overlap.push_back(a.overlap);
    }
  out.write_dataset(g + "open/key", key);
  out.write_dataset(g + "open/spring", flatten(spring), {key.size(), 3});
  out.write_dataset(g + "open/start_time", start);
  out.write_dataset(g + "open/max_overlap", max_overlap);
  out.write_dataset(g + "open/overlap", overlap);
  write_contact_records(out, g + "finished/", finished_);
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const std::string t = fmt::format("{}sensor_{}/", g, k);
    write_sensor_track(out, t, sensors_[k]);
    const SensorWindow& w = sensor_window_[k];
    out.write_dataset(t + "window", std::vector<double>{w.acceleration.x(), w.acceleration.y(), w.acceleration.z(),
                                                        w.angular_velocity.x(), w.angular_velocity.y(),
                                                        w.angular_velocity.z(), w.duration});
    const Eigen::Quaterniond& q = sensor_orientation_[k];
    out.write_dataset(t + "orientation", std::vector<double>{q.w(), q.x(), q.y(), q.z()});
  }
  std::ostringstream generator;
  generator << rng_;
  out.write_string_attribute(g, "generator", generator.str());
}

// The open contacts of a checkpoint (contact_key, each below n (n + 6)) into open_, each sphere's
// in the checkpoint's order.
void Simulation::restore_open_contacts(const std::vector<std::uint64_t>& key,
                                       const std::vector<Eigen::Vector3d>& spring, const std::vector<double>& start,
                                       const std::vector<double>& max_overlap, const std::vector<double>& overlap) {
  const std::uint64_t n = x_.size();
  std::vector<std::pair<std::uint64_t, OpenContact>> owned;
  for (std::size_t k = 0; k < key.size(); ++k) {
    const std::uint64_t code = key[k];
    const bool pair = code < n * n;
    const std::uint64_t owner = pair ? code / n : (code - n * n) / 6;
    const std::int32_t partner =
        pair ? static_cast<std::int32_t>(code % n) : -1 - static_cast<std::int32_t>((code - n * n) % 6);
    owned.push_back({owner, OpenContact{spring[k], start[k], max_overlap[k], overlap[k], partner, false}});
  }
  set_open_contacts(std::move(owned));
}

// The open contacts (each with the slot of the sphere that keeps it) into open_, each sphere's
// in the order given.
void Simulation::set_open_contacts(std::vector<std::pair<std::uint64_t, OpenContact>> owned) {
  std::stable_sort(owned.begin(), owned.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  open_.clear();
  std::fill(open_count_.begin(), open_count_.end(), 0);
  for (const auto& [owner, contact] : owned) {
    open_.push_back(contact);
    ++open_count_[owner];
  }
  for (std::size_t i = 1; i < x_.size(); ++i) open_begin_[i] = open_begin_[i - 1] + open_count_[i - 1];
}

Simulation Simulation::from_checkpoint(const Scenario& s, const std::string& file, std::uint64_t seed) {
  using scenario_reader::closed;
  using scenario_reader::finite;
  using scenario_reader::finite_non_negative;
  constexpr std::size_t kAny = CheckpointReader::kAnyCount;
  Simulation sim(s, initial_state(s, seed), seed);
  const CheckpointReader in(file, kCheckpoint);
  const std::size_t n = sim.x_.size();
  const std::int64_t last = static_cast<std::int64_t>(n) - 1;
  sim.reorder(std::vector<std::int32_t>(sim.slot_));  // by particle, as the checkpoint is
  sim.x_ = in.vectors("position", n);
  sim.list_stale_ = true;
  sim.v_ = in.vectors("velocity", n);
  sim.w_ = in.vectors("angular_velocity", n);
  sim.force_ = in.vectors("force", n);
  sim.torque_ = in.vectors("torque", n);
  if (sim.body_forces_) sim.contact_force_ = in.vectors("contact_force", n);
  // The time, the elastic energy (which follows from the open contacts), the next sensor sample's
  // time, the field, the work of the drive and of the contacts.
  const auto scalars = in.numbers("scalars", 8, finite());
  in.check("scalars", 0, scalars[0], closed(0.0, run_end_time(s)));
  in.check("scalars", 2, scalars[2], finite_non_negative());
  sim.time_ = scalars[0];
  sim.next_sensor_time_ = scalars[2];
  sim.field_ = Eigen::Vector3d(scalars[3], scalars[4], scalars[5]);
  sim.stats_.drive_work = scalars[6];
  sim.stats_.contact_work = scalars[7];
  const auto counters = in.integers<std::uint64_t>("counters", 4, 0, CheckpointReader::kMaxExactInteger);
  sim.step_ = counters[0];
  sim.stats_.steps = counters[1];
  sim.stats_.pair_contacts = counters[2];
  sim.stats_.wall_contacts = counters[3];
  const auto key = in.integers<std::uint64_t>("open/key", kAny, 0, static_cast<std::int64_t>(n * (n + 6)) - 1);
  const auto start = in.numbers("open/start_time", key.size(), closed(0.0, sim.time_));
  const auto max_overlap = in.numbers("open/max_overlap", key.size(), finite_non_negative());
  const auto overlap = in.numbers("open/overlap", key.size(), finite_non_negative());
  sim.restore_open_contacts(key, in.vectors("open/spring", key.size()), start, max_overlap, overlap);
  const auto order = in.integers<std::int32_t>("storage_order", n, 0, last);
  std::vector<bool> seen(n, false);
  for (std::int32_t p : order) {
    if (seen[static_cast<std::size_t>(p)]) in.corrupt(fmt::format("storage_order names particle {} twice", p));
    seen[static_cast<std::size_t>(p)] = true;
  }
  sim.reorder(order);
  const auto f_start = in.numbers("finished/start_time", kAny, closed(0.0, sim.time_));
  const auto f_duration = in.numbers("finished/duration", f_start.size(), closed(0.0, sim.time_));
  const auto f_overlap = in.numbers("finished/max_overlap", f_start.size(), finite_non_negative());
  const auto f_first = in.integers<std::int32_t>("finished/first", f_start.size(), 0, last);
  const auto f_second = in.integers<std::int32_t>("finished/second", f_start.size(), -6, last);  // -1 - w: wall w
  sim.finished_.clear();
  for (std::size_t k = 0; k < f_start.size(); ++k)
    sim.finished_.push_back({f_start[k], f_duration[k], f_first[k], f_second[k], f_overlap[k]});
  for (std::size_t k = 0; k < sim.sensors_.size(); ++k) {
    const std::string t = fmt::format("sensor_{}/", k);
    SensorTrack& track = sim.sensors_[k];
    track.time = in.numbers(t + "time", kAny, finite_non_negative());
    track.acceleration = in.vectors(t + "acceleration", track.time.size());
    track.angular_velocity = in.vectors(t + "angular_velocity", track.time.size());
    const auto w = in.numbers(t + "window", 7, finite());
    sim.sensor_window_[k] = {Eigen::Vector3d(w[0], w[1], w[2]), Eigen::Vector3d(w[3], w[4], w[5]), w[6]};
    const auto q = in.numbers(t + "orientation", 4, finite());
    sim.sensor_orientation_[k] = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  std::istringstream generator(in.string_attribute("generator"));
  generator >> sim.rng_;
  if (!generator) in.corrupt("the random generator's state does not read");
  sim.start_watch();
  return sim;
}

double design_impact_speed(const Scenario& s, const ParticleState& initial) {
  double fastest = 0.0, fastest_sphere = 0.0;
  for (std::size_t i = 0; i < initial.velocity.size(); ++i) {
    fastest = std::max(fastest, initial.velocity[i].norm() + s.particles.radius() * initial.angular_velocity[i].norm());
    fastest_sphere = std::max(fastest_sphere, initial.velocity[i].norm());
  }
  // The fastest sphere meets a wall or a sphere at rest at its own speed: a time step designed
  // for less integrates that contact unstably (the energies grow until they are NaN). Refused to
  // rounding (a single impact's sphere is set off at the design speed through a sum of squares).
  if (s.dem.max_impact_speed > 0 && s.dem.max_impact_speed < fastest_sphere * (1.0 - 1e-9))
    throw InputError(fmt::format(
        "{}: dem.max_impact_speed = {} m/s is below the speed of the initial state's fastest sphere, {:.6g} m/s: "
        "allowed 0 (derived from the initial state) or >= {:.6g} m/s",
        s.source, s.dem.max_impact_speed, fastest_sphere, fastest_sphere));
  if (s.dem.max_impact_speed > 0) return s.dem.max_impact_speed;
  // Driven walls heat the gas to speeds of a few times their own.
  double wall_speed = 0.0;
  for (const WallMotion& w : wall_motions(s)) wall_speed = std::max(wall_speed, w.max_speed());
  return std::max({2.0 * fastest, 4.0 * wall_speed, 1e-6});
}

Simulation resume(const Scenario& scenario, const std::string& checkpoint, std::uint64_t seed, Recorder& recorder) {
  require_same_scenario(checkpoint, scenario);
  Simulation sim = Simulation::from_checkpoint(scenario, checkpoint, seed);
  recorder.resume(read_series(checkpoint), checkpoint);
  return sim;
}

Output run(const Scenario& scenario, std::uint64_t realization, bool show_progress,
           const CheckpointOptions& checkpoint) {
  const std::uint64_t seed = realization_seed(scenario.initial.seed, realization);
  Recorder recorder(scenario);
  std::optional<Simulation> sim;
  if (!checkpoint.resume.empty()) {
    sim.emplace(resume(scenario, checkpoint.resume, seed, recorder));
  } else {
    sim.emplace(scenario, initial_state(scenario, seed), seed);
  }
  Progress progress(fmt::format("dem {}#{}", scenario.name, realization), run_end_time(scenario), show_progress);
  // Slices of steps between looks at the clock and at a request to stop (core/stop.hpp).
  const double slice = sim->time_step() * static_cast<double>(std::max<std::uint64_t>(
                                              1, checkpoint.work_per_slice / std::max(1, scenario.particles.count)));
  CheckpointWriter writer(checkpoint);
  while (sim->time() + 0.5 * sim->time_step() < run_end_time(scenario)) {
    sim->run(std::min(run_end_time(scenario), sim->time() + slice), &recorder, &progress);
    check_watchdogs(*sim, recorder);
    if (sim->time() + 0.5 * sim->time_step() >= run_end_time(scenario))
      break;  // done: the result supersedes a checkpoint
    if (stop_signal() != 0) {
      writer.write(*sim, recorder, scenario);
      break;
    }
    if (!checkpoint.path.empty()) writer.maybe_write(*sim, recorder, scenario);
  }
  progress.finish(sim->time(), static_cast<double>(sim->statistics().steps) * scenario.particles.count);
  sim->close_contacts();  // those still touching at the end, with their duration so far
  Output out;
  out.series = recorder.take();
  out.contacts = sim->contacts();
  // A total order: contacts opened in one step would otherwise keep the order of a hash map's buckets.
  std::sort(out.contacts.begin(), out.contacts.end(), [](const ContactRecord& a, const ContactRecord& b) {
    return std::tie(a.start_time, a.first, a.second) < std::tie(b.start_time, b.first, b.second);
  });
  // The collision log on the samples' clock, from run.origin on, as the Recorder keeps the EDMD's.
  const double origin = time_origin(scenario);
  if (scenario.output.collision_log)
    for (const ContactRecord& c : out.contacts)
      if (c.start_time >= origin) out.series.collision_log.push_back({c.start_time - origin, c.first, c.second});
  out.sensors = sim->sensors();
  out.statistics = sim->statistics();
  return out;
}

std::vector<std::string> ignored_keys(const Scenario& s) { return keys_unused_by(s, &UsedBy::dem); }

void write_extras(h5md::Writer& out, const Output& o) {
  write_contact_records(out, "/contacts/", o.contacts);
  out.write_string_attribute("/contacts", "description",
                             "every finished contact, first touch to separation; second = -1 - w for wall w");
  for (const SensorTrack& s : o.sensors) {
    const std::string g = fmt::format("/sensors/particle_{}/", s.particle);
    write_sensor_track(out, g, s);
    out.write_string_attribute(g, "frame", "particle (body) frame, from the orientation quaternion");
    out.write_string_attribute(g, "sampling", "mean over the sample period ending at each time");
  }
  out.write_double_attribute("/contacts", "time_step", o.statistics.time_step);
}

}  // namespace roughgas::dem
