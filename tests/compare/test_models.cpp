// The model registry's runners: every model of core/model.hpp has one, in the registry's order,
// and runs through compare on a tiny scenario.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "compare/comparison.hpp"
#include "compare/models.hpp"
#include "compare/observables.hpp"
#include "core/scenario.hpp"

using namespace roughgas;
using namespace roughgas::compare;

TEST(ModelRunners, EveryModelHasOneInTheRegistrysOrder) {
  ASSERT_EQ(model_runners().size(), model_library().size());
  for (std::size_t k = 0; k < model_library().size(); ++k) {
    const Model m = model_library()[k].model;
    EXPECT_EQ(model_runners()[k].model, m) << model_name(m);
    EXPECT_EQ(&model_runner(m), &model_runners()[k]);
    EXPECT_NE(model_runner(m).run, nullptr);
    EXPECT_NE(model_runner(m).ignored_keys, nullptr);
  }
}

TEST(ModelRunners, EveryModelRunsThroughCompare) {
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
                                   {"run.duration=0.5", "run.samples=6", "output.histogram_times=[]"});
  std::vector<Model> models;
  for (const ModelInfo& m : model_library()) models.push_back(m.model);
  const ScenarioComparison c = compare_scenario(s, models, 2, false);
  ASSERT_EQ(c.models.size(), models.size());
  for (std::size_t k = 0; k < models.size(); ++k) {
    const ModelResult& r = c.models[k];
    EXPECT_EQ(r.model, models[k]);
    EXPECT_EQ(r.realizations, model_info(models[k]).deterministic ? 1 : 2) << model_name(r.model);
    EXPECT_EQ(r.time.size(), 6u) << model_name(r.model);
    for (const ObservableInfo& o : observable_library())
      for (const std::string& name : {o.name, o.observed_name()}) {
        ASSERT_TRUE(r.mean.count(name)) << model_name(r.model) << " " << name;
        EXPECT_EQ(r.mean.at(name).size(), r.time.size()) << model_name(r.model) << " " << name;
        EXPECT_GT(r.mean.at(name).front() + r.mean.at(name).back(), 0.0) << model_name(r.model) << " " << name;
      }
    EXPECT_TRUE(c.summaries.count(r.model)) << model_name(r.model);
  }
}

TEST(ModelRunners, RoughgasRunGetsASeriesAndTheModelsOwnLines) {
  const Scenario s = load_scenario(std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml",
                                   {"run.duration=0.2", "run.samples=3", "output.histogram_times=[]"});
  for (const ModelRunner& r : model_runners()) {
    const ModelRun run = r.run(s, {});
    EXPECT_EQ(run.series.time.size(), 3u) << model_name(r.model);
    ASSERT_TRUE(run.statistics) << model_name(r.model);
    EXPECT_NE(run.statistics(1.0).find("wall-clock"), std::string::npos) << model_name(r.model);
  }
}
