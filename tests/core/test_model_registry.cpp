// One place for each model: code takes a Model and reaches its name through the registry
// (core/model.hpp), so that the names the user types are written once.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "core/error.hpp"
#include "core/model.hpp"
#include "tests/test_support.hpp"

using namespace roughgas;

TEST(ModelRegistry, NamesAreUniqueAndFoundAgain) {
  std::set<std::string> names;
  for (const ModelInfo& m : model_library()) {
    EXPECT_TRUE(names.insert(m.name).second) << m.name;
    EXPECT_FALSE(m.description.empty()) << m.name;
    EXPECT_EQ(find_model(m.name), m.model);
    EXPECT_EQ(parse_model(m.name), m.model);
    EXPECT_EQ(model_name(m.model), m.name);
    EXPECT_EQ(fmt::format("{}", m.model), m.name);
  }
  EXPECT_EQ(names.size(), 4u);
  EXPECT_EQ(find_model("auto"), std::nullopt);
}

TEST(ModelRegistry, ParticleModelsAreThoseThatRunRealizations) {
  std::vector<std::string> particle;
  for (const ModelInfo& m : model_library()) {
    EXPECT_NE(m.particle, m.deterministic) << m.name;
    if (m.particle) particle.push_back(m.name);
  }
  EXPECT_EQ(model_names(true), particle);
  EXPECT_EQ(model_names().size(), model_library().size());
}

TEST(ModelRegistry, AnUnknownNameListsTheAllowedOnes) {
  try {
    parse_model("hard_spheres");
    FAIL() << "no error";
  } catch (const InputError& e) {
    for (const std::string& name : model_names()) EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
  }
}

namespace {

// Where a model's name may stand as a string literal, and how often at most: the registry itself,
// and the scenario's tables of the same names (the parser, and the engines' ignored_keys, which
// name the other models' tables and the EDMD's own).
const std::map<std::string, int> kExempt = {
    {"core/model.cpp", 1 << 20},    // the registry
    {"compare/plots.py", 1 << 20},  // colours and labels of the model groups that results.h5 names
};

int occurrences(const std::string& text, const std::string& word) {
  int n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

}  // namespace

TEST(ModelRegistry, NoModelIsNamedOutsideTheRegistry) {
  const int files = roughgas::testing::for_each_source([](const std::string& file, const std::string& text) {
    int named = 0;
    for (const std::string& name : model_names()) named += occurrences(text, "\"" + name + "\"");
    const auto exempt = kExempt.find(file);
    EXPECT_LE(named, exempt == kExempt.end() ? 0 : exempt->second)
        << file << " names a model by a string literal; use roughgas::Model and the registry";
  });
  EXPECT_GT(files, 50);  // the walk found the sources
}
