#pragma once
// Measured-like data from the particle simulations: an ensemble of a scenario through EDMD or
// DEM, written in the measured-data format with the noise of finite N. The scenario's effects
// act in the simulation but are not written into the file (its header names the model, the
// realizations and the seed only), so `roughgas fit` must find them from the curves.
#include <cstdint>
#include <string>

#include "compare/measured_data.hpp"
#include "core/model.hpp"
#include "core/scenario.hpp"

namespace roughgas::compare {

struct SyntheticOptions {
  Model model = Model::dem;            // a particle model
  int realizations = 8;                // averaged, as the drops of a campaign; at least 2 (the sigmas)
  double relative_error_floor = 0.01;  // sigma >= this fraction of the value (a measurement's resolution)
  // The components a camera sees (the measured-data header's observed_axes): "xz" for the two
  // of a single view, as the drop-tower data; the energies are summed over these.
  std::string observed_axes = "xyz";
};

// A data file's header for the scenario's box and spheres, all three axes observed; no columns.
MeasuredData measured_data_header(const Scenario& scenario, const std::string& source);

// Sample times from the scenario's [run] schedule; the seed is initial.seed (realization k uses
// the seed derived from it and k, as everywhere). Columns: time and every observable of
// compare/observables.hpp with its sigma, the energies over the observed axes; sigma the standard
// error of the ensemble mean, floored (ObservableInfo::synthetic_floor).
MeasuredData synthesize(const Scenario& scenario, const SyntheticOptions& options);

}  // namespace roughgas::compare
