#pragma once
// Output space mapping's model (Bandler et al., IEEE Trans. MTT 52, 337 (2004)): the particle
// model at parameters p is the theory at p times a correction c(t) = particle/theory measured by
// an ensemble at a nearby p0.
#include <map>
#include <string>
#include <vector>

#include "fit/observed.hpp"

namespace roughgas::fit {

// The kinetic theory's curves at the data's times.
Curves theory_curves(const Scenario& s, const MeasuredData& d);

// The ensemble mean of a particle model (run.realizations runs, all cores and MPI ranks), sampled densely
// on a linear grid and interpolated to the data's times; and its finite-N noise, smooth in time
// (a cooling gas remembers its fluctuations): the correlation between every pair of data points
// (shrunk_correlation, observables() order) and each point's single-realization spread.
struct Ensemble {
  Curves mean;
  Eigen::MatrixXd noise_correlation;
  std::vector<double> noise_spread;
  double steps = 0.0;  // per realization (compare::ModelResult::steps)
};
Ensemble ensemble_curves(const Scenario& s, const MeasuredData& d, Model model);

// The scenario without the effects `model` has no face for.
Scenario with_faces_of(const Scenario& s, Model model);

// The correction c(t) = ensemble/theory at `s`, ln c smoothed (smoothing_polynomial).
EnsembleCorrection correction(const Scenario& s, const MeasuredData& d, Model model);

// Where `s` lies along the secant's direction: 0 at its `from`, 1 at its `to`, kept in [-1, 2]
// (beyond its two ensembles a linear ln c is a guess).
double secant_position(const EnsembleCorrection::Secant& secant, const Scenario& s);

// The model's prediction: the theory, times the particle model's correction when one is given.
Curves predict(const Scenario& s, const MeasuredData& d, const EnsembleCorrection* correction);

// ln(a/b), point by point, of two corrections' factors.
std::map<std::string, std::vector<double>> log_ratio(const EnsembleCorrection& a, const EnsembleCorrection& b);

}  // namespace roughgas::fit
