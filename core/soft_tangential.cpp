#include "core/soft_tangential.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace roughgas {

namespace {
constexpr double kLnRMin = -6.0 * std::numbers::ln10, kLnRMax = 6.0 * std::numbers::ln10;
constexpr int kRNodes = 601;  // 0.02 decades apart
constexpr double kLnRStep = (kLnRMax - kLnRMin) / (kRNodes - 1);
constexpr double kSMax = 12.0;     // s^3 exp(-s^2/2) is below 1e-28 beyond
constexpr int kSIntervals = 3000;  // composite Simpson in s, even
}  // namespace

SoftTangentialRestitution::SoftTangentialRestitution(std::vector<double> chi, std::vector<double> beta)
    : chi_(std::move(chi)), beta_(std::move(beta)) {
  if (chi_.size() < 2 || chi_.size() != beta_.size() || !std::is_sorted(chi_.begin(), chi_.end()) || chi_.front() <= 0)
    throw std::invalid_argument("soft tangential restitution: need >= 2 ascending positive chi, one beta each");
  g1_.resize(kRNodes);
  g2_.resize(kRNodes);
  // The Simpson weights and ln s are the same at every r, and chi = s/r rises with s: one pass
  // through the table per node instead of a search and a logarithm per point (the fit builds a
  // curve at every evaluation of the DEM's surrogate).
  const double h = kSMax / kSIntervals;
  struct Grid {
    std::vector<double> weight, ln_s, inverse_s;
  };
  static const Grid grid = [h] {
    Grid g{std::vector<double>(kSIntervals + 1, 0.0), std::vector<double>(kSIntervals + 1, 0.0),
           std::vector<double>(kSIntervals + 1, 0.0)};
    for (int i = 1; i <= kSIntervals; ++i) {  // the s = 0 end contributes nothing
      const double si = i * h;
      g.weight[i] = (i == kSIntervals ? 1.0 : (i % 2 ? 4.0 : 2.0)) * si * si * si * std::exp(-0.5 * si * si);
      g.ln_s[i] = std::log(si);
      g.inverse_s[i] = 1.0 / si;
    }
    return g;
  }();
  std::vector<double> ln_chi(chi_.size());
  std::transform(chi_.begin(), chi_.end(), ln_chi.begin(), [](double c) { return std::log(c); });
  for (int k = 0; k < kRNodes; ++k) {
    const double ln_r = kLnRMin + k * kLnRStep, r = std::exp(ln_r);
    double a1 = 0, a2 = 0;
    std::size_t j = 1;  // ln_chi[j - 1] <= ln chi < ln_chi[j] while inside the table
    for (int i = 1; i <= kSIntervals; ++i) {
      const double lc = grid.ln_s[i] - ln_r;
      double b;  // beta(s/r), as beta() has it
      if (lc <= ln_chi.front()) {
        b = beta_.front();
      } else if (lc >= ln_chi.back()) {
        b = -1.0 + r * grid.inverse_s[i];
      } else {
        while (ln_chi[j] <= lc) ++j;
        const double w = (lc - ln_chi[j - 1]) / (ln_chi[j] - ln_chi[j - 1]);
        b = (1 - w) * beta_[j - 1] + w * beta_[j];
      }
      a1 += grid.weight[i] * (1.0 + b);
      a2 += grid.weight[i] * (1.0 + b) * (1.0 + b);
    }
    g1_[k] = a1 * h / 3.0;
    g2_[k] = a2 * h / 3.0;
  }
  // G_k(a) = int 2 u^2 exp(-u^2) g_k(a u) d ln u by the trapezoidal rule on ln u = j kLnRStep, the
  // r grid's own spacing, so a u falls on a node of g_k; the integrand vanishes at both ends
  // (below u = 1e-4 and above u = 6), where the rule converges faster than any power of the step.
  const int j_low = static_cast<int>(std::floor(std::log(1e-4) / kLnRStep)),
            j_high = static_cast<int>(std::ceil(std::log(6.0) / kLnRStep));
  std::vector<double> kernel;  // the weights at j = j_low, ..., j_high, the same for every node
  for (int j = j_low; j <= j_high; ++j) {
    const double u = std::exp(j * kLnRStep);
    kernel.push_back(2.0 * u * u * std::exp(-u * u) * kLnRStep);
  }
  flux_g1_.assign(kRNodes, 0.0);
  flux_g2_.assign(kRNodes, 0.0);
  for (int k = 0; k < kRNodes; ++k)
    for (int j = j_low; j <= j_high; ++j) {
      const double w = kernel[static_cast<std::size_t>(j - j_low)];
      const int node = k + j;
      if (node >= 0 && node < kRNodes) {
        flux_g1_[k] += w * g1_[node];
        flux_g2_[k] += w * g2_[node];
      } else {  // beyond the table: moments()'s sliding and sticking limits
        const Moments m = moments(std::exp(kLnRMin + node * kLnRStep));
        flux_g1_[k] += w * m.first;
        flux_g2_[k] += w * m.second;
      }
    }
}

