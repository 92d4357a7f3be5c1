#include "fit/residual_tests.hpp"

#include <algorithm>
#include <cmath>

#include "fit/least_squares.hpp"

namespace roughgas::fit {

ResidualStructure structure_of(const std::string& name, const std::vector<double>& r, const std::vector<double>& model,
                               const std::vector<double>& data, const std::vector<double>& time) {
  ResidualStructure s;
  s.observable = name;
  s.points = static_cast<int>(r.size());
  int plus = 0, minus = 0, runs = 0;
  int last = 0;
  for (double x : r) {
    const int sign = x > 0 ? 1 : (x < 0 ? -1 : 0);
    if (sign == 0) continue;
    (sign > 0 ? plus : minus)++;
    if (sign != last) ++runs;
    last = sign;
  }
  const double n = plus + minus;
  if (plus > 0 && minus > 0 && n > 1) {
    const double mu = 2.0 * plus * minus / n + 1.0;
    const double var = (mu - 1.0) * (mu - 2.0) / (n - 1.0);
    s.runs_z = var > 0 ? (runs - mu) / std::sqrt(var) : 0.0;
  } else {
    s.runs_z = -std::sqrt(n);  // all on one side: as systematic as it gets
  }
  double num = 0, den = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    den += r[i] * r[i];
    if (i + 1 < r.size()) num += r[i] * r[i + 1];
  }
  s.lag1_autocorrelation = den > 0 ? num / den : 0.0;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] > 0 && data[i] > 0 && model[i] > 0) {
      x.push_back(std::log(time[i]));
      y.push_back(std::log(model[i] / data[i]));
    }
  if (x.size() > 3) {
    const double m = x.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
    const double slope = (m * sxy - sx * sy) / (m * sxx - sx * sx), intercept = (sy - slope * sx) / m;
    double rss = 0;
    for (std::size_t i = 0; i < x.size(); ++i) rss += std::pow(y[i] - intercept - slope * x[i], 2);
    const double se = std::sqrt(rss / (m - 2) / (sxx - sx * sx / m));
    s.log_trend_slope = slope;
    s.log_trend_t = se > 0 ? slope / se : (slope != 0 ? kInf : 0.0);
  }
  s.systematic = std::abs(s.runs_z) > 2.0 || s.lag1_autocorrelation > 2.0 / std::sqrt(std::max(1.0, n)) ||
                 std::abs(s.log_trend_t) > 3.0;
  return s;
}

std::optional<UnexplainedResidual> unexplained_residual(const FitResult& r, const MeasuredData& data) {
  if (!(verified_chi2_per_dof(r) > kUnexplainedChi2)) return std::nullopt;
  UnexplainedResidual u{verified_chi2_per_dof(r), {}};
  const std::vector<double>& time = data.time();
  for (const ResidualStructure& s : r.structure) {
    if (!s.systematic) continue;
    const std::vector<double>& z = r.residual.at(s.observable);
    ObservableExcess e{s.observable};
    for (double x : z) e.chi2_per_point += x * x / static_cast<double>(z.size());
    if (e.chi2_per_point <= 1) continue;  // structured, but within the noise
    // The run of same-signed residuals with the largest chi2: where the model misses.
    double best = 0;
    for (std::size_t i = 0; i < z.size();) {
      std::size_t j = i;
      double chi2 = 0, sum = 0;
      while (j < z.size() && z[j] != 0 && (z[j] > 0) == (z[i] > 0)) chi2 += z[j] * z[j], sum += z[j], ++j;
      if (j > i && chi2 > best) {
        best = chi2;
        e.window_start = time[i];
        e.window_end = time[j - 1];
        e.window_points = static_cast<int>(j - i);
        e.window_mean_z = sum / static_cast<double>(j - i);
      }
      i = std::max(j, i + 1);
    }
    u.observables.push_back(e);
  }
  if (u.observables.empty()) return std::nullopt;
  std::stable_sort(
      u.observables.begin(), u.observables.end(),
      [](const ObservableExcess& a, const ObservableExcess& b) { return a.chi2_per_point > b.chi2_per_point; });
  return u;
}

}  // namespace roughgas::fit
