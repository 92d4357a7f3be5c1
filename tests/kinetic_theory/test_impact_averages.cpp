// The Maxwellian impact averages against the closed forms of the theory notes (§1, §3, §5a),
// their limits, and Monte Carlo averages of the collision rules themselves (core/).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <cstdio>
#include <random>

#include "core/collision_rules.hpp"
#include "tests/test_support.hpp"
#include "core/error.hpp"
#include "core/scenario.hpp"
#include "core/soft_tangential.hpp"
#include "kinetic_theory/box_model.hpp"
#include "kinetic_theory/homogeneous_cooling.hpp"
#include "kinetic_theory/impact_averages.hpp"

using namespace roughgas;
using namespace roughgas::kinetic_theory;

namespace {

const ParticleSpec kSphere{57, 0.035, 0.0224, 2.74e-6};  // the paper's rubber sphere, q = 0.399

ContactLaw law(double e, TangentialModel model, double beta, double mu = 0.0) {
  ContactLaw l;
  l.normal_restitution = e;
  l.tangential = model;
  l.tangential_restitution = beta;
  l.friction_coefficient = mu;
  return l;
}

struct Estimate {
  double mean, error;
};

// Flux-weighted Monte Carlo mean of the energy changes the rule itself produces.
std::pair<Estimate, Estimate> monte_carlo(bool wall, const ContactLaw& l, double t_t, double t_r, int samples) {
  std::mt19937_64 rng(2024);
  const double sv = std::sqrt(t_t / kSphere.mass), sw = std::sqrt(t_r / kSphere.moment_of_inertia);
  std::normal_distribution<double> g(0.0, 1.0);
  auto vec = [&](double s) { return Eigen::Vector3d(s * g(rng), s * g(rng), s * g(rng)); };
  const BodyInertia b = body_inertia(kSphere);
  double sw_total = 0, st = 0, st2 = 0, sr = 0, sr2 = 0;
  for (int k = 0; k < samples; ++k) {
    Kinematics a{vec(sv), vec(sw)}, c{vec(sv), vec(sw)};
    double dt, dr, weight;
    if (wall) {
      const Eigen::Vector3d n(0, 0, 1);
      weight = std::max(0.0, -a.velocity.dot(n));
      if (weight == 0) continue;
      const WallCollision out = collide_wall(a, n, b, l);
      dt = 0.5 * b.mass * (out.body.velocity.squaredNorm() - a.velocity.squaredNorm());
      dr = 0.5 * b.moment_of_inertia * (out.body.angular_velocity.squaredNorm() - a.angular_velocity.squaredNorm());
    } else {
      const Eigen::Vector3d n = vec(1.0).normalized();
      weight = std::max(0.0, -(a.velocity - c.velocity).dot(n));
      if (weight == 0) continue;
      const PairCollision out = collide_pair(a, c, n, b, b, l);
      dt = 0.5 * b.mass *
           (out.first.velocity.squaredNorm() + out.second.velocity.squaredNorm() - a.velocity.squaredNorm() -
            c.velocity.squaredNorm());
      dr = 0.5 * b.moment_of_inertia *
           (out.first.angular_velocity.squaredNorm() + out.second.angular_velocity.squaredNorm() -
            a.angular_velocity.squaredNorm() - c.angular_velocity.squaredNorm());
    }
    sw_total += weight;
    st += weight * dt, st2 += weight * dt * dt;
    sr += weight * dr, sr2 += weight * dr * dr;
  }
  // Error of a ratio estimator, crude but conservative: sqrt(weighted variance / effective n).
  const double n_eff = samples / 2.0;
  const double mt = st / sw_total, mr = sr / sw_total;
  return {{mt, std::sqrt(std::max(0.0, st2 / sw_total - mt * mt) / n_eff)},
          {mr, std::sqrt(std::max(0.0, sr2 / sw_total - mr * mr) / n_eff)}};
}

}  // namespace

