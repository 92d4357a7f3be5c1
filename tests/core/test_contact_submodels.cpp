// The registry of soft-contact sub-models and the kernels against their closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>
#include <vector>

#include "core/contact/composition.hpp"
#include "core/hertz.hpp"

namespace roughgas::contact {
namespace {

TEST(ContactSubmodels, EveryHeaderIsRegisteredAndEveryRoleHasOne) {
  std::size_t headers = 0;
  for (const auto& f :
       std::filesystem::directory_iterator(std::string(ROUGHGAS_SOURCE_DIR) + "/core/contact/submodels"))
    headers += f.path().extension() == ".hpp";
  EXPECT_EQ(catalogue().size(), headers) << "a header of core/contact/submodels/ is missing from registry.hpp";
  for (const RoleInfo& r : kRoleKeys) {
    const auto n = names(r.role);
    ASSERT_FALSE(n.empty()) << r.key;
    EXPECT_EQ(std::set<std::string_view>(n.begin(), n.end()).size(), n.size()) << r.key << ": a name twice";
  }
}

// A key that two sub-models read must mean one number: same unit, default and range.
TEST(ContactSubmodels, SharedCoefficientsAgree) {
  for (const auto& a : catalogue())
    for (const auto& b : catalogue())
      for (const auto& x : a.coefficients)
        for (const auto& y : b.coefficients)
          if (x.key == y.key) {
            EXPECT_EQ(x.unit, y.unit) << x.key;
            EXPECT_TRUE(x.default_value == y.default_value ||
                        (std::isnan(x.default_value) && std::isnan(y.default_value)))
                << x.key;
            EXPECT_EQ(x.minimum, y.minimum) << x.key;
            EXPECT_EQ(x.maximum, y.maximum) << x.key;
          }
}

Setup rubber_pair(const std::map<std::string, double>& law, const std::map<std::string, double>& effects) {
  const double e_star = effective_modulus(50e6, 0.45, 50e6, 0.45);
  return {e_star, 1.0 / (2.0 * (2.0 - 0.45) / (50e6 / (2.0 * 1.45))), 0.0112, 0.00875, 1e-9, 0.3, 0.8, &law, &effects};
}

// F = dU/d delta and k = dF/d delta for each normal law; Hertz's K and the linear spring's contact
// time (theory notes §4).
TEST(ContactSubmodels, NormalLawsAreConservativeWithTheirStiffness) {
  const auto law = default_coefficients();
  const std::map<std::string, double> none;
  const contact::Setup s = rubber_pair(law, none);
  for (std::string_view name : names(Role::normal)) {
    const Normal normal = make_named<Normal>(name, s);
    std::visit(
        [&](const auto& n) {
          const double d = 1e-4, h = 1e-8;
          EXPECT_NEAR((n.energy(d + h) - n.energy(d - h)) / (2 * h), n.force(d), 1e-6 * n.force(d)) << name;
          EXPECT_NEAR((n.force(d + h) - n.force(d - h)) / (2 * h), n.stiffness(d), 1e-6 * n.stiffness(d)) << name;
        },
        normal);
  }
  const auto hertz = std::get<NormalHertz>(make_named<Normal>("hertz", s));
  EXPECT_DOUBLE_EQ(hertz.hertz_constant, 4.0 / 3.0 * s.effective_modulus * std::sqrt(s.effective_radius));
  const auto linear = std::get<NormalLinear>(make_named<Normal>("linear", s));
  EXPECT_NEAR(linear.duration(s.effective_mass, s.effective_radius, 1.0),
              hertz_contact_time(s.effective_mass, s.effective_radius, s.effective_modulus, s.reference_speed), 1e-15);
}

// kappa = Int g^2 dt / Int g^{3/2} dt over the Hertz pulse g = u/u_max, u'' = -u^{3/2} from
// u = 0, u' = 1: the closed form against the pulse integrated here by RK4 (scipy's solve_ivp at
// rtol 1e-12 gives 0.8955218748695).
TEST(ContactSubmodels, TwistFactorIsTheHertzPulsesRatio) {
  const double h = 1e-4;
  std::vector<double> u{0.0};
  double v = 1.0;
  auto acc = [](double x) { return -std::pow(std::max(x, 0.0), 1.5); };
  while (u.size() < 2 || u.back() > 0.0) {
    const double x = u.back();
    const double k1 = v, l1 = acc(x), k2 = v + 0.5 * h * l1, l2 = acc(x + 0.5 * h * k1);
    const double k3 = v + 0.5 * h * l2, l3 = acc(x + 0.5 * h * k2), k4 = v + h * l3, l4 = acc(x + h * k3);
    u.push_back(x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4));
    v += h / 6.0 * (l1 + 2 * l2 + 2 * l3 + l4);
  }
  const double u_max = *std::max_element(u.begin(), u.end());
  double g2 = 0.0, g32 = 0.0;
  for (double x : u) {
    const double g = std::max(x, 0.0) / u_max;
    g2 += g * g;
    g32 += std::pow(g, 1.5);
  }
  EXPECT_NEAR(hertz_twist_factor(), g2 / g32, 1e-6);
  EXPECT_NEAR(hertz_twist_factor(), 0.8955218748695, 1e-12);
}

TEST(ContactSubmodels, CompositionTakesTheNamedSubmodelsAndTheEffectsCoefficients) {
  auto law = default_coefficients();
  law["rolling_friction"] = 0.01;
  const std::map<std::string, double> effects{{"rolling_friction", 0.05}};
  const contact::Setup s = rubber_pair(law, effects);
  auto chosen = default_submodels();
  chosen["tangential_model"] = "viscous";
  const Composition c = compose(s, chosen);
  EXPECT_TRUE(std::holds_alternative<NormalHertz>(c.normal));
  EXPECT_TRUE(std::holds_alternative<TangentialViscous>(c.tangential));
  EXPECT_EQ(std::get<RollingConstantTorque>(c.rolling).coefficient, 0.05);  // the effect's, over the law's
  // Mindlin's k_t/k_n = 4 G*/E* = 2(1 - nu)/(2 - nu) for equal materials.
  const Composition spring = compose(s, default_submodels());
  EXPECT_NEAR(std::get<TangentialSpring>(spring.tangential).stiffness_ratio, 2 * (1 - 0.45) / (2 - 0.45), 1e-12);
  chosen["normal_model"] = "no_such_law";
  EXPECT_THROW(compose(s, chosen), InputError);
}

}  // namespace
}  // namespace roughgas::contact
