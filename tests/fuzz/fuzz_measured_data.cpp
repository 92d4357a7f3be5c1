// Fuzz target of the measured-data reader (`roughgas fit --data`, a scenario's data.file): a CSV
// file, or an HDF5 file made from a recipe (tests/fuzz/h5_recipe.hpp) when the input starts with
// the line "h5 recipe". Data that reads goes on to fit_scenario, as `roughgas fit` takes it. Bad
// input must end in InputError.
#include <cstdint>
#include <optional>
#include <string_view>

#include "compare/measured_data.hpp"
#include "core/error.hpp"
#include "fit/parameters.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/h5_recipe.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kRecipe = "h5 recipe\n";
  const bool hdf5 = input.substr(0, kRecipe.size()) == kRecipe;
  const std::string path = roughgas::fuzz::scratch_path(hdf5 ? ".h5" : ".csv");
  if (hdf5)
    roughgas::fuzz::write_h5_recipe(input.substr(kRecipe.size()), path);
  else
    roughgas::fuzz::write_bytes(path, input);
  std::optional<roughgas::fuzz::HeldOpen> held;
  if (hdf5) held.emplace(path);
  try {
    const roughgas::compare::MeasuredData d = roughgas::compare::read_measured_data(path);
    roughgas::fit::fit_scenario(d, std::nullopt);
  } catch (const roughgas::InputError&) {
  }
  return 0;
}