TEST(ImpactAverages, ConstantRestitutionIsHuthmannZippelius) {
  const double q = kSphere.reduced_inertia();
  for (double e : {0.6, 0.8, 1.0})
    for (double beta : {-1.0, -0.3, 0.0, 0.4, 1.0}) {
      const auto k = cooling_coefficients(e, beta, q);
      const double tt = 1e-4, tr = 0.7e-4;
      const EnergyChange d =
          mean_energy_change(pair_geometry(kSphere, tt, tr), law(e, TangentialModel::constant, beta));
      // (omega/3) <dE> = G [-A T^{3/2} + B T^{1/2} T_r] with G = (4/3) omega / sqrt(T): <dE> = 4(-A T + B T_r).
      EXPECT_NEAR(d.translational, 4 * (-k.A * tt + k.B * tr), 1e-13 * tt);
      EXPECT_NEAR(d.rotational, 4 * (k.B * tt - k.C * tr), 1e-13 * tt);
    }
}

TEST(ImpactAverages, ConstantRestitutionAtTheWallIsTheNotesWallTerm) {
  const double q = kSphere.reduced_inertia();
  for (double e : {0.7, 0.9})
    for (double beta : {-1.0, 0.0, 0.5}) {
      const double tt = 2e-4, tr = 1e-4;
      const double eta = q * (1 + beta) / (1 + q);
      const EnergyChange d =
          mean_energy_change(wall_geometry(kSphere, tt, tr), law(e, TangentialModel::constant, beta));
      // theory notes §5a: dT/dt = (2/3) nu_w <dE>.
      EXPECT_NEAR(d.translational, -(1 - e * e + 2 * eta - eta * eta) * tt + eta * eta / q * tr, 1e-13 * tt);
      EXPECT_NEAR(d.rotational, eta * eta / q * tt - 2 * eta / q * (1 - eta / (2 * q)) * tr, 1e-13 * tt);
    }
}

TEST(ImpactAverages, WaltonTendsToConstantBetaAsFrictionGrows) {
  for (bool wall : {false, true}) {
    const double tt = 1e-4, tr = 0.5e-4;
    const ImpactGeometry g = wall ? wall_geometry(kSphere, tt, tr) : pair_geometry(kSphere, tt, tr);
    const EnergyChange c = mean_energy_change(g, law(0.8, TangentialModel::constant, 0.4));
    const EnergyChange w = mean_energy_change(g, law(0.8, TangentialModel::coulomb, 0.4, 1e7));
    EXPECT_NEAR(w.translational / c.translational, 1.0, 1e-8);
    EXPECT_NEAR(w.rotational / c.rotational, 1.0, 1e-8);
  }
}

// The theory notes §3 closed form (X, Y with arccot), derived independently of this code.
TEST(ImpactAverages, TabulatedWaltonCurveReproducesWaltonsClosedForms) {
  // beta(chi) sampled from Walton's own rule, min{beta_0, -1 + 1/chi}, must give the averages of
  // the closed-form u-integrals (tables: 0.02 decades in r, Simpson in s, log-linear chi).
  for (double beta0 : {-0.3, 0.08, 0.6}) {
    std::vector<double> chi, beta;
    for (double c = 1e-3; c < 1e3; c *= 1.02) chi.push_back(c), beta.push_back(std::min(beta0, -1.0 + 1.0 / c));
    ContactLaw walton = law(0.8, TangentialModel::coulomb, beta0, 0.5);
    ContactLaw tabulated = walton;
    tabulated.soft_tangential = std::make_shared<const SoftTangentialRestitution>(chi, beta);
    for (bool wall : {false, true})
      for (double theta : {0.1, 1.0, 10.0}) {
        const ImpactGeometry g =
            wall ? wall_geometry(kSphere, 1e-4, theta * 1e-4) : pair_geometry(kSphere, 1e-4, theta * 1e-4);
        const EnergyChange a = mean_energy_change(g, walton), b = mean_energy_change(g, tabulated);
        // Relative to the energy exchanged: spin-rich, the translational net is a small difference.
        const double scale = std::abs(a.translational) + std::abs(a.rotational);
        EXPECT_NEAR(b.translational, a.translational, 1e-3 * scale) << beta0 << " " << wall << " " << theta;
        EXPECT_NEAR(b.rotational, a.rotational, 1e-3 * scale) << beta0 << " " << wall << " " << theta;
      }
  }
}

