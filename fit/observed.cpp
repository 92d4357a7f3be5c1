#include "fit/observed.hpp"

#include <algorithm>
#include <cmath>

#include "compare/comparison.hpp"
#include "compare/observables.hpp"

namespace roughgas::fit {

using compare::interpolate;
using compare::observable_library;
using compare::observable_named;
using compare::ObservableInfo;

std::vector<Observed> observables(const MeasuredData& d) {
  std::vector<Observed> out;
  for (const ObservableInfo& ob : observable_library()) {
    if (!d.has(ob.name)) continue;
    Observed o{ob.name, d[ob.name], {}};
    if (d.has(ob.sigma_column())) {
      o.sigma = d[ob.sigma_column()];
    } else {
      for (double v : o.value) o.sigma.push_back(ob.default_sigma(v, d.particles));
    }
    out.push_back(std::move(o));
  }
  return out;
}

// The sigmas of the weighted chi2 against a particle model's prediction: a collision count's
// variance gains the ensemble's own, s^2/R (one realization's spread s over R realizations). The
// correction's smoothing removes an energy's point-to-point noise, not a cumulative count's
// drift, one random rate per realization that every later point carries; at ensembles the size
// of the data's (EDMD recovery test, 16 and 16), count sigmas from the data alone fitted mu =
// 0.37 +- 0.02 against the true 0.5, a fresh ensemble there at chi2/dof 2.0. Only where the file
// gives the count's sigma (an ensemble's standard error, as synthesize writes): the Poisson sigma
// of a file without one is a single run's scatter over N spheres, sqrt(R) times the ensemble's
// noise already, and the fits of such files are those the README reports (with the term, the
// seed case's drop57 (a) EDMD fit chose Newton drag alone at 60 kg/m3 where it chose rolling
// resistance: about 1/R more count variance, R = 16, moves a choice that close). The generalized
// chi2 has this noise in its covariance (noise_factor) and takes the data's sigmas.
std::vector<Observed> weighted_observables(const MeasuredData& d, const EnsembleCorrection* c) {
  std::vector<Observed> out = observables(d);
  if (!c || c->noise_spread.empty()) return out;
  const double realizations = std::max(1, c->realizations);
  std::size_t k = 0;
  for (auto& o : out) {
    const ObservableInfo& ob = observable_named(o.name);
    const bool own_sigma = ob.cumulative && d.has(ob.sigma_column());
    for (double& sigma : o.sigma) {
      const double s = c->noise_spread.at(k++);
      if (own_sigma) sigma = std::sqrt(sigma * sigma + s * s / realizations);
    }
  }
  return out;
}

// Energies in the components the data observe, collisions as they are, at the data's times,
// from named observables (compare/comparison.hpp) sampled at `time`.
Curves curves_at(const std::map<std::string, std::vector<double>>& o, const std::vector<double>& time,
                 const MeasuredData& d) {
  Curves out;
  for (const ObservableInfo& ob : observable_library())
    for (double t : d.time()) out[ob.name].push_back(interpolate(time, o.at(ob.observed_name()), t));
  return out;
}

Standardized standardized(const Curves& pred, const std::vector<Observed>& observed) {
  Standardized out;
  for (const auto& o : observed)
    for (std::size_t i = 0; i < o.value.size(); ++i) {
      out.z.push_back((pred.at(o.name)[i] - o.value[i]) / o.sigma[i]);
      out.sigma.push_back(o.sigma[i]);
    }
  return out;
}

}  // namespace roughgas::fit
