#include "compare/steady_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/drive.hpp"
#include "core/error.hpp"

namespace roughgas::compare {

namespace {

// One realization's figures over the window.
struct SteadyRun {
  double translational, rotational, drive_axis_energy, other_axes_energy;  // J per particle, time averages
  double drive_power, dissipation_rate;                                    // W per particle
  std::vector<double> profile;                                             // over kProfileBins bins
};

// The mean and its standard error, sqrt(sum (x - mean)^2 / (n (n - 1))).
Estimate estimate(const std::vector<double>& x) {
  Estimate e;
  const double n = static_cast<double>(x.size());
  if (x.empty()) return e;
  double sum = 0.0;
  for (double v : x) sum += v;
  e.mean = sum / n;
  if (x.size() < 2) return e;
  double squares = 0.0;
  for (double v : x) squares += (v - e.mean) * (v - e.mean);
  e.standard_error = std::sqrt(squares / (n * (n - 1.0)));
  return e;
}

double window_start(const Scenario& s) { return s.compare.steady_window_start(s.run.duration); }

int drive_axis(const Scenario& s) { return s.drive.walls.front() / 2; }

// The range the centres reach along the drive axis: a radius inside each wall at its farthest
// out (a driven wall's rest position moved out by its amplitude).
std::pair<double, double> profile_range(const Scenario& s) {
  const int axis = drive_axis(s);
  const std::array<WallMotion, 6> motion = wall_motions(s);
  const double r = s.particles.radius();
  return {r - motion[2 * axis].amplitude, s.box.size[axis] - r + motion[2 * axis + 1].amplitude};
}

std::vector<double> profile_edges(const Scenario& s) {
  const auto [lo, hi] = profile_range(s);
  std::vector<double> edges(kProfileBins + 1);
  for (int b = 0; b <= kProfileBins; ++b) edges[b] = lo + (hi - lo) * b / kProfileBins;
  return edges;
}

// n(x)/n_mean per bin over the snapshots from time t0 on: counts times bins over all centres
// counted, so a profile whose every centre lies in range has mean 1.
std::vector<double> density_profile(const Scenario& s, const std::vector<Snapshot>& snapshots, double t0, int& used) {
  const int axis = drive_axis(s);
  const auto [lo, hi] = profile_range(s);
  std::vector<double> counts(kProfileBins, 0.0);
  double centres = 0.0;
  used = 0;
  for (const Snapshot& snap : snapshots) {
    if (snap.time < t0) continue;
    ++used;
    centres += static_cast<double>(snap.position.size());
    for (const Eigen::Vector3d& x : snap.position) {
      const double u = (x[axis] - lo) / (hi - lo);
      if (u < 0.0 || u > 1.0) continue;  // outside the walls' reach: missing from the mean
      counts[std::min(kProfileBins - 1, static_cast<int>(u * kProfileBins))] += 1.0;
    }
  }
  if (used == 0) return std::vector<double>(kProfileBins, std::nan(""));
  for (double& c : counts) c *= kProfileBins / centres;
  return counts;
}

SteadyRun measure_run(const Scenario& s, const Series& r, int& snapshots) {
  const double t0 = window_start(s);
  const std::size_t first =
      static_cast<std::size_t>(std::lower_bound(r.time.begin(), r.time.end(), t0) - r.time.begin());
  if (r.time.size() < first + 2)
    throw InputError(fmt::format(
        "{}: compare.steady_start = {} s leaves {} sample(s) in the steady window up to run.duration = {} s; "
        "allowed: a start that leaves at least 2 (lower it, or raise run.samples)",
        s.source, t0, r.time.size() - first, s.run.duration));
  // A series without the engines' energy ledger (a LAMMPS run read back) has no drive power or
  // dissipation rate: NaN, shown as "-".
  const bool ledger = r.drive_work.size() == r.time.size();
  const int axis = drive_axis(s);
  std::vector<double> along(r.time.size()), across(r.time.size());
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    const Eigen::Vector3d& e = r.translational_energy_components[k];
    along[k] = e[axis];
    across[k] = 0.5 * (e.sum() - e[axis]);
  }
  const double span = r.time.back() - r.time[first];
  SteadyRun out{time_average(r.time, r.translational_energy, t0),
                time_average(r.time, r.rotational_energy, t0),
                time_average(r.time, along, t0),
                time_average(r.time, across, t0),
                ledger ? (r.drive_work.back() - r.drive_work[first]) / span : std::nan(""),
                ledger ? (r.dissipated_energy.back() - r.dissipated_energy[first]) / span : std::nan(""),
                {}};
  out.profile = density_profile(s, r.snapshots, r.time[first], snapshots);
  return out;
}

}  // namespace

