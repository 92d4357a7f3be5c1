#pragma once
// The library of physical effects beyond the baseline contact model. Each effect is one file in
// core/effects/ holding its name, parameters (unit, default, allowed range, what the fit does with
// each), citation and its faces: its kinetic-theory rate terms, what `roughgas fit` needs (which
// parameters it frees, how a candidate starts, the plausibility of a fitted value), what it sets
// in the DEM (body forces and torques, contact sub-model coefficients), and the descriptions of
// its faces. This table is the single registry: the scenario parser, the theory, the DEM, the fit
// and `fit --list-effects` read it, and no code outside core/effects/ names an effect
// (tests/core/test_effect_registry.cpp). The EDMD's viscoelastic restitution comes from its
// effect file (viscoelastic_scales), the walls' own law from wall_contact_law.
//
// In a scenario an effect is switched on by its table, e.g.
//   [effects.rolling_resistance]
//   coefficient = 0.05
#include <array>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace roughgas {

struct Scenario;
struct EffectSpec;

// What `roughgas fit` does with a parameter of a candidate effect.
enum class FitRole {
  held,              // kept at its value: a drag coefficient beside the gas density, a correlation time
  free,              // fitted: a strength of the effect
  free_theory_only,  // fitted, but a closure of the theory's face alone, which the particle models do not read
};

// Which models read a scenario key (core/schema.hpp) or an effect's parameter.
struct UsedBy {
  bool theory = true;
  bool edmd = true;
  bool dem = true;
};

struct EffectParameter {
  std::string name;
  std::string unit;  // SI, "1" for dimensionless
  double default_value;
  double minimum, maximum;  // allowed closed range (maximum may be +inf)
  std::string meaning;
  // The fit's face of the parameter. The first free parameter is the effect's strength, whose
  // log-spaced scan over its range gives a candidate its start.
  FitRole fit = FitRole::held;
  // Where a candidate starts the parameter in place of its default (NaN: the default).
  double fit_start = std::numeric_limits<double>::quiet_NaN();
  // Values scanned beside the strength, every combination with those of the other parameters: of
  // a free parameter, whose start at a bound has no gradient through the fit's bounded maps, or of
  // a held one, whose values are hypotheses the fit chooses between (a steady field or jitter).
  std::vector<double> start_scan = {};
  // The fitted value against what is known of it, one line of report.md (null: nothing to say).
  std::string (*plausibility)(double value, const EffectSpec& spec, const Scenario& scenario) = nullptr;
  // The models whose face of the effect reads the parameter (of those that have a face).
  UsedBy used_by = {};
};

// What the kinetic theory knows about the gas when it asks an effect for its term.
struct TheoryState {
  double translational_temperature;  // T_t = m<v^2>/3, J
  double rotational_temperature;     // T_r = I<w^2>/3, J
  double pair_collision_frequency;   // per particle, 1/s
  double wall_collision_frequency;   // per particle, 1/s (0 in a periodic box)
  double pair_normal_restitution;    // e of the pair contact at this temperature
  double wall_normal_restitution;
  const Scenario* scenario;
  // Kinetic energy of the gas's coherent (centre-of-mass) motion along each box axis, J per
  // particle: (1/2) m <V_i^2>. Only an effect that drives the whole gas (g-jitter) fills it.
  std::array<double, 3> bulk_energy{};
};

struct TemperatureRates {
  double translational = 0.0;           // dT_t/dt, J/s
  double rotational = 0.0;              // dT_r/dt, J/s
  std::array<double, 3> bulk_energy{};  // d/dt of TheoryState::bulk_energy, J/s per particle
  // Relative increase of the pair collision frequency (and with it of every pair term) from an
  // inhomogeneous density the effect makes, and extra wall hits per particle per s.
  double pair_collision_enhancement = 0.0;
  double wall_collisions = 0.0;
  // Relative increase of the wall hits and with them of every wall term (a density raised at some
  // walls), beside `wall_collisions`, which counts hits whose energy the effect's own terms carry.
  double wall_collision_enhancement = 0.0;
  // Energy the gas stores with its translational temperature beyond the kinetic 3/2 (a potential
  // energy U(T_t) in a field), dU/dT_t per particle: every translational rate is shared with it,
  // dT_t/dt = (sum of the rates)/(1 + (2/3) dU/dT_t).
  double translational_heat_capacity = 0.0;
};

// What effects set in the DEM, filled by their faces and read once at set-up by dem/engine.cpp.
// The drags add up; contact sub-models (by role key, core/contact/submodel.hpp) and their
// coefficients set here take the place of the scenario's own at every contact.
struct DemSettings {
  double linear_drag = 0.0, linear_spin_drag = 0.0;        // F = -c v (N s/m), M = -c w (N m s)
  double quadratic_drag = 0.0, quadratic_spin_drag = 0.0;  // F = -c |v| v (N s^2/m^2), M = -c |w| w (N m s^2)
  bool container_jitter = false;                           // the container accelerates:
  double jitter_rms = 0.0;                                 //   rms acceleration, m/s^2
  double jitter_time = 0.0;                                //   correlation time, s (inf: steady along -z)
  std::map<std::string, std::string> contact_submodels;    // e.g. "damping" -> "viscoelastic"
  std::map<std::string, double> contact_coefficients;      // e.g. "rolling_friction" -> mu_r
};

