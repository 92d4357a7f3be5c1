#include "core/observables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/drive.hpp"
#include "core/ensemble.hpp"
#include "core/error.hpp"
#include "core/h5md.hpp"
#include "core/species.hpp"

namespace roughgas {

namespace {

Eigen::Vector3d mean_of(std::span<const Eigen::Vector3d> x) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const auto& v : x) m += v;
  return x.empty() ? m : Eigen::Vector3d(m / static_cast<double>(x.size()));
}

}  // namespace

KineticMoments kinetic_moments(std::span<const Eigen::Vector3d> velocity,
                               std::span<const Eigen::Vector3d> angular_velocity, std::span<const double> mass,
                               std::span<const double> moment_of_inertia) {
  KineticMoments k;
  const std::size_t n = velocity.size();
  if (n == 0) return k;
  const Eigen::Vector3d v_mean = mean_of(velocity);
  const Eigen::Vector3d w_mean = mean_of(angular_velocity);
  double v2 = 0, v4 = 0, w2 = 0, w4 = 0, v2w2 = 0;
  // Weights relative to the first sphere (exactly 1 for its kind): (1/N) sum m_i v_i^2/2 per axis.
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d v_sq = velocity[i].cwiseAbs2(), w_sq = angular_velocity[i].cwiseAbs2();
    if (mass[i] != mass[0]) v_sq *= mass[i] / mass[0];
    if (moment_of_inertia[i] != moment_of_inertia[0]) w_sq *= moment_of_inertia[i] / moment_of_inertia[0];
    k.translational_energy_components += v_sq;
    k.rotational_energy_components += w_sq;
    const double c2 = (velocity[i] - v_mean).squaredNorm();
    const double s2 = (angular_velocity[i] - w_mean).squaredNorm();
    v2 += c2;
    v4 += c2 * c2;
    w2 += s2;
    w4 += s2 * s2;
    v2w2 += c2 * s2;
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  k.translational_energy_components *= 0.5 * mass[0] * inv_n;
  k.rotational_energy_components *= 0.5 * moment_of_inertia[0] * inv_n;
  v2 *= inv_n, v4 *= inv_n, w2 *= inv_n, w4 *= inv_n, v2w2 *= inv_n;
  // Theory notes §6 definitions; zero where the distribution has no width.
  k.sonine_a20 = v2 > 0 ? 0.6 * v4 / (v2 * v2) - 1.0 : 0.0;
  k.sonine_a02 = w2 > 0 ? 0.6 * w4 / (w2 * w2) - 1.0 : 0.0;
  k.sonine_a11 = (v2 > 0 && w2 > 0) ? v2w2 / (v2 * w2) - 1.0 : 0.0;
  return k;
}

Histogram component_histogram(double time, std::span<const Eigen::Vector3d> velocity,
                              std::span<const Eigen::Vector3d> angular_velocity, int bins) {
  constexpr double range = 5.0;  // rms units: the tails beyond are below 6e-7 for a Gaussian
  Histogram h;
  h.time = time;
  h.bin_edges.resize(bins + 1);
  for (int b = 0; b <= bins; ++b) h.bin_edges[b] = -range + 2.0 * range * b / bins;
  auto fill = [&](std::span<const Eigen::Vector3d> x) {
    std::vector<double> density(bins, 0.0);
    if (x.empty()) return density;
    const Eigen::Vector3d mean = mean_of(x);
    Eigen::Vector3d var = Eigen::Vector3d::Zero();
    for (const auto& v : x) var += (v - mean).cwiseAbs2();
    var /= static_cast<double>(x.size());
    const double width = 2.0 * range / bins;
    const double weight = 1.0 / (3.0 * static_cast<double>(x.size()) * width);
    for (const auto& v : x)
      for (int a = 0; a < 3; ++a) {
        if (var[a] <= 0) continue;
        const double c = (v[a] - mean[a]) / std::sqrt(var[a]);
        const int b = static_cast<int>(std::floor((c + range) / width));
        if (b >= 0 && b < bins) density[b] += weight;
      }
    return density;
  };
  h.velocity_density = fill(velocity);
  h.angular_velocity_density = fill(angular_velocity);
  return h;
}

