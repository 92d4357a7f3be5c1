// The DEM on two threads reproduces its run on one bit for bit: the passes over the spheres add
// their contributions in one fixed order whatever the number of threads (dem/engine.cpp,
// for_each_block_in_order), on one thread as the force pass adds them (contact_sums) and on two
// as the gather pass does. Two runs of a few thousand spheres, above the size that runs on one
// thread and the size from which the spheres are sorted in memory (every 50 steps here): a dense
// periodic gas (the pass that fuses a step's second half kick with the next step's drift), and a
// box with driven walls, two species, sensors, a residual field, drag and rolling and twisting
// friction.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstdlib>

#include "core/initial_state.hpp"
#include "core/observables.hpp"
#include "dem/engine.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::scenario_from;

namespace {

struct ThreadedRun {
  int threads;
  ParticleState state;
  Series series;
  dem::Statistics statistics;
  std::vector<dem::ContactRecord> contacts;
  std::vector<dem::SensorTrack> sensors;
  double elastic_energy;
};

ThreadedRun run_on(int threads, const Scenario& s) {
  setenv("OMP_NUM_THREADS", "2", 1);  // the DEM runs on one thread unless it is set
  omp_set_num_threads(threads);
  dem::Simulation sim(s, initial_state(s, 3), 3);
  Recorder recorder(s);
  sim.run(s.run.duration, &recorder);
  ThreadedRun r{sim.threads(), sim.state(), recorder.take(), sim.statistics(), {}, {}, sim.elastic_energy()};
  sim.close_contacts();
  r.contacts = sim.contacts();
  r.sensors = sim.sensors();
  return r;
}

void expect_same(const ThreadedRun& a, const ThreadedRun& b) {
  EXPECT_EQ(a.threads, 1);
  EXPECT_EQ(b.threads, 2);
  EXPECT_EQ(a.state.position, b.state.position);
  EXPECT_EQ(a.state.velocity, b.state.velocity);
  EXPECT_EQ(a.state.angular_velocity, b.state.angular_velocity);
  EXPECT_EQ(a.series.translational_energy, b.series.translational_energy);
  EXPECT_EQ(a.series.rotational_energy, b.series.rotational_energy);
  EXPECT_EQ(a.series.collisions_particle, b.series.collisions_particle);
  EXPECT_EQ(a.series.collisions_wall, b.series.collisions_wall);
  EXPECT_EQ(a.series.drive_work, b.series.drive_work);
  EXPECT_EQ(a.series.dissipated_energy, b.series.dissipated_energy);
  EXPECT_EQ(a.statistics.pair_contacts, b.statistics.pair_contacts);
  EXPECT_EQ(a.statistics.wall_contacts, b.statistics.wall_contacts);
  EXPECT_EQ(a.statistics.drive_work, b.statistics.drive_work);
  EXPECT_EQ(a.statistics.contact_work, b.statistics.contact_work);
  EXPECT_EQ(a.elastic_energy, b.elastic_energy);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(a.contacts[k].start_time, b.contacts[k].start_time);
    EXPECT_EQ(a.contacts[k].duration, b.contacts[k].duration);
    EXPECT_EQ(a.contacts[k].first, b.contacts[k].first);
    EXPECT_EQ(a.contacts[k].second, b.contacts[k].second);
    EXPECT_EQ(a.contacts[k].max_overlap, b.contacts[k].max_overlap);
  }
  ASSERT_EQ(a.sensors.size(), b.sensors.size());
  for (std::size_t k = 0; k < a.sensors.size(); ++k) {
    EXPECT_EQ(a.sensors[k].acceleration, b.sensors[k].acceleration);
    EXPECT_EQ(a.sensors[k].angular_velocity, b.sensors[k].angular_velocity);
  }
}

}  // namespace

TEST(DemThreads, DensePeriodicGasOnTwoThreadsIsTheRunOnOne) {
  // 5000 spheres at packing 0.3, started on a lattice: contacts from the first steps on.
  const Scenario s = scenario_from("[box]\nsize = [0.711, 0.711, 0.711]\nboundary = \"periodic\"\n" +
                                   roughgas::testing::rubber_spheres(5000) +
                                   "[contact]\nnormal_restitution = 0.8\nfriction_coefficient = 0.5\n"
                                   "youngs_modulus = 50e6\npoisson_ratio = 0.45\n"
                                   "[initial]\ntranslational_energy = 0.94e-3\nrotational_energy = 0.58e-3\n"
                                   "positions = \"lattice\"\n[run]\nduration = 0.01\nsamples = 5\nspacing = "
                                   "\"linear\"\n[dem]\nsort_interval = 50\n");
  const ThreadedRun one = run_on(1, s), two = run_on(2, s);
  EXPECT_GT(one.statistics.pair_contacts, 1000u);
  expect_same(one, two);
}

TEST(DemThreads, DrivenBoxWithSensorsAndBodyForcesOnTwoThreadsIsTheRunOnOne) {
  const Scenario s =
      scenario_from("[box]\nsize = [0.7, 0.7, 0.7]\nboundary = \"walls\"\n" + roughgas::testing::rubber_spheres(4000) +
                    "[species.smart]\ncount = 600\nmass = 0.0175\nmoment_of_inertia = 2.14e-6\nwall_restitution = 0.7\n"
                    "sensors = true\n"
                    "[contact]\nnormal_restitution = 0.8\nfriction_coefficient = 0.5\nyoungs_modulus = 50e6\n"
                    "poisson_ratio = 0.45\n"
                    "[wall]\nnormal_restitution = 0.9\nfriction_coefficient = 0.5\nyoungs_modulus = 50e6\n"
                    "poisson_ratio = 0.45\n"
                    "[initial]\ntranslational_energy = 0.94e-3\nrotational_energy = 0.58e-3\npositions = \"lattice\"\n"
                    "[drive]\nwalls = [\"z-\", \"z+\"]\namplitude = 0.005\nfrequency = 20.0\nphase = [0.0, 3.14159]\n"
                    "[effects.residual_acceleration]\nacceleration = 0.2\ncorrelation_time = 0.01\n"
                    "[effects.air_drag_linear]\nviscosity = 1.8e-3\n"
                    "[effects.rolling_resistance]\ncoefficient = 0.01\n"
                    "[effects.torsional_friction]\ncoefficient = 0.1\n"
                    "[run]\nduration = 0.01\nsamples = 5\nspacing = \"linear\"\n[dem]\nsensor_rate = 1600.0\n"
                    "sort_interval = 50\n");
  const ThreadedRun one = run_on(1, s), two = run_on(2, s);
  EXPECT_GT(one.statistics.pair_contacts, 100u);
  EXPECT_GT(one.statistics.wall_contacts, 10u);
  EXPECT_EQ(one.sensors.size(), 600u);
  expect_same(one, two);
}