// What effects set in the EDMD, filled by their faces and read once at set-up by edmd/engine.cpp:
// the free flight between collisions and impulses added to the collision rule.
struct EdmdSettings {
  double drag_rate = 0.0, spin_drag_rate = 0.0;  // Stokes drag: dv/dt = -drag_rate v, dw/dt = -spin_drag_rate w, 1/s
  double quadratic_drag = 0.0, quadratic_spin_drag = 0.0;  // Newton drag: dv/dt = -k |v| v (1/m), dw/dt = -k_r |w| w
  bool container_jitter = false;                           // a uniform field on every sphere, as DemSettings:
  double jitter_rms = 0.0;                                 //   rms acceleration, m/s^2
  double jitter_time = 0.0;                                //   correlation time, s (inf: steady along -z)
  double rolling_friction = 0.0;                           // mu_r of the angular impulse against relative rolling
  double twisting_friction = 0.0;                          // mu of the angular impulse against relative twisting
};

struct EffectInfo {
  std::string name;
  std::string summary;
  std::string citation;
  std::vector<EffectParameter> parameters;
  // Additive term of the temperature equations (Maxwellian averages), or null for effects that
  // act by changing the collision model itself (their theory face lives in kinetic_theory/).
  TemperatureRates (*theory_rates)(const EffectSpec& spec, const TheoryState& state) = nullptr;
  std::string theory_face;  // one line: how kinetic theory includes it
  std::string dem_face;     // one line: how the DEM includes it; empty: it does not
  std::string edmd_face;    // the same for the EDMD
  // The theory's face beside its rate terms: a factor on the pair collision rate (its every
  // pair term), or null.
  double (*pair_rate_factor)(const EffectSpec& spec) = nullptr;
  // The DEM's face: what the effect sets there (null: nothing; the walls' law is read through
  // wall_contact_law), and whether it shapes a single contact's impact, so that the single
  // impacts which measure a soft contact's beta(chi) keep it (dem/impact.cpp).
  void (*dem_setup)(const EffectSpec& spec, const Scenario& scenario, DemSettings& dem) = nullptr;
  bool shapes_single_impacts = false;
  // The EDMD's face: its free flight and collision impulses (null: nothing; viscoelastic
  // restitution and the walls' own law are read through viscoelastic_scales and wall_contact_law).
  void (*edmd_setup)(const EffectSpec& spec, const Scenario& scenario, EdmdSettings& edmd) = nullptr;
  // The fit's face of the effect.
  bool default_candidate = true;             // offered by `roughgas fit` when --candidates names none
  bool replaces_normal_restitution = false;  // its restitution law takes the place of contact.normal_restitution
  // The walls no longer share the spheres' contact law: the effect has parameters
  // normal_restitution and friction_coefficient of the walls, and no off switch that keeps the
  // rest of the model as it is.
  bool gives_walls_their_own_law = false;
  // A candidate's starting points where a scan of its strength does not serve: values of its
  // parameters, tried in order on the current model, the best kept (null: the scan).
  std::vector<std::map<std::string, double>> (*start_grid)(const Scenario& current) = nullptr;
};

// An effect switched on in a scenario, every parameter resolved (defaults filled in).
struct EffectSpec {
  std::string name;
  std::map<std::string, double> parameters;
  double operator[](const std::string& key) const { return parameters.at(key); }
};

const std::vector<EffectInfo>& effect_library();
// The parameter called `name` of `effect` (std::out_of_range if it has none).
EffectParameter& parameter(EffectInfo& effect, std::string_view name);
// Whether `model` has a face of the effect.
bool has_face(const EffectInfo& effect, Model model);
const EffectInfo* find_effect(std::string_view name);

// One factory per file in core/effects/, declared from the registration list.
#define ROUGHGAS_EFFECT(name) EffectInfo name##_effect();
#include "core/effects/registry.hpp"
#undef ROUGHGAS_EFFECT

// Every switched-on effect's EDMD face, and why the EDMD cannot run them together (empty: it can).
EdmdSettings edmd_settings(const Scenario& scenario);
std::string edmd_conflict(const EdmdSettings& settings);

struct ContactLaw;
// The sphere-wall law of a scenario: [wall], or the walls' own values of wall_dissipation
// (Walton at the wall). Every model reads the walls through this.
ContactLaw wall_contact_law(const Scenario& scenario);

}  // namespace roughgas
