#include "core/hertz.hpp"

#include <algorithm>

namespace roughgas {

double hertz_twist_factor() {
  static const double kappa = [] {
    // u'' = -u^{3/2}, u(0) = 0, u'(0) = 1, to the return of u to 0; trapezoid sums of u^2 and u^{3/2}.
    const double h = 1e-5;
    double u = 0.0, v = 1.0, max_u = 0.0, sum_2 = 0.0, sum_32 = 0.0;
    auto acc = [](double x) { return -std::pow(std::max(x, 0.0), 1.5); };
    do {
      const double k1u = v, k1v = acc(u);
      const double k2u = v + 0.5 * h * k1v, k2v = acc(u + 0.5 * h * k1u);
      const double k3u = v + 0.5 * h * k2v, k3v = acc(u + 0.5 * h * k2u);
      const double k4u = v + h * k3v, k4v = acc(u + h * k3u);
      const double u_next = u + h / 6.0 * (k1u + 2 * k2u + 2 * k3u + k4u);
      v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
      const double a = std::max(u, 0.0), b = std::max(u_next, 0.0);
      sum_2 += 0.5 * h * (a * a + b * b);
      sum_32 += 0.5 * h * (std::pow(a, 1.5) + std::pow(b, 1.5));
      u = u_next;
      max_u = std::max(max_u, u);
    } while (u > 0.0);
    return sum_2 / (sum_32 * max_u);  // g = u/max_u: Int g^2 / Int g^{3/2} = Int u^2 / (max_u Int u^{3/2})
  }();
  return kappa;
}

}  // namespace roughgas