std::vector<double> sample_times(const RunSpec& run) {
  std::vector<double> t(run.samples);
  t[0] = 0.0;
  const int m = run.samples - 1;
  if (run.spacing == SampleSpacing::linear) {
    for (int k = 1; k <= m; ++k) t[k] = run.duration * k / m;
  } else {
    const double first = run.first_sample > 0 ? run.first_sample : run.duration * 1e-3;
    for (int k = 1; k <= m; ++k)
      t[k] = m == 1 ? run.duration : first * std::pow(run.duration / first, double(k - 1) / (m - 1));
  }
  t[m] = run.duration;  // exact, whatever pow's rounding
  return t;
}

Recorder::Recorder(const Scenario& s)
    : times_(sample_times(s.run)),
      snapshot_due_(times_.size(), 0),
      histogram_due_(times_.size(), 0),
      origin_(time_origin(s)),
      mass_(particle_masses(s)),
      moment_of_inertia_(particle_inertias(s)),
      histogram_bins_(s.output.histogram_bins),
      log_collisions_(s.output.collision_log) {
  series_.collision_log_recorded = log_collisions_;
  const std::size_t n = times_.size();
  if (s.output.snapshots == 1) snapshot_due_[n - 1] = 1;
  for (int k = 0; k < s.output.snapshots && s.output.snapshots > 1; ++k)
    snapshot_due_[static_cast<std::size_t>(std::llround(double(k) * (n - 1) / (s.output.snapshots - 1)))] = 1;
  for (double th : s.output.histogram_times) {
    const auto it = std::min_element(times_.begin(), times_.end(),
                                     [th](double a, double b) { return std::abs(a - th) < std::abs(b - th); });
    histogram_due_[it - times_.begin()] = 1;
  }
  for (double& t : times_) t += origin_;  // the engines' clock
}

Series Recorder::take() {
  Series s = std::move(series_);
  if (origin_ == 0.0) return s;
  const double pp = s.collisions_particle.empty() ? 0.0 : s.collisions_particle.front();
  const double wall = s.collisions_wall.empty() ? 0.0 : s.collisions_wall.front();
  const double work = s.drive_work.empty() ? 0.0 : s.drive_work.front();
  const double lost = s.dissipated_energy.empty() ? 0.0 : s.dissipated_energy.front();
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    s.time[k] -= origin_;
    s.collisions_particle[k] -= pp;
    s.collisions_wall[k] -= wall;
    s.drive_work[k] -= work;
    s.dissipated_energy[k] -= lost;
  }
  for (Histogram& h : s.histograms) h.time -= origin_;
  for (Snapshot& snap : s.snapshots) snap.time -= origin_;
  std::erase_if(s.collision_log, [&](const CollisionRecord& c) { return c.time < origin_; });
  for (CollisionRecord& c : s.collision_log) c.time -= origin_;
  return s;
}

bool Recorder::wants_positions() const { return !done() && snapshot_due_[next_]; }

void Recorder::record(std::int64_t step, std::span<const Eigen::Vector3d> position,
                      std::span<const Eigen::Vector3d> velocity, std::span<const Eigen::Vector3d> angular_velocity,
                      double particle_collisions, double wall_collisions, const EnergyLedger& ledger) {
  const double t = times_[next_];
  const KineticMoments k = kinetic_moments(velocity, angular_velocity, mass_, moment_of_inertia_);
  Series& s = series_;
  s.time.push_back(t);
  s.step.push_back(step);
  s.translational_energy_components.push_back(k.translational_energy_components);
  s.rotational_energy_components.push_back(k.rotational_energy_components);
  s.translational_energy.push_back(k.translational_energy_components.sum());
  s.rotational_energy.push_back(k.rotational_energy_components.sum());
  s.collisions_particle.push_back(particle_collisions);
  s.collisions_wall.push_back(wall_collisions);
  s.sonine_a20.push_back(k.sonine_a20);
  s.sonine_a02.push_back(k.sonine_a02);
  s.sonine_a11.push_back(k.sonine_a11);
  s.drive_work.push_back(ledger.drive_work);
  s.dissipated_energy.push_back(ledger.dissipated);
  if (histogram_due_[next_])
    s.histograms.push_back(component_histogram(t, velocity, angular_velocity, histogram_bins_));
  if (snapshot_due_[next_]) {
    Snapshot snap;
    snap.time = t;
    snap.step = step;
    snap.position.assign(position.begin(), position.end());
    snap.velocity.assign(velocity.begin(), velocity.end());
    snap.angular_velocity.assign(angular_velocity.begin(), angular_velocity.end());
    s.snapshots.push_back(std::move(snap));
  }
  ++next_;
}

