#include "core/effects.hpp"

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
      return !e.dem_face.empty();
    case Model::edmd:
      return !e.edmd_face.empty();
  }
  return false;
}

}  // namespace roughgas
