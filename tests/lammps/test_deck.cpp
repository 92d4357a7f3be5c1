// The LAMMPS export without LAMMPS: the Tsuji calibration against the bisection that ran LAMMPS
// itself (shared/reference/lammps/calib/calib_results.txt), the deck's moduli against Hertz's
// effective modulus, the data file against the DEM's initial state, the g-jitter's table against
// the DEM's impulse, the wiggles against core/drive.hpp, the species' types and walls, and the
// refusals.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>

#include "core/contact/submodels/normal_hertz.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/hertz.hpp"
#include "core/drive.hpp"
#include "core/initial_state.hpp"
#include "dem/engine.hpp"
#include "lammps/deck.hpp"

using namespace roughgas;

namespace {

Scenario drop57(const std::vector<std::string>& overrides = {}) {
  return load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml", overrides);
}

std::string file_of(const std::vector<lammps::DeckFile>& deck, const std::string& name) {
  for (const auto& f : deck)
    if (f.name == name) return f.text;
  ADD_FAILURE() << "no " << name;
  return "";
}

// The numbers after `prefix` on the deck's line that starts with it.
std::vector<double> numbers_after(const std::string& deck, const std::string& prefix) {
  std::istringstream in(deck.substr(deck.find(prefix) + prefix.size()));
  std::string line;
  std::getline(in, line);
  std::istringstream words(line);
  std::vector<double> out;
  for (std::string w; words >> w;) {
    try {
      std::size_t used = 0;
      const double v = std::stod(w, &used);
      if (used == w.size()) out.push_back(v);
    } catch (const std::exception&) {
    }
  }
  return out;
}

std::string refusal(const Scenario& s) {
  try {
    lammps::export_deck(s, 0);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// LAMMPS's bisection without limit_damping: c = 0.72927 gives e = 0.80001 head-on. The DEM's
// dashpot for e = 0.8 (Antypov & Elliott's exact alpha) inverts to the same c.
TEST(LammpsDeck, TsujiCoefficientIsLammpsOwnCalibration) {
  const double alpha = contact::NormalHertz::dashpot_for_restitution(0.8);
  const double c = lammps::tsuji_coefficient(alpha, "e");
  EXPECT_NEAR(c, 0.72927, 2e-4);
  EXPECT_NEAR(lammps::tsuji_alpha(c), alpha, 1e-12);
  EXPECT_THROW(lammps::tsuji_coefficient(contact::NormalHertz::dashpot_for_restitution(0.05), "e"), InputError);
}

// pair_style granular mixes E/(2(1 - nu^2)) for two spheres; fix wall/gran takes E/(2(1 - nu)).
TEST(LammpsDeck, ModuliGiveHertzEffectiveModulus) {
  const Scenario s = drop57({"particles.moment_of_inertia=2.744e-6"});
  const std::string deck = file_of(lammps::export_deck(s, 0), lammps::kDeckFile);
  const double e_star = effective_modulus(50e6, 0.45, 50e6, 0.45);
  const std::vector<double> pair = numbers_after(deck, "pair_coeff * * hertz/material");
  ASSERT_GE(pair.size(), 3u);
  EXPECT_NEAR(pair[0] / (2.0 * (1.0 - pair[2] * pair[2])), e_star, 1e-6 * e_star);
  const std::vector<double> wall = numbers_after(deck, "fix wall_x all wall/gran granular hertz/material");
  ASSERT_GE(wall.size(), 3u);
  EXPECT_NEAR(wall[0] / (2.0 * (1.0 - wall[2])), e_star, 1e-6 * e_star);
  // Wall e = 0.9 and pair e = 0.8: two Tsuji coefficients, each LAMMPS's calibration of its e.
  EXPECT_NEAR(pair[1], 0.72927, 2e-4);
  EXPECT_GT(wall[1], pair[1]);
  // No limit_damping: the DEM's normal force turns tensile at the end of a damped contact.
  const std::size_t line = deck.find("pair_coeff");
  EXPECT_EQ(deck.substr(line, deck.find('\n', line) - line).find("limit_damping"), std::string::npos);
}

TEST(LammpsDeck, DataFileHoldsTheDemInitialState) {
  const Scenario s = drop57({"particles.moment_of_inertia=2.744e-6"});
  const ParticleState st = initial_state(s, realization_seed(s.initial.seed, 2));
  std::istringstream data(file_of(lammps::export_deck(s, 2), lammps::kDataFile));
  std::string line;
  while (std::getline(data, line) && line != "Velocities") {
  }
  std::getline(data, line);
  for (int i = 0; i < s.particles.count; ++i) {
    int id = 0;
    double v[6];
    data >> id >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5];
    ASSERT_EQ(id, i + 1);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(v[k], st.velocity[i][k]);
      EXPECT_EQ(v[3 + k], st.angular_velocity[i][k]);
    }
  }
}

TEST(LammpsDeck, RefusesWhatLammpsCannotExpress) {
  EXPECT_EQ(refusal(drop57()), "") << "I = 2.74e-6 kg m^2 lies within 1 % of (2/5) m R^2";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"effects.air_drag_quadratic.air_density=1.2", "effects.air_drag_quadratic"},
      {"particles.moment_of_inertia=4e-6", "particles.moment_of_inertia"},
      {"contact.normal_restitution=0.05", "[contact] normal_restitution"},
  };
  for (const auto& [override_text, named] : cases) {
    const std::string message = refusal(drop57({override_text}));
    EXPECT_NE(message.find(named), std::string::npos) << override_text << ": " << message;
    EXPECT_NE(message.find("allowed"), std::string::npos) << message;
  }
}

