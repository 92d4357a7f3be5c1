#include "lammps/import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/h5md.hpp"
#include "core/model.hpp"
#include "core/species.hpp"
#include "lammps/deck.hpp"

namespace roughgas::lammps {

namespace {

// One snapshot of a LAMMPS text dump: its step and, per atom in id order, the columns after id.
struct Frame {
  long step = 0;
  std::vector<int> id;  // from 0 (LAMMPS's id - 1)
  std::vector<std::vector<double>> columns;
};

[[noreturn]] void malformed(const std::string& path, const std::string& what) {
  throw InputError(fmt::format("{}: {}: not a dump the exported deck writes", path, what));
}

// The frames of a dump whose atoms carry `columns` (as "ITEM: ATOMS id <columns>" names them).
std::vector<Frame> read_dump(const std::string& path, const std::string& columns) {
  std::istringstream in(read_text_file(path, "LAMMPS dump"));
  std::vector<Frame> frames;
  const std::size_t width = std::count(columns.begin(), columns.end(), ' ') + 1;
  std::string line;
  while (std::getline(in, line)) {
    if (line != "ITEM: TIMESTEP") malformed(path, fmt::format("'{}' where ITEM: TIMESTEP was due", line));
    Frame f;
    std::size_t atoms = 0;
    if (!(in >> f.step) || !std::getline(in, line) || !std::getline(in, line) || !(in >> atoms))
      malformed(path, "a frame without its step and atom count");
    for (int k = 0; k < 5; ++k) std::getline(in, line);  // the count's line end, the box's four lines
    if (!std::getline(in, line) || line != "ITEM: ATOMS id " + columns)
      malformed(path, fmt::format("'{}' where ITEM: ATOMS id {} was due", line, columns));
    for (std::size_t a = 0; a < atoms; ++a) {
      int id = 0;
      std::vector<double> row(width);
      if (!(in >> id)) malformed(path, fmt::format("frame of step {} ends after {} atoms of {}", f.step, a, atoms));
      for (double& v : row)
        if (!(in >> v)) malformed(path, fmt::format("atom {} of step {} has too few columns", id, f.step));
      f.id.push_back(id - 1);
      f.columns.push_back(std::move(row));
    }
    if (atoms > 0) std::getline(in, line);  // the last atom's line end
    frames.push_back(std::move(f));
  }
  return frames;
}

// The key of a touching pair (i < j) or of sphere i at wall w (second = -1 - w).
using ContactKey = std::pair<int, int>;

// What touches in one frame of the contacts' dump, at time t: pairs closer than a diameter (the
// minimum image in a periodic box), spheres within a radius of a wall where it stands then
// (core/drive.hpp).
std::set<ContactKey> touching(const Frame& f, const Scenario& s, double t) {
  const double d = s.particles.diameter, r = s.particles.radius();
  const Eigen::Vector3d& box = s.box.size;
  const bool periodic = s.box.boundary == Boundary::periodic;
  const std::array<WallMotion, 6> motion = wall_motions(s);
  std::array<double, 6> wall{};
  for (int w = 0; w < 6; ++w) wall[w] = wall_coordinate(box, w, motion[w], t);
  std::set<ContactKey> out;
  auto position = [&](std::size_t k) { return Eigen::Vector3d(f.columns[k][0], f.columns[k][1], f.columns[k][2]); };
  for (std::size_t a = 0; a < f.id.size(); ++a) {
    const Eigen::Vector3d x = position(a);
    for (int axis = 0; axis < 3 && !periodic; ++axis) {
      if (x[axis] < wall[2 * axis] + r) out.insert({f.id[a], -1 - 2 * axis});
      if (x[axis] > wall[2 * axis + 1] - r) out.insert({f.id[a], -2 - 2 * axis});
    }
    for (std::size_t b = a + 1; b < f.id.size(); ++b) {
      Eigen::Vector3d dr = position(b) - x;
      if (periodic) dr -= (dr.array() / box.array()).round().matrix().cwiseProduct(box);
      if (dr.norm() < d) out.insert(std::minmax(f.id[a], f.id[b]));
    }
  }
  return out;
}

// Every collision, at the first sample of its contact in the dump, in time order.
std::vector<CollisionRecord> collisions(const std::vector<Frame>& frames, const Scenario& s, double dt) {
  std::vector<CollisionRecord> out;
  std::set<ContactKey> before;
  for (const Frame& f : frames) {
    std::set<ContactKey> now = touching(f, s, f.step * dt);
    for (const ContactKey& c : now)
      if (!before.contains(c)) out.push_back({f.step * dt, c.first, c.second});
    before = std::move(now);
  }
  return out;
}

std::map<std::string, std::string> export_values(const std::string& folder) {
  const std::string path = (std::filesystem::path(folder) / kExportFile).string();
  std::istringstream in(read_text_file(path, "the export's record"));
  std::map<std::string, std::string> out;
  for (std::string key, value; in >> key >> value;) out[key] = value;
  if (!out.contains("time_step")) malformed(path, "no time_step");
  return out;
}

std::vector<Eigen::Vector3d> column_vectors(const Frame& f, int first) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& row : f.columns) out.emplace_back(row[first], row[first + 1], row[first + 2]);
  return out;
}

}  // namespace

