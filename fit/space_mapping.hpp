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

// `s` with the realizations of its m-th fresh ensemble (m >= 1): other seeds than the fit's.
Scenario with_fresh_seeds(const Scenario& s, int m);

// The particle model's BIC at a fit's parameters over fresh ensembles, and the paired difference
// of two fits' BICs ensemble by ensemble (the same fresh seeds for both).
struct FreshBic {
  std::vector<double> bic;  // one per fresh ensemble, kInf where it cannot be evaluated
  double mean() const;
};
FreshBic fresh_bic(const FitResult& r, const MeasuredData& data, const FitOptions& options, int ensembles);
struct BicGap {
  double mean = 0.0, standard_error = 0.0;  // of b's BIC minus a's
};
BicGap paired_gap(const FreshBic& a, const FreshBic& b);

// The particle-model fit refined from `start` (and the alternative starts), verified by a fresh
// ensemble.
FitResult refine(const FitResult& start, const ContactLaw& declared, const MeasuredData& data,
                 const std::vector<std::string>& effects, const FitOptions& options,
                 const std::vector<AlternativeStart>& also_from = {});

}  // namespace roughgas::fit
