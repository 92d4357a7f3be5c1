#pragma once
// The models of roughgas, each named once: the exact event-driven hard spheres (EDMD), the
// Hertzian soft spheres (DEM), the kinetic theory, and the DEM's contacts exported to LAMMPS
// (lammps/deck.hpp), run by Debian's `lmp`. Code takes a Model and reaches its name,
// and what kind of model it is, through this table; how each model runs is compare/models.hpp,
// which has a row for every model here. No other source names a model by its string
// (tests/core/test_model_registry.cpp).
#include <fmt/format.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace roughgas {

enum class Model { edmd, dem, theory, lammps };

struct ModelInfo {
  Model model;
  std::string name;         // as the user writes it: option values, JSON keys, file names
  std::string description;  // one line
  bool deterministic;       // one run; the others average realizations of derived seeds
  bool particle;            // simulates the spheres themselves, with the noise of finite N
  bool external;            // runs another program: named, never in the default set of compare and fit
};

// Every model, in the order the command line offers them and `compare` runs them.
const std::vector<ModelInfo>& model_library();
const ModelInfo& model_info(Model model);
const std::string& model_name(Model model);
std::optional<Model> find_model(std::string_view name);
// The model of a name, or an InputError that lists the allowed names.
Model parse_model(std::string_view name);
// The names of every model, or of the particle models only.
std::vector<std::string> model_names(bool particle_only = false);
// The names of the models of roughgas's own engines, which compare runs and fit offers by default.
std::vector<std::string> own_model_names();

}  // namespace roughgas

// Formats a Model as its name.
template <>
struct fmt::formatter<roughgas::Model> : fmt::formatter<std::string_view> {
  template <class Context>
  auto format(roughgas::Model model, Context& context) const {
    return fmt::formatter<std::string_view>::format(roughgas::model_name(model), context);
  }
};