TEST(LammpsDeck, ExpressesLinearDragAndASteadyField) {
  const std::string deck = file_of(
      lammps::export_deck(
          drop57({"effects.air_drag_linear.viscosity=1.81e-5", "effects.residual_acceleration.acceleration=1e-3"}), 0),
      lammps::kDeckFile);
  // fix langevin's damp is m/c with c = 6 pi mu R (Stokes).
  const double damp = numbers_after(deck, "fix drag all langevin")[2];
  EXPECT_NEAR(damp, 0.0224 / (6.0 * 3.14159265358979323846 * 1.81e-5 * 0.0175), 1e-9 * damp);
  EXPECT_NEAR(numbers_after(deck, "fix field all gravity")[0], 1e-3, 1e-15);
}

namespace {

Scenario scenario(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/" + name + ".toml", overrides);
}

std::vector<double> lines_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

// Every run's length in the deck, in order.
std::vector<long> run_lengths(const std::string& deck) {
  std::istringstream in(deck);
  std::vector<long> out;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("run ", 0) == 0) out.push_back(std::stol(line.substr(4)));
  return out;
}

// The LAMMPS step at which the deck's line starting with `prefix` is read: the runs before it,
// from the last reset_timestep.
long step_of(const std::string& deck, const std::string& prefix) {
  std::istringstream in(deck);
  long step = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return step;
    if (line.rfind("run ", 0) == 0) step += std::stol(line.substr(4));
    if (line.rfind("reset_timestep ", 0) == 0) step = std::stol(line.substr(15));
  }
  ADD_FAILURE() << "no line " << prefix;
  return -1;
}

long export_value(const std::vector<lammps::DeckFile>& deck, const std::string& key) {
  std::istringstream in(file_of(deck, lammps::kExportFile));
  for (std::string k, v; in >> k >> v;)
    if (k == key) return std::stol(v);
  ADD_FAILURE() << "no " << key;
  return 0;
}

}  // namespace

// The velocity velocity Verlet gives a sphere under the jitter's stretches as LAMMPS holds them:
// fix addforce at a[k] from the first step after stretch k's start, the force at step 0 a[0]
// (the run's set-up), v(E_k) = v0 + dt (a_0/2 + sum_j K_j a_j - a_k/2), at each stretch's end.
std::vector<Eigen::Vector3d> stretch_velocities(const Eigen::Vector3d& v0, const std::vector<std::vector<double>>& a,
                                                long stretch, long steps, double dt) {
  auto at = [&](std::size_t k) { return Eigen::Vector3d(a[0][k], a[1][k], a[2][k]); };
  Eigen::Vector3d sum = 0.5 * at(0);
  std::vector<Eigen::Vector3d> out;
  for (std::size_t k = 0; k < a[0].size(); ++k) {
    sum += static_cast<double>(std::min(stretch, steps - static_cast<long>(k) * stretch)) * at(k);
    out.push_back(v0 + dt * (sum - 0.5 * at(k)));
  }
  return out;
}

