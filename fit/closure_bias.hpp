#pragma once
// The kinetic theory's known bias as the fit's inner model: its Maxwellian closure against the
// exact EDMD in the data's box.
#include <map>
#include <string>

#include "fit/least_squares.hpp"

namespace roughgas::fit {

// The kinetic theory's known bias in this box (--model theory): the Knudsen number, and an EDMD
// ensemble at the theory's fitted baseline against the theory there, observable by observable.
struct ClosureBias {
  double knudsen_number = 0.0;                            // mean free path over the smallest box edge
  int realizations = 0;                                   // of the EDMD check; 0 where the EDMD cannot run the scenario
  std::map<std::string, double> edmd_over_theory_at_end;  // the ratio at the data's last time
  std::map<std::string, double> largest_deviation;        // max |edmd/theory - 1| over the data's times
};

// The mean free path of hard spheres over the smallest box edge.
double knudsen_number(const Scenario& s);

// The theory against an EDMD ensemble at the theory's baseline.
ClosureBias closure_bias(const FitResult& baseline, const MeasuredData& data);

}  // namespace roughgas::fit
