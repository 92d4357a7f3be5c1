// The collision rules against conservation laws and the closed forms they must satisfy
// (theory notes §0, §3; Luding et al., PRE 58, 3416 (1998)).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/collision_rules.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;
using Eigen::Vector3d;

namespace {

ContactLaw constant_law(double e, double beta) {
  ContactLaw law;
  law.normal_restitution = e;
  law.tangential = TangentialModel::constant;
  law.tangential_restitution = beta;
  return law;
}

ContactLaw coulomb_law(double e, double beta0, double mu) {
  ContactLaw law = constant_law(e, beta0);
  law.tangential = TangentialModel::coulomb;
  law.friction_coefficient = mu;
  return law;
}

Vector3d random_vector(std::mt19937_64& rng, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  return {g(rng), g(rng), g(rng)};
}

Vector3d contact_velocity(const Kinematics& a, const Kinematics& b, const Vector3d& n, double ra, double rb) {
  return a.velocity - b.velocity - (ra * a.angular_velocity + rb * b.angular_velocity).cross(n);
}

double kinetic(const Kinematics& k, const BodyInertia& b) {
  return 0.5 * b.mass * k.velocity.squaredNorm() + 0.5 * b.moment_of_inertia * k.angular_velocity.squaredNorm();
}

// An approaching pair with random spins; n from b to a.
struct PairCase {
  Kinematics a, b;
  Vector3d n;
};
PairCase random_pair(std::mt19937_64& rng) {
  PairCase c;
  c.n = random_vector(rng, 1.0).normalized();
  c.a.velocity = random_vector(rng, 1.0);
  c.b.velocity = random_vector(rng, 1.0);
  c.a.angular_velocity = random_vector(rng, 30.0);
  c.b.angular_velocity = random_vector(rng, 30.0);
  if ((c.a.velocity - c.b.velocity).dot(c.n) > 0) c.n = -c.n;
  return c;
}

}  // namespace

class PairRule : public ::testing::TestWithParam<ContactLaw> {};

TEST_P(PairRule, ConservesMomentumAndAngularMomentumAboutTheContactPoint) {
  std::mt19937_64 rng(7);
  // Unequal spheres check the general inertia bookkeeping too.
  const BodyInertia ia{0.0224, 2.74e-6, 0.0175}, ib{0.0175, 1.9e-6, 0.0175};
  for (int trial = 0; trial < 1000; ++trial) {
    const PairCase c = random_pair(rng);
    const PairCollision out = collide_pair(c.a, c.b, c.n, ia, ib, GetParam());
    const Vector3d p_before = ia.mass * c.a.velocity + ib.mass * c.b.velocity;
    const Vector3d p_after = ia.mass * out.first.velocity + ib.mass * out.second.velocity;
    EXPECT_LT((p_after - p_before).norm(), 1e-14 * (1 + p_before.norm()));
    // Each body's angular momentum about the contact point is unchanged: the impulse acts there.
    auto l_a = [&](const Kinematics& k) {
      return Vector3d(ia.mass * (ia.radius * c.n).cross(k.velocity) + ia.moment_of_inertia * k.angular_velocity);
    };
    auto l_b = [&](const Kinematics& k) {
      return Vector3d(ib.mass * (-ib.radius * c.n).cross(k.velocity) + ib.moment_of_inertia * k.angular_velocity);
    };
    EXPECT_LT((l_a(out.first) - l_a(c.a)).norm(), 1e-15 * (1 + l_a(c.a).norm()) + 1e-18);
    EXPECT_LT((l_b(out.second) - l_b(c.b)).norm(), 1e-15 * (1 + l_b(c.b).norm()) + 1e-18);
  }
}