// The jitter's table against the DEM itself: one sphere in a periodic box feels nothing but the
// field, so its velocity is v0 plus the field's impulse; the deck's stretches must give the DEM's
// velocity at every stretch's end within dt/2 of the field's change in a stretch (not growing).
TEST(LammpsDeck, JitterTableCarriesTheDemsImpulse) {
  const double rms = 0.5;
  const Scenario s =
      scenario("drop57",
               {"particles.count=1", "box.boundary=\"periodic\"", "particles.moment_of_inertia=2.744e-6",
                "effects.residual_acceleration.acceleration=0.5", "effects.residual_acceleration.correlation_time=0.02",
                "run.duration=0.05", "dem.max_impact_speed=1.0", "output.histogram_times=[]"});
  const std::vector<lammps::DeckFile> deck = lammps::export_deck(s, 3);
  const std::uint64_t seed = realization_seed(s.initial.seed, 3);
  dem::Simulation sim(s, initial_state(s, seed), seed);
  const double dt = sim.time_step();
  const std::string text = file_of(deck, lammps::kDeckFile);
  const std::vector<long> runs = run_lengths(text);
  ASSERT_EQ(runs.size(), 1u);
  const long stretch = std::stol(text.substr(text.find(" every ", text.find("\nrun ")) + 7));
  EXPECT_EQ(stretch, std::lround(0.02 / 50.0 / dt)) << "t_j/50";
  std::vector<std::vector<double>> a;
  for (const char* f : lammps::kJitterFiles) a.push_back(lines_of(file_of(deck, f)));
  ASSERT_EQ(a[0].size(), static_cast<std::size_t>((runs[0] + stretch - 1) / stretch));
  const std::vector<Eigen::Vector3d> v = stretch_velocities(sim.state().velocity[0], a, stretch, runs[0], dt);
  double square = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    sim.run(static_cast<double>(std::min(runs[0], static_cast<long>(k + 1) * stretch)) * dt);
    ASSERT_NEAR((sim.state().velocity[0] - v[k]).norm(), 0.0, 0.5 * dt * rms) << "stretch " << k;
    square += Eigen::Vector3d(a[0][k], a[1][k], a[2][k]).squaredNorm();
  }
  // The impulse of the whole run, 0.05 s of a 0.5 m/s^2 field, is far above the bound.
  EXPECT_GT((sim.state().velocity[0] - initial_state(s, seed).velocity[0]).norm(), 1000 * dt * rms);
  EXPECT_NEAR(std::sqrt(square / a[0].size()), rms, 0.3) << "an OU field of 0.5 m/s^2 rms over 2.5 t_j";
}

namespace {
// The DEM's time step for realization 0 of `s`, the one the deck of realization 0 runs at.
double realization_time_step(const Scenario& s) {
  const std::uint64_t seed = realization_seed(s.initial.seed, 0);
  return dem::Simulation(s, initial_state(s, seed), seed).time_step();
}
}  // namespace

// The wiggles against core/drive.hpp: LAMMPS's wall at c + A - A cos(2 pi (L - L0) dt/P), L0 the
// step its fix is made, L = first_step + n at the DEM's step n, stands where the DEM's wall does.
TEST(LammpsDeck, WiggleFollowsTheDemsDrive) {
  const Scenario s = scenario("driven57", {"particles.moment_of_inertia=2.744e-6", "drive.phase=[0.7, 3.14159]"});
  const std::vector<lammps::DeckFile> deck = lammps::export_deck(s, 0);
  const std::string text = file_of(deck, lammps::kDeckFile);
  const long first = export_value(deck, "first_step");
  const double dt = realization_time_step(s);
  const std::array<WallMotion, 6> motion = wall_motions(s);
  EXPECT_GT(first, 0);
  EXPECT_LT(first * dt, 1.0 / 15.0) << "at most a period before t = 0";
  for (const auto& [wall, prefix] : {std::pair{0, "fix wall_xlo all"}, std::pair{1, "fix wall_xhi all"}}) {
    const long made = step_of(text, prefix);
    const std::string line = text.substr(text.find(prefix), text.find('\n', text.find(prefix)) - text.find(prefix));
    const std::vector<double> w = numbers_after(line, " wiggle x");
    ASSERT_EQ(w.size(), 2u) << line;
    const std::vector<double> plane = numbers_after(line, "xplane");
    ASSERT_FALSE(plane.empty()) << line;
    const double amplitude = w[0], period = w[1];
    for (double t : {0.0, 0.013, 0.5, 7.31}) {
      const long n = std::lround(t / dt);
      const double arg = 2.0 * std::numbers::pi / period * static_cast<double>(first + n - made) * dt;
      const double lammps_wall = plane[0] + amplitude - amplitude * std::cos(arg);
      EXPECT_NEAR(lammps_wall, wall_coordinate(s.box.size, wall, motion[wall], n * dt),
                  amplitude * motion[wall].angular_frequency * dt)
          << prefix << " at t = " << t;
    }
  }
}

