#include "core/model.hpp"

#include <fmt/ranges.h>

#include "core/error.hpp"

namespace roughgas {

const std::vector<ModelInfo>& model_library() {
  static const std::vector<ModelInfo> library = {
      {Model::edmd, "edmd", "event-driven hard spheres: exact instantaneous collisions by Walton's rule", false, true,
       false},
      {Model::dem, "dem", "discrete-element soft spheres: Hertz-Mindlin contacts integrated by velocity Verlet", false,
       true, false},
      {Model::theory, "theory", "kinetic theory: the Maxwellian temperature equations of the box, integrated in time",
       true, false, false},
      {Model::lammps, "lammps", "the DEM's contacts and initial state exported to LAMMPS and run by its lmp", false,
       true, true},
  };
  return library;
}

const ModelInfo& model_info(Model model) {
  for (const auto& m : model_library())
    if (m.model == model) return m;
  throw InputError(fmt::format("model {} is not in the model library", static_cast<int>(model)));
}

const std::string& model_name(Model model) { return model_info(model).name; }

std::optional<Model> find_model(std::string_view name) {
  for (const auto& m : model_library())
    if (m.name == name) return m.model;
  return std::nullopt;
}

Model parse_model(std::string_view name) {
  if (const auto model = find_model(name)) return *model;
  throw InputError(fmt::format("unknown model '{}': allowed {}", name, fmt::join(model_names(), ", ")));
}

std::vector<std::string> model_names(bool particle_only) {
  std::vector<std::string> names;
  for (const auto& m : model_library())
    if (m.particle || !particle_only) names.push_back(m.name);
  return names;
}

std::vector<std::string> own_model_names() {
  std::vector<std::string> names;
  for (const auto& m : model_library())
    if (!m.external) names.push_back(m.name);
  return names;
}

}  // namespace roughgas
