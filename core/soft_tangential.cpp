#include "core/soft_tangential.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace roughgas {

namespace {
constexpr double kLnRMin = -6.0 * std::numbers::ln10, kLnRMax = 6.0 * std::numbers::ln10;
constexpr int kRNodes = 601;  // 0.02 decades apart
constexpr double kLnRStep = (kLnRMax - kLnRMin) / (kRNodes - 1);
constexpr double kSMax = 12.0;  // s^3 exp(-s^2/2) is below 1e-28 beyond
constexpr int kSIntervals = 3000;  // composite Simpson in s, even
}  // namespace

SoftTangentialRestitution::SoftTangentialRestitution(std::vector<double> chi, std::vector<double> beta)
    : chi_(std::move(chi)), beta_(std::move(beta)) {
  if (chi_.size() < 2 || chi_.size() != beta_.size() || !std::is_sorted(chi_.begin(), chi_.end()) || chi_.front() <= 0)
    throw std::invalid_argument("soft tangential restitution: need >= 2 ascending positive chi, one beta each");
  g1_.resize(kRNodes);
  g2_.resize(kRNodes);
  const double h = kSMax / kSIntervals;
  for (int k = 0; k < kRNodes; ++k) {
    const double r = std::exp(kLnRMin + k * kLnRStep);
    double a1 = 0, a2 = 0;
    for (int i = 1; i <= kSIntervals; ++i) {  // the s = 0 end contributes nothing
      const double s = i * h, w = (i == kSIntervals ? 1.0 : (i % 2 ? 4.0 : 2.0)) * s * s * s * std::exp(-0.5 * s * s);
      const double b = 1.0 + this->beta(s / r);
      a1 += w * b;
      a2 += w * b * b;
    }
    g1_[k] = a1 * h / 3.0;
    g2_[k] = a2 * h / 3.0;
  }
}

double SoftTangentialRestitution::beta(double chi) const {
  if (chi <= chi_.front()) return beta_.front();
  if (chi >= chi_.back()) return -1.0 + 1.0 / chi;
  const std::size_t k = std::upper_bound(chi_.begin(), chi_.end(), chi) - chi_.begin();
  const double w = std::log(chi / chi_[k - 1]) / std::log(chi_[k] / chi_[k - 1]);
  return (1 - w) * beta_[k - 1] + w * beta_[k];
}

double SoftTangentialRestitution::moment(const std::vector<double>& table, double r, int power) const {
  if (!(r > 0)) return 0.0;  // no normal impulse: nothing to stick or slide with
  const double u = (std::log(r) - kLnRMin) / kLnRStep;
  if (u <= 0) {
    // Gross sliding on every impact that matters: 1 + beta = r/s, <(r/s) s^2> = r sqrt(pi/2), <r^2> = r^2.
    return power == 1 ? r * std::sqrt(0.5 * std::numbers::pi) : r * r;
  }
  if (u >= kRNodes - 1) {
    const double b = 1.0 + beta_.front();  // every impact sticks; <s^2> = 2
    return 2.0 * (power == 1 ? b : b * b);
  }
  const int k = static_cast<int>(u);
  const double w = u - k;
  return (1 - w) * table[k] + w * table[k + 1];
}

}  // namespace roughgas
