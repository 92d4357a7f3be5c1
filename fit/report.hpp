#pragma once
// What `roughgas fit` writes and prints: diagnosis.json, report.md, curves.json and the plots,
// the warnings a user must not miss, and the effect library's listing.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "fit/diagnosis.hpp"

namespace roughgas::fit {

// DIR/diagnosis.json (keys: baseline, candidates, selected_effects, error_before, error_after,
// residual_structure_before, residual_structure_after, model_choice, ties, rejected_effects,
// unexplained_residual (true or false) with unexplained_residual_details where true,
// partial_effects and partial_fit, closure_bias
// for the theory), DIR/report.md (warnings_text first) and the plots.
void write_diagnosis(const Diagnosis& d, const MeasuredData& data, const std::string& directory,
                     const std::string& python);

// diagnosis.json's content.
nlohmann::json diagnosis_json(const Diagnosis& d);

// What the user must not miss, one paragraph each: an unexplained residual, ties, effects not
// selected because they leave the fit worse, the theory's closure bias (empty where none).
std::string warnings_text(const Diagnosis& d);

// `fit --list-effects`: the library with each effect's parameters and source.
std::string effect_library_text();

}  // namespace roughgas::fit
