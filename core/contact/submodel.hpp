#pragma once
// What every soft-contact (DEM) sub-model declares. A contact is composed of one sub-model per
// role (normal elasticity, normal damping, tangential force, rolling and twisting resistance),
// after the LAMMPS GRANULAR package: each sub-model is a small type in core/contact/submodels/
// with its name (the value of its role's scenario key), its coefficients (scenario keys of
// [contact] and [wall], each with unit, default and allowed range), a `make` that builds it once
// at set-up and the kernel the DEM calls per contact. They are registered in
// core/contact/registry.hpp and composed by core/contact/composition.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>
#include <string_view>

namespace roughgas::contact {

enum class Role { normal, damping, tangential, rolling, twisting };
inline constexpr int kRoles = 5;

// The scenario key that selects each role's sub-model in [contact] and [wall].
struct RoleInfo {
  Role role;
  std::string_view key;
  std::string_view meaning;
};
inline constexpr std::array<RoleInfo, kRoles> kRoleKeys = {{
    {Role::normal, "normal_model", "elastic normal force"},
    {Role::damping, "damping", "normal damping"},
    {Role::tangential, "tangential_model", "tangential force with the Coulomb limit"},
    {Role::rolling, "rolling_model", "torque against relative rolling"},
    {Role::twisting, "twisting_model", "torque against relative twisting about the normal"},
}};

// (-ln e)/sqrt(pi^2 + ln^2 e): the damping ratio of a linear oscillator whose half period returns
// the fraction e of the approach speed (theory notes §4); 0 for e >= 1.
inline double restitution_damping_ratio(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(std::max(e, 1e-12));
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

inline constexpr double kDerived = std::numeric_limits<double>::quiet_NaN();  // a default computed at set-up

// A coefficient a sub-model reads from its contact law; NaN default: derived at set-up, as
// `meaning` says. The allowed range is [minimum, maximum], open at the minimum if minimum_open.
struct Coefficient {
  std::string_view key;
  std::string_view unit;  // SI, "1" for dimensionless
  double default_value;
  double minimum;
  bool minimum_open;
  std::string_view meaning;
  double maximum = std::numeric_limits<double>::infinity();
};

// What a sub-model is built from: the contact type's materials and bodies, and the law's
// coefficients with any an effect sets in their place.
struct Setup {
  double effective_modulus;        // E*, Pa
  double effective_shear_modulus;  // Mindlin's G*, Pa
  double effective_mass;           // m*, kg: m/2 for a pair, m at a wall
  double effective_radius;         // R*, m: R/2 for a pair, R at a wall
  double rotational_inertia;       // I/2 for a pair, I at a wall, kg m^2
  double reference_speed;          // rms relative speed at t = 0, m/s
  double normal_restitution;       // e of the law
  const std::map<std::string, double>* law_coefficients;
  const std::map<std::string, double>* effect_coefficients;  // set by effects' DEM faces; win over the law's

  double coefficient(const std::string& key) const {
    if (auto it = effect_coefficients->find(key); it != effect_coefficients->end()) return it->second;
    return law_coefficients->at(key);
  }
};

}  // namespace roughgas::contact

namespace roughgas::contact {

// A contact law's sub-models by role key (e.g. "normal_model" -> "hertz"), each role's first
// registered sub-model by default, and every registered coefficient at its default.
std::map<std::string, std::string> default_submodels();
std::map<std::string, double> default_coefficients();

}  // namespace roughgas::contact
