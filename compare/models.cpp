#include "compare/models.hpp"

#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "core/drive.hpp"
#include "core/error.hpp"
#include "dem/engine.hpp"
#include "dem/impact.hpp"
#include "edmd/engine.hpp"
#include "kinetic_theory/box_model.hpp"
#include "lammps/run.hpp"
#include "sensors/collisions.hpp"
#include "sensors/sensor_model.hpp"

namespace roughgas::compare {

namespace {

// The driven walls' work ([drive]), where they did any.
std::string drive_work(double work) {
  return work != 0.0 ? fmt::format("work of the driven walls on all spheres {:.4g} J\n", work) : "";
}

std::string edmd_statistics(const edmd::Statistics& st, double wall_seconds) {
  return fmt::format(
      "events {} (pair {}, wall {}, cell crossings {}, stale {}, elastic by collapse protection {})\n"
      "{}wall-clock {:.3f} s, {:.3g} events/s\n",
      st.events, st.pair_collisions, st.wall_collisions, st.cell_crossings, st.stale_events,
      st.elastic_by_collapse_protection, drive_work(st.drive_work), wall_seconds,
      wall_seconds > 0 ? st.events / wall_seconds : 0.0);
}

ModelRun run_edmd(const Scenario& s, const RunRequest& request) {
  edmd::Statistics stats;
  ModelRun out;
  out.series = edmd::run(s, request.realization, request.show_progress, &stats, request.checkpoint);
  out.statistics = [stats](double wall) { return edmd_statistics(stats, wall); };
  return out;
}

std::string dem_statistics(const dem::Statistics& st, double time_step_safety, int particles, double wall) {
  return fmt::format(
      "time step {:.3g} s ({:.3g} of the Hertz contact time {:.3g} s at {:.3g} m/s), {} steps, "
      "contacts: pair {}, wall {}\n"
      "{}wall-clock {:.3f} s, {:.3g} particle-steps/s\n",
      st.time_step, time_step_safety, st.contact_time, st.design_impact_speed, st.steps, st.pair_contacts,
      st.wall_contacts, drive_work(st.drive_work), wall, wall > 0 ? st.steps * double(particles) / wall : 0.0);
}

std::vector<ParticleCollision> detected_collisions(const Scenario& s, std::uint64_t realization,
                                                   const std::vector<dem::SensorTrack>& tracks) {
  std::vector<ParticleCollision> out;
  const double origin = time_origin(s);  // the sensors' clock is the engine's; the samples start at run.origin
  for (const dem::SensorTrack& track : tracks)
    for (const sensors::Collision& c :
         sensors::detect_collisions(sensors::emulated_log(s, realization, track), sensors::DetectorOptions{}))
      if (c.time >= origin) out.push_back({c.time - origin, track.particle});
  return out;
}

ModelRun run_dem(const Scenario& s, const RunRequest& request) {
  auto output =
      std::make_shared<dem::Output>(dem::run(s, request.realization, request.show_progress, request.checkpoint));
  ModelRun out;
  out.series = std::move(output->series);
  out.write_extras = [output](h5md::Writer& writer) { dem::write_extras(writer, *output); };
  out.statistics = [stats = output->statistics, safety = s.dem.time_step_safety, n = s.particles.count](double wall) {
    return dem_statistics(stats, safety, n, wall);
  };
  if (!output->sensors.empty())
    out.sensor_collisions = [output, scenario = std::make_shared<const Scenario>(s), k = request.realization] {
      return detected_collisions(*scenario, k, output->sensors);
    };
  return out;
}

// The DEM's contacts and initial state through LAMMPS, in a temporary folder (lammps/run.hpp).
ModelRun run_lammps(const Scenario& s, const RunRequest& request) {
  const lammps::Imported imported = lammps::run_deck(lammps::export_deck(s, request.realization));
  ModelRun out;
  out.series = imported.series;
  out.statistics = [dt = imported.time_step, duration = s.run.duration](double wall) {
    return fmt::format("LAMMPS's lmp: time step {:.3g} s, {:.0f} steps, wall-clock {:.3f} s\n", dt, duration / dt,
                       wall);
  };
  return out;
}

std::string homogeneous_cooling_text(const Scenario& scenario) {
  const auto h = kinetic_theory::BoxModel(scenario).homogeneous_cooling();
  if (std::isfinite(h.ratio))
    return fmt::format(
        "homogeneous cooling: T_r/T_t -> {:.4f}, tau = {:.4g} s, N_pp = {:.3f} ln(1 + t/tau), "
        "N_wall = {:.3f} ln(1 + t/tau){}\n",
        h.ratio, h.haff_time, h.pair_collision_coefficient, h.wall_collision_coefficient,
        h.spin_freezes ? " (spins also freeze from large T_r/T_t: bistable)" : "");
  return fmt::format("homogeneous cooling: no finite T_r/T_t; {}\n",
                     h.spin_freezes ? "spins freeze (T_r/T_t grows without bound)" : "no fixed point found");
}

// The theory of the contact law the scenario declares: under [theory] dem_contact_face the DEM
// contact's beta(chi), measured by single impacts.
ModelRun run_theory(const Scenario& s, const RunRequest&) {
  auto faced = std::make_shared<const Scenario>(dem::with_dem_contact_face(s));
  ModelRun out;
  out.series = kinetic_theory::run(*faced);
  out.statistics = [faced](double wall) {
    return homogeneous_cooling_text(*faced) + fmt::format("wall-clock {:.3f} s\n", wall);
  };
  return out;
}

// The theory's balance of drive and dissipation, solved from the run's last state (on the way to
// it when the run is long enough), with the contact law run_theory integrates.
SteadyState theory_steady_state(const Scenario& s, const std::vector<Series>& runs) {
  const Series& r = runs.front();
  const kinetic_theory::BoxModel model(dem::with_dem_contact_face(s));
  const double steady = time_origin(s) + s.compare.steady_window_start(s.run.duration);
  return balance_steady_state(
      s, model.steady_state(steady, 2.0 / 3.0 * r.translational_energy.back(), 2.0 / 3.0 * r.rotational_energy.back()));
}

}  // namespace

const std::vector<ModelRunner>& model_runners() {
  static const std::vector<ModelRunner> runners = {
      {Model::edmd, run_edmd, edmd::ignored_keys, measure_steady_state},
      {Model::dem, run_dem, dem::ignored_keys, measure_steady_state},
      {Model::theory, run_theory, kinetic_theory::ignored_keys, theory_steady_state},
      {Model::lammps, run_lammps, dem::ignored_keys, measure_steady_state},
  };
  return runners;
}

const ModelRunner& model_runner(Model model) {
  for (const auto& r : model_runners())
    if (r.model == model) return r;
  throw InputError(fmt::format("model {} has no runner", model));
}

}  // namespace roughgas::compare
