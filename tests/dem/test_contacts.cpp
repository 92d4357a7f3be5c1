// Binary impacts through the DEM against the analytic results of the contact sub-models:
// restitution of the damping models, Hertz's contact time, the tangential restitution of a
// sticking spring and Walton's sliding branch, energy conservation without damping.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/hertz.hpp"
#include "dem/engine.hpp"
#include "core/viscoelastic.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using roughgas::testing::scenario_from;

namespace {

// Two spheres in a large periodic box (no walls), the paper's rubber unless overridden.
Scenario pair_scenario(const std::vector<std::string>& set) {
  std::vector<std::string> all = {"box.boundary=periodic"};
  all.insert(all.end(), set.begin(), set.end());
  return scenario_from(R"(
[box]
size = [1.0, 1.0, 1.0]
)" + roughgas::testing::rubber_spheres(2) +
                           R"([contact]
normal_restitution = 0.8
tangential = "coulomb"
friction_coefficient = 0.5
youngs_modulus = 50e6
poisson_ratio = 0.45
[initial]
translational_energy = 1e-3
rotational_energy = 0.0
[run]
duration = 1.0
[dem]
time_step_safety = 0.005
)",
                       all);
}

struct Impact {
  double restitution;             // -g_n'/g_n
  double tangential_restitution;  // -g_t'.g_t/|g_t|^2
  double duration;
  std::uint64_t contacts;
  double energy_error;      // relative change of the kinetic energy, before to after
  double max_energy_error;  // relative, kinetic plus elastic, during the contact
};

// Sphere 0 hits sphere 1 (at rest) with speed v at impact angle psi from the normal (tan psi =
// |g_t|/|g_n|), no spin. Pre- and post-collision contact velocities are taken along the normal at
// first touch and at separation: an oblique soft contact turns the normal while it lasts.
Impact collide(const Scenario& s, double speed, double tan_psi) {
  const double d = s.particles.diameter, r = 0.5 * d;
  ParticleState st;
  const double vn = speed / std::sqrt(1 + tan_psi * tan_psi);
  st.position = {Eigen::Vector3d(0.5 + d + 1e-6, 0.5, 0.5), Eigen::Vector3d(0.5, 0.5, 0.5)};
  st.velocity = {Eigen::Vector3d(-vn, vn * tan_psi, 0), Eigen::Vector3d::Zero()};
  st.angular_velocity = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Scenario sc = s;
  sc.dem.max_impact_speed = speed;
  dem::Simulation sim(sc, st, 1);
  const double e0 = sim.translational_energy() + sim.rotational_energy();
  auto contact_velocity = [&](const ParticleState& p, const Eigen::Vector3d& n) {
    return Eigen::Vector3d(p.velocity[0] - p.velocity[1] -
                           (r * (p.angular_velocity[0] + p.angular_velocity[1])).cross(n));
  };
  Eigen::Vector3d n_first = Eigen::Vector3d::Zero(), n_last = Eigen::Vector3d::Zero();
  double max_error = 0.0;
  bool touched = false;
  while (!touched || sim.statistics().pair_contacts == 0 ||
         (sim.state().position[0] - sim.state().position[1]).norm() < d) {
    sim.run(sim.time() + sim.time_step());
    const ParticleState now = sim.state();
    const Eigen::Vector3d dr = now.position[0] - now.position[1];
    if (dr.norm() < d) {
      if (!touched) n_first = dr.normalized();
      touched = true;
      n_last = dr.normalized();
    }
    // While touching: at separation a tangential spring still loaded takes its energy with it.
    if (dr.norm() < d)
      max_error = std::max(
          max_error, std::abs(sim.translational_energy() + sim.rotational_energy() + sim.elastic_energy() - e0) / e0);
    if (sim.time() > 1.0) break;
  }
  sim.run(sim.time() + 2 * sim.time_step());  // let the contact close
  const Eigen::Vector3d g0 = contact_velocity(st, n_first), g1 = contact_velocity(sim.state(), n_last);
  Impact out;
  out.restitution = -g1.dot(n_last) / g0.dot(n_first);
  const Eigen::Vector3d t0 = g0 - g0.dot(n_first) * n_first, t1 = g1 - g1.dot(n_last) * n_last;
  out.tangential_restitution = t0.norm() > 0 ? -t1.dot(t0) / (t1.norm() * t0.norm()) * t1.norm() / t0.norm() : 0.0;
  out.duration = sim.contacts().empty() ? 0.0 : sim.contacts().front().duration;
  out.contacts = sim.statistics().pair_contacts;
  out.energy_error = std::abs(sim.translational_energy() + sim.rotational_energy() - e0) / e0;
  out.max_energy_error = max_error;
  return out;
}

double hertz_time(const Scenario& s, double speed) { return pair_contact_time(s.particles, s.contact, speed); }

}  // namespace