std::shared_ptr<const SoftTangentialRestitution> SoftTangentialRestitution::shared(std::vector<double> chi,
                                                                                   std::vector<double> beta) {
  using Key = std::pair<std::vector<double>, std::vector<double>>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const SoftTangentialRestitution>> curves;
  constexpr std::size_t kMaxCurves = 64;  // a fit's recent trials; older curves are rebuilt on demand
  Key key{std::move(chi), std::move(beta)};
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = curves.find(key);
    if (found != curves.end()) return found->second;
  }
  auto curve = std::make_shared<const SoftTangentialRestitution>(key.first, key.second);  // outside the lock
  const std::lock_guard<std::mutex> lock(mutex);
  if (curves.size() >= kMaxCurves) curves.clear();
  return curves.try_emplace(std::move(key), std::move(curve)).first->second;
}

double SoftTangentialRestitution::beta(double chi) const {
  if (chi <= chi_.front()) return beta_.front();
  if (chi >= chi_.back()) return -1.0 + 1.0 / chi;
  const std::size_t k = std::upper_bound(chi_.begin(), chi_.end(), chi) - chi_.begin();
  const double w = std::log(chi / chi_[k - 1]) / std::log(chi_[k] / chi_[k - 1]);
  return (1 - w) * beta_[k - 1] + w * beta_[k];
}

SoftTangentialRestitution::Moments SoftTangentialRestitution::moments(double r) const {
  if (!(r > 0)) return {0.0, 0.0};  // no normal impulse: nothing to stick or slide with
  const double u = (std::log(r) - kLnRMin) / kLnRStep;
  if (u <= 0) {
    // Gross sliding on every impact that matters: 1 + beta = r/s, <(r/s) s^2> = r sqrt(pi/2), <r^2> = r^2.
    return {r * std::sqrt(0.5 * std::numbers::pi), r * r};
  }
  if (u >= kRNodes - 1) {
    const double b = 1.0 + beta_.front();  // every impact sticks; <s^2> = 2
    return {2.0 * b, 2.0 * b * b};
  }
  const int k = static_cast<int>(u);
  const double w = u - k;
  return {(1 - w) * g1_[k] + w * g1_[k + 1], (1 - w) * g2_[k] + w * g2_[k + 1]};
}

SoftTangentialRestitution::Moments SoftTangentialRestitution::flux_moments(double a) const {
  if (!(a > 0)) return {0.0, 0.0};
  const double u = (std::log(a) - kLnRMin) / kLnRStep;
  if (u <= 0) {
    // Every impact slides: g_1 = r sqrt(pi/2), g_2 = r^2, and <u> = sqrt(pi)/2, <u^2> = 1.
    return {a * std::sqrt(0.5 * std::numbers::pi) * 0.5 * std::sqrt(std::numbers::pi), a * a};
  }
  if (u >= kRNodes - 1) {
    const double b = 1.0 + beta_.front();  // every impact sticks
    return {2.0 * b, 2.0 * b * b};
  }
  // Cubic Lagrange on the four nodes around a (linear at the table's ends): the fit's finite
  // differences see a smooth function of e and mu.
  const int k = std::clamp(static_cast<int>(u), 1, kRNodes - 3);
  const double x = u - k;
  if (x < 0 || x > 1) {
    const int i = static_cast<int>(u);
    const double w = u - i;
    return {(1 - w) * flux_g1_[i] + w * flux_g1_[i + 1], (1 - w) * flux_g2_[i] + w * flux_g2_[i + 1]};
  }
  const double c0 = -x * (x - 1) * (x - 2) / 6, c1 = (x + 1) * (x - 1) * (x - 2) / 2, c2 = -(x + 1) * x * (x - 2) / 2,
               c3 = (x + 1) * x * (x - 1) / 6;
  auto at = [&](const std::vector<double>& t) { return c0 * t[k - 1] + c1 * t[k] + c2 * t[k + 1] + c3 * t[k + 2]; };
  return {at(flux_g1_), at(flux_g2_)};
}

}  // namespace roughgas
