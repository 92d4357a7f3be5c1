#include "fit/closure_bias.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit/diagnosis.hpp"
#include "kinetic_theory/box_model.hpp"
#include "kinetic_theory/homogeneous_cooling.hpp"

namespace roughgas::fit {

// The mean free path of hard spheres, 1/(sqrt 2 pi n sigma^2 chi) (Chapman & Cowling, with the
// Enskog factor chi of Carnahan-Starling), over the smallest box edge.
double knudsen_number(const Scenario& s) {
  const double n = s.particles.count / accessible_volume(s);
  const double chi = kinetic_theory::contact_value(packing_fraction(s));
  const double free_path =
      1.0 / (std::sqrt(2.0) * std::numbers::pi * n * s.particles.diameter * s.particles.diameter * chi);
  return free_path / s.box.size.minCoeff();
}

// The theory against an EDMD ensemble at the theory's baseline (the effects the EDMD has faces
// for, as the particle fit's correction): how far the closure itself is from the exact model here.
ClosureBias closure_bias(const FitResult& baseline, const MeasuredData& data) {
  constexpr int kRealizations = 16;
  ClosureBias b;
  b.knudsen_number = knudsen_number(baseline.scenario);
  if (default_inner_model(baseline.scenario).first != Model::edmd) return b;
  Scenario s = with_faces_of(baseline.scenario, Model::edmd);
  s.run.realizations = std::max(kRealizations, s.run.realizations);
  const Curves exact = ensemble_curves(s, data, Model::edmd).mean;
  const Curves theory = theory_curves(s, data);
  b.realizations = s.run.realizations;
  for (const auto& [name, th] : theory) {
    const std::vector<double>& ex = exact.at(name);
    double largest = 0;
    for (std::size_t i = 0; i < th.size(); ++i)
      if (th[i] > 0 && ex[i] > 0) largest = std::max(largest, std::abs(ex[i] / th[i] - 1));
    b.largest_deviation[name] = largest;
    if (th.back() > 0) b.edmd_over_theory_at_end[name] = ex.back() / th.back();
  }
  return b;
}

}  // namespace roughgas::fit
