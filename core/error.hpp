#pragma once
// Errors a user can fix (bad scenario, bad data file, impossible parameter). The CLI prints
// what() and exits non-zero; anything else escaping is a bug.
#include <stdexcept>
#include <string>

namespace roughgas {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace roughgas
