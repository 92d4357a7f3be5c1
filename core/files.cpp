#include "core/files.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string_view>

#include "core/ensemble.hpp"
#include "core/error.hpp"

namespace roughgas {

namespace fs = std::filesystem;

namespace {

std::string type_name(fs::file_type t) {
  switch (t) {
    case fs::file_type::regular:
      return "a regular file";
    case fs::file_type::directory:
      return "a folder";
    case fs::file_type::character:
      return "a character device";
    case fs::file_type::block:
      return "a block device";
    case fs::file_type::fifo:
      return "a named pipe";
    case fs::file_type::socket:
      return "a socket";
    default:
      return "a special file";
  }
}

fs::path normalized(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(p, ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

// One file under two names: the same inode where both exist (links included), else one path.
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return normalized(a) == normalized(b);
}

// The folder a missing directory output is made in: its nearest existing ancestor.
fs::path nearest_existing(const fs::path& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path).parent_path();
  while (!fs::exists(p, ec) && p != p.root_path()) p = p.parent_path();
  return p;
}

void check_folder(const std::string& option, const std::string& path, const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw InputError(
        fmt::format("{} {}: the folder '{}' does not exist: allowed a path in an existing, writable folder", option,
                    path, folder.string()));
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw InputError(fmt::format("{} {}: the folder '{}' is not writable ({}): allowed a path in a writable folder",
                                 option, path, folder.string(), std::strerror(errno)));
}

}  // namespace

std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(fmt::format("cannot read {} '{}': it is a folder", what, path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read {} '{}': {}", what, path, std::strerror(errno)));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) throw InputError(fmt::format("cannot read {} '{}': read error", what, path));
  constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";
  if (text.starts_with(kByteOrderMark)) text.erase(0, kByteOrderMark.size());
  return text;
}

void check_output(const std::string& option, const std::string& path, OutputKind kind,
                  const std::vector<InputPath>& inputs) {
  if (path.empty()) throw InputError(fmt::format("{}: an empty path: allowed a file or folder name", option));
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  const bool exists = fs::exists(status);
  const bool file = kind == OutputKind::file;
  if (exists && status.type() != (file ? fs::file_type::regular : fs::file_type::directory))
    throw InputError(fmt::format("{} {}: {}, not {}: allowed {}", option, path, type_name(status.type()),
                                 file ? "a regular file" : "a folder",
                                 file ? "a new file or a regular file" : "a folder (made if missing)"));
  for (const InputPath& in : inputs)
    if (!in.path.empty() && same_file(path, in.path))
      throw InputError(fmt::format("{} {}: the same file as {} '{}': allowed a path that is not an input", option, path,
                                   in.role, in.path));
  if (file)
    check_folder(option, path, fs::absolute(path).parent_path());
  else
    check_folder(option, path, exists ? fs::path(path) : nearest_existing(path));
}

std::string temporary_path(const std::string& path) { return path + ".partial-" + std::to_string(::getpid()); }

void remove_stale_partials(const std::string& path) {
  const fs::path target = fs::absolute(path);
  const std::string prefix = target.filename().string() + ".partial-";
  std::error_code ec;
  for (auto it = fs::directory_iterator(target.parent_path(), ec); !ec && it != fs::directory_iterator();
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const char* first = name.data() + prefix.size();
    const char* last = name.data() + name.size();
    int pid = 0;
    const auto [end, error] = std::from_chars(first, last, pid);
    if (error != std::errc() || end != last || pid <= 0) continue;
    std::error_code removed;
    if (::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(it->path(), removed);
  }
}

void write_file(const std::string& path, const std::string& bytes) {
  if (!ensemble::writes_outputs()) return;  // another MPI rank: rank 0 writes the same bytes
  remove_stale_partials(path);              // a killed writer's litter beside it
  const std::string temp = temporary_path(path);
  const auto fail = [&](const std::string& reason) {
    std::remove(temp.c_str());
    throw InputError(fmt::format("cannot write '{}': {}", path, reason));
  };
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) fail(fmt::format("cannot create '{}': {}", temp, std::strerror(errno)));
    out << bytes;
    out.close();
    if (!out) fail(fmt::format("writing '{}' failed: {}", temp, std::strerror(errno)));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0)
    fail(fmt::format("cannot rename '{}' onto it: {}", temp, std::strerror(errno)));
}

void run_plot_script(const std::string& python, const std::string& script, const std::string& folder) {
  std::vector<std::string> words = {python, script, folder};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const std::string command = fmt::format("{} {} {}", python, script, folder);
  const auto failed = [&](const std::string& why) {
    return InputError(
        fmt::format("plotting failed: {}: {} (needs Debian's python3-matplotlib and python3-h5py)", command, why));
  };
  pid_t pid = 0;
  if (const int e = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ); e != 0)
    throw failed(fmt::format("cannot start {}: {}", python, std::strerror(e)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw failed(std::strerror(errno));
  if (WIFSIGNALED(status)) throw failed(fmt::format("killed by signal {}", WTERMSIG(status)));
  if (WEXITSTATUS(status) != 0) throw failed(fmt::format("exit status {}", WEXITSTATUS(status)));
}

}  // namespace roughgas