TEST(DemImpact, ConstantRestitutionDampingGivesTheRestitutionAtEverySpeed) {
  for (double e : {0.5, 0.8, 0.9}) {
    const Scenario s =
        pair_scenario({"contact.normal_restitution=" + std::to_string(e), "contact.friction_coefficient=0"});
    for (double v : {0.05, 0.5, 3.0}) {
      const Impact i = collide(s, v, 0.0);
      // Antypov & Elliott's alpha is exact for a contact that ends at delta = 0.
      EXPECT_NEAR(i.restitution, e, 2e-3) << "e " << e << " v " << v;
      EXPECT_EQ(i.contacts, 1u) << "one collision per contact";
    }
  }
}

TEST(DemImpact, ContactTimeIsHertz) {
  const Scenario s =
      pair_scenario({"contact.normal_restitution=1.0", "contact.friction_coefficient=0", "dem.time_step_safety=0.002"});
  for (double v : {0.1, 1.0}) {
    const Impact i = collide(s, v, 0.0);
    // t_c = 2.8683 (m*^2/(R* E*^2 v))^{1/5}, resolved to the step (0.002 t_c).
    EXPECT_NEAR(i.duration / hertz_time(s, v), 1.0, 0.005) << "v " << v;
    EXPECT_NEAR(i.restitution, 1.0, 1e-6);
    EXPECT_LT(i.energy_error, 1e-6) << "elastic Hertz returns all the energy";
    EXPECT_LT(i.max_energy_error, 1e-4) << "kinetic plus elastic energy during the contact (Verlet, O(dt^2))";
  }
}

TEST(DemImpact, ViscoelasticRestitutionFollowsTheSeries) {
  const double a = 2e-5;  // dissipation time, s
  const Scenario s =
      pair_scenario({"contact.friction_coefficient=0", "effects.velocity_dependent_restitution.dissipation_time=2e-5"});
  const double e_star = effective_modulus(50e6, 0.45, 50e6, 0.45);
  const double kappa = viscoelastic_kappa(e_star, 0.25 * s.particles.diameter, 0.5 * s.particles.mass);
  double previous = 1.0;
  for (double v : {0.02, 0.2, 2.0}) {
    const Impact i = collide(s, v, 0.0);
    const double series = viscoelastic_restitution(v, a, kappa);
    // Second-order series (Schwager & Poeschel 1998); the third-order term is below 1e-3 here.
    EXPECT_NEAR(i.restitution, series, 3e-3) << "v " << v;
    EXPECT_LT(i.restitution, previous);  // harder impacts dissipate more
    previous = i.restitution;
  }
}

TEST(DemImpact, StrongViscoelasticDampingFollowsTheExactRestitution) {
  // delta = A kappa^{2/5} g^{1/5} from 0.25 to 1.2, where the second-order series fails (its
  // minimum is 0.583): the DEM's contact integration against the tabulated exact contact.
  const double e_star = effective_modulus(50e6, 0.45, 50e6, 0.45);
  const Scenario probe = pair_scenario({});
  const double kappa = viscoelastic_kappa(e_star, 0.25 * probe.particles.diameter, 0.5 * probe.particles.mass);
  for (double a : {1e-4, 3e-4}) {
    const Scenario s = pair_scenario({"contact.friction_coefficient=0",
                                      "effects.velocity_dependent_restitution.dissipation_time=" + std::to_string(a)});
    for (double v : {0.1, 1.0}) {
      const Impact i = collide(s, v, 0.0);
      const double delta = a * std::pow(kappa, 0.4) * std::pow(v, 0.2);
      EXPECT_NEAR(i.restitution, viscoelastic_restitution(v, a, kappa), 2e-3) << "v " << v << ", delta " << delta;
    }
  }
}

TEST(Viscoelastic, ExactRestitutionHasTheSeriesAsItsSmallDampingLimit) {
  // Schwager & Poeschel 1998: eps = 1 - C1 delta + C2 delta^2 + O(delta^3).
  const double c1 = viscoelastic_c1(), c2 = viscoelastic_c2();
  double previous = 1.0;
  for (double delta : {0.005, 0.01, 0.02, 0.05, 0.1}) {
    const double eps = viscoelastic_restitution_of(delta);
    EXPECT_NEAR(eps, 1.0 - c1 * delta + c2 * delta * delta, 2.0 * delta * delta * delta) << "delta " << delta;
    EXPECT_LT(eps, previous);
    previous = eps;
    EXPECT_NEAR(viscoelastic_delta_for(eps), delta, 1e-9);
  }
  EXPECT_EQ(viscoelastic_restitution_of(0.0), 1.0);
  // Below the truncated series' minimum of 0.583 (the DEM test above checks the values there).
  EXPECT_LT(viscoelastic_restitution_of(1.0), 0.4);
  EXPECT_LT(viscoelastic_restitution_of(4.0), 0.01);
}

