// The DEM's watchdogs (Simulation::watch, core/watchdog.hpp), each seen on a state that has what
// it looks for: a corrupted checkpoint, impacts far faster than the time step was designed for;
// none on the scenarios' own runs; and a time step the clock cannot resolve refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/checkpoint.hpp"
#include "core/initial_state.hpp"
#include "core/watchdog.hpp"
#include "dem/engine.hpp"
#include "tests/checkpoint_support.hpp"

using namespace roughgas;
using roughgas::testing::corrupt_checkpoint;

namespace {

Scenario scenario(const std::string& name, std::vector<std::string> overrides = {}) {
  overrides.push_back("run.duration=1");
  if (name == "drop57") overrides.push_back("output.histogram_times=[]");
  if (name != "drop57") overrides.push_back("compare.steady_start=0.5");
  if (name == "parabolic120") overrides.push_back("compare.interval_window=[0.2, 0.8]");
  return load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/" + name + ".toml", overrides);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The state and samples of `s` at t = 0.1 s in a checkpoint, as --checkpoint writes them.
std::string checkpoint_at_a_tenth(const std::string& name, const Scenario& s) {
  const std::string file = std::string(ROUGHGAS_BINARY_DIR) + "/tests/" + name + ".h5";
  std::remove(file.c_str());
  const std::uint64_t seed = realization_seed(s.initial.seed, 0);
  dem::Simulation sim(s, initial_state(s, seed), seed);
  Recorder recorder(s);
  sim.run(0.1, &recorder);
  CheckpointOptions options;
  options.path = file;
  CheckpointWriter(options).write(sim, recorder, s);
  return file;
}

// Resumes from `file` with a check after every `steps` steps: the alarm (or "none").
std::string resumed_alarm(const Scenario& s, const std::string& file, int steps, std::size_t* samples = nullptr) {
  CheckpointOptions resume;
  resume.resume = file;
  resume.work_per_slice = static_cast<std::uint64_t>(steps * s.particles.count);
  try {
    dem::run(s, 0, false, resume);
  } catch (const WatchdogAlarm& alarm) {
    if (samples) *samples = alarm.samples().time.size();
    return alarm.what();
  }
  return "none";
}

}  // namespace

// A velocity NaN from the start (a checkpoint refuses one, so it is set in the initial state):
// the check after the first slice, at t = 0.1 s, names the sphere, and the alarm carries the
// samples so far.
TEST(DemWatchdog, ANonFiniteVelocityStopsTheRunWithTheSamplesSoFar) {
  const Scenario s = scenario("drop57");
  const std::uint64_t seed = realization_seed(s.initial.seed, 0);
  ParticleState state = initial_state(s, seed);
  state.velocity[9].z() = std::nan("");
  dem::Simulation sim(s, state, seed);
  Recorder recorder(s);
  sim.run(0.1, &recorder);
  try {
    check_watchdogs(sim, recorder);
    FAIL() << "no alarm";
  } catch (const WatchdogAlarm& alarm) {
    const std::string seen = alarm.what();
    const std::string lead = "dem: non-finite positions, velocities or spins at t = ";
    ASSERT_TRUE(contains(seen, lead)) << seen;
    EXPECT_NEAR(std::stod(seen.substr(seen.find(lead) + lead.size())), 0.1, sim.time_step()) << seen;
    EXPECT_TRUE(contains(seen, "(particle 9: x = (")) << seen;
    EXPECT_GT(alarm.samples().time.size(), 1u);
    EXPECT_LT(alarm.samples().time.size(), static_cast<std::size_t>(s.run.samples));
  }
}

// A force of 10^4 N on sphere 7 in a checkpoint (the forces of the last step, which the next
// step's first half kick applies): energy the ledger does not hold, seen within a step.
TEST(DemWatchdog, EnergyFromACorruptedForceIsSeen) {
  const Scenario s = scenario("drop57");
  const std::string file = checkpoint_at_a_tenth("dem_watchdog_force", s);
  corrupt_checkpoint(file, "/checkpoint/dem/force", 3 * 7, 1e4);
  const std::string seen = resumed_alarm(s, file, 1);
  EXPECT_TRUE(contains(seen, "dem: the kinetic energy rose from ")) << seen;
  EXPECT_TRUE(contains(seen, "the most energetic sphere is particle 7 (")) << seen;
}

// parabolic120's drive heats spheres nearly at rest to the walls' 0.63 m/s; with the design speed
// set to the fastest sphere's at the start, 0.07 m/s, its impacts overlap far deeper than the
// time step was designed for. At the derived design speed (four times the walls') they do not.
TEST(DemWatchdog, ImpactsFasterThanTheDesignSpeedAreSeen) {
  CheckpointOptions often;
  often.work_per_slice = 10 * 120;
  try {
    dem::run(scenario("parabolic120", {"dem.max_impact_speed=0.07"}), 0, false, often);
    FAIL() << "no alarm";
  } catch (const WatchdogAlarm& alarm) {
    const std::string seen = alarm.what();
    EXPECT_TRUE(contains(seen, "dem: particle ")) << seen;
    EXPECT_TRUE(contains(seen, "deeper than 4 times the ")) << seen;
    EXPECT_TRUE(contains(seen, " of an impact at the design speed 0.07 m/s")) << seen;
    EXPECT_FALSE(alarm.samples().time.empty());
  }
  EXPECT_NO_THROW(dem::run(scenario("parabolic120"), 0, false, often));
}

// A time step below 2^-40 of the run's end (a Young's modulus of 10^40 Pa) is refused: the clock
// could not resolve it.
TEST(DemWatchdog, ATimeStepTheClockCannotResolveIsRefused) {
  try {
    dem::run(scenario("drop57", {"contact.youngs_modulus=1e40", "wall.youngs_modulus=1e40"}), 0);
    FAIL() << "not refused";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), "below 2^-40 of the run's end at 1 s")) << e.what();
  }
}

// e = 0 at the spheres and the walls (the dashpot's damping ratio is that of e = 1e-12, 0.99):
// the run ends, checked every 10 steps, and the gas has lost most of its energy.
TEST(DemWatchdog, ZeroRestitutionRunsToTheEnd) {
  const Scenario s = scenario("drop57", {"contact.normal_restitution=0", "wall.normal_restitution=0"});
  CheckpointOptions often;
  often.work_per_slice = 10 * 57;
  const dem::Output out = dem::run(s, 0, false, often);
  ASSERT_EQ(out.series.time.size(), static_cast<std::size_t>(s.run.samples));
  const double first = out.series.translational_energy.front() + out.series.rotational_energy.front();
  const double last = out.series.translational_energy.back() + out.series.rotational_energy.back();
  EXPECT_LT(last, 0.8 * first);
  EXPECT_GT(last, 0.0);
}

// The scenarios' own runs, checked every 10 steps: no alarm.
TEST(DemWatchdog, NoAlarmInTheScenariosRuns) {
  for (const std::string name : {"drop57", "driven57", "parabolic120"}) {
    SCOPED_TRACE(name);
    const Scenario s = scenario(name);
    CheckpointOptions often;
    often.work_per_slice = static_cast<std::uint64_t>(10 * s.particles.count);
    EXPECT_NO_THROW(dem::run(s, 0, false, often));
  }
}
