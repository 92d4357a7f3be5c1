// Writes the seed checkpoints of the checkpoint fuzz target: tests/fuzz/checkpoint.toml through
// the EDMD and the DEM, each checkpointed after every slice of work so that the file left is a
// state some slices before the end. Usage: seed_checkpoints FOLDER (writes edmd.h5 and dem.h5).
#include <cstdio>
#include <string>

#include "core/checkpoint.hpp"
#include "core/error.hpp"
#include "core/scenario.hpp"
#include "dem/engine.hpp"
#include "edmd/engine.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: seed_checkpoints FOLDER\n");
    return 2;
  }
  const std::string folder = argv[1];
  const roughgas::Scenario s = roughgas::load_scenario(ROUGHGAS_SOURCE_DIR "/tests/fuzz/checkpoint.toml");
  roughgas::CheckpointOptions edmd;
  edmd.path = folder + "/edmd.h5";
  edmd.interval = 0.0;
  edmd.work_per_slice = 10;
  roughgas::edmd::run(s, 0, false, nullptr, edmd);
  roughgas::CheckpointOptions dem = edmd;
  dem.path = folder + "/dem.h5";
  dem.work_per_slice = 6 * 4000;
  roughgas::dem::run(s, 0, false, dem);
  return 0;
}