TEST(DemImpact, SlidingBranchIsWalton) {
  // Low friction, glancing impacts: the contact slides throughout and Walton's
  // beta = -1 + mu (1+e)(1 + 1/q) / tan psi holds (theory notes §3).
  const double mu = 0.05, e = 0.8;
  const Scenario s = pair_scenario({"contact.friction_coefficient=0.05", "contact.youngs_modulus=5e9"});
  const double q = s.particles.reduced_inertia();
  for (double tan_psi : {2.0, 4.0}) {
    const Impact i = collide(s, 1.0, tan_psi);
    const double walton = -1 + mu * (1 + i.restitution) * (1 + 1 / q) / tan_psi;
    EXPECT_NEAR(i.tangential_restitution, walton, 0.01) << "tan psi " << tan_psi;
    EXPECT_NEAR(i.restitution, e, 5e-3);
  }
}

TEST(DemImpact, StickingLinearSpringHasTheAnalyticTangentialRestitution) {
  // Linear normal and tangential springs, no damping, infinite friction: g_t oscillates at
  // w_t = sqrt(k_t K_t) during the half period pi/w_n of the normal one, so
  // beta = -cos(pi w_t/w_n), w_t/w_n = sqrt((k_t/k_n)(K_t/K_n)) (Schaefer, Dippel & Wolf, J. Phys. I 6, 5 (1996)).
  for (double ratio : {0.2, 2.0 / 7.0, 0.5}) {
    const Scenario s =
        pair_scenario({"contact.normal_model=linear", "contact.normal_restitution=1.0",
                       "contact.friction_coefficient=1e6", "contact.tangential_damping=0", "contact.youngs_modulus=5e9",
                       "contact.tangential_stiffness_ratio=" + std::to_string(ratio)});
    const double q = s.particles.reduced_inertia();
    const double beta = -std::cos(std::numbers::pi * std::sqrt(ratio * (1 + 1 / q)));
    const Impact i = collide(s, 0.5, 0.3);
    EXPECT_NEAR(i.tangential_restitution, beta, 0.01) << "k_t/k_n " << ratio;
    EXPECT_LT(i.max_energy_error, 1e-4) << "no damping: kinetic plus spring energy conserved during the contact";
  }
}

TEST(DemImpact, HertzMindlinSticksAtHighFrictionWithOneTangentialRestitution) {
  // The rigid-body (Walton) picture: below the critical angle the contact sticks and beta takes
  // one value beta_0, independent of the angle; far above, the sliding branch.
  const Scenario s = pair_scenario({"contact.friction_coefficient=1e6", "contact.youngs_modulus=5e9"});
  const double beta_small = collide(s, 0.5, 0.05).tangential_restitution;
  const double beta_mid = collide(s, 0.5, 0.3).tangential_restitution;
  EXPECT_NEAR(beta_small, beta_mid, 0.02);
  EXPECT_GT(beta_small, -1.0);
  EXPECT_LT(beta_small, 1.0);
}

TEST(DemImpact, FrictionlessObliqueImpactConservesEnergyWithoutDamping) {
  const Scenario s = pair_scenario({"contact.normal_restitution=1.0", "contact.friction_coefficient=0"});
  const Impact i = collide(s, 0.7, 1.0);
  EXPECT_LT(i.energy_error, 1e-6);
  EXPECT_NEAR(i.restitution, 1.0, 1e-4);
}

TEST(DemWall, WallRestitutionAndContactCount) {
  Scenario s = scenario_from(R"(
[box]
size = [0.3, 0.3, 0.3]
)" + roughgas::testing::rubber_spheres(1) +
                             R"([contact]
normal_restitution = 0.8
[wall]
normal_restitution = 0.6
youngs_modulus = 1e9
[initial]
translational_energy = 1e-3
rotational_energy = 0.0
[run]
duration = 1.0
[dem]
time_step_safety = 0.005
)");
  ParticleState st;
  st.position = {Eigen::Vector3d(0.0176, 0.15, 0.15)};
  st.velocity = {Eigen::Vector3d(-0.4, 0, 0)};
  st.angular_velocity = {Eigen::Vector3d::Zero()};
  s.dem.max_impact_speed = 0.4;
  dem::Simulation sim(s, st, 1);
  sim.run(0.05);
  EXPECT_NEAR(sim.state().velocity[0].x() / 0.4, 0.6, 2e-3);
  EXPECT_EQ(sim.statistics().wall_contacts, 1u);
  EXPECT_EQ(sim.statistics().pair_contacts, 0u);
}

