#include "dem/engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/cell_grid.hpp"
#include "core/error.hpp"
#include "core/h5md.hpp"
#include "core/hertz.hpp"
#include "core/progress.hpp"
#include "core/schema.hpp"
#include "core/species.hpp"
#include "core/stop.hpp"
#include "core/viscoelastic.hpp"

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

// The cell of point p in a grid of `cells` cells of edges `size`; points beyond the box fall in
// its edge cells.
Eigen::Vector3i cell_of(const Eigen::Vector3d& p, const Eigen::Vector3i& cells, const Eigen::Vector3d& size) {
  Eigen::Vector3i c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor(p[a] / size[a])), 0, cells[a] - 1);
  return c;
}

// The number of cells of at least `reach` along each edge of the box.
Eigen::Vector3i cell_counts(const Eigen::Vector3d& box, double reach) {
  Eigen::Vector3i cells;
  for (int a = 0; a < 3; ++a) cells[a] = std::max(1, static_cast<int>(std::floor(box[a] / reach)));
  return cells;
}

}  // namespace

Simulation::Simulation(const Scenario& s, const ParticleState& init, std::uint64_t seed)
    : species_(s.particles),
      periodic_(s.box.boundary == Boundary::periodic),
      box_(s.box.size),
      skin_(s.dem.neighbour_skin * s.particles.diameter),
      rng_(seed ^ 0xD1B54A32D192ED03ULL) {
  const std::size_t n = init.position.size();
  if (n == 0 || init.velocity.size() != n || init.angular_velocity.size() != n)
    throw InputError("dem: the initial state must hold positions, velocities and spins for every particle");
  x_ = init.position;
  v_ = init.velocity;
  w_ = init.angular_velocity;
  orientation_.assign(n, Eigen::Quaterniond::Identity());
  force_.assign(n, Eigen::Vector3d::Zero());
  torque_.assign(n, Eigen::Vector3d::Zero());
  contact_force_.assign(n, Eigen::Vector3d::Zero());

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
      std::normal_distribution<double> g(0.0, jitter_rms_ / std::sqrt(3.0));
      field_ = Eigen::Vector3d(g(rng_), g(rng_), g(rng_));
    }
  }

  for (int p : sensor_particles(s)) sensors_.push_back({p, {}, {}, {}});
  sensor_window_.assign(sensors_.size(), SensorWindow{});
  sensor_period_ = 1.0 / s.dem.sensor_rate;
  next_sensor_time_ = sensor_period_;  // the first sample closes the first full period

  cells_ = cell_counts(box_, species_.diameter);
  cell_size_ = box_.cwiseQuotient(cells_.cast<double>());
  list_cells_ = cell_counts(box_, species_.diameter + skin_);
  list_cell_size_ = box_.cwiseQuotient(list_cells_.cast<double>());
  cell_head_.assign(static_cast<std::size_t>(list_cells_.prod()), -1);
  cell_next_.assign(n, -1);
  neighbour_begin_.assign(n + 1, 0);
  open_begin_.assign(n + 1, 0);
  next_open_begin_.assign(n + 1, 0);
  compute_forces();
}

// The force of a touching contact; a first touch opens the contact and counts the collision.
// The contact carries over into next_open_ from i's open contacts of the last step.
ContactForce Simulation::touch(int i, std::int32_t partner, const ContactModel& model, const ContactGeometry& c,
                               std::uint64_t& counter) {
  const auto last = open_.begin() + open_begin_[i + 1];
  const auto found =
      std::find_if(open_.begin() + open_begin_[i], last, [&](const OpenContact& o) { return o.partner == partner; });
  OpenContact& a = next_open_.emplace_back();
  if (found != last) {
    a = *found;
    found->touched = true;
  } else {
    a.start_time = time_;
    a.partner = partner;
    ++counter;
  }
  a.max_overlap = std::max(a.max_overlap, c.overlap);
  return contact_force(model, c, a.spring, dt_);
}

