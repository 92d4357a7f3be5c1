#pragma once
// The observables that the comparison, the fit and synthesize measure, each described once: its
// name (the key of a model's curves, of results.h5 and of the fit's residuals, and the column of
// the measured-data format), unit, how a model measures it, and its sigma rules. Code loops over
// observable_library() or asks for one by its id; adding an observable is its row here and the
// Series member a model fills.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "compare/measured_data.hpp"
#include "core/observables.hpp"

namespace roughgas::compare {

enum class Observable { translational_energy, rotational_energy, collisions_particle, collisions_wall };

struct ObservableInfo {
  Observable id;
  std::string name;    // as above; its uncertainty's column is sigma_column()
  std::string symbol;  // in the command line's tables
  std::string unit;    // SI, "1" for a count
  std::string meaning;
  // How a model measures it: the whole gas's value at each sample and, for an energy, its part
  // along each axis, of which the data observe those `observed_axes` names (null for a count).
  std::vector<double> Series::*total;
  std::vector<Eigen::Vector3d> Series::*components;
  std::vector<int> (MeasuredData::*observed_axes)() const;
  // The sigma of a data point where the file gives none, and the rule in words.
  double (*default_sigma)(double value, int particles);
  std::string sigma_rule;
  // The smallest sigma synthesize writes beside the relative floor, for an ensemble of
  // `realizations` runs of `particles` spheres.
  double (*synthetic_floor)(int particles, int realizations);
  // A running count: one random rate per realization that every later point carries, so its
  // ensemble noise does not average out point by point.
  bool cumulative;

  std::string sigma_column() const { return name + "_sigma"; }
  // A model's curve of what the data observe: an energy summed over the observed axes.
  std::string observed_name() const { return components ? name + "_observed" : name; }
  std::string component_name(int axis) const { return name + "_" + "xyz"[axis]; }
};

// In the order of the measured-data columns and of the fit's residual vector.
const std::vector<ObservableInfo>& observable_library();
const ObservableInfo& observable(Observable id);
// The observable of a name; InputError where none has it.
const ObservableInfo& observable_named(const std::string& name);

}  // namespace roughgas::compare
