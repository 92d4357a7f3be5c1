// One place for each effect: the engines, the theory, the fit and the command line reach the
// effects through the registry (core/effects.hpp), never by name, so that an effect is its file
// in core/effects/, its registration and its test.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/effects.hpp"

namespace fs = std::filesystem;

TEST(EffectRegistry, NoEffectIsNamedOutsideItsFile) {
  const fs::path root = ROUGHGAS_SOURCE_DIR;
  int files = 0;
  for (const char* folder : {"core", "edmd", "dem", "kinetic_theory", "compare", "fit", "cli", "bench"})
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const fs::path& p = entry.path();
      const std::string ext = p.extension().string();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".py")) continue;
      if (p.parent_path() == root / "core" / "effects") continue;
      std::ifstream in(p);
      std::stringstream text;
      text << in.rdbuf();
      ++files;
      for (const auto& e : roughgas::effect_library())
        EXPECT_EQ(text.str().find("\"" + e.name + "\""), std::string::npos)
            << fs::relative(p, root).string() << " names the effect " << e.name;
    }
  EXPECT_GT(files, 50);  // the walk found the sources
}
