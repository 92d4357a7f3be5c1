// Viscoelastic spheres: impact-speed dependent restitution. Its theory face changes the collision model itself
// (kinetic_theory/box_model.cpp, where rates and restitution are built) rather than adding a term.
#include "core/effects.hpp"
#include "core/hertz.hpp"
#include "core/scenario.hpp"
#include "core/viscoelastic.hpp"

namespace roughgas {

namespace {

// The DEM's viscoelastic damping sub-model with this dissipative constant at every contact.
void dem_setup(const EffectSpec& spec, const Scenario&, DemSettings& dem) {
  dem.contact_submodels["damping"] = "viscoelastic";
  dem.contact_coefficients["dissipation_time"] = spec["dissipation_time"];
}

}  // namespace

EffectInfo velocity_dependent_restitution_effect() {
  EffectInfo info{
      "velocity_dependent_restitution",
      "Viscoelastic spheres: restitution falls with impact speed, eps(g) = 1 - C1 A kappa^{2/5} g^{1/5} + ...",
      "Brilliantov, Spahn, Hertzsch & Poeschel, PRE 53, 5382 (1996); Schwager & Poeschel, PRE 57, 650 (1998)",
      {{"dissipation_time", "s", 1e-4, 0.0, 1.0,
        "the material's dissipative constant A (viscous relaxation time of the Hertz contact)", FitRole::free}},
      nullptr,
      "replaces the constant normal restitution of pair and wall contacts by eps(g_n) inside the impact averages",
      "viscoelastic damping sub-model (Brilliantov et al. 1996)",
      "eps(g_n) of each impact in the collision rule"};
  // Viscoelastic spheres have no constant restitution: e(g) replaces it in every model, and a free
  // e would only be a dead parameter charged to the BIC.
  info.replaces_normal_restitution = true;
  info.dem_setup = dem_setup;
  info.shapes_single_impacts = true;
  return info;
}

ViscoelasticScales viscoelastic_scales(const Scenario& s) {
  const EffectSpec* v = s.effect("velocity_dependent_restitution");
  if (!v) return {};
  const double a = (*v)["dissipation_time"];
  const ParticleSpec& p = s.particles;
  const double pair_kappa = viscoelastic_kappa(pair_modulus(s), 0.5 * p.radius(), 0.5 * p.mass);
  const double wall_kappa = viscoelastic_kappa(wall_modulus(s), p.radius(), p.mass);
  return {viscoelastic_delta_scale(a, pair_kappa), viscoelastic_delta_scale(a, wall_kappa)};
}

}  // namespace roughgas