// A drive that ends: the wall stands where it stopped, from a run of its own that starts at the
// drive's end with every wall's fix made anew, and the samples' list repeats the sample pending
// there (the set-up reads one).
TEST(LammpsDeck, DriveEndStopsTheWallWhereTheDemsStops) {
  const Scenario s =
      scenario("drop57_excited", {"particles.moment_of_inertia=2.744e-6", "drive.end=0.3", "run.duration=0.5",
                                  "run.spacing=\"linear\"", "run.samples=11", "output.histogram_times=[]"});
  const std::vector<lammps::DeckFile> deck = lammps::export_deck(s, 0);
  const std::string text = file_of(deck, lammps::kDeckFile);
  const long first = export_value(deck, "first_step");
  const double dt = realization_time_step(s);
  const long end = std::lround(0.3 / dt);
  const std::size_t unfix = text.find("unfix wall_xlo\n", text.find("fix integrate"));
  ASSERT_NE(unfix, std::string::npos);
  EXPECT_EQ(step_of(text, "unfix wall_xlo"), first + end);
  for (const char* fix : {"unfix wall_xhi\n", "unfix wall_y\n", "unfix wall_z\n"})
    EXPECT_NE(text.find(fix, text.find("fix integrate")), std::string::npos) << fix << ": every wall's fix anew";
  const std::size_t remade = text.find("fix wall_xlo all", unfix);
  const std::string line = text.substr(remade, text.find('\n', remade) - remade);
  EXPECT_EQ(line.find("wiggle"), std::string::npos) << line;
  const double stopped = wall_motions(s)[0].displacement(0.3);
  EXPECT_NE(line.find(fmt::format("xplane {:.17g} NULL", stopped)), std::string::npos) << line;
  // Samples every 0.05 s from t = 0 at the drive's end (run.origin = "drive_end"), the one after
  // it listed twice.
  const std::vector<double> steps = lines_of(file_of(deck, lammps::kSampleStepsFile));
  ASSERT_EQ(steps.size(), 11u + 1u + 1u);
  EXPECT_EQ(steps[0], first + end);
  EXPECT_EQ(steps[1], first + std::lround((0.3 + 0.05) / dt));
  EXPECT_EQ(steps[1], steps[2]);
  EXPECT_EQ(run_lengths(text).back(), std::lround(0.8 / dt) - end);
}

// [species.smart]: an atom type of its own mass, pair_coeff for each pair of types, and fixes
// wall/gran per type (a group each) with the species' wall restitution in Tsuji's coefficient.
TEST(LammpsDeck, SpeciesAreAtomTypesWithTheirOwnWalls) {
  const Scenario s = scenario("parabolic120", {"particles.moment_of_inertia=2.744e-6"});
  const std::vector<lammps::DeckFile> deck = lammps::export_deck(s, 0);
  const std::string text = file_of(deck, lammps::kDeckFile);
  EXPECT_NE(text.find("group kind2 type 2"), std::string::npos);
  for (const char* pair : {"pair_coeff 1 1 ", "pair_coeff 1 2 ", "pair_coeff 2 2 "})
    EXPECT_NE(text.find(pair), std::string::npos) << pair;
  for (const auto& [prefix, e] : {std::pair{"fix wall_x_kind1 kind1 wall/gran granular hertz/material", 0.9},
                                  std::pair{"fix wall_x_kind2 kind2 wall/gran granular hertz/material", 0.7}}) {
    const std::vector<double> w = numbers_after(text, prefix);
    ASSERT_GE(w.size(), 2u) << prefix;
    EXPECT_NEAR(lammps::tsuji_alpha(w[1]), contact::NormalHertz::dashpot_for_restitution(e), 1e-12) << prefix;
  }
  std::istringstream data(file_of(deck, lammps::kDataFile));
  std::string line;
  while (std::getline(data, line) && line != "Atoms # sphere") {
  }
  std::getline(data, line);
  for (int i = 0; i < 120; ++i) {
    int id = 0, type = 0;
    double d = 0.0, density = 0.0, x[3];
    data >> id >> type >> d >> density >> x[0] >> x[1] >> x[2];
    const double mass = density * std::numbers::pi / 6.0 * d * d * d;
    EXPECT_EQ(type, i < 90 ? 1 : 2);
    EXPECT_NEAR(mass, i < 90 ? 0.0224 : 0.0175, 1e-15);
  }
}

TEST(LammpsDeck, RefusesDrivesAndSpeciesItCannotExpress) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"drive.start=0.5"}, "drive.phase"},
      {{"species.smart.moment_of_inertia=3e-6"}, "species.smart.moment_of_inertia"},
      {{"effects.air_drag_linear.viscosity=1.81e-5"}, "[species.smart]"},
  };
  for (const auto& [overrides, named] : cases) {
    std::vector<std::string> o = overrides;
    o.push_back("particles.moment_of_inertia=2.744e-6");
    const std::string message = refusal(scenario("parabolic120", o));
    EXPECT_NE(message.find(named), std::string::npos) << overrides.front() << ": " << message;
    EXPECT_NE(message.find("allowed"), std::string::npos) << message;
  }
  // A later start with the phase the wiggle starts from (-pi/2: at rest, drawn back) is expressible.
  EXPECT_EQ(refusal(scenario("parabolic120", {"particles.moment_of_inertia=2.744e-6", "drive.start=0.5",
                                              "drive.phase=[-1.5707963267948966, -1.5707963267948966]"})),
            "");
}
