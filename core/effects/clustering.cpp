// Clustering correction to the pair collision rate. Its theory face changes the collision model itself
// (kinetic_theory/box_model.cpp, where rates and restitution are built) rather than adding a term.
#include "core/effects.hpp"

namespace roughgas {

EffectInfo clustering_effect() {
  EffectInfo info{"clustering",
                  "Density fluctuations raise the pair collision rate by 1 + <dn^2>/n^2",
                  "Goldhirsch & Zanetti, PRL 70, 1619 (1993); theory notes §5f",
                  {{"density_variance", "1", 0.1, 0.0, 10.0, "<dn^2>/n^2 of the number density", FitRole::free}},
                  nullptr,
                  "multiplies the pair collision frequency by 1 + <dn^2>/n^2",
                  "",
                  ""};
  info.default_candidate = false;  // from the cooling curves alone it is a change of e
  return info;
}

}  // namespace roughgas