// At constant e the soft curve's averages come from its flux table (a trapezoidal convolution on
// the table's own grid); a restitution law that returns the same constant takes the adaptive
// quadrature over the normal speed instead. Both must agree, across sliding, micro-slip and
// sticking (mu from 0.01 to 10) and spin-poor to spin-rich gases (measured: within 1e-4 of the
// energy exchanged, the tables' interpolation error).
TEST(ImpactAverages, WaltonClosedFormMatchesTheQuadratureOverTheNormalSpeed) {
  // A restitution given as a function forces the quadrature over x; at a constant e the
  // x-integral is the closed form of impact_averages.cpp.
  const double e = 0.8;
  const RestitutionLaw constant = [e](double) { return e; };
  for (double mu : {0.01, 0.2, 0.5, 3.0})
    for (double beta0 : {-0.5, 0.4, 1.0})
      for (bool wall : {false, true})
        for (double theta : {0.01, 1.0, 30.0}) {
          const ContactLaw walton = law(e, TangentialModel::coulomb, beta0, mu);
          const ImpactGeometry g =
              wall ? wall_geometry(kSphere, 1e-4, theta * 1e-4) : pair_geometry(kSphere, 1e-4, theta * 1e-4);
          const EnergyChange closed = mean_energy_change(g, walton),
                             quadrature = mean_energy_change(g, walton, constant);
          const double scale = std::abs(quadrature.translational) + std::abs(quadrature.rotational);
          EXPECT_NEAR(closed.translational, quadrature.translational, 1e-9 * scale)
              << mu << " " << beta0 << " " << theta;
          EXPECT_NEAR(closed.rotational, quadrature.rotational, 1e-9 * scale) << mu << " " << beta0 << " " << theta;
        }
}

TEST(ImpactAverages, SoftCurveFluxTableMatchesTheQuadrature) {
  std::vector<double> chi,
      beta;  // the shape of the DEM contact's curve (dem/impact.hpp): -0.28 sticking, +0.27 at 0.55
  for (double c = 0.01; c < 20.0; c *= 1.25)
    chi.push_back(c), beta.push_back(c < 0.55 ? -0.28 + 0.55 * c / 0.55 : std::min(0.27, -1.0 + 1.0 / c));
  const double e = 0.8;
  const RestitutionLaw constant = [e](double) { return e; };
  for (double mu : {0.01, 0.1, 0.5, 2.0, 10.0}) {
    ContactLaw soft = law(e, TangentialModel::coulomb, 0.08, mu);
    soft.soft_tangential = std::make_shared<const SoftTangentialRestitution>(chi, beta);
    for (bool wall : {false, true})
      for (double theta : {0.01, 0.3, 1.0, 30.0}) {
        const ImpactGeometry g =
            wall ? wall_geometry(kSphere, 1e-4, theta * 1e-4) : pair_geometry(kSphere, 1e-4, theta * 1e-4);
        const EnergyChange table = mean_energy_change(g, soft), quadrature = mean_energy_change(g, soft, constant);
        const double scale = std::abs(quadrature.translational) + std::abs(quadrature.rotational);
        EXPECT_NEAR(table.translational, quadrature.translational, 3e-4 * scale) << mu << " " << wall << " " << theta;
        EXPECT_NEAR(table.rotational, quadrature.rotational, 3e-4 * scale) << mu << " " << wall << " " << theta;
      }
  }
}

TEST(ImpactAverages, DemContactFaceWithoutItsCurveIsAnInputError) {
  Scenario s;
  s.source = "x.toml";
  s.particles = kSphere;
  s.contact = law(0.8, TangentialModel::coulomb, 0.08, 0.5);
  s.wall = s.contact;
  s.theory.dem_contact_face = true;
  EXPECT_THROW(BoxModel{s}, InputError);
}

