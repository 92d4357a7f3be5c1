// The LAMMPS export without LAMMPS: the Tsuji calibration against the bisection that ran LAMMPS
// itself (shared/reference/lammps/calib/calib_results.txt), the deck's moduli against Hertz's
// effective modulus, the data file against the DEM's initial state, and the refusals.
#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "core/contact/submodels/normal_hertz.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/hertz.hpp"
#include "core/initial_state.hpp"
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
      {"effects.residual_acceleration.correlation_time=0.01", "effects.residual_acceleration.correlation_time"},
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
