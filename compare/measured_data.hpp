#pragma once
// Measured data a user brings from an experiment, in a documented format (README: "Measured
// data"): CSV with `# key: value` header lines, first line `# roughgas measured-data v1`, then the
// columns of measured_columns(): time and each observable of compare/observables.hpp with its
// sigma (energies in J per particle over the observed degrees of freedom, collisions cumulative
// per particle; any column but time may be absent). The same columns and header keys are
// accepted as an HDF5 file (datasets at the root, header keys as string attributes).
#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/scenario.hpp"

namespace roughgas::compare {

struct MeasuredData {
  std::string path;
  std::map<std::string, std::string> header;
  int particles = 0;
  Eigen::Vector3d box = Eigen::Vector3d::Zero();
  double diameter = 0, mass = 0, moment_of_inertia = 0;
  int observed_translational_dof = 3, observed_rotational_dof = 3;
  std::string observed_axes;  // which Cartesian components the dof are ("xz"); default the first ones
  std::string source;
  std::map<std::string, std::vector<double>> columns;  // present columns, by name

  bool has(const std::string& column) const { return columns.count(column) != 0; }
  const std::vector<double>& operator[](const std::string& column) const { return columns.at(column); }
  const std::vector<double>& time() const { return columns.at("time"); }
  // Indices (0, 1, 2) of the observed translational / rotational components.
  std::vector<int> translational_axes() const;
  std::vector<int> rotational_axes() const;
};

// The most data rows a file may have: 10^7 rows of nine columns are 720 MB in memory. A fit
// averages them in at most fit::kFitRows bins of time (fit/observed.hpp).
inline constexpr std::size_t kMaxDataRows = 10'000'000;

// Throws InputError naming the file, the line (CSV) and what was expected.
MeasuredData read_measured_data(const std::string& path);

// Data given as header keys and columns (a caller's arrays, e.g. from Python), read as an HDF5
// file's: the header as interpret_header reads a file's, the columns' names, lengths and values as
// the file's rows (InputError naming `name`, the key or column, and the row).
MeasuredData measured_data(const std::string& name, std::map<std::string, std::string> header,
                           std::map<std::string, std::vector<double>> columns);

// Writes `data` as CSV in the same format (header keys, then the present columns in the order
// of measured_columns()), through a temporary file and a rename.
void write_measured_data(const MeasuredData& data, const std::string& path);

// Throws InputError naming both values when the header's N or box is not the scenario's
// particles.count or box.size (to the header's 10 digits): data of another gas.
void check_same_gas(const MeasuredData& data, const Scenario& scenario);

// time, then each observable and its sigma column.
const std::vector<std::string>& measured_columns();

}  // namespace roughgas::compare