double time_average(const std::vector<double>& t, const std::vector<double>& y, double start, double end) {
  const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), start) - t.begin());
  const auto last = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), end) - t.begin()) - 1;
  // (1/(t_b - t_a)) int y dt by the trapezoid rule over the samples.
  double sum = 0.0;
  for (std::size_t k = first; k < last; ++k) sum += 0.5 * (y[k] + y[k + 1]) * (t[k + 1] - t[k]);
  return sum / (t[last] - t[first]);
}

bool permanently_driven(const Scenario& s) {
  return s.drive.active() && s.drive.end >= run_end_time(s) && s.drive.start <= time_origin(s) + window_start(s);
}

SteadyState measure_steady_state(const Scenario& s, const std::vector<Series>& runs) {
  SteadyState out;
  out.window_start = window_start(s);
  out.window_end = s.run.duration;
  out.drive_axis = drive_axis(s);
  std::vector<double> e_t, e_r, ratio, anisotropy, power, loss, imbalance;
  std::vector<std::vector<double>> bins(kProfileBins);
  for (const Series& r : runs) {
    const SteadyRun m = measure_run(s, r, out.profile_snapshots);
    e_t.push_back(m.translational);
    e_r.push_back(m.rotational);
    ratio.push_back(m.rotational / m.translational);
    anisotropy.push_back(m.drive_axis_energy / m.other_axes_energy);
    power.push_back(m.drive_power);
    loss.push_back(m.dissipation_rate);
    imbalance.push_back(m.drive_power - m.dissipation_rate);
    for (int b = 0; b < kProfileBins; ++b) bins[b].push_back(m.profile[b]);
  }
  out.translational_energy = estimate(e_t);
  out.rotational_energy = estimate(e_r);
  out.ratio = estimate(ratio);
  out.anisotropy = estimate(anisotropy);
  out.drive_power = estimate(power);
  out.dissipation_rate = estimate(loss);
  out.imbalance = estimate(imbalance);
  out.profile_edges = profile_edges(s);
  for (const auto& b : bins) {
    const Estimate e = estimate(b);
    out.profile.push_back(e.mean);
    out.profile_standard_error.push_back(e.standard_error);
  }
  return out;
}

SteadyState balance_steady_state(const Scenario& s, const kinetic_theory::SteadyBalance& b) {
  SteadyState out;
  out.window_start = window_start(s);
  out.window_end = s.run.duration;
  out.drive_axis = drive_axis(s);
  out.homogeneous = true;
  if (!b.converged) return out;  // NaN throughout: no balance found
  // E = (3/2) T for each of the three translational and rotational degrees of freedom.
  auto exact = [](double x) { return Estimate{x, 0.0}; };
  out.translational_energy = exact(1.5 * b.translational_temperature);
  out.rotational_energy = exact(1.5 * b.rotational_temperature);
  out.ratio = exact(b.rotational_temperature / b.translational_temperature);
  out.anisotropy = exact(1.0);
  out.drive_power = exact(b.drive_power);
  out.dissipation_rate = exact(b.collisional_loss);
  out.imbalance = exact(b.drive_power - b.collisional_loss);
  out.profile_edges = profile_edges(s);
  out.profile.assign(kProfileBins, 1.0);
  out.profile_standard_error.assign(kProfileBins, 0.0);
  return out;
}

}  // namespace roughgas::compare
