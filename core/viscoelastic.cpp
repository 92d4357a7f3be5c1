#include "core/viscoelastic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include <gsl/gsl_spline.h>

namespace roughgas {

namespace {

constexpr double kStep = 0.01;    // of delta
constexpr double kFirst = -0.05;  // an anti-damped contact (eps > 1): the spline's free end lies outside the range used
constexpr std::size_t kPoints = 806;  // delta up to 8, where eps ~ 1e-4; beyond it is taken as 0

// In units of the Hertz contact (overlap g T, time T = (rho/m_eff)^{-2/5} g^{-1/5}, and kappa^{2/5}
// = (3/2) (rho/m_eff)^{2/5}) the contact equation is u'' + delta u^{1/2} u' + u^{3/2} = 0, u(0) = 0,
// u'(0) = 1 (Brilliantov et al. 1996, eq. 14), and eps = -u' where u returns to 0. Classical RK4,
// step 1e-3 (1 + delta) (eps to 1e-6 against a step of 2e-4; the series to 5e-7 at delta = 0.01).
double integrate_contact(double delta) {
  const double h = 1e-3 * (1.0 + delta);  // the overdamped contacts of large delta are long and smooth
  auto acceleration = [delta](double u, double v) {
    const double root = std::sqrt(std::max(u, 0.0));
    return -root * (u + delta * v);
  };
  double u = 0.0, v = 1.0;
  for (long step = 0; step < 10'000'000; ++step) {
    const double k1u = v, k1v = acceleration(u, v);
    const double k2u = v + 0.5 * h * k1v, k2v = acceleration(u + 0.5 * h * k1u, v + 0.5 * h * k1v);
    const double k3u = v + 0.5 * h * k2v, k3v = acceleration(u + 0.5 * h * k2u, v + 0.5 * h * k2v);
    const double k4u = v + h * k3v, k4v = acceleration(u + h * k3u, v + h * k3v);
    const double u_next = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
    const double v_next = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (step > 0 && u_next <= 0.0) {
      const double s = u / (u - u_next);  // the crossing, linearly within the step
      return std::max(0.0, -(v + s * (v_next - v)));
    }
    u = u_next;
    v = v_next;
  }
  return 0.0;
}

// A natural cubic spline through the table (GSL): the impact averages integrate eps(g) by
// adaptive quadrature, which the kinks of a linear interpolant would slow by orders of magnitude.
// Read-only after construction (each thread keeps its own accelerator), so threads may share it.
struct Table {
  std::array<double, kPoints> delta{}, eps{};
  gsl_spline* spline = nullptr;
  Table() {
    for (std::size_t i = 0; i < kPoints; ++i) {
      delta[i] = kFirst + kStep * static_cast<double>(i);
      eps[i] = integrate_contact(delta[i]);
    }
    spline = gsl_spline_alloc(gsl_interp_cspline, kPoints);
    gsl_spline_init(spline, delta.data(), eps.data(), kPoints);
  }
  ~Table() { gsl_spline_free(spline); }
  Table(const Table&) = delete;
  Table& operator=(const Table&) = delete;
};

const Table& table() {
  static const Table t;
  return t;
}

}  // namespace

double viscoelastic_restitution_of(double delta) {
  if (!(delta > 0.0)) return 1.0;
  const Table& t = table();
  if (delta >= t.delta.back()) return 0.0;
  // The grid is uniform, so the interval is known without GSL's binary search: the accelerator
  // is handed it as its cached guess (checked there, and searched for where rounding missed it).
  // The impact averages' quadratures evaluate eps(g) millions of times in a fit. One per thread:
  // an accelerator is written on every call.
  thread_local gsl_interp_accel accelerator{0, 0, 0};
  const double cell = std::floor((delta - kFirst) / kStep);
  accelerator.cache = static_cast<std::size_t>(std::clamp(cell, 0.0, static_cast<double>(kPoints - 2)));
  return std::clamp(gsl_spline_eval(t.spline, delta, &accelerator), 0.0, 1.0);
}

double viscoelastic_delta_for(double restitution) {
  if (restitution >= 1.0) return 0.0;
  double lo = 0.0, hi = table().delta.back();
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (viscoelastic_restitution_of(mid) > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace roughgas
