#include "core/effects.hpp"

#include "core/scenario.hpp"

#include <stdexcept>

namespace roughgas {

const std::vector<EffectInfo>& effect_library() {
  static const std::vector<EffectInfo> library = {
#define ROUGHGAS_EFFECT(name) name##_effect(),
#include "core/effects/registry.hpp"
#undef ROUGHGAS_EFFECT
  };
  return library;
}

const EffectInfo* find_effect(std::string_view name) {
  for (const auto& e : effect_library())
    if (e.name == name) return &e;
  return nullptr;
}

EffectParameter& parameter(EffectInfo& effect, std::string_view name) {
  for (auto& p : effect.parameters)
    if (p.name == name) return p;
  throw std::out_of_range("effect " + effect.name + " has no parameter " + std::string(name));
}

bool has_face(const EffectInfo& e, Model model) {
  switch (model) {
    case Model::theory:
      return true;  // every effect is built from its theory face first
    case Model::dem:
    case Model::lammps:  // the exported deck carries the DEM's faces (lammps/deck.hpp)
      return !e.dem_face.empty();
    case Model::edmd:
      return !e.edmd_face.empty();
  }
  return false;
}

EdmdSettings edmd_settings(const Scenario& scenario) {
  EdmdSettings out;
  for (const auto& e : scenario.effects)
    if (const auto setup = find_effect(e.name)->edmd_setup) setup(e, scenario, out);
  return out;
}

// A Newton drag has an exact flight only without a field (edmd/free_flight.hpp).
std::string edmd_conflict(const EdmdSettings& s) {
  if (s.quadratic_drag > 0.0 && s.container_jitter)
    return "a Newton drag beside a residual field has no exact free flight in the EDMD";
  return {};
}

}  // namespace roughgas
