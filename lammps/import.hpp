#pragma once
// What a deck of lammps/deck.hpp wrote, read back as the Series a particle model's run gives:
// energies, their components, Sonine coefficients, histograms and snapshots from the samples'
// dump through the Recorder (core/observables.hpp) with LAMMPS's spheres ((2/5) m R^2), and the
// collisions from the dump of touching spheres, a collision being a contact's first sample there.
#include <string>

#include "core/observables.hpp"
#include "core/scenario.hpp"

namespace roughgas::lammps {

struct Imported {
  Scenario scenario;  // the exported one, with the moment of inertia LAMMPS's spheres have
  Series series;      // without the energy ledger, which LAMMPS does not keep
  double time_step;   // s
};

// Reads the deck's folder; InputError naming the file and what is missing or malformed.
Imported import_run(const std::string& folder);

// `roughgas import lammps`: import_run's series written to `output` in the H5MD layout of `run`.
void write_import(const std::string& folder, const std::string& output);

}  // namespace roughgas::lammps
