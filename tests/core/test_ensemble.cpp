// The ensemble runner in one process (core/ensemble.hpp): results in realization order whatever
// the order the threads finish in, each realization's failure kept beside it, the ensemble
// statistics against their closed forms, and a Series through its bytes bit for bit. Across MPI
// ranks: tests/cli/cli_ensemble.cmake.
#include "core/ensemble.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <thread>

#include "core/observables.hpp"
#include "core/watchdog.hpp"

namespace roughgas {
namespace {

TEST(EnsembleRunner, ResultsInRealizationOrderWhateverFinishesFirst) {
  constexpr int kCount = 12;
  // Early realizations take longest, so on several threads they finish last.
  auto work = [](int k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5 * (kCount - k)));
    return "realization " + std::to_string(k);
  };
  const std::vector<ensemble::Outcome> out = ensemble::run(kCount, work, "test", false);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(kCount));
  for (int k = 0; k < kCount; ++k) {
    EXPECT_EQ(out[k].result, "realization " + std::to_string(k));
    EXPECT_TRUE(out[k].error.empty());
  }
}

TEST(EnsembleRunner, KeepsEachRealizationsFailure) {
  auto work = [](int k) -> std::string {
    if (k == 1) throw std::runtime_error("bad state");
    if (k == 2) throw WatchdogAlarm("overlap", {});
    return "ok";
  };
  const std::vector<ensemble::Outcome> out = ensemble::run(4, work, "test", false);
  EXPECT_EQ(out[0].result, "ok");
  EXPECT_EQ(out[1].error, "bad state");
  EXPECT_FALSE(out[1].alarmed);
  EXPECT_EQ(out[2].error, "overlap");
  EXPECT_TRUE(out[2].alarmed);
  EXPECT_EQ(out[3].result, "ok");
}

TEST(EnsembleRunner, OneProcessIsRankZeroOfOne) {
  EXPECT_EQ(ensemble::rank(), 0);
  EXPECT_EQ(ensemble::ranks(), 1);
  EXPECT_TRUE(ensemble::writes_outputs());
  EXPECT_GE(ensemble::process_threads(), 1);
  EXPECT_LE(ensemble::process_threads(), static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

TEST(EnsembleStatistics, MeanAndStandardErrorOfTheMean) {
  const std::vector<double> a{1.0, 10.0}, b{2.0, 10.0}, c{3.0, 10.0}, d{4.0, 10.0};
  const ensemble::Statistics s = ensemble::statistics({&a, &b, &c, &d});
  EXPECT_DOUBLE_EQ(s.mean[0], 2.5);
  EXPECT_DOUBLE_EQ(s.mean[1], 10.0);
  // Sample variance of 1..4: 5/3; standard error sqrt(5/3)/sqrt(4).
  EXPECT_NEAR(s.standard_error[0], std::sqrt(5.0 / 3.0) / 2.0, 1e-15);
  EXPECT_EQ(s.standard_error[1], 0.0);
  const ensemble::Statistics one = ensemble::statistics({&a});
  EXPECT_EQ(one.mean, a);
  EXPECT_EQ(one.standard_error, (std::vector<double>{0.0, 0.0}));
  const std::vector<double> short_run{1.0};
  EXPECT_THROW(ensemble::statistics({&a, &short_run}), std::invalid_argument);
}

// Every member set, with doubles whose bits a conversion would change (-0, a subnormal, a NaN
// payload, the largest finite).
Series awkward_series() {
  const double nan = std::bit_cast<double>(0x7ff8'0000'dead'beefULL);
  const std::vector<double> v{-0.0, std::numeric_limits<double>::denorm_min(), nan, std::numeric_limits<double>::max(),
                              1.0 / 3.0};
  Series s;
  s.time = s.translational_energy = s.rotational_energy = s.collisions_particle = s.collisions_wall = v;
  s.sonine_a20 = s.sonine_a02 = s.sonine_a11 = s.drive_work = s.dissipated_energy = v;
  s.step = {0, 1, -7, std::numeric_limits<std::int64_t>::max(), 42};
  s.translational_energy_components = {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], 5.0)};
  s.rotational_energy_components = {Eigen::Vector3d(v[2], v[3], v[4])};
  s.histograms = {{0.5, {-1.0, 0.0, 1.0}, {0.25, 0.75}, {v[1], v[2]}}};
  Snapshot snap;
  snap.time = v[4];
  snap.step = 9;
  snap.position = s.translational_energy_components;
  snap.velocity = s.rotational_energy_components;
  snap.angular_velocity = {};
  s.snapshots = {snap, snap};
  s.collision_log = {{0.125, 3, -5}, {v[4], 0, 1}};
  s.collision_log_recorded = true;
  return s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(SeriesBytes, RoundTripBitForBit) {
  const Series s = awkward_series();
  ensemble::Packer p;
  pack_series(p, s);
  p.put(std::string("after"));
  const std::string bytes = p.take();
  ensemble::Unpacker u(bytes);
  const Series r = unpack_series(u);
  EXPECT_EQ(u.get_string(), "after");
  EXPECT_TRUE(u.done());
  for (auto member : {&Series::time, &Series::translational_energy, &Series::rotational_energy,
                      &Series::collisions_particle, &Series::collisions_wall, &Series::sonine_a20, &Series::sonine_a02,
                      &Series::sonine_a11, &Series::drive_work, &Series::dissipated_energy})
    EXPECT_TRUE(same_bits(s.*member, r.*member));
  EXPECT_EQ(r.step, s.step);
  EXPECT_TRUE(same_bits(flatten(r.translational_energy_components), flatten(s.translational_energy_components)));
  EXPECT_TRUE(same_bits(flatten(r.rotational_energy_components), flatten(s.rotational_energy_components)));
  ASSERT_EQ(r.histograms.size(), 1u);
  EXPECT_EQ(r.histograms[0].time, 0.5);
  EXPECT_EQ(r.histograms[0].bin_edges, s.histograms[0].bin_edges);
  EXPECT_EQ(r.histograms[0].velocity_density, s.histograms[0].velocity_density);
  EXPECT_TRUE(same_bits(r.histograms[0].angular_velocity_density, s.histograms[0].angular_velocity_density));
  ASSERT_EQ(r.snapshots.size(), 2u);
  EXPECT_EQ(r.snapshots[1].step, 9);
  EXPECT_TRUE(same_bits(flatten(r.snapshots[1].position), flatten(s.snapshots[1].position)));
  EXPECT_TRUE(same_bits(flatten(r.snapshots[1].velocity), flatten(s.snapshots[1].velocity)));
  EXPECT_TRUE(r.snapshots[1].angular_velocity.empty());
  ASSERT_EQ(r.collision_log.size(), 2u);
  EXPECT_EQ(r.collision_log[0].time, 0.125);
  EXPECT_EQ(r.collision_log[0].first, 3);
  EXPECT_EQ(r.collision_log[0].second, -5);
  EXPECT_TRUE(r.collision_log_recorded);
}

TEST(SeriesBytes, ReadingPastTheEndThrows) {
  ensemble::Packer p;
  p.put(std::vector<double>{1.0, 2.0});
  std::string bytes = p.take();
  bytes.resize(bytes.size() - 1);  // one byte short of the second double
  ensemble::Unpacker u(bytes);
  EXPECT_THROW(u.get_vector<double>(), std::logic_error);
}

}  // namespace
}  // namespace roughgas