// The contacts of i with its listed partners, in the order in which a scan of the cell grid
// meets them, so that each force_[k] sums its contributions in one fixed order.
void Simulation::pair_contacts(int i) {
  const double d2 = species_.diameter * species_.diameter;
  touching_.clear();
  for (std::uint32_t k = neighbour_begin_[i]; k < neighbour_begin_[i + 1]; ++k) {
    const int j = neighbour_[k];
    Eigen::Vector3d dr = x_[i] - x_[j];
    if (periodic_) minimum_image(dr, box_);
    if (dr.squaredNorm() < d2) touching_.push_back({0, j, dr});
  }
  if (touching_.size() > 1) {
    for (Touching& t : touching_) t.order = scan_order(i, t.j);
    std::sort(touching_.begin(), touching_.end(),
              [](const Touching& a, const Touching& b) { return a.order < b.order; });
  }
  for (const Touching& t : touching_) pair_contact(i, t.j, t.dr);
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

bool Simulation::neighbour_list_outdated() const {
  if (list_stale_) return true;
  const double limit = 0.25 * skin_ * skin_;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    Eigen::Vector3d moved = x_[i] - x_at_build_[i];
    if (periodic_) minimum_image(moved, box_);
    if (moved.squaredNorm() > limit) return true;
  }
  return false;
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
  for (int i = 0; i < n; ++i) {
    neighbour_begin_[i] = static_cast<std::uint32_t>(neighbour_.size());
    for_each_neighbour_cell(cell_of(x_[i], list_cells_, list_cell_size_), list_cells_, periodic_, [&](int cell) {
      for (int j = cell_head_[cell]; j >= 0; j = cell_next_[j]) {
        if (j <= i) continue;
        Eigen::Vector3d dr = x_[i] - x_[j];
        if (periodic_) minimum_image(dr, box_);
        if (dr.squaredNorm() < reach * reach) neighbour_.push_back(j);
      }
    });
  }
  neighbour_begin_[n] = static_cast<std::uint32_t>(neighbour_.size());
  x_at_build_ = x_;
  list_stale_ = false;
}

void Simulation::pair_contact(int i, int j, const Eigen::Vector3d& dr) {
  const double dist = dr.norm();
  const double r = species_.radius();
  ContactGeometry c;
  c.overlap = species_.diameter - dist;
  c.normal = dr / dist;
  c.relative_velocity = v_[i] - v_[j] - (r * (w_[i] + w_[j])).cross(c.normal);
  c.relative_spin = w_[i] - w_[j];
  const ContactForce f = touch(i, j, pair_[kind_[i] * kind_mass_.size() + kind_[j]], c, stats_.pair_contacts);
  // The tangential force acts at the contact point, -R n from i and +R n from j: both spins turn
  // the same way (as in core/collision_rules.hpp).
  const Eigen::Vector3d lever = -r * c.normal.cross(f.force);
  force_[i] += f.force;
  force_[j] -= f.force;
  contact_force_[i] += f.force;
  contact_force_[j] -= f.force;
  torque_[i] += lever + f.torque;
  torque_[j] += lever - f.torque;
  elastic_energy_ += f.elastic_energy;
}

// A driven wall stands at its displacement u(t) and moves at u'(t) along its axis (place_walls):
// the contact sees the sphere's velocity relative to it, and the wall does the work F.u' dt.
void Simulation::wall_contacts(int i) {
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
    const ContactForce f = touch(i, -1 - wall, wall_[kind_[i]], c, stats_.wall_contacts);
    stats_.drive_work += f.force.dot(wall_velocity) * dt_;
    force_[i] += f.force;
    contact_force_[i] += f.force;
    torque_[i] += -r * c.normal.cross(f.force) + f.torque;
    elastic_energy_ += f.elastic_energy;
  }
}

void Simulation::body_forces() {
  if (jitter_rms_ > 0.0 && std::isfinite(jitter_time_)) {
    // Ornstein-Uhlenbeck acceleration with rms magnitude a and correlation time t_j, exact in dt.
    const double decay = std::exp(-dt_ / jitter_time_);
    std::normal_distribution<double> g(0.0, jitter_rms_ / std::sqrt(3.0) * std::sqrt(1.0 - decay * decay));
    field_ = decay * field_ + Eigen::Vector3d(g(rng_), g(rng_), g(rng_));
  }
  const bool drag = drag_linear_ > 0 || drag_quadratic_ > 0 || drag_linear_spin_ > 0 || drag_quadratic_spin_ > 0;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    force_[i] += mass(i) * field_;
    if (!drag) continue;
    const Eigen::Vector3d f = -(drag_linear_ + drag_quadratic_ * v_[i].norm()) * v_[i];
    force_[i] += f;
    contact_force_[i] += f;  // an accelerometer feels the drag, not the field
    torque_[i] -= (drag_linear_spin_ + drag_quadratic_spin_ * w_[i].norm()) * w_[i];
  }
}

