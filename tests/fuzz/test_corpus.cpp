// The fuzz targets' seed corpus and the HDF5 recipes they are made from (tests/fuzz/h5_recipe.hpp):
// a recipe gives the file it describes, and every seed reads, so that fuzzing starts from inputs
// the readers accept (scripts/fuzz-corpus writes the seeds).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "compare/measured_data.hpp"
#include "core/checkpoint.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/h5md.hpp"
#include "core/observables.hpp"
#include "core/scenario.hpp"
#include "dem/engine.hpp"
#include "edmd/engine.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/h5_recipe.hpp"

using namespace roughgas;

namespace {

const std::string kCorpus = ROUGHGAS_SOURCE_DIR "/tests/fuzz/corpus/";

// The HDF5 file of a seed recipe, beside this process's other scratch files.
std::string file_of_recipe(const std::string& recipe_path, const std::string& suffix) {
  const std::string path = fuzz::scratch_path(suffix);
  fuzz::write_h5_recipe(read_text_file(recipe_path, "recipe"), path);
  return path;
}

}  // namespace

TEST(H5Recipe, DescribesShapesValuesAndAttributes) {
  const std::string path = fuzz::scratch_path("_recipe.h5");
  fuzz::write_h5_recipe(
      "h5 recipe\n"
      "d /a/matrix f64 2x3 1.5 -2 inf\n"
      "d /a/count i64 - 7\n"
      "d /empty f64 0\n"
      "d /huge f32 3000000\n"
      "d /text str not a number\n"
      "a / format str roughgas\\nmeasured\n"
      "a /a name vstr spaced  words\n"
      "l /link /a/count\n"
      "d /a/count f64 4 1 2 3 4\n"
      "bad line\n",
      path);
  std::vector<std::size_t> dims;
  const std::vector<double> matrix = h5md::read_double_dataset(path, "/a/matrix", &dims);
  EXPECT_EQ(dims, (std::vector<std::size_t>{2, 3}));
  // The values in turn, repeated to fill the shape.
  EXPECT_EQ(matrix, (std::vector<double>{1.5, -2, INFINITY, 1.5, -2, INFINITY}));
  EXPECT_EQ(h5md::read_double_dataset(path, "/a/count", &dims), std::vector<double>{7});
  EXPECT_TRUE(dims.empty());  // a scalar; the second /a/count was skipped
  EXPECT_TRUE(h5md::read_double_dataset(path, "/empty").empty());
  // Chunked, no chunk written: the reader refuses elements the file does not store.
  EXPECT_THROW(h5md::read_double_dataset(path, "/huge"), InputError);
  EXPECT_THROW(h5md::read_double_dataset(path, "/text"), InputError);
  EXPECT_EQ(h5md::read_string_attribute(path, "/", "format"), "roughgas\nmeasured");
  EXPECT_EQ(h5md::read_string_attribute(path, "/a", "name"), "spaced  words");
  EXPECT_EQ(h5md::read_double_dataset(path, "/link"), std::vector<double>{7});
  std::remove(path.c_str());
}

TEST(FuzzCorpus, SeedScenariosReadWithTheirOverrides) {
  std::size_t seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus + "scenario")) {
    SCOPED_TRACE(entry.path().string());
    // The TOML text, then each --set after a NUL byte (tests/fuzz/fuzz_scenario.cpp).
    std::stringstream input(read_text_file(entry.path().string(), "seed"));
    std::string toml, item;
    std::getline(input, toml, '\0');
    std::vector<std::string> overrides;
    while (std::getline(input, item, '\0')) overrides.push_back(item);
    const Scenario s = parse_scenario(toml, "fuzz.toml", overrides);
    if (entry.path().filename() == "drop57_set.toml") {
      EXPECT_EQ(s.particles.count, 4);  // its first --set
    }
    ++seeds;
  }
  EXPECT_GE(seeds, 9u);
}

TEST(FuzzCorpus, SeedMeasuredDataReadAndTheHdf5RecipeHoldsTheCsvColumns) {
  std::size_t seeds = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kCorpus + "measured_data")) {
    SCOPED_TRACE(entry.path().string());
    const bool recipe = entry.path().extension() == ".recipe";
    const compare::MeasuredData d =
        compare::read_measured_data(recipe ? file_of_recipe(entry.path().string(), ".h5") : entry.path().string());
    EXPECT_GT(d.time().size(), 1u);
    ++seeds;
  }
  EXPECT_GE(seeds, 5u);
  const compare::MeasuredData csv = compare::read_measured_data(kCorpus + "measured_data/drop57.csv");
  const compare::MeasuredData h5 =
      compare::read_measured_data(file_of_recipe(kCorpus + "measured_data/drop57.h5.recipe", ".h5"));
  EXPECT_EQ(h5.columns, csv.columns);
  EXPECT_EQ(h5.header, csv.header);
}

// The seed checkpoints hold states of tests/fuzz/checkpoint.toml part of the way: resumed, each
// engine's run ends bit for bit as an uninterrupted one.
TEST(FuzzCorpus, SeedCheckpointsContinueAsAnUninterruptedRun) {
  const Scenario s = load_scenario(ROUGHGAS_SOURCE_DIR "/tests/fuzz/checkpoint.toml");
  CheckpointOptions resume;
  resume.resume = file_of_recipe(kCorpus + "checkpoint/edmd.recipe", ".h5");
  const std::size_t edmd_samples = read_series(resume.resume).time.size();
  const Series edmd_whole = edmd::run(s, 0);
  const Series edmd_resumed = edmd::run(s, 0, false, nullptr, resume);
  EXPECT_GT(edmd_samples, 0u);
  EXPECT_LT(edmd_samples, edmd_whole.time.size());
  EXPECT_EQ(edmd_resumed.translational_energy, edmd_whole.translational_energy);
  EXPECT_EQ(edmd_resumed.collisions_particle, edmd_whole.collisions_particle);
  EXPECT_EQ(edmd_resumed.collision_log.size(), edmd_whole.collision_log.size());

  resume.resume = file_of_recipe(kCorpus + "checkpoint/dem.recipe", ".h5");
  const std::size_t dem_samples = read_series(resume.resume).time.size();
  const dem::Output dem_whole = dem::run(s, 0);
  const dem::Output dem_resumed = dem::run(s, 0, false, resume);
  EXPECT_GT(dem_samples, 0u);
  EXPECT_LT(dem_samples, dem_whole.series.time.size());
  EXPECT_EQ(dem_resumed.series.translational_energy, dem_whole.series.translational_energy);
  EXPECT_EQ(dem_resumed.series.rotational_energy, dem_whole.series.rotational_energy);
  ASSERT_EQ(dem_resumed.sensors.size(), 1u);
  EXPECT_EQ(dem_resumed.sensors[0].acceleration, dem_whole.sensors[0].acceleration);
  std::remove(resume.resume.c_str());
}
