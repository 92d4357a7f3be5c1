#include "lammps/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/model.hpp"
#include "lammps/deck.hpp"

namespace roughgas::lammps {

namespace {

constexpr const char* kLogFile = "log.lammps";
constexpr std::size_t kLogTail = 2000;  // characters of LAMMPS's log quoted when it fails

// A folder of its own under the system's temporary folder, removed with its files when it goes.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "roughgas-lammps-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot make a temporary folder for LAMMPS: " + pattern);
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace

std::string find_lmp() {
  const char* path = std::getenv("PATH");
  for (std::string_view rest = path ? path : ""; !rest.empty();) {
    const std::size_t colon = rest.find(':');
    const std::filesystem::path candidate = std::filesystem::path(rest.substr(0, colon)) / "lmp";
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
  }
  throw InputError(fmt::format(
      "model {}: LAMMPS's lmp is not on PATH; install Debian's package (apt-get install lammps, 29 Sep 2021) or put "
      "Debian's lmp of 29 Sep 2021 on PATH (the deck's wall modulus is that version's)",
      model_name(Model::lammps)));
}

Imported run_deck(const std::vector<DeckFile>& deck) {
  const std::string lmp = find_lmp();
  const TemporaryFolder folder;
  write_deck(deck, folder.path());
  // One thread: compare runs its realizations side by side.
  const std::string command = fmt::format("cd '{}' && OMP_NUM_THREADS=1 '{}' -in {} -log {} -screen none",
                                          folder.path(), lmp, kDeckFile, kLogFile);
  if (std::system(command.c_str()) != 0) {
    std::string log;
    try {
      log = read_text_file((std::filesystem::path(folder.path()) / kLogFile).string(), "LAMMPS's log");
    } catch (const InputError& e) {
      log = e.what();
    }
    throw std::runtime_error(fmt::format("{} -in {} failed; the end of its log:\n{}", lmp, kDeckFile,
                                         log.substr(log.size() > kLogTail ? log.size() - kLogTail : 0)));
  }
  return import_run(folder.path());
}

}  // namespace roughgas::lammps
