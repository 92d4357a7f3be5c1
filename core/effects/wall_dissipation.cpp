// Walls with their own dissipation. Its theory face changes the collision model itself (kinetic_theory/box_model.cpp,
// where rates and restitution are built) rather than adding a term.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

namespace {

// The best of a small grid that holds the walls of the spheres' material (the current model's, so
// the candidate nests it) and walls more elastic or smoother: from the current model's own point
// a compromise of e and mu shared by both contacts can sit where the walls' gradient is flat.
std::vector<std::map<std::string, double>> start_grid(const Scenario& s) {
  const double e = std::clamp(s.contact.normal_restitution, 0.01, 0.99),
               mu = std::max(s.contact.friction_coefficient, 1e-3);
  std::vector<std::map<std::string, double>> grid;
  for (double e_w : {e, 0.5 * (e + 1.0), 0.25 * (e + 3.0)})
    for (double mu_w : {mu, 0.3 * mu, 0.1 * mu})
      grid.push_back({{"tangential_restitution", s.contact.tangential_restitution},
                      {"normal_restitution", e_w},
                      {"friction_coefficient", mu_w}});
  return grid;
}

}  // namespace

EffectInfo wall_dissipation_effect() {
  EffectInfo info{"wall_dissipation",
                  "Walls with their own restitution and friction, independent of the spheres' contact",
                  "theory notes §5a (wall terms); Walton & Braun, J. Rheol. 30, 949 (1986)",
                  {{"normal_restitution", "1", 0.9, 0.0, 1.0, "sphere-wall normal restitution", FitRole::free},
                   {"tangential_restitution", "1", 0.4, -1.0, 1.0, "sphere-wall tangential restitution (sticking)"},
                   {"friction_coefficient", "1", 0.5, 0.0, 1e6, "sphere-wall Coulomb friction", FitRole::free}},
                  nullptr,
                  "replaces the [wall] law (Walton at the wall) with these values",
                  "wall contacts with this restitution and friction",
                  "wall collision rule with these values"};
  info.gives_walls_their_own_law = true;
  info.shapes_single_impacts = true;
  info.start_grid = start_grid;
  // A soft contact's tangential restitution emerges from its spring: the DEM reads mu alone.
  parameter(info, "tangential_restitution").used_by.dem = false;
  return info;
}

ContactLaw wall_contact_law(const Scenario& s) {
  ContactLaw law = s.wall;
  if (const EffectSpec* w = s.effect("wall_dissipation")) {
    law.normal_restitution = (*w)["normal_restitution"];
    law.tangential = TangentialModel::coulomb;
    law.tangential_restitution = (*w)["tangential_restitution"];
    law.friction_coefficient = (*w)["friction_coefficient"];
  }
  return law;
}

}  // namespace roughgas