TEST(DemSensors, BodyFrameSpinAndSampleRate) {
  Scenario s = load_scenario(
      std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
      {"dem.sensor_particles=[0, 5]", "dem.sensor_rate=1600", "run.duration=1.0", "output.histogram_times=[]"});
  const dem::Output out = dem::run(s, 0);
  ASSERT_EQ(out.sensors.size(), 2u);
  const auto& track = out.sensors[0];
  EXPECT_NEAR(static_cast<double>(track.time.size()), 1600.0, 2.0);
  // The gyroscope reads the spin in the particle frame: the same magnitude as in the lab.
  const ParticleState st = initial_state(s, realization_seed(s.initial.seed, 0));
  EXPECT_NEAR(track.angular_velocity.front().norm(), st.angular_velocity[0].norm(), 1e-9);
  // Between collisions the accelerometer reads zero; during one it reads the contact force.
  double peak = 0.0;
  for (const auto& a : track.acceleration) peak = std::max(peak, a.norm());
  EXPECT_GT(peak, 1.0);
}

TEST(DemImpact, ViscousTangentialModelStopsOrSlides) {
  // Haff & Werner's history-free friction: below the critical angle the contact-point slip is
  // brought to rest (beta = 0), above it the contact slides (Walton's sliding branch).
  const Scenario s = pair_scenario(
      {"contact.tangential_model=viscous", "contact.youngs_modulus=5e9", "contact.friction_coefficient=0.5"});
  const double q = s.particles.reduced_inertia();
  EXPECT_NEAR(collide(s, 0.5, 0.3).tangential_restitution, 0.0, 0.03);
  const Impact glancing = collide(s, 0.5, 8.0);
  EXPECT_NEAR(glancing.tangential_restitution, -1 + 0.5 * (1 + glancing.restitution) * (1 + 1 / q) / 8.0, 0.01);
}

TEST(DemCheckpoint, ResumedRunIsIdenticalToAnUninterruptedOne) {
  // Walls, open contacts with spring history, the jitter's random generator, sensors: every
  // piece of state a checkpoint must carry.
  const std::string checkpoint = ROUGHGAS_BINARY_DIR "/tests/dem_resume_test_checkpoint.h5";
  std::remove(checkpoint.c_str());
  const Scenario s = load_scenario(
      std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml",
      {"run.duration=0.6", "run.samples=13", "output.histogram_times=[]", "dem.sensor_particles=[3]",
       "effects.residual_acceleration.acceleration=0.6", "effects.residual_acceleration.correlation_time=0.05"});
  const dem::Output uninterrupted = dem::run(s, 2);
  CheckpointOptions write;
  write.path = checkpoint;
  write.interval = 0.0;  // after every slice: the file left behind is some slices before the end
  write.work_per_slice = 57 * 500;
  const dem::Output with_checkpoints = dem::run(s, 2, false, write);
  ASSERT_LT(read_series(checkpoint).time.size(), uninterrupted.series.time.size());
  ASSERT_GT(read_series(checkpoint).time.size(), 1u);
  CheckpointOptions resume;
  resume.resume = checkpoint;
  const dem::Output resumed = dem::run(s, 2, false, resume);
  for (const dem::Output* other : {&with_checkpoints, &resumed}) {
    SCOPED_TRACE(other == &resumed ? "resumed" : "with checkpoints");
    EXPECT_EQ(other->series.translational_energy, uninterrupted.series.translational_energy);
    EXPECT_EQ(other->series.rotational_energy, uninterrupted.series.rotational_energy);
    EXPECT_EQ(other->series.collisions_wall, uninterrupted.series.collisions_wall);
    EXPECT_EQ(other->statistics.steps, uninterrupted.statistics.steps);
    ASSERT_EQ(other->contacts.size(), uninterrupted.contacts.size());
    for (std::size_t k = 0; k < other->contacts.size(); ++k) {
      EXPECT_EQ(other->contacts[k].start_time, uninterrupted.contacts[k].start_time) << k;
      EXPECT_EQ(other->contacts[k].max_overlap, uninterrupted.contacts[k].max_overlap) << k;
    }
    ASSERT_EQ(other->sensors.size(), 1u);
    EXPECT_EQ(other->sensors[0].time, uninterrupted.sensors[0].time);
    ASSERT_EQ(other->sensors[0].acceleration.size(), uninterrupted.sensors[0].acceleration.size());
    EXPECT_EQ(other->sensors[0].acceleration.back(), uninterrupted.sensors[0].acceleration.back());
  }
  // Another scenario's checkpoint is refused, naming both.
  Scenario other = s;
  other.resolved_toml += "# changed\n";
  other.source = "other.toml";
  try {
    dem::run(other, 2, false, resume);
    ADD_FAILURE() << "resumed another scenario's checkpoint";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.toml"), std::string::npos) << e.what();
  }
  std::remove(checkpoint.c_str());
}
