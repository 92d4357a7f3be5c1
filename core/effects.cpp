#include "core/effects.hpp"

namespace roughgas {

const std::vector<EffectInfo>& effect_library() {
  static const std::vector<EffectInfo> library = {
      air_drag_linear_effect(),
      air_drag_quadratic_effect(),
      rolling_resistance_effect(),
      torsional_friction_effect(),
      velocity_dependent_restitution_effect(),
      wall_dissipation_effect(),
      residual_acceleration_effect(),
      clustering_effect(),
  };
  return library;
}

const EffectInfo* find_effect(std::string_view name) {
  for (const auto& e : effect_library())
    if (e.name == name) return &e;
  return nullptr;
}

bool has_face(const EffectInfo& e, const std::string& model) {
  if (model == "theory") return true;  // every effect is built from its theory face first
  return !(model == "dem" ? e.dem_face : e.edmd_face).empty();
}

}  // namespace roughgas
