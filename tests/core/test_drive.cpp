// [drive]: the wall kinematics of core/drive.hpp against their closed form, and the scenario's
// refusals of a drive that cannot run, each naming the key, the value and what is allowed.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/initial_state.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::scenario_from;

namespace {

std::string driven_box(const std::string& drive) {
  return "[box]\nsize = [0.30, 0.30, 0.40]\n" + roughgas::testing::rubber_spheres(57) +
         "[contact]\nnormal_restitution = 0.8\n[initial]\ntranslational_energy = 1e-3\nrotational_energy = "
         "0.0\n[run]\nduration = 3.0\n[drive]\n" +
         drive;
}

// u(t) = A sin(2 pi f (t - start) + phi) inside [start, end], held outside; u' its derivative.
TEST(Drive, WallsMoveAsTheirSineAndStandOutsideTheDrive) {
  const Scenario s = scenario_from(
      driven_box("walls = [\"x-\", \"z+\"]\namplitude = 0.004\nfrequency = 25\nphase = [0.3, 1.2]\nstart = 0.5\n"
                 "end = 1.7\n"));
  const auto walls = wall_motions(s);
  const double w = 2 * std::numbers::pi * 25;
  for (int k : {0, 5}) {
    const WallMotion& m = walls[static_cast<std::size_t>(k)];
    const double phi = k == 0 ? 0.3 : 1.2;
    EXPECT_DOUBLE_EQ(m.displacement(0.2), 0.004 * std::sin(phi));
    EXPECT_NEAR(m.displacement(1.1), 0.004 * std::sin(w * 0.6 + phi), 1e-15);
    EXPECT_NEAR(m.velocity(1.1), 0.004 * w * std::cos(w * 0.6 + phi), 1e-13);
    EXPECT_NEAR(m.displacement(2.5), 0.004 * std::sin(w * 1.2 + phi), 1e-15);
    EXPECT_EQ(m.velocity(0.2), 0.0);
    EXPECT_EQ(m.velocity(2.5), 0.0);
    EXPECT_NEAR(m.max_acceleration(), 0.004 * w * w, 1e-12);
  }
  for (int k : {1, 2, 3, 4}) EXPECT_FALSE(walls[static_cast<std::size_t>(k)].moves());
  // The initial spheres lie inside the walls where they stand at t = 0.
  const ParticleState init = initial_state(s, 4);
  for (const auto& x : init.position) {
    EXPECT_GE(x.x(), 0.0175 + 0.004 * std::sin(0.3));
    EXPECT_LE(x.z(), 0.40 - 0.0175 + 0.004 * std::sin(1.2));
  }
}

TEST(Drive, RefusesADriveThatCannotRun) {
  const auto message = [](const std::string& drive, const std::vector<std::string>& overrides = {}) {
    try {
      scenario_from(driven_box(drive), overrides);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string ok = "walls = [\"x-\", \"x+\"]\namplitude = 0.005\nfrequency = 20\n";
  EXPECT_EQ(message(ok), "accepted");
  EXPECT_NE(message("walls = [\"x-\", \"w+\"]\namplitude = 0.005\nfrequency = 20\n").find("drive.walls[1]"),
            std::string::npos);
  EXPECT_NE(message("walls = [\"x-\", \"x-\"]\namplitude = 0.005\nfrequency = 20\n").find("twice"), std::string::npos);
  EXPECT_NE(message("walls = [\"x-\"]\nfrequency = 20\n").find("drive.amplitude = 0"), std::string::npos);
  EXPECT_NE(message(ok + "phase = [0, 1, 2]\n").find("one per wall"), std::string::npos);
  EXPECT_NE(message(ok + "start = 2\nend = 1\n").find("drive.end = 1"), std::string::npos);
  EXPECT_NE(message(ok, {"drive.amplitude=0.1"}).find("would close the box"), std::string::npos);
  EXPECT_NE(message(ok, {"box.boundary=\"periodic\""}).find("periodic"), std::string::npos);
}

}  // namespace
