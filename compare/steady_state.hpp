#pragma once
// The steady state of a gas driven for the whole run ([drive] to the run's end or beyond): over
// the window [compare.steady_start, run.duration] the time averages of E_T, E_R, E_R/E_T and the
// anisotropy T_drive/T_other, the driven walls' input rate against the collisions' dissipation
// rate (the engines' EnergyLedger; NaN for a series without it), and the number density along the
// drive axis from the snapshots in the window; ensemble means with their standard errors.
#include <limits>
#include <vector>

#include "core/observables.hpp"
#include "core/scenario.hpp"
#include "kinetic_theory/box_model.hpp"

namespace roughgas::compare {

// An ensemble mean and its standard error (NaN from fewer than two realizations; 0 for the
// deterministic theory).
struct Estimate {
  double mean = std::numeric_limits<double>::quiet_NaN();
  double standard_error = std::numeric_limits<double>::quiet_NaN();
};

struct SteadyState {
  double window_start = 0.0, window_end = 0.0;       // s, sample times
  int drive_axis = 0;                                // the first driven wall's axis
  bool homogeneous = false;                          // the theory: uniform and isotropic by construction
  Estimate translational_energy, rotational_energy;  // J per particle
  Estimate ratio;                                    // E_R/E_T
  Estimate anisotropy;                     // the drive axis's translational energy over the mean of the other two axes'
  Estimate drive_power, dissipation_rate;  // W per particle
  Estimate imbalance;                      // drive_power - dissipation_rate, paired by realization, W per particle
  std::vector<double> profile_edges;       // m, centres' coordinate along the drive axis
  std::vector<double> profile, profile_standard_error;  // number density over its mean, per bin
  int profile_snapshots = 0;                            // snapshots per realization inside the window
};

// Bins of the density profile over the range the centres reach along the drive axis.
inline constexpr int kProfileBins = 20;

// The time average of y(t) over the samples t in [start, end] (at least two of them), by the
// trapezoid rule.
double time_average(const std::vector<double>& t, const std::vector<double>& y, double start,
                    double end = std::numeric_limits<double>::infinity());

// Whether the drive lasts from the window's start to the run's end.
bool permanently_driven(const Scenario& scenario);

// A particle model's steady state from its realizations' series (their ledgers and snapshots).
SteadyState measure_steady_state(const Scenario& scenario, const std::vector<Series>& runs);

// The theory's: the balance of kinetic_theory::BoxModel::steady_state, uniform and isotropic.
SteadyState balance_steady_state(const Scenario& scenario, const kinetic_theory::SteadyBalance& balance);

}  // namespace roughgas::compare
