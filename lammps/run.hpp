#pragma once
// A deck of lammps/deck.hpp through LAMMPS: its files in a temporary folder,
// run by the `lmp` on PATH on one thread, read back (lammps/import.hpp), the folder removed.
#include <cstdint>
#include <string>

#include "core/scenario.hpp"
#include "lammps/deck.hpp"
#include "lammps/import.hpp"

namespace roughgas::lammps {

// The path of the `lmp` on PATH, or an InputError that says how to install it.
std::string find_lmp();

// The deck run and read back; InputError where lmp is missing, std::runtime_error with the end of
// LAMMPS's log where it fails.
Imported run_deck(const std::vector<DeckFile>& deck);

}  // namespace roughgas::lammps
