#pragma once
// The data's observables with their sigmas, model curves at the data's times, and residuals in
// units of sigma.
#include <map>
#include <string>
#include <vector>

#include "fit/noise.hpp"

namespace roughgas::fit {

struct Observed {
  std::string name;
  std::vector<double> value, sigma;
};

// The data's observables (compare/observables.hpp) with their sigmas: the file's, else the
// observable's default_sigma (5 % of an energy, Poisson sqrt((count + 1)/N) for a count per
// particle over N particles).
std::vector<Observed> observables(const MeasuredData& d);

// The sigmas of the weighted chi2 against a particle model's prediction (a count the file gives a
// sigma for also carries the ensemble's own noise, s^2/R).
std::vector<Observed> weighted_observables(const MeasuredData& d, const EnsembleCorrection* c);

using Curves = std::map<std::string, std::vector<double>>;  // observable -> values at the data's times

// Energies in the components the data observe, collisions as they are, at the data's times,
// from named observables (compare/comparison.hpp) sampled at `time`.
Curves curves_at(const std::map<std::string, std::vector<double>>& o, const std::vector<double>& time,
                 const MeasuredData& d);

// (model - data)/sigma at every data point in observables() order, beside the sigmas: the data's
// own (observables, the generalized chi2's) or the weighted chi2's (weighted_observables).
struct Standardized {
  std::vector<double> z, sigma;
};
Standardized standardized(const Curves& pred, const std::vector<Observed>& observed);

}  // namespace roughgas::fit
