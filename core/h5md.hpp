#pragma once
// A thin wrapper over the HDF5 C++ API that writes the H5MD layout (de Buyl et al.,
// Comput. Phys. Commun. 185, 1546 (2014)): h5md/ metadata, particles/all/..., observables/...,
// parameters/. The file is built in memory, written by commit() to a temporary name beside the
// target and renamed onto it (core/files.hpp): a crash or a full disk never leaves a half-written
// result under the final name, and a failed write leaves no temporary file.
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace roughgas::h5md {

class Writer {
 public:
  // Creates "<final_path>.partial-<pid>" (core/files.hpp), after removing those dead processes
  // left beside it, and writes the h5md/ group (version 1.1, author, creator "roughgas" with its
  // version). Throws InputError if the directory is not writable.
  explicit Writer(std::string final_path, const std::string& author = "roughgas user");
  ~Writer();  // without commit(): nothing is written
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // <group>/<name>/{step,time,value}: step (T) int64, time (T) float64 in s, value (T) or
  // (T, components) float64. `unit` becomes the "unit" attribute of value when non-empty.
  void write_observable(const std::string& name, const std::vector<std::int64_t>& step, const std::vector<double>& time,
                        const std::vector<double>& value, std::size_t components = 1, const std::string& unit = "",
                        const std::string& group = "/observables");

  // particles/all/<name>/{step,time,value}, value of shape (T, particles, 3), row-major.
  void write_particle_series(const std::string& name, const std::vector<std::int64_t>& step,
                             const std::vector<double>& time, const std::vector<double>& value, std::size_t particles,
                             const std::string& unit = "");

  // particles/all/box: attributes dimension = 3, boundary = "none"/"periodic" per axis, and
  // the dataset edges (3) in m.
  void write_box(const Eigen::Vector3d& edges, bool periodic);

  // parameters/: every TOML table a group, every scalar or array key an attribute of its
  // group (strings, booleans as int8, integers int64, floats float64, arrays as 1-D), and the
  // whole resolved text as the string attribute parameters/scenario_toml.
  void write_parameters(const std::string& toml_text);

  // Any dataset at an absolute path ("/observables/x/value"), intermediate groups created.
  // dims gives the shape (product = size of data); empty dims means 1-D.
  void write_dataset(const std::string& path, const std::vector<double>& data,
                     const std::vector<std::size_t>& dims = {}, const std::string& unit = "");
  void write_dataset(const std::string& path, const std::vector<std::int64_t>& data,
                     const std::vector<std::size_t>& dims = {});
  void write_string_attribute(const std::string& object_path, const std::string& name, const std::string& value);
  void write_double_attribute(const std::string& object_path, const std::string& name, double value);

  // Writes the file through its temporary name onto the final path; InputError on any failure
  // (a full disk, a quota), the previous file at the final path left as it was.
  void commit();

  const std::string& final_path() const { return final_path_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string final_path_;
};

// Reading back, for tests and for compare/: one observable as written above.
struct Observable {
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<double> value;  // row-major (T, components)
  std::size_t components = 1;
};
// Throws InputError naming the file and the missing or malformed object.
Observable read_observable(const std::string& file_path, const std::string& name);
std::vector<double> read_double_dataset(const std::string& file_path, const std::string& path,
                                        std::vector<std::size_t>* dims = nullptr);
// An integer dataset (of any integer type) as int64; InputError for a floating-point one.
std::vector<std::int64_t> read_integer_dataset(const std::string& file_path, const std::string& path);
std::string read_string_attribute(const std::string& file_path, const std::string& object_path,
                                  const std::string& name);
// Whether a group or dataset exists at an absolute path; throws InputError if the file cannot be read.
bool has_object(const std::string& file_path, const std::string& path);

}  // namespace roughgas::h5md
