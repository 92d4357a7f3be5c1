// Clustering correction to the pair collision rate. Its theory face is a factor on the pair
// collision rate, which every pair term of the theory carries, rather than a term of its own.
#include "core/effects.hpp"

namespace roughgas {

namespace {

// <n^2>/<n>^2 = 1 + <dn^2>/n^2: the pair rate, quadratic in the local density, averaged over
// uncorrelated density fluctuations (Goldhirsch & Zanetti 1993).
double pair_rate_factor(const EffectSpec& spec) { return 1.0 + spec["density_variance"]; }

}  // namespace

EffectInfo clustering_effect() {
  EffectInfo info{"clustering",
                  "Density fluctuations raise the pair collision rate by 1 + <dn^2>/n^2",
                  "Goldhirsch & Zanetti, PRL 70, 1619 (1993); theory notes §5f",
                  {{"density_variance", "1", 0.1, 0.0, 10.0, "<dn^2>/n^2 of the number density", FitRole::free}},
                  nullptr,
                  "multiplies the pair collision frequency by 1 + <dn^2>/n^2",
                  "",
                  ""};
  info.pair_rate_factor = pair_rate_factor;
  info.default_candidate = false;  // from the cooling curves alone it is a change of e
  return info;
}

}  // namespace roughgas