std::vector<double> flatten(const std::vector<Eigen::Vector3d>& v) {
  std::vector<double> out;
  out.reserve(3 * v.size());
  for (const auto& x : v) out.insert(out.end(), {x[0], x[1], x[2]});
  return out;
}

std::vector<Eigen::Vector3d> unflatten(const std::vector<double>& v, std::size_t offset, std::size_t count) {
  std::vector<Eigen::Vector3d> out(count);
  for (std::size_t i = 0; i < count; ++i)
    out[i] = Eigen::Vector3d(v[offset + 3 * i], v[offset + 3 * i + 1], v[offset + 3 * i + 2]);
  return out;
}

namespace {

// An observable of a series sampled at every sample time: its name under observables/, its
// values (T, components) row-major and their unit.
struct Sampled {
  std::string name;
  std::vector<double> value;
  std::size_t components;
  std::string unit;
};

std::vector<Sampled> sampled_observables(const Series& s) {
  std::vector<Sampled> o = {{"translational_energy", s.translational_energy, 1, "J"},
                            {"rotational_energy", s.rotational_energy, 1, "J"},
                            {"translational_energy_components", flatten(s.translational_energy_components), 3, "J"},
                            {"rotational_energy_components", flatten(s.rotational_energy_components), 3, "J"},
                            {"collisions_particle", s.collisions_particle, 1, ""},
                            {"collisions_wall", s.collisions_wall, 1, ""}};
  if (!s.sonine_a20.empty()) {  // Maxwellian kinetic theory has none
    o.push_back({"sonine_a20", s.sonine_a20, 1, ""});
    o.push_back({"sonine_a02", s.sonine_a02, 1, ""});
    o.push_back({"sonine_a11", s.sonine_a11, 1, ""});
  }
  if (!s.drive_work.empty()) {  // the theory keeps no ledger
    o.push_back({"drive_work", s.drive_work, 1, "J"});
    o.push_back({"dissipated_energy", s.dissipated_energy, 1, "J"});
  }
  return o;
}

// The observables of a series, its histograms among them, under `group`.
void write_observables(h5md::Writer& out, const Series& s, const std::string& group) {
  for (const Sampled& o : sampled_observables(s))
    out.write_observable(o.name, s.step, s.time, o.value, o.components, o.unit, group);
  if (!s.histograms.empty()) {
    for (const char* which : {"velocity_histogram", "angular_velocity_histogram"}) {
      std::vector<std::int64_t> step;
      std::vector<double> time, value;
      for (const auto& h : s.histograms) {
        const auto it = std::find(s.time.begin(), s.time.end(), h.time);
        step.push_back(it == s.time.end() ? 0 : s.step[it - s.time.begin()]);
        time.push_back(h.time);
        const auto& d = std::string(which) == "velocity_histogram" ? h.velocity_density : h.angular_velocity_density;
        value.insert(value.end(), d.begin(), d.end());
      }
      out.write_observable(which, step, time, value, s.histograms.front().velocity_density.size(), "", group);
      out.write_dataset(group + "/" + which + "/bin_edges", s.histograms.front().bin_edges);
    }
  }
}

}  // namespace

SnapshotColumns snapshot_columns(const std::vector<Snapshot>& snapshots) {
  SnapshotColumns c;
  for (const Snapshot& snap : snapshots) {
    c.step.push_back(snap.step);
    c.time.push_back(snap.time);
    for (auto [dst, src] : {std::pair{&c.position, &snap.position},
                            {&c.velocity, &snap.velocity},
                            {&c.angular_velocity, &snap.angular_velocity}})
      for (const Eigen::Vector3d& v : *src) dst->insert(dst->end(), v.data(), v.data() + 3);
  }
  return c;
}

CollisionColumns collision_columns(const std::vector<CollisionRecord>& log) {
  CollisionColumns c;
  for (const CollisionRecord& r : log) {
    c.time.push_back(r.time);
    c.first.push_back(r.first);
    c.second.push_back(r.second);
  }
  return c;
}