void Simulation::place_walls() {
  for (std::size_t w = 0; w < 6; ++w) {
    const WallMotion& m = wall_motion_[w];
    wall_position_[w] = wall_coordinate(box_, static_cast<int>(w), m, time_);
    wall_velocity_[w] = m.moves() ? m.velocity(time_) : 0.0;
  }
}

void Simulation::compute_forces() {
  const int n = static_cast<int>(x_.size());
  place_walls();
  std::fill(force_.begin(), force_.end(), Eigen::Vector3d::Zero());
  std::fill(torque_.begin(), torque_.end(), Eigen::Vector3d::Zero());
  std::fill(contact_force_.begin(), contact_force_.end(), Eigen::Vector3d::Zero());
  elastic_energy_ = 0.0;
  if (periodic_)
    for (Eigen::Vector3d& x : x_)
      for (int a = 0; a < 3; ++a) x[a] -= box_[a] * std::floor(x[a] / box_[a]);
  if (neighbour_list_outdated()) build_neighbour_list();
  next_open_.clear();
  for (int i = 0; i < n; ++i) {
    next_open_begin_[i] = static_cast<std::uint32_t>(next_open_.size());
    pair_contacts(i);
    if (!periodic_) wall_contacts(i);
    end_untouched_contacts(i);
  }
  next_open_begin_[n] = static_cast<std::uint32_t>(next_open_.size());
  open_.swap(next_open_);
  open_begin_.swap(next_open_begin_);
  contact_only_force_ = force_;
  contact_torque_ = torque_;
  body_forces();
}

void Simulation::close_contacts() {
  for (std::size_t i = 0; i < x_.size(); ++i)
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i + 1]; ++k) end_contact(static_cast<int>(i), open_[k]);
  open_.clear();
  std::fill(open_begin_.begin(), open_begin_.end(), 0);
}

void Simulation::end_untouched_contacts(int i) {
  for (std::uint32_t k = open_begin_[i]; k < open_begin_[i + 1]; ++k)
    if (!open_[k].touched) end_contact(i, open_[k]);
}

void Simulation::end_contact(int i, const OpenContact& a) {
  finished_.push_back({a.start_time, time_ - a.start_time, i, a.partner, a.max_overlap});
}

// A sample is the mean over its window, (1/T) sum of x dt over the steps since the last one (a
// boxcar of the period T); a second sample due in the same step has an empty window and reads
// the instantaneous value.
void Simulation::record_sensors() {
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const int p = sensors_[k].particle;
    const Eigen::Quaterniond to_body = orientation_[p].conjugate();
    SensorWindow& w = sensor_window_[k];
    w.acceleration += to_body * (contact_force_[p] / mass(p)) * dt_;
    w.angular_velocity += to_body * w_[p] * dt_;
    w.duration += dt_;
  }
  while (!sensors_.empty() && time_ + 0.5 * dt_ >= next_sensor_time_) {
    for (std::size_t k = 0; k < sensors_.size(); ++k) {
      SensorTrack& s = sensors_[k];
      SensorWindow& w = sensor_window_[k];
      const Eigen::Quaterniond to_body = orientation_[s.particle].conjugate();
      s.time.push_back(next_sensor_time_);
      s.acceleration.push_back(w.duration > 0.0
                                   ? Eigen::Vector3d(w.acceleration / w.duration)
                                   : Eigen::Vector3d(to_body * (contact_force_[s.particle] / mass(s.particle))));
      s.angular_velocity.push_back(w.duration > 0.0 ? Eigen::Vector3d(w.angular_velocity / w.duration)
                                                    : Eigen::Vector3d(to_body * w_[s.particle]));
      w = SensorWindow{};
    }
    next_sensor_time_ += sensor_period_;
  }
}

void Simulation::sample(Recorder& recorder) {
  const std::size_t n = x_.size();
  while (!recorder.done() && time_ + 0.5 * dt_ >= recorder.next_time()) {
    sample_position_.clear();
    if (recorder.wants_positions()) sample_position_ = x_;
    recorder.record(static_cast<std::int64_t>(step_), sample_position_, v_, w_,
                    2.0 * static_cast<double>(stats_.pair_contacts) / n, static_cast<double>(stats_.wall_contacts) / n,
                    {stats_.drive_work / n, -(stats_.contact_work + elastic_energy_) / n});
  }
}

