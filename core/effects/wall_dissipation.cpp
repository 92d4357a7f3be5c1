// Walls with their own dissipation. Its theory face changes the collision model itself (kinetic_theory/box_model.cpp,
// where rates and restitution are built) rather than adding a term.
#include "core/effects.hpp"
#include "core/scenario.hpp"

namespace roughgas {

EffectInfo wall_dissipation_effect() {
  return {"wall_dissipation",
          "Walls with their own restitution and friction, independent of the spheres' contact",
          "theory notes §5a (wall terms); Walton & Braun, J. Rheol. 30, 949 (1986)",
          {{"normal_restitution", "1", 0.9, 0.0, 1.0, "sphere-wall normal restitution"},
           {"tangential_restitution", "1", 0.4, -1.0, 1.0, "sphere-wall tangential restitution (sticking)"},
           {"friction_coefficient", "1", 0.5, 0.0, 1e6, "sphere-wall Coulomb friction"}},
          nullptr,
          "replaces the [wall] law (Walton at the wall) with these values",
          "wall contacts with this restitution and friction",
          "wall collision rule with these values"};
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
