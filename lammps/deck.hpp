#pragma once
// A scenario as a LAMMPS deck (Debian's lammps, 29 Sep 2021): in.roughgas with the data file of
// the DEM's initial state for one realization, which runs as `lmp -in in.roughgas` in its folder
// and writes the samples and the contacts that lammps/import.hpp reads back. The contacts are the
// DEM's as dem::Simulation composes them (core/contact/), each sub-model mapped onto
// pair_style granular's and fix wall/gran's with the coefficients that give the same forces, at
// the DEM's time step; what LAMMPS cannot express is refused with an InputError.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/initial_state.hpp"
#include "core/scenario.hpp"

namespace roughgas::lammps {

// The deck's files, in its folder.
inline constexpr const char* kDeckFile = "in.roughgas";
inline constexpr const char* kDataFile = "initial.data";
inline constexpr const char* kSampleStepsFile = "sample_steps.txt";  // the steps of the samples after t = 0
inline constexpr const char* kScenarioFile = "scenario.toml";        // the resolved scenario
inline constexpr const char* kExportFile = "export.txt";             // realization and time step, for the import
// The g-jitter's acceleration per stretch of the run, one line per stretch, m/s^2 along x, y, z.
inline constexpr const char* kJitterFiles[3] = {"jitter_x.txt", "jitter_y.txt", "jitter_z.txt"};
// What LAMMPS writes: every sphere at each sample, and the spheres touching anything every few steps.
inline constexpr const char* kSamplesFile = "samples.dump";
inline constexpr const char* kContactsFile = "contacts.dump";

// The step at which the DEM records a sample of time t on its clock (its first step within half a
// step of t).
inline long sample_step(double t, double time_step) { return std::lround(t / time_step); }

struct DeckFile {
  std::string name;
  std::string text;
};

// The deck of realization `realization` (its initial state: initial_state with realization_seed).
std::vector<DeckFile> export_deck(const Scenario& scenario, std::uint64_t realization);
// The deck of a given initial state (a binary impact), the DEM's time step set for it as
// dem::Simulation sets it.
std::vector<DeckFile> export_deck(const Scenario& scenario, const ParticleState& state, std::uint64_t realization);
// A deck's files written into `folder` (made if missing) through write_file.
void write_deck(const std::vector<DeckFile>& files, const std::string& folder);

// LAMMPS's `damping tsuji` turns its coefficient c into the dashpot factor alpha of
// F = alpha sqrt(m* k(delta)) d(delta)/dt by the polynomial fit of Tsuji, Tanaka & Ishida
// (Powder Technol. 71, 239 (1992)) that its GRANULAR package evaluates:
// 1.2728 - 4.2783 c + 11.087 c^2 - 22.348 c^3 + 27.467 c^4 - 18.022 c^5 + 4.8218 c^6.
double tsuji_alpha(double coefficient);
// The coefficient in [0, 1] whose tsuji_alpha is `alpha` (bisection: the polynomial falls from
// 1.2728 at 0 to 3e-4 at 1); InputError naming `what` where alpha lies outside that range.
double tsuji_coefficient(double alpha, const std::string& what);

}  // namespace roughgas::lammps