void Simulation::run(double end_time, Recorder* recorder, Progress* progress) {
  const std::size_t n = x_.size();
  if (recorder) sample(*recorder);
  while (time_ + 0.5 * dt_ < end_time) {
    // Velocity Verlet (Swope et al., J. Chem. Phys. 76, 637 (1982)) for translation and
    // rotation; forces evaluated with the half-step velocities, as usual in DEM.
    for (std::size_t i = 0; i < n; ++i) {
      v_[i] += 0.5 * dt_ / mass(i) * force_[i];
      w_[i] += 0.5 * dt_ / inertia(i) * torque_[i];
      x_[i] += dt_ * v_[i];
      const double angle = w_[i].norm() * dt_;
      if (angle > 0.0)
        orientation_[i] =
            (Eigen::Quaterniond(Eigen::AngleAxisd(angle, w_[i] / w_[i].norm())) * orientation_[i]).normalized();
    }
    time_ += dt_;
    ++step_;
    const double drive_work = stats_.drive_work;
    compute_forces();
    for (std::size_t i = 0; i < n; ++i) {
      v_[i] += 0.5 * dt_ / mass(i) * force_[i];
      w_[i] += 0.5 * dt_ / inertia(i) * torque_[i];
    }
    add_contact_work(stats_.drive_work - drive_work);
    ++stats_.steps;
    if (recorder) sample(*recorder);
    record_sensors();
    if (progress) progress->update(time_, static_cast<double>(stats_.steps * n));
  }
}

// The two half kicks of the step's forces F change the kinetic energy by exactly F.v dt at the
// full step's velocity v (m/2 (v+^2 - v-^2) = m (v+ + v-)/2 . (v+ - v-)): the contacts' work is
// sum_i (F_i.v_i + M_i.w_i) dt over their forces and torques, less the driven walls' part F.u dt.
void Simulation::add_contact_work(double wall_work) {
  double power = 0.0;
  for (std::size_t i = 0; i < x_.size(); ++i)
    power += contact_only_force_[i].dot(v_[i]) + contact_torque_[i].dot(w_[i]);
  stats_.contact_work += power * dt_ - wall_work;
}

ParticleState Simulation::state() const { return {x_, v_, w_}; }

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

Eigen::Vector3d Simulation::body_frame_angular_velocity(int i) const { return orientation_[i].conjugate() * w_[i]; }

std::size_t Simulation::bytes_per_particle() const {
  const std::size_t n = std::max<std::size_t>(1, x_.size());
  const std::size_t bytes =
      6 * x_.capacity() * sizeof(Eigen::Vector3d) + orientation_.capacity() * sizeof(Eigen::Quaterniond) +
      x_at_build_.capacity() * sizeof(Eigen::Vector3d) +
      (cell_head_.capacity() + cell_next_.capacity() + neighbour_.capacity() + neighbour_begin_.capacity()) *
          sizeof(std::int32_t) +
      (open_.capacity() + next_open_.capacity()) * sizeof(OpenContact) +
      (open_begin_.capacity() + next_open_begin_.capacity()) * sizeof(std::uint32_t);
  return bytes / n;
}

