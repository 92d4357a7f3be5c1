#pragma once
// The refinement of a theory fit into a particle-model fit: trust-region output space mapping
// (Bakr, Bandler, Biernacki, Chen & Madsen, IEEE Trans. MTT 46, 2412 (1998)) from one or more
// starts, Gauss-Newton on the particle model where it does not converge, and a fresh ensemble's
// verification.
#include <optional>
#include <string>
#include <vector>

#include "fit/least_squares.hpp"

namespace roughgas::fit {

// Whether the inner model's ensembles are cheap enough for refinements a slower model skips: an
// EDMD ensemble of a few hundred spheres takes milliseconds, a DEM ensemble minutes.
inline bool cheap_ensembles(const FitOptions& options) { return options.model == Model::edmd; }

// The particle model at `values`: the corrected theory with the correction measured there, so
// the prediction is the smoothed ensemble itself.
FitResult particle_fit_at(const Scenario& around, const std::vector<FittedParameter>& values, const MeasuredData& data,
                          const FitOptions& options);

// A refinement's trial: the particle model at `values`, or nothing where it cannot be evaluated.
std::optional<FitResult> particle_trial(const FitResult& around, const std::vector<FittedParameter>& values,
                                        const MeasuredData& data, const FitOptions& options);

// Another point the refinement may start from, if the particle model fits better there; the
// keys its first space mapping holds at these values (the hypothesis the start stands for),
// freed for a second.
struct AlternativeStart {
  std::vector<FittedParameter> values;
  std::string label;
  std::vector<std::string> held_first = {};
};

// How a space mapping ended: converged, stuck (every trial rejected) or short of convergence.
enum class MappingEnd { converged, stuck, short_of_it };
FitResult space_map(FitResult current, const ContactLaw& declared, const MeasuredData& data,
                    const std::vector<std::string>& effects, const FitOptions& options, MappingEnd& end);

// The particle-model fit refined from `start` (and the alternative starts), verified by a fresh
// ensemble.
FitResult refine(const FitResult& start, const ContactLaw& declared, const MeasuredData& data,
                 const std::vector<std::string>& effects, const FitOptions& options,
                 const std::vector<AlternativeStart>& also_from = {});

}  // namespace roughgas::fit