TEST(ImpactAverages, WaltonPairMatchesTheNotesClosedForm) {
  const double m = kSphere.mass, q = kSphere.reduced_inertia();
  for (double mu : {0.1, 0.3, 0.5, 1.0})
    for (double ratio : {0.2, 1.0, 5.0}) {
      const double e = 0.8, beta0 = 0.4, tt = 1e-4, tr = ratio * tt;
      const double a = 2 * tt / m, b = 2 * tr / (q * m), s = a + b;
      const double eta_n = (1 + e) / 2, eta0 = q * (1 + beta0) / (2 * (1 + q));
      const double big_k = mu * (1 + e) * (1 + 1 / q) / (1 + beta0), k = big_k * std::sqrt(a / s);
      const double d = (1 + k * k) * (1 + k * k);
      const double x =
          2 * eta0 * s * std::pow(k, 4) / d + mu * eta_n * std::sqrt(a * s) * (std::atan(1 / k) + k * (1 - k * k) / d);
      const double y = 2 * eta0 * eta0 * s * std::pow(k, 4) / d + 2 * mu * mu * eta_n * eta_n * a / d;
      const EnergyChange got =
          mean_energy_change(pair_geometry(kSphere, tt, tr), law(e, TangentialModel::coulomb, beta0, mu));
      EXPECT_NEAR(got.translational, -(1 - e * e) * tt - m * (a / s) * x + m * y, 1e-9 * tt) << mu << " " << ratio;
      EXPECT_NEAR(got.rotational, -m * (b / s) * x + (m / q) * y, 1e-9 * tt) << mu << " " << ratio;
    }
}

struct McCase {
  bool wall;
  ContactLaw law;
  double ratio;
};

class MonteCarlo : public ::testing::TestWithParam<McCase> {};

TEST_P(MonteCarlo, AveragesOfTheCollisionRuleAgree) {
  const McCase c = GetParam();
  const double tt = 1e-4, tr = c.ratio * tt;
  const auto [mt, mr] = monte_carlo(c.wall, c.law, tt, tr, 1000000);
  const EnergyChange d =
      mean_energy_change(c.wall ? wall_geometry(kSphere, tt, tr) : pair_geometry(kSphere, tt, tr), c.law);
  std::printf("MC %+.5e +- %.1e (theory %+.5e), rot %+.5e +- %.1e (theory %+.5e)\n", mt.mean, mt.error, d.translational,
              mr.mean, mr.error, d.rotational);
  EXPECT_NEAR(d.translational, mt.mean, 5 * mt.error) << "MC " << mt.mean << " +- " << mt.error;
  EXPECT_NEAR(d.rotational, mr.mean, 5 * mr.error + 1e-12 * tt) << "MC " << mr.mean << " +- " << mr.error;
}

INSTANTIATE_TEST_SUITE_P(Rules, MonteCarlo,
                         ::testing::Values(McCase{false, law(0.8, TangentialModel::constant, 0.0), 0.8},
                                           McCase{false, law(0.8, TangentialModel::coulomb, 0.4, 0.5), 0.62},
                                           McCase{false, law(0.9, TangentialModel::coulomb, 0.4, 0.15), 3.0},
                                           McCase{true, law(0.9, TangentialModel::constant, 0.2), 0.6},
                                           McCase{true, law(0.9, TangentialModel::coulomb, 0.4, 0.5), 0.62},
                                           McCase{true, law(0.7, TangentialModel::coulomb, -0.2, 0.1), 2.0}),
                         [](const ::testing::TestParamInfo<McCase>& info) {
                           const ContactLaw& l = info.param.law;
                           const bool walton = l.tangential == TangentialModel::coulomb;
                           return std::string(info.param.wall ? "wall_" : "pair_") +
                                  (walton ? "walton_" : "constant_") +
                                  roughgas::testing::case_name({{"e", l.normal_restitution},
                                                                {"beta", l.tangential_restitution},
                                                                {"mu", walton ? l.friction_coefficient : 0.0}});
                         });
