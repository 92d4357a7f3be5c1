#pragma once
// A candidate effect on top of the current model: its start (a scan of its strength, a grid for
// walls of their own), whether it matters at the fitted point, and the walls' nested starts.
#include <optional>
#include <string>
#include <vector>

#include "fit/space_mapping.hpp"

namespace roughgas::fit {

// The scenario with a candidate effect switched on at a starting strength worth fitting from.
Scenario with_candidate(const Scenario& current, const std::string& name, const MeasuredData& d,
                        const EnsembleCorrection* correction, Estimator estimator);

// Whether switching `effect` off at the fitted values of everything else costs more than the
// selection threshold in generalized chi2.
bool strength_significant(const FitResult& r, const std::string& effect, const MeasuredData& data,
                          const FitOptions& options);

// The parameters of a candidate `effect` that gives the walls their own law moved to the nested
// point: the current fit's values, and the walls' own restitution and friction equal to the
// spheres'.
std::vector<FittedParameter> walls_of_the_spheres(const FitResult& candidate, const std::string& effect,
                                                  const FitResult& current);

// Such a candidate's start with the spheres of the declared contact law held and the
// walls and the initial energies fitted; none where the contact is held.
std::optional<AlternativeStart> walls_apart_from_declared_spheres(const FitResult& current, const ContactLaw& declared,
                                                                  const MeasuredData& data,
                                                                  const std::vector<std::string>& effects,
                                                                  const FitOptions& options);

}  // namespace roughgas::fit