Imported import_run(const std::string& folder) {
  namespace fs = std::filesystem;
  const std::string scenario_path = (fs::path(folder) / kScenarioFile).string();
  const std::map<std::string, std::string> exported = export_values(folder);
  Imported out{parse_scenario(read_text_file(scenario_path, "the exported scenario"), scenario_path),
               {},
               std::stod(exported.at("time_step"))};
  const long first = exported.contains("first_step") ? std::stol(exported.at("first_step")) : 0;
  Scenario& s = out.scenario;
  // LAMMPS's spheres are solid: I = (2/5) m R^2 of each kind.
  const double r2 = s.particles.radius() * s.particles.radius();
  s.particles.moment_of_inertia = 0.4 * s.particles.mass * r2;
  for (SpeciesSpec& k : s.species) k.moment_of_inertia = 0.4 * k.mass * r2;
  const std::string samples_path = (fs::path(folder) / kSamplesFile).string();
  std::vector<Frame> samples = read_dump(samples_path, "x y z vx vy vz omegax omegay omegaz");
  std::vector<Frame> contacts = read_dump((fs::path(folder) / kContactsFile).string(), "x y z");
  for (auto* frames : {&samples, &contacts})
    for (Frame& f : *frames) f.step -= first;  // the DEM's steps
  const std::vector<CollisionRecord> log = collisions(contacts, s, out.time_step);
  std::map<long, const Frame*> by_step;
  for (const Frame& f : samples) by_step[f.step] = &f;
  Recorder recorder(s);
  const double n = s.particles.count;
  std::size_t logged = 0, pairs = 0, walls = 0;
  while (!recorder.done()) {
    const long step = sample_step(recorder.next_time(), out.time_step);
    const auto it = by_step.find(step);
    if (it == by_step.end() || it->second->id.size() != static_cast<std::size_t>(s.particles.count))
      malformed(samples_path,
                fmt::format("no frame of all {} spheres at step {} (t = {} s)", n, step + first, recorder.next_time()));
    for (; logged < log.size() && log[logged].time <= step * out.time_step + 0.5 * out.time_step; ++logged)
      ++(log[logged].second >= 0 ? pairs : walls);
    const Frame& f = *it->second;
    recorder.record(step, recorder.wants_positions() ? column_vectors(f, 0) : std::vector<Eigen::Vector3d>{},
                    column_vectors(f, 3), column_vectors(f, 6), 2.0 * pairs / n, walls / n, {});
  }
  for (const CollisionRecord& c : log) recorder.log_collision(c);
  out.series = recorder.take();
  out.series.drive_work.clear();
  out.series.dissipated_energy.clear();
  return out;
}

void write_import(const std::string& folder, const std::string& output) {
  const Imported run = import_run(folder);
  h5md::Writer writer(output);
  write_series(writer, run.series, run.scenario);
  writer.write_string_attribute("/parameters", "model", model_name(Model::lammps));
  writer.write_double_attribute("/parameters", "time_step", run.time_step);
  writer.commit();
}

}  // namespace roughgas::lammps
