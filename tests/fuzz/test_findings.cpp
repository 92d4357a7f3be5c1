// The faults of the readers that the fuzz targets reach (docs/dev/reliability.md, "Fuzzing and
// sanitizers"), each input reproduced and refused with InputError naming the file, the dataset, the
// element and what is allowed. The inputs are the seed corpus's files with one object changed, read
// through the entry points of the CLI (`roughgas run --resume`, `roughgas fit --data`).
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "compare/measured_data.hpp"
#include "core/checkpoint.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/scenario.hpp"
#include "dem/engine.hpp"
#include "edmd/engine.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/h5_recipe.hpp"

using namespace roughgas;

namespace {

const std::string kCorpus = ROUGHGAS_SOURCE_DIR "/tests/fuzz/corpus/";

// The HDF5 file of a seed recipe whose objects under `path` (the path or below it) give way to
// the line `replacement` (an empty one: removed).
std::string damaged(const std::string& seed, const std::string& path, const std::string& replacement) {
  std::istringstream in(read_text_file(kCorpus + seed, "seed"));
  std::string recipe, line;
  bool replaced = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string kind, object;
    words >> kind >> object;
    if (object == path || object.rfind(path + "/", 0) == 0) {
      if (!replaced) recipe += replacement + "\n";
      replaced = true;
    } else {
      recipe += line + "\n";
    }
  }
  EXPECT_TRUE(replaced) << path;
  const std::string file = fuzz::scratch_path("_damaged.h5");
  fuzz::write_h5_recipe(recipe, file);
  return file;
}

// The message of `roughgas run --resume FILE --model ENGINE` for the checkpoint scenario.
std::string resume_error(const std::string& engine, const std::string& file) {
  const Scenario s = load_scenario(ROUGHGAS_SOURCE_DIR "/tests/fuzz/checkpoint.toml");
  CheckpointOptions options;
  options.resume = file;
  try {
    if (engine == "edmd")
      edmd::run(s, 0, false, nullptr, options);
    else
      dem::run(s, 0, false, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "resumed";
}

void expect_refused(const std::string& engine, const std::string& path, const std::string& replacement,
                    const std::string& message) {
  SCOPED_TRACE(engine + ": " + replacement);
  const std::string file = damaged("checkpoint/" + engine + ".recipe", path, replacement);
  const std::string error = resume_error(engine, file);
  EXPECT_NE(error.find("'" + file + "'"), std::string::npos) << error;
  EXPECT_NE(error.find(message), std::string::npos) << error;
}

}  // namespace

// Values cast to the engines' integers (unchecked, a NaN cell or a negative count is undefined
// behaviour) or used as times (an empty dataset read at [0] throws std::out_of_range; a time of
// -1e300 cast to a calendar bin is undefined behaviour) are held to their ranges.
TEST(FuzzFindings, EdmdCheckpointValuesOutOfRangeAreRefused) {
  const std::string g = "/checkpoint/edmd/";
  expect_refused("edmd", g + "now", "d " + g + "now f64 0", g + "now holds 0 numbers, expected 1");
  expect_refused("edmd", g + "now", "d " + g + "now f64 1 -1e300", g + "now[0] = -1e+300: allowed [0, 2]");
  expect_refused("edmd", g + "cell", "d " + g + "cell f64 6 nan", g + "cell[0] = nan: allowed an integer in [0, ");
  expect_refused("edmd", g + "collisions", "d " + g + "collisions f64 6 -1",
                 g + "collisions[0] = -1: allowed an integer in [0, 4294967295]");
  expect_refused("edmd", g + "statistics", "d " + g + "statistics i64 6 -5",
                 g + "statistics[0] = -5: allowed an integer in [0, 9007199254740992]");
  expect_refused("edmd", g + "crossing_code", "d " + g + "crossing_code f64 6 7",
                 g + "crossing_code[0] = 7: allowed an integer in [0, 5]");
  expect_refused("edmd", g + "position", "d " + g + "position f64 6x3 inf",
                 g + "position[0] = inf: allowed any finite number");
}

TEST(FuzzFindings, DemCheckpointValuesOutOfRangeAreRefused) {
  const std::string g = "/checkpoint/dem/";
  expect_refused("dem", g + "open/key", "d " + g + "open/key i64 1 -1",
                 g + "open/key[0] = -1: allowed an integer in [0, 71]");
  expect_refused("dem", g + "finished/first", "d " + g + "finished/first f64 39 1e300",
                 g + "finished/first[0] = 1e+300: allowed an integer in [0, 5]");
  expect_refused("dem", g + "counters", "d " + g + "counters i64 4 -1",
                 g + "counters[0] = -1: allowed an integer in [0, 9007199254740992]");
  // A time long before the start would take the run 10^300 s of steps to its end.
  expect_refused("dem", g + "scalars", "d " + g + "scalars f64 8 -1e300", g + "scalars[0] = -1e+300: allowed [0, 2]");
}

// The samples so far: an observable missing (unchecked, the output writer throws
// std::invalid_argument at the end of the run), too few components (a read past the end of the
// values), a collision partner stored as a float (cast to int32: undefined behaviour) or beyond
// the spheres, sample times off the schedule.
TEST(FuzzFindings, CheckpointSamplesThatDoNotFitTogetherAreRefused) {
  expect_refused("edmd", "/observables/sonine_a20", "", "an observable holds 0 values for its 5 samples");
  expect_refused("edmd", "/observables/translational_energy_components/value",
                 "d /observables/translational_energy_components/value f64 5x2 1",
                 "observable 'translational_energy_components' holds 5 samples of 2 values, expected 5 of 3");
  expect_refused("edmd", "/collisions/first", "d /collisions/first f64 27 1e300",
                 "'/collisions/first' is not an integer dataset");
  expect_refused("edmd", "/collisions/first", "d /collisions/first i64 27 99", "a collision names partners 99 and ");
  expect_refused("dem", "/observables/translational_energy/time",
                 "d /observables/translational_energy/time f64 5 0 0.5 0.8 1.2 1.6",
                 "its 5 sample times are not the first of the scenario's 6");
}

// A 2 kB file declaring 10^12 elements that it does not store: unchecked, the reader allocates
// 8 TB (std::bad_alloc; AddressSanitizer: allocation-size-too-big).
TEST(FuzzFindings, ADatasetLargerThanItsStorageIsRefused) {
  const std::string file = damaged("measured_data/drop57.h5.recipe", "/time", "d /time f64 1000000000000");
  try {
    compare::read_measured_data(file);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'/time' declares 1000000000000 elements of 8 bytes, more than the 0 bytes"),
              std::string::npos)
        << e.what();
  }
}