void write_series(h5md::Writer& out, const Series& s, const Scenario& scenario) {
  out.write_box(scenario.box.size, scenario.box.boundary == Boundary::periodic);
  write_observables(out, s, "/observables");

  if (!s.snapshots.empty()) {
    const SnapshotColumns c = snapshot_columns(s.snapshots);
    const std::size_t n = s.snapshots.front().position.size();
    out.write_particle_series("position", c.step, c.time, c.position, n, "m");
    out.write_particle_series("velocity", c.step, c.time, c.velocity, n, "m s-1");
    out.write_particle_series("angular_velocity", c.step, c.time, c.angular_velocity, n, "rad s-1");
  }

  if (s.collision_log_recorded) {
    const CollisionColumns c = collision_columns(s.collision_log);
    out.write_dataset("/collisions/time", c.time, {}, "s");
    out.write_dataset("/collisions/first", c.first);
    out.write_dataset("/collisions/second", c.second);
    out.write_string_attribute("/collisions", "description",
                               "every collision in time order; second >= 0 is a particle, "
                               "second = -1 - w a wall w (0..5: -x, +x, -y, +y, -z, +z)");
  }
  out.write_parameters(scenario.resolved_toml);
}

std::vector<std::string> sampled_observable_names(const Series& series) {
  std::vector<std::string> names;
  for (Sampled& o : sampled_observables(series)) names.push_back(std::move(o.name));
  return names;
}

void write_ensemble(h5md::Writer& out, const std::vector<Series>& runs, const Scenario& scenario) {
  out.write_box(scenario.box.size, scenario.box.boundary == Boundary::periodic);
  for (std::size_t k = 0; k < runs.size(); ++k)
    write_observables(out, runs[k], fmt::format("/realizations/{}/observables", k));
  std::vector<std::vector<Sampled>> each;
  for (const Series& r : runs) each.push_back(sampled_observables(r));
  const std::vector<double>& time = runs.front().time;
  std::vector<std::int64_t> index(time.size());  // the realizations' own steps differ
  std::iota(index.begin(), index.end(), 0);
  for (std::size_t j = 0; j < each.front().size(); ++j) {
    std::vector<const std::vector<double>*> values;
    for (const auto& e : each) values.push_back(&e[j].value);
    const ensemble::Statistics st = ensemble::statistics(values);
    const Sampled& o = each.front()[j];
    out.write_observable(o.name, index, time, st.mean, o.components, o.unit);
    const std::vector<std::size_t> dims =
        o.components > 1 ? std::vector<std::size_t>{time.size(), o.components} : std::vector<std::size_t>{};
    out.write_dataset("/observables/" + o.name + "/standard_error", st.standard_error, dims, o.unit);
  }
  out.write_double_attribute("/observables", "realizations", static_cast<double>(runs.size()));
  out.write_parameters(scenario.resolved_toml);
}

void pack_series(ensemble::Packer& p, const Series& s) {
  for (const auto* v :
       {&s.time, &s.translational_energy, &s.rotational_energy, &s.collisions_particle, &s.collisions_wall,
        &s.sonine_a20, &s.sonine_a02, &s.sonine_a11, &s.drive_work, &s.dissipated_energy})
    p.put(*v);
  p.put(s.step);
  p.put(flatten(s.translational_energy_components));
  p.put(flatten(s.rotational_energy_components));
  p.put<std::uint64_t>(s.histograms.size());
  for (const Histogram& h : s.histograms) {
    p.put(h.time);
    p.put(h.bin_edges);
    p.put(h.velocity_density);
    p.put(h.angular_velocity_density);
  }
  p.put<std::uint64_t>(s.snapshots.size());
  for (const Snapshot& snap : s.snapshots) {
    p.put(snap.time);
    p.put(snap.step);
    for (const auto* v : {&snap.position, &snap.velocity, &snap.angular_velocity}) p.put(flatten(*v));
  }
  p.put(s.collision_log);
  p.put<char>(s.collision_log_recorded);
}

namespace {
std::vector<Eigen::Vector3d> unpack_vectors(ensemble::Unpacker& u) {
  const std::vector<double> flat = u.get_vector<double>();
  return unflatten(flat, 0, flat.size() / 3);
}
}  // namespace

