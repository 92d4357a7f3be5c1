// The EDMD's watchdogs (Simulation::watch, core/watchdog.hpp), each seen on a state that has what
// it looks for: a sphere a field holds on a wall, a clock slow for the run's span, a corrupted
// checkpoint, energy added outside the ledger; none on the scenarios' own runs. And runs that
// would go on at one instant (at e = 0, and with spheres faster than the search's rounding at a
// driven wall) run to their end, with an energy the ledger accounts for.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/checkpoint.hpp"
#include "core/initial_state.hpp"
#include "core/watchdog.hpp"
#include "edmd/engine.hpp"
#include "tests/checkpoint_support.hpp"

using namespace roughgas;
using roughgas::testing::corrupt_checkpoint;

namespace {

Scenario scenario(const std::string& name, std::vector<std::string> overrides = {}) {
  return load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/" + name + ".toml", overrides);
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Runs to `end` in slices of `slice` events, as edmd::run does: the first watchdog's alarm, or "".
std::string run_watched(edmd::Simulation& sim, double end, std::uint64_t slice) {
  for (bool reached = false; !reached;) {
    reached = sim.run(end, nullptr, nullptr, slice);
    if (std::string seen = sim.watch(); !seen.empty()) return seen;
  }
  return "";
}

// The state and samples of `s` at t = 0.5 s in a checkpoint, as --checkpoint writes them.
std::string checkpoint_at_half_a_second(const std::string& name, const Scenario& s) {
  const std::string file = std::string(ROUGHGAS_BINARY_DIR) + "/tests/" + name + ".h5";
  std::remove(file.c_str());
  edmd::Simulation sim(s, initial_state(s, 1));
  Recorder recorder(s);
  sim.run(0.5, &recorder);
  CheckpointOptions options;
  options.path = file;
  CheckpointWriter(options).write(sim, recorder, s);
  return file;
}

}  // namespace

// e = 0 at the spheres and the walls, in drop57's box and in a periodic one, to t = 0.545 s (the
// reported run) and to 10 s. A pair an e = 0 collision leaves touching, its normal approach at the
// rounding level, would collide again at the same instant for ever, each impulse below the
// velocities' rounding; it grazes apart (approaches_at_contact) and every run ends within the
// test's time limit, the energy never rising and the ledger's dissipation accounting for every
// joule lost.
TEST(ZeroRestitution, RunsToTheEndWithEnergiesThatNeverRise) {
  for (const std::string boundary : {"walls", "periodic"})
    for (const std::string duration : {"0.545", "10"}) {
      SCOPED_TRACE(boundary + ", " + duration + " s");
      const Scenario s =
          scenario("drop57", {"contact.normal_restitution=0", "wall.normal_restitution=0", "run.duration=" + duration,
                              "output.histogram_times=[]", "box.boundary=\"" + boundary + "\""});
      const Series out = edmd::run(s, 0);
      ASSERT_EQ(out.time.size(), static_cast<std::size_t>(s.run.samples));
      const double e0 = out.translational_energy[0] + out.rotational_energy[0];
      for (std::size_t k = 1; k < out.time.size(); ++k) {
        const double e = out.translational_energy[k] + out.rotational_energy[k];
        ASSERT_LE(e, (out.translational_energy[k - 1] + out.rotational_energy[k - 1]) * (1 + 1e-12))
            << "t = " << out.time[k];
        ASSERT_NEAR(e0 - e, out.dissipated_energy[k], 1e-9 * e0) << "t = " << out.time[k];
      }
      EXPECT_GT(out.collisions_particle.back(), 0.5);
    }
}

// driven57 at 1 kJ a sphere (300 m/s): the search for a driven wall steps by
// (rate + sqrt(rate^2 + 2 K gap))/K, which rounds to 0 once 2 K gap is below the rounding of
// rate^2 (a gap below about 1e-13 m at 300 m/s, outside the contact tolerance of 3.5e-14 m), and
// the search would stand still for ever; such a step meets the wall at once and the run ends,
// its energy the start's plus the drive's work less the dissipation.
TEST(FastSpheres, MeetDrivenWallsAndTheRunEnds) {
  const Scenario s =
      scenario("driven57", {"initial.translational_energy=1e3", "run.duration=0.5", "compare.steady_start=0.25"});
  const Series out = edmd::run(s, 0);
  ASSERT_EQ(out.time.size(), static_cast<std::size_t>(s.run.samples));
  const double e0 = out.translational_energy[0] + out.rotational_energy[0];
  for (std::size_t k = 1; k < out.time.size(); ++k)
    ASSERT_NEAR(out.translational_energy[k] + out.rotational_energy[k],
                e0 + out.drive_work[k] - out.dissipated_energy[k], 1e-9 * e0)
        << "t = " << out.time[k];
  EXPECT_GT(out.collisions_wall.back(), 1.0);
}

// A steady field along -z (as 1 g) and walls of restitution 1e-12: a sphere stopped on the floor
// leaves it at 1e-12 of its impact speed, and the field turns it back within 1e-26 m, far below
// what its position resolves: the TC guard's elastic collisions would reflect what little it has
// at 10^7 wall collisions a microsecond, or it would sink into the floor. The first such
// collision names it. At restitution 0 the run is refused.
TEST(EdmdWatchdog, ASpherePressedOnAWallByAFieldRestsOnIt) {
  const std::vector<std::string> field = {"effects.residual_acceleration.acceleration=9.81",
                                          "effects.residual_acceleration.correlation_time=inf",
                                          "output.histogram_times=[]"};
  std::vector<std::string> resting = field;
  resting.push_back("wall.normal_restitution=1e-12");
  const Scenario s = scenario("drop57", resting);
  CheckpointOptions slices;
  slices.work_per_slice = 100000;
  try {
    edmd::run(s, 0, false, nullptr, slices);
    FAIL() << "no alarm";
  } catch (const WatchdogAlarm& alarm) {
    const std::string seen = alarm.what();
    EXPECT_TRUE(contains(seen, "edmd: particle 53 rests on wall z- at t = ")) << seen;
    EXPECT_TRUE(contains(seen, "which the field's 9.81 m/s^2 towards it turns back within ")) << seen;
    ASSERT_FALSE(alarm.samples().time.empty());
    EXPECT_LT(alarm.samples().time.back(), 0.1);
  }
  std::vector<std::string> refused = field;
  refused.push_back("wall.normal_restitution=0");
  EXPECT_THROW(edmd::run(scenario("drop57", refused), 0), InputError);
  // At the walls' restitution of 0.9 a sphere on the floor bounces 1e-8 m high under the TC guard
  // (g t_c^2 / 8): it does not rest, and the run ends.
  std::vector<std::string> bouncing = field;
  bouncing.push_back("run.duration=2");
  EXPECT_NO_THROW(edmd::run(scenario("drop57", bouncing), 0, false, nullptr, slices));
}

// The clock watchdog's arithmetic: a run to 10^9 s allows 1e-9 of it, 1 s, per 1000 events per
// sphere. Elastic smooth spheres at 300 m/s (1 kJ each) collide about 1000 times a second, at
// which rate the run would need 10^12 events per sphere: the clock stalls on its scale within the
// first second, and the message counts the span's events.
TEST(EdmdWatchdog, AClockSlowForTheRunsSpanStalls) {
  const Scenario s =
      scenario("drop57", {"run.duration=1e9", "initial.translational_energy=1e3", "initial.rotational_energy=1e3",
                          "contact.normal_restitution=1", "wall.normal_restitution=1", "contact.friction_coefficient=0",
                          "wall.friction_coefficient=0", "output.histogram_times=[]"});
  edmd::Simulation sim(s, initial_state(s, 1));
  const std::string seen = run_watched(sim, s.run.duration, 100000);
  EXPECT_TRUE(contains(seen, "edmd: the simulated clock stalled at t = ")) << seen;
  EXPECT_TRUE(contains(seen, "over 1000 per sphere per 1 s (1e-09 of the run's span)")) << seen;
  EXPECT_LT(sim.time(), 1.0);
}

// edmd.max_events: a run of more events stops at the check after the slice that passed them,
// with the samples so far; one within them ends as without the key.
TEST(EdmdWatchdog, ARunBeyondItsEventBudgetStops) {
  const Scenario free = scenario("drop57", {"output.histogram_times=[]"});
  edmd::Statistics all;
  const Series whole = edmd::run(free, 0, false, &all);
  CheckpointOptions slices;
  slices.work_per_slice = 100;
  const std::string budget = fmt::format("edmd.max_events={}", all.events / 2);
  try {
    edmd::run(scenario("drop57", {"output.histogram_times=[]", budget}), 0, false, nullptr, slices);
    FAIL() << "no alarm";
  } catch (const WatchdogAlarm& alarm) {
    EXPECT_TRUE(
        contains(alarm.what(), fmt::format("edmd: {} events by t = ", all.events / 2 + 100 - all.events / 2 % 100)))
        << alarm.what();
    EXPECT_TRUE(contains(alarm.what(), fmt::format("beyond edmd.max_events = {} (", all.events / 2))) << alarm.what();
    EXPECT_LT(alarm.samples().time.size(), whole.time.size());
  }
  const Series within =
      edmd::run(scenario("drop57", {"output.histogram_times=[]", fmt::format("edmd.max_events={}", all.events)}), 0);
  EXPECT_EQ(within.translational_energy, whole.translational_energy);
}

// A velocity NaN from the start (a checkpoint refuses one, so it is set in the initial state):
// the check after the first slice of 200 events names the sphere, and the alarm carries the
// samples so far.
TEST(EdmdWatchdog, ANonFiniteVelocityStopsTheRunWithTheSamplesSoFar) {
  const Scenario s = scenario("drop57", {"run.duration=2", "output.histogram_times=[]"});
  ParticleState state = initial_state(s, 1);
  state.velocity[5].y() = std::nan("");
  edmd::Simulation sim(s, state);
  Recorder recorder(s);
  sim.run(s.run.duration, &recorder, nullptr, 200);
  try {
    check_watchdogs(sim, recorder);
    FAIL() << "no alarm";
  } catch (const WatchdogAlarm& alarm) {
    EXPECT_TRUE(contains(alarm.what(), "edmd: non-finite positions, velocities or spins at t = ")) << alarm.what();
    EXPECT_TRUE(contains(alarm.what(), "(particle 5: x = (")) << alarm.what();
    EXPECT_GE(alarm.samples().time.size(), 1u);
    EXPECT_LT(alarm.samples().time.size(), static_cast<std::size_t>(s.run.samples));
  }
}

// Sphere 1 moved into sphere 0 in a checkpoint (half a diameter deep, with its velocity, so the
// two stay together): the first check names both.
TEST(EdmdWatchdog, AnOverlapIsSeenWithBothSpheres) {
  const Scenario s = scenario("drop57", {"run.duration=2", "output.histogram_times=[]"});
  const std::string file = checkpoint_at_half_a_second("watchdog_overlap", s);
  const auto x = h5md::read_double_dataset(file, "/checkpoint/edmd/position");
  const auto v = h5md::read_double_dataset(file, "/checkpoint/edmd/velocity");
  const auto t = h5md::read_double_dataset(file, "/checkpoint/edmd/time");
  const auto cell = h5md::read_double_dataset(file, "/checkpoint/edmd/cell");
  const double toward_centre = x[0] < 0.15 ? 1.0 : -1.0;
  for (int a = 0; a < 3; ++a) {
    corrupt_checkpoint(file, "/checkpoint/edmd/position", 3 + a, x[a] + (a == 0 ? 0.5 * 0.035 * toward_centre : 0.0));
    corrupt_checkpoint(file, "/checkpoint/edmd/velocity", 3 + a, v[a]);
  }
  corrupt_checkpoint(file, "/checkpoint/edmd/time", 1, t[0]);
  corrupt_checkpoint(file, "/checkpoint/edmd/cell", 1, cell[0]);
  edmd::Simulation sim = edmd::Simulation::from_checkpoint(s, file);
  const std::string seen = run_watched(sim, 2.0, 1);
  EXPECT_TRUE(contains(seen, "edmd: particle 0 overlaps particle 1 by 0.0175 m (0.5 of a diameter)")) << seen;
}

// Energy added outside the ledger (the benchmarks' thermostat), 2 % of it: seen, with the most
// energetic sphere; a rescaling within rounding is not.
TEST(EdmdWatchdog, EnergyAddedOutsideTheLedgerIsSeen) {
  const Scenario s = scenario("drop57");
  edmd::Simulation sim(s, initial_state(s, 1));
  EXPECT_EQ(run_watched(sim, 0.5, 1000), "");
  sim.scale_velocities(1.0 + 1e-13);
  EXPECT_EQ(sim.watch(), "");
  sim.scale_velocities(1.01);
  const ParticleState now = sim.state();
  std::size_t most = 0;
  for (std::size_t i = 0; i < now.velocity.size(); ++i)
    if (now.velocity[i].squaredNorm() * s.particles.mass +
            now.angular_velocity[i].squaredNorm() * s.particles.moment_of_inertia >
        now.velocity[most].squaredNorm() * s.particles.mass +
            now.angular_velocity[most].squaredNorm() * s.particles.moment_of_inertia)
      most = i;
  const std::string seen = sim.watch();
  EXPECT_TRUE(contains(seen, "edmd: the kinetic energy rose from ")) << seen;
  EXPECT_TRUE(contains(seen, "the most energetic sphere is particle " + std::to_string(most) + " (")) << seen;
}

// The scenarios' own runs, checked every 100 events: no alarm.
TEST(EdmdWatchdog, NoAlarmInTheScenariosRuns) {
  CheckpointOptions often;
  often.work_per_slice = 100;
  for (const std::string name : {"drop57", "driven57", "parabolic120"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(edmd::run(scenario(name), 0, false, nullptr, often));
  }
}
