// The DEM's spheres reordered in memory along the cell grid (dem.sort_interval, dem/engine.cpp
// sort_spheres): every contact and its spring history are carried to the spheres' new places,
// the outputs stay by particle number, and a run checkpointed between two sorts and resumed
// sorts where the uninterrupted one does, so it repeats it bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/checkpoint.hpp"
#include "core/initial_state.hpp"
#include "core/observables.hpp"
#include "dem/engine.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::scenario_from;

namespace {

// 5000 rubber spheres at packing 0.3 in a periodic box, started on the lattice (contacts from the
// first steps on), above the size from which the DEM sorts them.
std::string dense_gas(int sort_interval, double duration) {
  return "[box]\nsize = [0.711, 0.711, 0.711]\nboundary = \"periodic\"\n" + roughgas::testing::rubber_spheres(5000) +
         "[contact]\nnormal_restitution = 0.8\nfriction_coefficient = 0.5\n"
         "youngs_modulus = 50e6\npoisson_ratio = 0.45\n"
         "[initial]\ntranslational_energy = 0.94e-3\nrotational_energy = 0.58e-3\n"
         "positions = \"lattice\"\n[run]\nsamples = 5\nspacing = \"linear\"\nduration = " +
         std::to_string(duration) + "\n[dem]\nsensor_particles = [0, 4321]\nsensor_rate = 5000.0\nsort_interval = " +
         std::to_string(sort_interval) + "\n";
}

}  // namespace

TEST(DemSort, ReorderedSpheresKeepTheirContactsAndSprings) {
  // The same gas unsorted and sorted every 20 steps: the sums over each sphere's contacts run in
  // another order, which changes their last bits, and nothing else. Over 400 steps, with each
  // sphere in several contacts, the two stay within 1e-9 of a diameter; a contact lost, opened
  // anew or with its spring on the wrong side at a reordering would part them by the spring's
  // work, orders of magnitude more.
  const double duration = 0.008;
  const Scenario unsorted = scenario_from(dense_gas(0, duration)), sorted = scenario_from(dense_gas(20, duration));
  dem::Simulation a(unsorted, initial_state(unsorted, 5), 5), b(sorted, initial_state(sorted, 5), 5);
  a.run(duration);
  b.run(duration);
  ASSERT_GT(a.statistics().steps, 300u);
  EXPECT_GT(a.statistics().pair_contacts, 2000u);
  EXPECT_EQ(a.statistics().pair_contacts, b.statistics().pair_contacts);
  const ParticleState x = a.state(), y = b.state();
  double largest = 0.0;
  for (std::size_t i = 0; i < x.position.size(); ++i) {
    Eigen::Vector3d d = x.position[i] - y.position[i];
    for (int k = 0; k < 3; ++k) d[k] -= 0.711 * std::round(d[k] / 0.711);
    largest = std::max(largest, d.norm());
  }
  EXPECT_LT(largest, 1e-9 * 0.035);
  EXPECT_NEAR(b.rotational_energy(), a.rotational_energy(), 1e-9 * a.rotational_energy());
  EXPECT_NEAR(b.elastic_energy(), a.elastic_energy(), 1e-6 * a.elastic_energy());
  EXPECT_NEAR(b.statistics().contact_work, a.statistics().contact_work, 1e-9 * std::abs(a.statistics().contact_work));
  ASSERT_EQ(a.contacts().size(), b.contacts().size());
  // The sensors ride on their particles wherever those lie in memory.
  ASSERT_EQ(a.sensors().size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_EQ(a.sensors()[k].acceleration.size(), b.sensors()[k].acceleration.size());
    ASSERT_GT(a.sensors()[k].acceleration.size(), 30u);
    for (std::size_t t = 0; t < a.sensors()[k].acceleration.size(); ++t)
      EXPECT_LT((a.sensors()[k].acceleration[t] - b.sensors()[k].acceleration[t]).norm(), 1e-6) << k << " " << t;
  }
}

TEST(DemSort, ARunResumedBetweenSortsIsTheUninterruptedOne) {
  const std::string checkpoint = ROUGHGAS_BINARY_DIR "/tests/dem_sort_resume_checkpoint.h5";
  std::remove(checkpoint.c_str());
  const Scenario s = scenario_from(dense_gas(37, 0.006));
  const dem::Output uninterrupted = dem::run(s, 1);
  CheckpointOptions write;
  write.path = checkpoint;
  write.interval = 0.0;              // after every slice: the file left behind is some slices before the end
  write.work_per_slice = 5000 * 50;  // 50 steps a slice: checkpoints between the sorts
  dem::run(s, 1, false, write);
  ASSERT_LT(read_series(checkpoint).time.size(), uninterrupted.series.time.size());
  CheckpointOptions resume;
  resume.resume = checkpoint;
  const dem::Output resumed = dem::run(s, 1, false, resume);
  EXPECT_EQ(resumed.series.translational_energy, uninterrupted.series.translational_energy);
  EXPECT_EQ(resumed.series.rotational_energy, uninterrupted.series.rotational_energy);
  EXPECT_EQ(resumed.series.dissipated_energy, uninterrupted.series.dissipated_energy);
  EXPECT_EQ(resumed.statistics.contact_work, uninterrupted.statistics.contact_work);
  ASSERT_EQ(resumed.contacts.size(), uninterrupted.contacts.size());
  for (std::size_t k = 0; k < resumed.contacts.size(); ++k) {
    EXPECT_EQ(resumed.contacts[k].first, uninterrupted.contacts[k].first) << k;
    EXPECT_EQ(resumed.contacts[k].second, uninterrupted.contacts[k].second) << k;
    EXPECT_EQ(resumed.contacts[k].duration, uninterrupted.contacts[k].duration) << k;
  }
  std::remove(checkpoint.c_str());
}
