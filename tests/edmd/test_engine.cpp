// The EDMD engine against conservation laws, geometry (no overlaps) and reproducibility.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "core/hertz.hpp"
#include "edmd/engine.hpp"
#include "core/viscoelastic.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::periodic_gas;
using roughgas::testing::scenario_from;

namespace {

double total_energy(const edmd::Simulation& sim) { return sim.translational_energy() + sim.rotational_energy(); }

// Runs in slices until `events` events, checking energy and overlaps along the way.
void run_conserving(edmd::Simulation& sim, std::uint64_t events, double tolerance) {
  const double e0 = total_energy(sim);
  double t = sim.time();
  const double slice = 1e-3;
  while (sim.statistics().events < events) {
    t += slice;
    sim.run(t);
    ASSERT_GT(sim.min_gap(), -1e-9 * 0.01) << "overlap at t = " << t;
  }
  EXPECT_NEAR(total_energy(sim) / e0, 1.0, tolerance);
}

}  // namespace

TEST(Engine, ElasticSmoothSpheresConserveEnergyOverAMillionEvents) {
  const Scenario s = scenario_from(periodic_gas(1000, 0.3, 1.0, -1.0, 1.0, 1.0), {"initial.positions=\"lattice\""});
  edmd::Simulation sim(s, initial_state(s, 1));
  run_conserving(sim, 1000000, 1e-10);
  EXPECT_GT(sim.statistics().pair_collisions, 300000u);
  // Smooth spheres never exchange spin.
  EXPECT_NEAR(sim.rotational_energy(), 1000 * 1.5e-3, 1e-12);
}

TEST(Engine, ElasticRoughSpheresWithBetaOneConserveEnergy) {
  const Scenario s = scenario_from(periodic_gas(1000, 0.2, 1.0, 1.0, 0.5, 1.0), {"initial.positions=\"lattice\""});
  edmd::Simulation sim(s, initial_state(s, 2));
  const double rot0 = sim.rotational_energy();
  run_conserving(sim, 300000, 1e-10);
  EXPECT_GT(std::abs(sim.rotational_energy() / rot0 - 1.0), 0.05);  // energy really flows between modes
}

TEST(Engine, ElasticWallsKeepEverySphereInsideAndConserveEnergy) {
  const Scenario s = scenario_from(R"(
[box]
size = [0.30, 0.30, 0.40]
boundary = "walls"
)" + roughgas::testing::rubber_spheres(300) +
                                   R"([contact]
normal_restitution = 1.0
tangential = "constant"
tangential_restitution = 1.0
[wall]
normal_restitution = 1.0
tangential_restitution = -1.0
[initial]
translational_energy = 1e-3
rotational_energy = 0.6e-3
[run]
duration = 1.0
)");
  edmd::Simulation sim(s, initial_state(s, 4));
  run_conserving(sim, 200000, 1e-10);
  EXPECT_GT(sim.statistics().wall_collisions, 10000u);
}

TEST(Engine, MomentumIsConservedInAPeriodicBox) {
  const Scenario s = scenario_from(periodic_gas(2000, 0.1, 0.7, 0.3, 1.0, 0.05));
  edmd::Simulation sim(s, initial_state(s, 5));
  sim.run(0.05);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const auto& v : sim.state().velocity) p += v;
  EXPECT_GT(sim.statistics().pair_collisions, 4000u);
  EXPECT_LT(p.norm(), 1e-12 * 2000);
}

TEST(Engine, SameSeedSameResultBitForBit) {
  const Scenario s = scenario_from(periodic_gas(500, 0.1, 0.8, 0.0, 1.0, 0.2));
  const Series a = edmd::run(s, 0), b = edmd::run(s, 0), c = edmd::run(s, 1);
  EXPECT_EQ(a.translational_energy, b.translational_energy);
  EXPECT_EQ(a.rotational_energy, b.rotational_energy);
  EXPECT_EQ(a.step, b.step);
  EXPECT_NE(a.translational_energy.back(), c.translational_energy.back());
}

TEST(Engine, CollapseProtectionMakesQuickRepeatsElastic) {
  // With a protection time longer than the run, only each particle's first collision dissipates.
  const Scenario s = scenario_from(periodic_gas(400, 0.2, 0.5, 0.0, 1.0, 0.05), {"edmd.collapse_time=10.0"});
  edmd::Simulation sim(s, initial_state(s, 6));
  sim.run(0.05);
  const auto& st = sim.statistics();
  EXPECT_GT(st.pair_collisions, 4000u);
  EXPECT_GE(st.elastic_by_collapse_protection, st.pair_collisions - 400);
}