namespace {

constexpr const char* kCheckpoint = "/checkpoint/dem/";

// An open contact in a checkpoint: i n + j for spheres i < j, n^2 + 6 i + w for sphere i at wall w.
std::int64_t contact_key(std::size_t i, std::int32_t partner, std::size_t n) {
  const std::size_t key =
      partner >= 0 ? i * n + static_cast<std::size_t>(partner) : n * n + 6 * i + static_cast<std::size_t>(-1 - partner);
  return static_cast<std::int64_t>(key);
}

std::vector<double> as_doubles(const std::vector<Eigen::Quaterniond>& q) {
  std::vector<double> out;
  for (const auto& x : q) out.insert(out.end(), {x.w(), x.x(), x.y(), x.z()});
  return out;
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
  out.write_dataset(g + "position", flatten(x_), {n, 3});
  out.write_dataset(g + "velocity", flatten(v_), {n, 3});
  out.write_dataset(g + "angular_velocity", flatten(w_), {n, 3});
  // The forces of the last step, not a fresh evaluation: that would advance the springs again.
  out.write_dataset(g + "force", flatten(force_), {n, 3});
  out.write_dataset(g + "torque", flatten(torque_), {n, 3});
  out.write_dataset(g + "contact_force", flatten(contact_force_), {n, 3});
  out.write_dataset(g + "orientation", as_doubles(orientation_), {n, 4});
  out.write_dataset(g + "scalars", std::vector<double>{time_, elastic_energy_, next_sensor_time_, field_.x(),
                                                       field_.y(), field_.z(), stats_.drive_work, stats_.contact_work});
  out.write_dataset(g + "counters",
                    std::vector<std::int64_t>{static_cast<std::int64_t>(step_), static_cast<std::int64_t>(stats_.steps),
                                              static_cast<std::int64_t>(stats_.pair_contacts),
                                              static_cast<std::int64_t>(stats_.wall_contacts)});
  std::vector<std::int64_t> key;
  std::vector<Eigen::Vector3d> spring;
  std::vector<double> start, overlap;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = open_begin_[i]; k < open_begin_[i + 1]; ++k) {
      const OpenContact& a = open_[k];
      key.push_back(contact_key(i, a.partner, n));
      spring.push_back(a.spring);
      start.push_back(a.start_time);
      overlap.push_back(a.max_overlap);
    }
  out.write_dataset(g + "open/key", key);
  out.write_dataset(g + "open/spring", flatten(spring), {key.size(), 3});
  out.write_dataset(g + "open/start_time", start);
  out.write_dataset(g + "open/max_overlap", overlap);
  write_contact_records(out, g + "finished/", finished_);
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const std::string t = fmt::format("{}sensor_{}/", g, k);
    write_sensor_track(out, t, sensors_[k]);
    const SensorWindow& w = sensor_window_[k];
    out.write_dataset(t + "window", std::vector<double>{w.acceleration.x(), w.acceleration.y(), w.acceleration.z(),
                                                        w.angular_velocity.x(), w.angular_velocity.y(),
                                                        w.angular_velocity.z(), w.duration});
  }
  std::ostringstream generator;
  generator << rng_;
  out.write_string_attribute(g, "generator", generator.str());
}

// The open contacts of a checkpoint (contact_key, each below n (n + 6)) into open_, each sphere's
// in the checkpoint's order.
void Simulation::restore_open_contacts(const std::vector<std::uint64_t>& key,
                                       const std::vector<Eigen::Vector3d>& spring, const std::vector<double>& start,
                                       const std::vector<double>& overlap) {
  const std::uint64_t n = x_.size();
  std::vector<std::pair<std::uint64_t, OpenContact>> owned;
  for (std::size_t k = 0; k < key.size(); ++k) {
    const std::uint64_t code = key[k];
    const bool pair = code < n * n;
    const std::uint64_t owner = pair ? code / n : (code - n * n) / 6;
    const std::int32_t partner =
        pair ? static_cast<std::int32_t>(code % n) : -1 - static_cast<std::int32_t>((code - n * n) % 6);
    owned.push_back({owner, OpenContact{spring[k], start[k], overlap[k], partner, false}});
  }
  std::stable_sort(owned.begin(), owned.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  open_.clear();
  std::fill(open_begin_.begin(), open_begin_.end(), 0);
  for (const auto& [owner, contact] : owned) {
    open_.push_back(contact);
    ++open_begin_[owner + 1];
  }
  for (std::size_t i = 0; i < n; ++i) open_begin_[i + 1] += open_begin_[i];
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
  sim.x_ = in.vectors("position", n);
  sim.list_stale_ = true;
  sim.v_ = in.vectors("velocity", n);
  sim.w_ = in.vectors("angular_velocity", n);
  sim.force_ = in.vectors("force", n);
  sim.torque_ = in.vectors("torque", n);
  sim.contact_force_ = in.vectors("contact_force", n);
  const auto q = in.numbers("orientation", 4 * n, finite());
  for (std::size_t i = 0; i < n; ++i)
    sim.orientation_[i] = Eigen::Quaterniond(q[4 * i], q[4 * i + 1], q[4 * i + 2], q[4 * i + 3]);
  // The time, the elastic energy, the next sensor sample's time, the field, the work of the drive
  // and of the contacts.
  const auto scalars = in.numbers("scalars", 8, finite());
  in.check("scalars", 0, scalars[0], closed(0.0, run_end_time(s)));
  in.check("scalars", 1, scalars[1], finite_non_negative());
  in.check("scalars", 2, scalars[2], finite_non_negative());
  sim.time_ = scalars[0];
  sim.elastic_energy_ = scalars[1];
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
  const auto overlap = in.numbers("open/max_overlap", key.size(), finite_non_negative());
  sim.restore_open_contacts(key, in.vectors("open/spring", key.size()), start, overlap);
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
  }
  std::istringstream generator(in.string_attribute("generator"));
  generator >> sim.rng_;
  if (!generator) in.corrupt("the random generator's state does not read");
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
