// The models' results as NumPy arrays: a run's Series (the arrays over its vectors' memory where
// the Series holds one vector per observable) and an ensemble's means and standard errors.
#include <pybind11/stl.h>

#include "compare/intervals.hpp"
#include "python/binding.hpp"

namespace roughgas::python {

namespace {

py::object namespace_of(py::dict fields) { return py::module_::import("types").attr("SimpleNamespace")(**fields); }

py::ssize_t ssize(std::size_t n) { return static_cast<py::ssize_t>(n); }

// The histograms as the H5MD file holds them: time (H), bin_edges (B + 1), densities (H, B).
py::object histograms_of(std::vector<Histogram>&& histograms) {
  if (histograms.empty()) return py::none();
  const std::size_t bins = histograms.front().velocity_density.size();
  std::vector<double> time, velocity, spin;
  for (const Histogram& h : histograms) {
    time.push_back(h.time);
    velocity.insert(velocity.end(), h.velocity_density.begin(), h.velocity_density.end());
    spin.insert(spin.end(), h.angular_velocity_density.begin(), h.angular_velocity_density.end());
  }
  py::dict f;
  f["time"] = owning_array(std::move(time));
  f["bin_edges"] = owning_array(std::move(histograms.front().bin_edges));
  f["velocity_density"] = owning_array(std::move(velocity), {ssize(histograms.size()), ssize(bins)});
  f["angular_velocity_density"] = owning_array(std::move(spin), {ssize(histograms.size()), ssize(bins)});
  return namespace_of(f);
}

// The snapshots as particles/all/ holds them: time and step (S), position, velocity and
// angular_velocity (S, N, 3).
py::object snapshots_of(const std::vector<Snapshot>& snapshots) {
  if (snapshots.empty()) return py::none();
  SnapshotColumns c = snapshot_columns(snapshots);
  const std::vector<py::ssize_t> shape = {ssize(snapshots.size()), ssize(snapshots.front().position.size()), 3};
  py::dict f;
  f["time"] = owning_array(std::move(c.time));
  f["step"] = owning_array(std::move(c.step));
  f["position"] = owning_array(std::move(c.position), shape);
  f["velocity"] = owning_array(std::move(c.velocity), shape);
  f["angular_velocity"] = owning_array(std::move(c.angular_velocity), shape);
  return namespace_of(f);
}

// The collision log as /collisions/ holds it: time, first, second (-1 - w for wall w).
py::object collisions_of(const Series& s) {
  if (!s.collision_log_recorded) return py::none();
  CollisionColumns c = collision_columns(s.collision_log);
  py::dict f;
  f["time"] = owning_array(std::move(c.time));
  f["first"] = owning_array(std::move(c.first));
  f["second"] = owning_array(std::move(c.second));
  return namespace_of(f);
}

py::dict named_arrays(std::map<std::string, std::vector<double>>&& named) {
  py::dict d;
  for (auto& [name, values] : named) d[py::str(name)] = owning_array(std::move(values));
  return d;
}

}  // namespace

py::object series_result(Series&& s, const Scenario& scenario) {
  py::dict f;
  // The intervals of compare's selection (compare.interval_*; every particle by default).
  f["collision_intervals"] = owning_array(compare::collision_intervals(
      compare::particle_collisions(s.collision_log), scenario.particles.count, compare::interval_selection(scenario)));
  f["collisions"] = collisions_of(s);
  f["time"] = owning_array(std::move(s.time));
  f["step"] = owning_array(std::move(s.step));
  f["translational_energy"] = owning_array(std::move(s.translational_energy));
  f["rotational_energy"] = owning_array(std::move(s.rotational_energy));
  f["translational_energy_components"] = owning_array(std::move(s.translational_energy_components));
  f["rotational_energy_components"] = owning_array(std::move(s.rotational_energy_components));
  f["collisions_particle"] = owning_array(std::move(s.collisions_particle));
  f["collisions_wall"] = owning_array(std::move(s.collisions_wall));
  f["sonine_a20"] = owning_array(std::move(s.sonine_a20));
  f["sonine_a02"] = owning_array(std::move(s.sonine_a02));
  f["sonine_a11"] = owning_array(std::move(s.sonine_a11));
  f["drive_work"] = owning_array(std::move(s.drive_work));
  f["dissipated_energy"] = owning_array(std::move(s.dissipated_energy));
  f["histograms"] = histograms_of(std::move(s.histograms));
  f["snapshots"] = snapshots_of(s.snapshots);
  return namespace_of(f);
}

py::object ensemble_result(compare::ModelResult&& r) {
  py::dict f;
  f["model"] = model_name(r.model);
  f["realizations"] = r.realizations;
  f["time"] = owning_array(std::move(r.time));
  f["mean"] = named_arrays(std::move(r.mean));
  f["standard_error"] = named_arrays(std::move(r.standard_error));
  f["collision_intervals"] = owning_array(std::move(r.collision_intervals));
  f["wall_seconds"] = r.wall_seconds;
  return namespace_of(f);
}

}  // namespace roughgas::python