TEST(Engine, DenseVeryInelasticGasDoesNotCollapse) {
  // e = 0.1 at phi = 0.4 collapses without the TC model (McNamara & Young 1994); with the
  // default Hertz protection time the run completes.
  const Scenario s = scenario_from(periodic_gas(500, 0.4, 0.1, -1.0, 1.0, 0.5), {"initial.positions=\"lattice\""});
  edmd::Simulation sim(s, initial_state(s, 7));
  EXPECT_GT(sim.collapse_time(), 0.0);
  sim.run(0.5);
  EXPECT_GT(sim.min_gap(), -1e-9);
  EXPECT_GT(sim.statistics().pair_collisions, 1000u);
}

TEST(Engine, OverlappingInitialSpheresAreRefused) {
  const Scenario s = scenario_from(periodic_gas(10, 0.01, 1.0, -1.0, 1.0, 1.0));
  ParticleState st = initial_state(s, 1);
  st.position[1] = st.position[0] + Eigen::Vector3d(0.005, 0, 0);
  try {
    edmd::Simulation sim(s, st);
    FAIL() << "overlap accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlap"), std::string::npos);
  }
}

TEST(Engine, MemoryPerParticleStaysUnderTwoHundredBytes) {
  const Scenario s = scenario_from(periodic_gas(20000, 0.3, 1.0, -1.0, 1.0, 1.0), {"initial.positions=\"lattice\""});
  edmd::Simulation sim(s, initial_state(s, 1));
  EXPECT_LT(sim.bytes_per_particle(), 200u);
}

// A renumbering of the records (sort_records) at any moment changes no result: a run renumbered
// after every slice against the same run renumbered on its own schedule only, bit for bit, in
// particle order (states, statistics, collision logs with the scenario's particle numbers).
TEST(Engine, RenumberingTheRecordsChangesNoResult) {
  for (const std::string boundary : {"periodic", "walls"}) {
    SCOPED_TRACE(boundary);
    Scenario s = scenario_from(periodic_gas(2000, 0.25, 0.8, 0.3, 1.0, 10.0), {"box.boundary=\"" + boundary + "\""});
    s.output.collision_log = true;
    const ParticleState start = initial_state(s, 1);
    edmd::Simulation plain(s, start), renumbered(s, start);
    Recorder plain_log(s), renumbered_log(s);
    constexpr double forever = std::numeric_limits<double>::infinity();
    plain.run(forever, &plain_log, nullptr, 30000);
    for (int slice = 0; slice < 6; ++slice) {
      renumbered.run(forever, &renumbered_log, nullptr, 5000);
      renumbered.sort_records();
    }
    const ParticleState a = plain.state(), b = renumbered.state();
    EXPECT_EQ(a.position, b.position);
    EXPECT_EQ(a.velocity, b.velocity);
    EXPECT_EQ(a.angular_velocity, b.angular_velocity);
    EXPECT_EQ(plain.statistics().pair_collisions, renumbered.statistics().pair_collisions);
    EXPECT_EQ(plain.statistics().dissipated, renumbered.statistics().dissipated);
    const Series x = plain_log.take(), y = renumbered_log.take();
    ASSERT_EQ(x.collision_log.size(), y.collision_log.size());
    ASSERT_GT(x.collision_log.size(), 10000u);
    for (std::size_t k = 0; k < x.collision_log.size(); ++k) {
      const CollisionRecord &p = x.collision_log[k], &q = y.collision_log[k];
      ASSERT_TRUE(p.time == q.time && p.first == q.first && p.second == q.second) << "collision " << k;
    }
    EXPECT_EQ(x.translational_energy, y.translational_energy);
  }
}

