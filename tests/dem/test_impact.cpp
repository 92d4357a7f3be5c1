// Single DEM impacts (dem/impact.hpp) against what they must obey: the restitution the damping
// was built for, the homogeneity of the tangential spring in (g_t, mu), gross sliding as
// Walton's -1 + 1/chi; and the kinetic theory with the measured beta(chi) against a DEM gas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/scenario.hpp"
#include "core/soft_tangential.hpp"
#include "dem/engine.hpp"
#include "dem/impact.hpp"
#include "kinetic_theory/box_model.hpp"

using namespace roughgas;

namespace {
Scenario hidden_effect_box(std::vector<std::string> sets = {}) {
  return load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml", sets);
}
}  // namespace

TEST(SoftContactFace, RestitutionHomogeneityAndGrossSliding) {
  const Scenario s = hidden_effect_box({"dem.time_step_safety=0.005"});
  const double stretch = 1.0 + 1.0 / s.particles.reduced_inertia();
  for (bool wall : {false, true}) {
    // Hertz with the delta^{1/4} damping: e exactly (Antypov & Elliott 2011), at any angle that
    // does not turn a pair's normal much during the contact.
    for (double t : {0.1, 1.0})
      EXPECT_NEAR(dem::single_impact(s, wall, t).normal_restitution, 0.8, 0.005) << wall << " " << t;
    // Half the friction at half the angle: the same beta (the spring's equations are homogeneous
    // in g_t and mu; the normal history differs only by the time step's share of it).
    Scenario half = s;
    half.contact.friction_coefficient = half.wall.friction_coefficient = 0.25;
    for (double t : {0.3, 1.2})
      EXPECT_NEAR(dem::single_impact(half, wall, 0.5 * t).tangential_restitution,
                  dem::single_impact(s, wall, t).tangential_restitution, 5e-3)
          << wall << " " << t;
  }
  // A wall does not turn: sliding from first touch to separation gives the Coulomb impulse
  // mu (1+e) m g_n, Walton's -1 + 1/chi (a soft pair gains normal speed at such angles).
  for (double chi : {3.0, 8.0})
    EXPECT_NEAR(dem::single_impact(s, true, chi * 0.5 * 1.8 * stretch).tangential_restitution, -1.0 + 1.0 / chi, 5e-3)
        << chi;
  // The curve: a sticking plateau, not Walton's beta_0 = 0.08 matched over the gas's impacts
  // but about -0.28, a maximum near chi = 0.55 (micro-slip; Maw, Barber & Fawcett 1976), then
  // the sliding branch.
  const auto curve = dem::tangential_restitution_curve(hidden_effect_box(), false);
  EXPECT_LT(curve->beta(0.01), -0.2);
  EXPECT_GT(curve->beta(0.55), 0.2);
  EXPECT_NEAR(curve->beta(3.0), -1.0 + 1.0 / 3.0, 0.15);
}

// A sphere that does not part from the wall (e near 0, sticking) rolls along it into the box's
// other faces: no binary impact, so single_impact throws rather than return what those faces did.
// A flat wall leaves the normal motion alone, so a glancing sticking impact at e = 0.2 keeps it.
TEST(SoftContactFace, AContactThatDoesNotEndIsNoImpact) {
  Scenario s = hidden_effect_box();
  s.wall.friction_coefficient = 1e6;
  s.wall.normal_restitution = 1e-9;
  try {
    dem::single_impact(s, true, 1.0);
    ADD_FAILURE() << "single_impact returned for a sphere that stays on the wall";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("had not ended"), std::string::npos) << e.what();
  }
  s.wall.normal_restitution = 0.2;
  for (double tan_psi : {1e4, 1e6}) EXPECT_NEAR(dem::single_impact(s, true, tan_psi).normal_restitution, 0.2, 0.005);
}

namespace {
struct Deviation {
  double walton, soft;  // rms of model/DEM - 1 over E_T and E_R at every sample after t = 0
};

// The DEM gas's mean cooling (realizations of dem::run) against the kinetic theory with
// Walton's rule at the scenario's beta_0 and with the DEM contacts' measured beta(chi).
Deviation theory_against_dem(const Scenario& s, int realizations) {
  std::vector<double> et, er, time;
  for (int r = 0; r < realizations; ++r) {
    const Series d = dem::run(s, r).series;
    if (et.empty()) et.assign(d.time.size(), 0.0), er.assign(d.time.size(), 0.0), time = d.time;
    for (std::size_t i = 0; i < d.time.size(); ++i) {
      et[i] += d.translational_energy[i] / realizations;
      er[i] += d.rotational_energy[i] / realizations;
    }
  }
  auto deviation = [&](const Scenario& theory_scenario) {
    const Series t = kinetic_theory::run(theory_scenario, time);
    double sum = 0;
    for (std::size_t i = 1; i < time.size(); ++i)
      sum += std::pow(t.translational_energy[i] / et[i] - 1, 2) + std::pow(t.rotational_energy[i] / er[i] - 1, 2);
    return std::sqrt(sum / (2.0 * (time.size() - 1)));
  };
  Scenario soft = s;
  soft.theory.dem_contact_face = true;
  return {deviation(s), deviation(dem::with_dem_contact_face(soft))};
}
}  // namespace

// The Maxwellian theory with the measured beta(chi) against DEM gases of the hidden-effect box
// (16 realizations: noise about 0.01 in this rms): where the pairs stick (mu = 2) it follows the
// DEM and Walton's beta_0 = 0.08, matched at mu = 0.5, does not; at low friction both slide
// alike; at mu = 0.5 the matched beta_0 is the better face (measured 0.050 against 0.105 with 32 realizations: the
// soft face gets the spin-up right, then keeps too much spin; README, "Hidden-effect test").
TEST(SoftContactFace, TheoryWithTheMeasuredBetaAgainstTheDemGas) {
  const int realizations = 16;
  auto run = [&](std::vector<std::string> sets) {
    const Deviation d = theory_against_dem(hidden_effect_box(sets), realizations);
    std::printf("%s: rms deviation, Walton %.4f, measured beta(chi) %.4f\n",
                sets.empty() ? "declared" : sets[0].c_str(), d.walton, d.soft);
    return d;
  };
  const Deviation sticking = run({"contact.friction_coefficient=2", "wall.friction_coefficient=2"});
  EXPECT_LT(sticking.soft, 0.07);
  EXPECT_GT(sticking.walton, 0.09);
  const Deviation sliding = run({"contact.friction_coefficient=0.03", "wall.friction_coefficient=0.03"});
  EXPECT_LT(sliding.soft, 0.04);
  EXPECT_NEAR(sliding.soft, sliding.walton, 0.01);
  const Deviation declared = run({});
  EXPECT_LT(declared.walton, 0.085);
}
