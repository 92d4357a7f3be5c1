#pragma once
// The fit's parameters: dotted scenario keys read and written on a Scenario, their bounds and the
// smooth maps through which the solver sees them, which of an effect's parameters the fit frees,
// the baseline's free set, and the scenario a data file describes.
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "compare/measured_data.hpp"
#include "core/error.hpp"
#include "core/model.hpp"
#include "core/scenario.hpp"
#include "core/schema.hpp"

namespace roughgas::fit {

using compare::MeasuredData;

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A fitted parameter: dotted scenario key, value and 1-sigma uncertainty (from the covariance
// of the weighted least-squares problem).
struct FittedParameter {
  std::string key;
  double value = 0.0;
  double sigma = 0.0;
  double lower = 0.0, upper = 0.0;  // allowed range
};

struct FitOptions {
  std::optional<Model> model;           // the inner model; none: default_inner_model's choice
  std::map<std::string, double> fixed;  // --fix KEY=VALUE
  std::set<std::string> freed;          // --free KEY: a parameter held by default, fitted
  double significance_bic =
      10.0;  // an effect is selected when it lowers BIC by more ("very strong", Kass & Raftery 1995)
  int max_effects = 2;
  std::vector<std::string> candidates;  // empty: every effect with a theory face or collision-model face
  bool progress = false;                // one line per stage on stderr
};

void set_key(Scenario& s, const std::string& key, double v);

// Whether the walls are of the spheres' material (no wall_dissipation effect).
bool walls_follow_contact(const Scenario& s);

// The fixed values and `p` written into `s`; walls of the spheres' material follow the contact.
void apply(Scenario& s, const std::vector<FittedParameter>& p, const FitOptions& o);

// The solver's coordinate of a bounded parameter, its inverse and d(external)/d(internal).
double to_internal(const FittedParameter& p, double v);
double to_external(const FittedParameter& p, double x);
double derivative(const FittedParameter& p, double x);

// Whether the fit frees `parameter` of `effect` (its strengths).
bool is_free(const std::string& effect, const std::string& parameter);

// Whether `key` is a closure of the theory's face alone, which the particle models do not read.
bool surrogate_only(const std::string& key);

// The baseline's free parameters for the scenario's contact law, minus the fixed ones.
std::vector<FittedParameter> baseline_parameters(const Scenario& s, const FitOptions& o);

// How far inside its range a bounded parameter starts.
double start_inset(const FittedParameter& q);

// Whether the scenario's initial energies lie within 1e-3 .. 1e3 of the data's first ones (brought
// to 3D by the observed degrees of freedom; an energy the data do not measure, or measure as zero,
// is not checked): the refinement runs no ensemble where they do not.
bool plausible_initial_energies(const Scenario& s, const MeasuredData& data);

// The scenario a data file describes: from the config when given (its [data] ignored), else from
// the data header with the paper's rubber defaults; the walls made of the spheres' material.
Scenario fit_scenario(const MeasuredData& data, const std::optional<Scenario>& config);

}  // namespace roughgas::fit