TEST(Engine, ResumedRunIsIdenticalToAnUninterruptedOne) {
  const std::string dir = ROUGHGAS_BINARY_DIR "/tests";
  const std::string checkpoint = dir + "/resume_test_checkpoint.h5";
  std::remove(checkpoint.c_str());
  Scenario s = scenario_from(periodic_gas(300, 0.1, 0.8, 0.3, 1.0, 0.3));
  s.output.snapshots = 3;
  s.output.histogram_times = {0.1};
  s.output.collision_log = true;
  const Series uninterrupted = edmd::run(s, 0);
  // Checkpoint after every slice: the file left behind is the state some slices before the end.
  CheckpointOptions write;
  write.path = checkpoint;
  write.interval = 0.0;
  write.work_per_slice = 2000;
  const Series with_checkpoints = edmd::run(s, 0, false, nullptr, write);
  CheckpointOptions resume;
  resume.resume = checkpoint;
  const Series resumed = edmd::run(s, 0, false, nullptr, resume);
  ASSERT_GT(read_series(checkpoint).time.size(), 1u);
  ASSERT_LT(read_series(checkpoint).time.size(), uninterrupted.time.size());
  for (const Series* other : {&with_checkpoints, &resumed}) {
    SCOPED_TRACE(other == &resumed ? "resumed" : "with checkpoints");
    for (std::size_t k = 0; k < other->time.size(); ++k)
      if (other->translational_energy[k] != uninterrupted.translational_energy[k]) {
        ADD_FAILURE() << "first difference at sample " << k << " t = " << other->time[k] << ": "
                      << other->translational_energy[k] - uninterrupted.translational_energy[k];
        break;
      }
    EXPECT_EQ(other->translational_energy, uninterrupted.translational_energy);
    EXPECT_EQ(other->rotational_energy, uninterrupted.rotational_energy);
    EXPECT_EQ(other->collisions_particle, uninterrupted.collisions_particle);
    ASSERT_EQ(other->collision_log.size(), uninterrupted.collision_log.size());
    EXPECT_EQ(other->collision_log.back().time, uninterrupted.collision_log.back().time);
    ASSERT_EQ(other->snapshots.size(), 3u);
    EXPECT_EQ(other->snapshots.back().position, uninterrupted.snapshots.back().position);
    EXPECT_EQ(other->histograms.front().velocity_density, uninterrupted.histograms.front().velocity_density);
  }
  // A checkpoint is refused for a different scenario.
  s.contact.normal_restitution = 0.7;
  s.resolved_toml += "# changed\n";
  EXPECT_THROW(edmd::run(s, 0, false, nullptr, resume), InputError);
}

// A checkpoint that cannot be written (here its folder is gone, as a full disk fails a write) does
// not end the run: it runs to the end with the same samples, and a warning says why.
TEST(Engine, ACheckpointThatCannotBeWrittenLeavesTheRunGoing) {
  const Scenario s = scenario_from(periodic_gas(300, 0.1, 0.8, 0.3, 1.0, 0.3));
  const Series uninterrupted = edmd::run(s, 0);
  CheckpointOptions write;
  write.path = ROUGHGAS_BINARY_DIR "/tests/no_such_folder/checkpoint.h5";
  write.interval = 0.0;
  write.work_per_slice = 2000;
  ::testing::internal::CaptureStderr();
  const Series with_failing_checkpoints = edmd::run(s, 0, false, nullptr, write);
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(warnings.find("roughgas: warning: checkpoint not written"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("the run goes on"), std::string::npos) << warnings;
  EXPECT_EQ(with_failing_checkpoints.translational_energy, uninterrupted.translational_energy);
  EXPECT_EQ(with_failing_checkpoints.rotational_energy, uninterrupted.rotational_energy);
}

TEST(Engine, VelocityDependentRestitutionFollowsTheViscoelasticSeries) {
  // One head-on collision of two spheres: the restitution is eps(g) at the impact speed.
  Scenario s = scenario_from(periodic_gas(2, 0.001, 1.0, -1.0, 0.0, 1.0,
                                          "[effects.velocity_dependent_restitution]\n"
                                          "dissipation_time = 1e-5\n"),
                             {"edmd.collapse_time=0"});
  ParticleState st;
  const double g = 0.8;  // m/s
  st.position = {Eigen::Vector3d(0.10, 0.05, 0.05), Eigen::Vector3d(0.05, 0.05, 0.05)};
  st.velocity = {Eigen::Vector3d(-g / 2, 0, 0), Eigen::Vector3d(g / 2, 0, 0)};
  st.angular_velocity = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  edmd::Simulation sim(s, st);
  sim.run(0.06);  // the spheres meet at t = 0.05 s
  ASSERT_EQ(sim.statistics().pair_collisions, 1u);
  const auto after = sim.state();
  const double e_star = effective_modulus(s.contact.youngs_modulus, s.contact.poisson_ratio, s.contact.youngs_modulus,
                                          s.contact.poisson_ratio);
  const double kappa = viscoelastic_kappa(e_star, 0.5 * s.particles.radius(), 0.5 * s.particles.mass);
  EXPECT_NEAR((after.velocity[0] - after.velocity[1]).x() / g, viscoelastic_restitution(g, 1e-5, kappa), 1e-12);
  EXPECT_LT((after.velocity[0] - after.velocity[1]).x() / g, 0.99);
}