Series unpack_series(ensemble::Unpacker& u) {
  Series s;
  for (auto* v : {&s.time, &s.translational_energy, &s.rotational_energy, &s.collisions_particle, &s.collisions_wall,
                  &s.sonine_a20, &s.sonine_a02, &s.sonine_a11, &s.drive_work, &s.dissipated_energy})
    *v = u.get_vector<double>();
  s.step = u.get_vector<std::int64_t>();
  s.translational_energy_components = unpack_vectors(u);
  s.rotational_energy_components = unpack_vectors(u);
  s.histograms.resize(u.get<std::uint64_t>());
  for (Histogram& h : s.histograms) {
    h.time = u.get<double>();
    h.bin_edges = u.get_vector<double>();
    h.velocity_density = u.get_vector<double>();
    h.angular_velocity_density = u.get_vector<double>();
  }
  s.snapshots.resize(u.get<std::uint64_t>());
  for (Snapshot& snap : s.snapshots) {
    snap.time = u.get<double>();
    snap.step = u.get<std::int64_t>();
    for (auto* v : {&snap.position, &snap.velocity, &snap.angular_velocity}) *v = unpack_vectors(u);
  }
  s.collision_log = u.get_vector<CollisionRecord>();
  s.collision_log_recorded = u.get<char>() != 0;
  return s;
}

}  // namespace roughgas

