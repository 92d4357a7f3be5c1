// Binary impacts, sphere-sphere and sphere-wall, through roughgas's DEM and through the exported
// deck in LAMMPS (label lammps: needs Debian's lmp): the same scenario, initial state and time
// step in both engines. Normal restitution against impact speed and tangential restitution against
// impact angle agree within 1 % (beta within 0.01 of its range [-1, 1]).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/hertz.hpp"
#include "dem/engine.hpp"
#include "lammps/run.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;

namespace {

struct Outcome {
  double normal, tangential;  // -g_n'/g_n, -g_t'/g_t of the contact point
  double spin;                // |w'| of sphere 0 over its |w| before (1 without spin)
};

struct Impact {
  bool wall;
  double speed;     // m/s
  double angle;     // degrees from head-on
  double spin = 0;  // rad/s of the moving sphere about z (x with twisting): its contact point slides at R w in y
  double rolling_friction = 0, twisting_friction = 0;
};

// The drop57 spheres and contacts (I = (2/5) m R^2, as LAMMPS's spheres) in a box of four
// diameters: periodic for a pair, walled for a sphere at the wall x = 0.
Scenario impact_scenario(const Impact& c, double duration) {
  const double d = 0.035;
  return load_scenario(
      std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
      {"particles.moment_of_inertia=2.744e-6", fmt::format("particles.count={}", c.wall ? 1 : 2),
       fmt::format("box.size=[{0},{0},{0}]", 4 * d), fmt::format("box.boundary=\"{}\"", c.wall ? "walls" : "periodic"),
       fmt::format("dem.max_impact_speed={}", c.speed), fmt::format("run.duration={}", duration), "run.samples=2",
       "run.spacing=\"linear\"", "output.snapshots=2", "output.histogram_times=[]",
       fmt::format("contact.rolling_friction={}", c.rolling_friction),
       fmt::format("contact.twisting_friction={}", c.twisting_friction),
       fmt::format("wall.rolling_friction={}", c.rolling_friction),
       fmt::format("wall.twisting_friction={}", c.twisting_friction)});
}

// Sphere 0 moving in -x onto sphere 1 at rest, or onto the wall, touching.
ParticleState impact_state(const Impact& c) {
  const double d = 0.035, r = 0.5 * d, psi = c.angle * std::numbers::pi / 180.0;
  const Eigen::Vector3d v(-c.speed * std::cos(psi), c.speed * std::sin(psi), 0.0);
  ParticleState st;
  st.position = {c.wall ? Eigen::Vector3d(r + 1e-9, 2 * d, 2 * d) : Eigen::Vector3d(3 * d + 1e-9, 2 * d, 2 * d)};
  st.velocity = {v};
  st.angular_velocity = {c.twisting_friction > 0 ? Eigen::Vector3d(c.spin, 0, 0) : Eigen::Vector3d(0, 0, c.spin)};
  if (!c.wall) {
    st.position.push_back(Eigen::Vector3d(2 * d, 2 * d, 2 * d));
    st.velocity.push_back(Eigen::Vector3d::Zero());
    st.angular_velocity.push_back(Eigen::Vector3d::Zero());
  }
  return st;
}

// The contact-point velocity of sphere 0 relative to its partner, normal n from the partner to it.
Eigen::Vector3d contact_velocity(bool wall, const Eigen::Vector3d& n, const std::vector<Eigen::Vector3d>& v,
                                 const std::vector<Eigen::Vector3d>& w) {
  const double r = 0.0175;
  Eigen::Vector3d g = v[0] - r * w[0].cross(n);
  if (!wall) g -= v[1] + r * w[1].cross(n);
  return g;
}

// The restitutions of the contact-point velocity, the normal through the centres at the end
// (pair) or the wall's; the tangential one along the approach's sliding direction y.
Outcome outcome(const Impact& c, const ParticleState& before, const std::vector<Eigen::Vector3d>& x,
                const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3d>& w) {
  const Eigen::Vector3d n = c.wall ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d((x[0] - x[1]).normalized());
  const Eigen::Vector3d g = contact_velocity(c.wall, n, v, w);
  const Eigen::Vector3d g0 =
      contact_velocity(c.wall, Eigen::Vector3d(1, 0, 0), before.velocity, before.angular_velocity);
  const Eigen::Vector3d t(0, 1, 0);
  const double w0 = before.angular_velocity[0].norm();
  return {g.dot(n) / -g0.x(), g0.dot(t) != 0.0 ? -g.dot(t) / g0.dot(t) : 0.0, w0 > 0 ? w[0].norm() / w0 : 1.0};
}

class BinaryImpact : public ::testing::TestWithParam<Impact> {};

TEST_P(BinaryImpact, DemAndLammpsAgree) {
  const Impact c = GetParam();
  // Two contact times: the impact ends and the spheres fly apart, whatever the angle.
  const double t_c = hertz_contact_time(c.wall ? 0.0224 : 0.0112, c.wall ? 0.0175 : 0.00875,
                                        effective_modulus(50e6, 0.45, 50e6, 0.45), c.speed * std::cos(c.angle / 57.3));
  const Scenario s = impact_scenario(c, 2.0 * t_c);
  const ParticleState st = impact_state(c);
  dem::Simulation sim(s, st, 1);
  sim.run(s.run.duration);
  const ParticleState dem = sim.state();
  const Outcome a = outcome(c, st, dem.position, dem.velocity, dem.angular_velocity);
  const Snapshot last = lammps::run_deck(lammps::export_deck(s, st, 0)).series.snapshots.back();
  const Outcome b = outcome(c, st, last.position, last.velocity, last.angular_velocity);
  EXPECT_NEAR(b.normal, a.normal, 0.01 * a.normal) << "normal restitution";
  EXPECT_NEAR(b.tangential, a.tangential, 0.01) << "tangential restitution";
  EXPECT_NEAR(b.spin, a.spin, 0.01 * a.spin) << "spin kept";
  RecordProperty("dem_e", std::to_string(a.normal));
  RecordProperty("lammps_e", std::to_string(b.normal));
  RecordProperty("dem_beta", std::to_string(a.tangential));
  RecordProperty("lammps_beta", std::to_string(b.tangential));
  RecordProperty("dem_spin", std::to_string(a.spin));
  RecordProperty("lammps_spin", std::to_string(b.spin));
}

std::vector<Impact> impacts() {
  std::vector<Impact> out;
  for (bool wall : {false, true}) {
    for (double v : {0.03, 0.1, 0.3, 1.0, 2.0}) out.push_back({wall, v, 0.0});
    for (double psi : {10.0, 20.0, 30.0, 40.0, 50.0, 60.0, 70.0, 80.0, 85.0}) out.push_back({wall, 0.3, psi});
    // A spinning sphere head-on, its contact point sliding at 0.1 to 3 times the approach speed.
    for (double spin : {2.0, 10.0, 50.0}) out.push_back({wall, 0.3, 0.0, spin});
    // Rolling resistance against the spin about z, and twisting friction against a spin about the
    // normal at the rms impact speed of drop57 (0.41 m/s), where the deck's twisting cap is the DEM's.
    out.push_back({wall, 0.3, 0.0, 50.0, 0.05, 0.0});
    out.push_back({wall, 0.41, 0.0, 50.0, 0.0, 0.5});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Lammps, BinaryImpact, ::testing::ValuesIn(impacts()),
                         [](const ::testing::TestParamInfo<Impact>& info) {
                           return std::string(info.param.wall ? "wall_" : "pair_") +
                                  roughgas::testing::case_name({{"v", info.param.speed},
                                                                {"psi", info.param.angle},
                                                                {"w", info.param.spin},
                                                                {"roll", info.param.rolling_friction},
                                                                {"twist", info.param.twisting_friction}});
                         });

}  // namespace
