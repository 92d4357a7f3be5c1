// Fuzz target of the checkpoint readers (`roughgas run --resume`): an HDF5 file made from a
// recipe (tests/fuzz/h5_recipe.hpp), resumed as dem::run resumes it where it has a group
// /checkpoint/dem, else as edmd::run does, for the scenario of the seed corpus
// (tests/fuzz/checkpoint.toml). A state that reads runs on for a bounded amount of work and its
// output is built in memory, so that what the readers let through is known not to break the
// engines or the writer either. Bad input must end in InputError.
#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/h5md.hpp"
#include "core/initial_state.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"
#include "dem/engine.hpp"
#include "edmd/engine.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/h5_recipe.hpp"

namespace {

const roughgas::Scenario& scenario() {
  static const roughgas::Scenario s = roughgas::load_scenario(ROUGHGAS_SOURCE_DIR "/tests/fuzz/checkpoint.toml");
  return s;
}

// The output `roughgas run` writes, built in memory and dropped.
roughgas::h5md::Writer output() { return roughgas::h5md::Writer(roughgas::fuzz::scratch_path("_output.h5")); }

void resume_edmd(const std::string& path) {
  constexpr std::uint64_t kEvents = 2000;
  roughgas::Recorder recorder(scenario());
  roughgas::edmd::Simulation sim = roughgas::edmd::resume(scenario(), path, recorder);
  sim.run(roughgas::run_end_time(scenario()), &recorder, nullptr, kEvents);
  roughgas::h5md::Writer out = output();
  roughgas::write_series(out, recorder.take(), scenario());
}

void resume_dem(const std::string& path) {
  constexpr double kSteps = 200;
  roughgas::Recorder recorder(scenario());
  const std::uint64_t seed = roughgas::realization_seed(scenario().initial.seed, 0);
  roughgas::dem::Simulation sim = roughgas::dem::resume(scenario(), path, seed, recorder);
  sim.run(std::min(roughgas::run_end_time(scenario()), sim.time() + kSteps * sim.time_step()), &recorder);
  sim.close_contacts();
  roughgas::h5md::Writer out = output();
  roughgas::write_series(out, recorder.take(), scenario());
  roughgas::dem::write_extras(out, {{}, sim.contacts(), sim.sensors(), sim.statistics()});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = roughgas::fuzz::scratch_path(".h5");
  roughgas::fuzz::write_h5_recipe(std::string_view(reinterpret_cast<const char*>(data), size), path);
  const roughgas::fuzz::HeldOpen held(path);
  try {
    if (roughgas::h5md::has_object(path, "/checkpoint/dem"))
      resume_dem(path);
    else
      resume_edmd(path);
  } catch (const roughgas::InputError&) {
  }
  return 0;
}
