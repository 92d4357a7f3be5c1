// Viscoelastic spheres: impact-speed dependent restitution. Its theory face changes the collision model itself
// (kinetic_theory/box_model.cpp, where rates and restitution are built) rather than adding a term.
#include "core/effects.hpp"

namespace roughgas {

EffectInfo velocity_dependent_restitution_effect() {
  return {"velocity_dependent_restitution",
          "Viscoelastic spheres: restitution falls with impact speed, eps(g) = 1 - C1 A kappa^{2/5} g^{1/5} + ...",
          "Brilliantov, Spahn, Hertzsch & Poeschel, PRE 53, 5382 (1996); Schwager & Poeschel, PRE 57, 650 (1998)",
          {{"dissipation_time", "s", 1e-4, 0.0, 1.0,
            "the material's dissipative constant A (viscous relaxation time of the Hertz contact)"}},
          nullptr,
          "replaces the constant normal restitution of pair and wall contacts by eps(g_n) inside the impact averages",
          "viscoelastic damping sub-model (Brilliantov et al. 1996)",
          "eps(g_n) of each impact in the collision rule"};
}

}  // namespace roughgas