TEST_P(PairRule, ContactVelocityAndEnergyLossFollowTheClosedForm) {
  std::mt19937_64 rng(11);
  const BodyInertia ib{0.0224, 2.74e-6, 0.0175};
  const ContactLaw law = GetParam();
  const double m_eff = ib.mass / 2;
  const double q = 4 * ib.moment_of_inertia / (ib.mass * 4 * ib.radius * ib.radius);
  for (int trial = 0; trial < 1000; ++trial) {
    const PairCase c = random_pair(rng);
    const PairCollision out = collide_pair(c.a, c.b, c.n, ib, ib, law);
    const Vector3d g = contact_velocity(c.a, c.b, c.n, ib.radius, ib.radius);
    const Vector3d g2 = contact_velocity(out.first, out.second, c.n, ib.radius, ib.radius);
    const double gn = g.dot(c.n);
    const Vector3d gt = g - gn * c.n;
    const double beta = out.tangential_restitution;
    EXPECT_NEAR(g2.dot(c.n), -law.normal_restitution * gn, 1e-13);
    EXPECT_LT((g2 - g2.dot(c.n) * c.n + beta * gt).norm(), 1e-12 * (1 + gt.norm()));
    // Delta E = -(1-e^2) m*/2 g_n^2 - (1-beta^2) (q/(1+q)) m*/2 g_t^2 for equal spheres
    // (Huthmann & Zippelius 1997, Eq. 5).
    const double expected_loss = 0.5 * m_eff * (1 - law.normal_restitution * law.normal_restitution) * gn * gn +
                                 0.5 * m_eff * (q / (1 + q)) * (1 - beta * beta) * gt.squaredNorm();
    const double loss = kinetic(c.a, ib) + kinetic(c.b, ib) - kinetic(out.first, ib) - kinetic(out.second, ib);
    EXPECT_NEAR(loss, expected_loss, 1e-12 * (kinetic(c.a, ib) + kinetic(c.b, ib)));
    if (law.tangential == TangentialModel::constant) {
      EXPECT_EQ(beta, law.tangential_restitution);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, PairRule,
                         ::testing::Values(constant_law(0.8, -1.0), constant_law(0.8, 0.0), constant_law(0.9, 0.4),
                                           constant_law(1.0, 1.0), coulomb_law(0.8, 0.4, 0.5),
                                           coulomb_law(0.6, 1.0, 0.1), coulomb_law(0.95, -0.2, 2.0)),
                         [](const ::testing::TestParamInfo<ContactLaw>& info) {
                           const ContactLaw& l = info.param;
                           const bool walton = l.tangential == TangentialModel::coulomb;
                           return std::string(walton ? "walton_" : "constant_") +
                                  roughgas::testing::case_name({{"e", l.normal_restitution},
                                                                {"beta", l.tangential_restitution},
                                                                {"mu", walton ? l.friction_coefficient : 0.0}});
                         });

// Walton: a non-spinning sphere pair hit at angle psi from the normal sticks (beta = beta0)
// while tan psi < mu (1+e)(1+1/q)/(1+beta0), and slides with |J_t| = mu |J_n| beyond.
TEST(WaltonRule, SwitchesFromStickingToSlidingAtTheCriticalAngle) {
  const BodyInertia b{0.0224, 2.74e-6, 0.0175};
  const double q = b.moment_of_inertia / (b.mass * b.radius * b.radius);
  const double e = 0.8, beta0 = 0.4, mu = 0.5;
  const ContactLaw law = coulomb_law(e, beta0, mu);
  const double tan_critical = mu * (1 + e) * (1 + 1 / q) / (1 + beta0);
  const Vector3d n(0, 0, 1);
  for (double factor : {0.98, 0.999, 1.001, 1.02, 3.0}) {
    const double tan_psi = factor * tan_critical;
    Kinematics a, bb;
    a.velocity = Vector3d(0.5 * tan_psi, 0, -0.5);
    bb.velocity = -a.velocity;
    const PairCollision out = collide_pair(a, bb, n, b, b, law);
    EXPECT_EQ(out.sliding, factor > 1.0) << "factor " << factor;
    const Vector3d j = b.mass * (out.first.velocity - a.velocity);
    const double jn = std::abs(j.dot(n)), jt = (j - j.dot(n) * n).norm();
    if (factor > 1.0) {
      EXPECT_NEAR(jt, mu * jn, 1e-14);
      EXPECT_LT(out.tangential_restitution, beta0);
    } else {
      EXPECT_EQ(out.tangential_restitution, beta0);
      EXPECT_LT(jt, mu * jn);
    }
  }
}

TEST(WaltonRule, InfiniteFrictionIsTheConstantRule) {
  std::mt19937_64 rng(3);
  const BodyInertia b{0.0224, 2.74e-6, 0.0175};
  for (int trial = 0; trial < 100; ++trial) {
    const PairCase c = random_pair(rng);
    const PairCollision walton = collide_pair(c.a, c.b, c.n, b, b, coulomb_law(0.8, 0.3, 1e12));
    const PairCollision constant = collide_pair(c.a, c.b, c.n, b, b, constant_law(0.8, 0.3));
    EXPECT_LT((walton.first.velocity - constant.first.velocity).norm(), 1e-14);
    EXPECT_LT((walton.second.angular_velocity - constant.second.angular_velocity).norm(), 1e-12);
  }
}

TEST(WallRule, RestitutionAndAngularMomentumAboutTheContactPoint) {
  std::mt19937_64 rng(5);
  const BodyInertia b{0.0224, 2.74e-6, 0.0175};
  for (const ContactLaw& law : {constant_law(0.9, 0.4), coulomb_law(0.9, 0.4, 0.5), constant_law(1.0, -1.0)}) {
    for (int trial = 0; trial < 500; ++trial) {
      Kinematics a;
      a.velocity = random_vector(rng, 1.0);
      a.angular_velocity = random_vector(rng, 30.0);
      Vector3d n = random_vector(rng, 1.0).normalized();
      if (a.velocity.dot(n) > 0) n = -n;  // moving into the wall
      const WallCollision out = collide_wall(a, n, b, law);
      const Vector3d g = a.velocity - b.radius * a.angular_velocity.cross(n);
      const Vector3d g2 = out.body.velocity - b.radius * out.body.angular_velocity.cross(n);
      EXPECT_NEAR(g2.dot(n), -law.normal_restitution * g.dot(n), 1e-13);
      const Vector3d gt = g - g.dot(n) * n, gt2 = g2 - g2.dot(n) * n;
      EXPECT_LT((gt2 + out.tangential_restitution * gt).norm(), 1e-12 * (1 + gt.norm()));
      // Angular momentum about the contact point (at -R n from the centre) is conserved.
      auto l = [&](const Kinematics& k) {
        return Vector3d(b.mass * (b.radius * n).cross(k.velocity) + b.moment_of_inertia * k.angular_velocity);
      };
      EXPECT_LT((l(out.body) - l(a)).norm(), 1e-15 * (1 + l(a).norm()) + 1e-18);
      // Energy loss: (1-e^2) m g_n^2/2 + (1-beta^2) (q_w/(1+q_w)) m g_t^2/2, q_w = I/(m R^2).
      const double qw = b.moment_of_inertia / (b.mass * b.radius * b.radius);
      const double beta = out.tangential_restitution;
      const double expected =
          0.5 * b.mass * (1 - law.normal_restitution * law.normal_restitution) * std::pow(g.dot(n), 2) +
          0.5 * b.mass * (qw / (1 + qw)) * (1 - beta * beta) * gt.squaredNorm();
      EXPECT_NEAR(kinetic(a, b) - kinetic(out.body, b), expected, 1e-12 * kinetic(a, b));
    }
  }
}

TEST(WallRule, WaltonSwitchesAtTheCriticalAngle) {
  const BodyInertia b{0.0224, 2.74e-6, 0.0175};
  const double qw = b.moment_of_inertia / (b.mass * b.radius * b.radius);
  const double e = 0.9, beta0 = 0.4, mu = 0.3;
  const double tan_critical = mu * (1 + e) * (1 + 1 / qw) / (1 + beta0);
  const Vector3d n(1, 0, 0);
  for (double factor : {0.99, 1.01}) {
    Kinematics a;
    a.velocity = Vector3d(-1.0, factor * tan_critical, 0);
    const WallCollision out = collide_wall(a, n, b, coulomb_law(e, beta0, mu));
    EXPECT_EQ(out.sliding, factor > 1.0);
    const Vector3d j = b.mass * (out.body.velocity - a.velocity);
    if (factor > 1.0) {
      EXPECT_NEAR(std::abs(j[1]), mu * std::abs(j[0]), 1e-14);
    }
  }
}
