// One place for each effect: the engines, the theory, the fit and the command line reach the
// effects through the registry (core/effects.hpp), never by name, so that an effect is its file
// in core/effects/, its registration and its test.
#include <gtest/gtest.h>

#include <string>

#include "core/effects.hpp"
#include "tests/test_support.hpp"

TEST(EffectRegistry, NoEffectIsNamedOutsideItsFile) {
  const int files = roughgas::testing::for_each_source([](const std::string& file, const std::string& text) {
    if (file.starts_with("core/effects/")) return;
    for (const auto& e : roughgas::effect_library())
      EXPECT_EQ(text.find("\"" + e.name + "\""), std::string::npos) << file << " names the effect " << e.name;
  });
  EXPECT_GT(files, 50);  // the walk found the sources
}
