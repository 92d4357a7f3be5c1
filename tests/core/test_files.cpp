// The files of a command (core/files.hpp): outputs refused before the work, temporary files of
// dead processes removed, a failed write leaving the previous file and no temporary file.
#include "core/files.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "core/h5md.hpp"

namespace roughgas {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(ROUGHGAS_BINARY_DIR) / "tests" / "files";

std::string fresh(const std::string& name) {
  fs::create_directories(kDir);
  const fs::path p = kDir / name;
  fs::remove_all(p);
  return p.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string refusal(const std::string& path, OutputKind kind, const std::vector<InputPath>& inputs = {}) {
  try {
    check_output("-o", path, kind, inputs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A process id no process has: a child's, after it was reaped.
int dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

// A write limit of `bytes` per file for the scope (SIGXFSZ ignored: writes fail with EFBIG).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = ::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limit);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    ::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  sighandler_t previous_;
};

TEST(CheckOutput, RefusesDevicesInputsAndMissingFolders) {
  EXPECT_NE(refusal("/dev/full", OutputKind::file).find("-o /dev/full: a character device, not a regular file"),
            std::string::npos);
  const std::string input = fresh("input.toml");
  std::ofstream(input) << "x";
  EXPECT_NE(refusal(input, OutputKind::file, {{"the scenario", input}}).find("the same file as the scenario"),
            std::string::npos);
  // Another spelling of the same file, and an output that does not exist yet against a path.
  const std::string other = (kDir / "." / "input.toml").string();
  EXPECT_NE(refusal(other, OutputKind::file, {{"the scenario", input}}), "");
  EXPECT_NE(refusal(fresh("new.h5"), OutputKind::file, {{"--checkpoint", (kDir / "new.h5").string()}}), "");
  EXPECT_NE(refusal(fresh("no") + "/x.h5", OutputKind::file).find("does not exist"), std::string::npos);
  EXPECT_NE(refusal(input, OutputKind::directory).find("a regular file, not a folder"), std::string::npos);
  EXPECT_EQ(refusal(fresh("out") + "/deeper", OutputKind::directory), "");  // made when written
  EXPECT_EQ(refusal(fresh("new.csv"), OutputKind::file, {{"the scenario", input}}), "");
}

TEST(RemoveStalePartials, RemovesThoseOfDeadProcessesOnly) {
  const std::string out = fresh("run.h5");
  const std::string dead = out + ".partial-" + std::to_string(dead_pid());
  const std::string alive = temporary_path(out);
  const std::string other = fresh("other.h5") + ".partial-" + std::to_string(dead_pid());
  for (const auto& p : {dead, alive, other}) std::ofstream(p) << "x";
  remove_stale_partials(out);
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(other));  // beside another output
}

// A report's files (diagnosis.json, summary.json, ...) clear the litter of a killed writer as they are written.
TEST(WriteFile, RemovesTheTemporaryFilesDeadProcessesLeftBesideIt) {
  const std::string out = fresh("diagnosis.json");
  const std::string dead = out + ".partial-" + std::to_string(dead_pid());
  std::ofstream(dead) << "x";
  write_file(out, "{}");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_EQ(read(out), "{}");
}

TEST(WriteFile, FailureKeepsThePreviousFileAndLeavesNoTemporary) {
  const std::string out = fresh("full.txt");
  write_file(out, "previous");
  {
    const FileSizeLimit limit(4096);
    EXPECT_THROW(write_file(out, std::string(100000, 'x')), InputError);
  }
  EXPECT_EQ(read(out), "previous");
  EXPECT_FALSE(fs::exists(temporary_path(out)));
}

// A full disk during an H5MD output: an InputError with the reason, no crash in HDF5's close,
// the previous output intact and no temporary file.
TEST(WriteFile, FullDiskDuringAnH5mdOutputIsAnInputError) {
  const std::string out = fresh("full.h5");
  write_file(out, "previous");
  std::string message;
  try {
    const FileSizeLimit limit(4096);
    h5md::Writer w(out);
    w.write_dataset("/observables/x/value", std::vector<double>(100000, 1.0));
    w.commit();
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  EXPECT_EQ(read(out), "previous");
  EXPECT_FALSE(fs::exists(temporary_path(out)));
}

TEST(ReadTextFile, DropsAByteOrderMarkAndNamesWhatIsMissing) {
  const std::string path = fresh("bom.txt");
  std::ofstream(path) << "\xEF\xBB\xBFtext";
  EXPECT_EQ(read_text_file(path, "scenario file"), "text");
  EXPECT_THROW(read_text_file(fresh("missing.txt"), "scenario file"), InputError);
  EXPECT_THROW(read_text_file(kDir.string(), "scenario file"), InputError);
}

}  // namespace
}  // namespace roughgas
