#include "compare/observables.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "core/error.hpp"

namespace roughgas::compare {

namespace {

// An energy without its sigma column: 5 % of the value.
double energy_sigma(double value, int) { return 0.05 * value; }
// A count per particle over N particles: Poisson, sqrt((count + 1)/N).
double count_sigma(double value, int particles) { return std::sqrt((value + 1.0) / particles); }
double no_floor(int, int) { return 0.0; }
// One collision of the whole ensemble, 1/(N R) per particle: at t = 0 there is none.
double one_collision(int particles, int realizations) { return 1.0 / (static_cast<double>(particles) * realizations); }

ObservableInfo energy(Observable id, std::string name, std::string symbol, std::string meaning,
                      std::vector<double> Series::*total, std::vector<Eigen::Vector3d> Series::*components,
                      std::vector<int> (MeasuredData::*axes)() const) {
  return {.id = id,
          .name = std::move(name),
          .symbol = std::move(symbol),
          .unit = "J",
          .meaning = std::move(meaning),
          .total = total,
          .components = components,
          .observed_axes = axes,
          .default_sigma = energy_sigma,
          .sigma_rule = "5 % of the value",
          .synthetic_floor = no_floor,
          .cumulative = false};
}

ObservableInfo count(Observable id, std::string name, std::string symbol, std::string meaning,
                     std::vector<double> Series::*total) {
  return {.id = id,
          .name = std::move(name),
          .symbol = std::move(symbol),
          .unit = "1",
          .meaning = std::move(meaning),
          .total = total,
          .components = nullptr,
          .observed_axes = nullptr,
          .default_sigma = count_sigma,
          .sigma_rule = "Poisson, sqrt((N_c + 1)/N)",
          .synthetic_floor = one_collision,
          .cumulative = true};
}

}  // namespace

const std::vector<ObservableInfo>& observable_library() {
  static const std::vector<ObservableInfo> library = {
      energy(Observable::translational_energy, "translational_energy", "E_T",
             "kinetic energy of translation per particle, (1/N) sum m v^2/2; against data, over the axes they observe",
             &Series::translational_energy, &Series::translational_energy_components,
             &MeasuredData::translational_axes),
      energy(Observable::rotational_energy, "rotational_energy", "E_R",
             "kinetic energy of rotation per particle, (1/N) sum I w^2/2; against data, over the axes they observe",
             &Series::rotational_energy, &Series::rotational_energy_components, &MeasuredData::rotational_axes),
      count(Observable::collisions_particle, "collisions_particle", "N_pp",
            "cumulative particle-particle collisions per particle", &Series::collisions_particle),
      count(Observable::collisions_wall, "collisions_wall", "N_wall",
            "cumulative particle-wall collisions per particle", &Series::collisions_wall),
  };
  return library;
}

const ObservableInfo& observable(Observable id) {
  for (const auto& o : observable_library())
    if (o.id == id) return o;
  throw InputError(fmt::format("observable {} is not in the observable library", static_cast<int>(id)));
}

const ObservableInfo& observable_named(const std::string& name) {
  for (const auto& o : observable_library())
    if (o.name == name) return o;
  throw InputError(fmt::format("'{}' is not an observable", name));
}

}  // namespace roughgas::compare