namespace roughgas {

void Recorder::resume(Series recorded, const std::string& checkpoint) {
  auto corrupt = [&](const std::string& what) {
    throw InputError(fmt::format("checkpoint '{}' is corrupt: {}", checkpoint, what));
  };
  const Series& s = recorded;
  const std::size_t k = s.time.size();
  if (k > times_.size() || !std::equal(s.time.begin(), s.time.end(), times_.begin()))
    corrupt(fmt::format("its {} sample times are not the first of the scenario's {}", k, times_.size()));
  for (const std::size_t size :
       {s.step.size(), s.translational_energy.size(), s.rotational_energy.size(),
        s.translational_energy_components.size(), s.rotational_energy_components.size(), s.collisions_particle.size(),
        s.collisions_wall.size(), s.sonine_a20.size(), s.sonine_a02.size(), s.sonine_a11.size(), s.drive_work.size(),
        s.dissipated_energy.size()})
    if (size != k) corrupt(fmt::format("an observable holds {} values for its {} samples", size, k));
  const auto due = [&](const std::vector<char>& flags) {
    return static_cast<std::size_t>(std::count(flags.begin(), flags.begin() + static_cast<std::ptrdiff_t>(k), 1));
  };
  const std::size_t bins = static_cast<std::size_t>(histogram_bins_);
  if (s.histograms.size() != due(histogram_due_) ||
      std::any_of(s.histograms.begin(), s.histograms.end(), [&](const Histogram& h) {
        return h.velocity_density.size() != bins || h.angular_velocity_density.size() != bins;
      }))
    corrupt(fmt::format("its histograms are not the {} of {} bins due by its last sample", due(histogram_due_), bins));
  const std::size_t n = mass_.size();
  if (s.snapshots.size() != due(snapshot_due_) ||
      std::any_of(s.snapshots.begin(), s.snapshots.end(),
                  [&](const Snapshot& snap) { return snap.position.size() != n; }))
    corrupt(fmt::format("its snapshots are not the {} of {} spheres due by its last sample", due(snapshot_due_), n));
  if (s.collision_log_recorded != log_collisions_)
    corrupt(fmt::format("its collision log is {} where output.collision_log = {}",
                        s.collision_log_recorded ? "present" : "absent", log_collisions_));
  const std::int64_t last = static_cast<std::int64_t>(n) - 1;
  for (const CollisionRecord& c : s.collision_log)
    if (c.first < 0 || c.first > last || c.second < -6 || c.second > last)
      corrupt(fmt::format("a collision names partners {} and {}: allowed spheres 0 to {} and walls -1 to -6", c.first,
                          c.second, last));
  next_ = k;
  series_ = std::move(recorded);
}

Series read_series(const std::string& file) {
  auto malformed = [&](const std::string& what) { throw InputError(fmt::format("HDF5 file '{}': {}", file, what)); };
  Series s;
  const h5md::Observable e_t = h5md::read_observable(file, "translational_energy");
  const std::size_t n = e_t.time.size();
  s.time = e_t.time;
  s.step = e_t.step;
  s.translational_energy = e_t.value;
  // Another observable of the samples of translational_energy, `components` values each.
  auto values = [&](const std::string& name, std::size_t components) {
    const h5md::Observable o = h5md::read_observable(file, name);
    if (o.time.size() != n || o.components != components)
      malformed(fmt::format("observable '{}' holds {} samples of {} values, expected {} of {}", name, o.time.size(),
                            o.components, n, components));
    return o.value;
  };
  s.rotational_energy = values("rotational_energy", 1);
  s.translational_energy_components = unflatten(values("translational_energy_components", 3), 0, n);
  s.rotational_energy_components = unflatten(values("rotational_energy_components", 3), 0, n);
  s.collisions_particle = values("collisions_particle", 1);
  s.collisions_wall = values("collisions_wall", 1);
  if (h5md::has_object(file, "/observables/sonine_a20")) {
    s.sonine_a20 = values("sonine_a20", 1);
    s.sonine_a02 = values("sonine_a02", 1);
    s.sonine_a11 = values("sonine_a11", 1);
  }
  if (h5md::has_object(file, "/observables/drive_work")) {
    s.drive_work = values("drive_work", 1);
    s.dissipated_energy = values("dissipated_energy", 1);
  }
  if (h5md::has_object(file, "/observables/velocity_histogram")) {
    const h5md::Observable v = h5md::read_observable(file, "velocity_histogram");
    const h5md::Observable w = h5md::read_observable(file, "angular_velocity_histogram");
    const std::vector<double> edges = h5md::read_double_dataset(file, "/observables/velocity_histogram/bin_edges");
    const std::size_t bins = v.components;
    if (w.time.size() != v.time.size() || w.components != bins || edges.size() != bins + 1)
      malformed(
          fmt::format("the velocity histograms ({} of {} bins), the angular velocity histograms ({} of {}) and "
                      "the {} bin edges do not match",
                      v.time.size(), bins, w.time.size(), w.components, edges.size()));
    for (std::size_t k = 0; k < v.time.size(); ++k) {
      Histogram h;
      h.time = v.time[k];
      h.bin_edges = edges;
      h.velocity_density.assign(v.value.begin() + k * bins, v.value.begin() + (k + 1) * bins);
      h.angular_velocity_density.assign(w.value.begin() + k * bins, w.value.begin() + (k + 1) * bins);
      s.histograms.push_back(std::move(h));
    }
  }
  if (h5md::has_object(file, "/particles/all/position")) {
    std::vector<std::size_t> dims;
    const auto pos = h5md::read_double_dataset(file, "/particles/all/position/value", &dims);
    const auto vel = h5md::read_double_dataset(file, "/particles/all/velocity/value");
    const auto spin = h5md::read_double_dataset(file, "/particles/all/angular_velocity/value");
    const auto time = h5md::read_double_dataset(file, "/particles/all/position/time");
    const auto step = h5md::read_integer_dataset(file, "/particles/all/position/step");
    if (dims.size() != 3 || dims[0] != time.size() || dims[2] != 3 || step.size() != time.size() ||
        vel.size() != pos.size() || spin.size() != pos.size())
      malformed("the snapshots' positions, velocities, angular velocities, times and steps do not match");
    const std::size_t particles = dims[1];
    for (std::size_t k = 0; k < time.size(); ++k) {
      Snapshot snap;
      snap.time = time[k];
      snap.step = step[k];
      snap.position = unflatten(pos, 3 * particles * k, particles);
      snap.velocity = unflatten(vel, 3 * particles * k, particles);
      snap.angular_velocity = unflatten(spin, 3 * particles * k, particles);
      s.snapshots.push_back(std::move(snap));
    }
  }
  if (h5md::has_object(file, "/collisions/time")) {
    s.collision_log_recorded = true;
    const auto time = h5md::read_double_dataset(file, "/collisions/time");
    const auto first = h5md::read_integer_dataset(file, "/collisions/first");
    const auto second = h5md::read_integer_dataset(file, "/collisions/second");
    if (first.size() != time.size() || second.size() != time.size())
      malformed(fmt::format("the collision log holds {} times, {} first and {} second partners", time.size(),
                            first.size(), second.size()));
    constexpr auto kLow = std::numeric_limits<std::int32_t>::min(), kHigh = std::numeric_limits<std::int32_t>::max();
    for (std::size_t k = 0; k < time.size(); ++k) {
      if (first[k] < kLow || first[k] > kHigh || second[k] < kLow || second[k] > kHigh)
        malformed(fmt::format("collision {} names partners {} and {}: allowed 32-bit indices", k, first[k], second[k]));
      s.collision_log.push_back({time[k], static_cast<std::int32_t>(first[k]), static_cast<std::int32_t>(second[k])});
    }
  }
  return s;
}

}  // namespace roughgas
