#pragma once
// What the fuzz targets share: the file of this process that an input is written to for the
// readers, which take a path, and a handle that keeps an HDF5 file open while they read it.
#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace roughgas::fuzz {

// "<temporary folder>/roughgas-fuzz-<pid><suffix>", e.g. suffix ".csv".
inline std::string scratch_path(const std::string& suffix) {
  return (std::filesystem::temp_directory_path() / ("roughgas-fuzz-" + std::to_string(::getpid()) + suffix)).string();
}

inline void write_bytes(const std::string& path, std::string_view bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// An HDF5 file held open while the readers open and close it by its path: HDF5 then shares the
// one open file among them instead of setting up a file (its metadata cache, a megabyte zeroed)
// at every open, and a fuzz input reads in a few milliseconds instead of a hundred.
class HeldOpen {
 public:
  explicit HeldOpen(const std::string& path) : id_(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
  ~HeldOpen() {
    if (id_ >= 0) H5Fclose(id_);
  }
  HeldOpen(const HeldOpen&) = delete;
  HeldOpen& operator=(const HeldOpen&) = delete;

 private:
  hid_t id_;
};

}  // namespace roughgas::fuzz
