#include "core/hertz.hpp"

#include <cmath>
#include <numbers>

namespace roughgas {

// Along the pulse v^2 = 1 - (4/5) u^{5/2}, so Int u^p dt = 2 Int u^p du / v and, with
// x = u/u_max, Int g^p dt = (4/5) u_max B(2(p+1)/5, 1/2): kappa = B(6/5, 1/2) / B(1, 1/2).
double hertz_twist_factor() {
  static const double kappa = std::tgamma(1.2) * std::sqrt(std::numbers::pi) / (2.0 * std::tgamma(1.7));
  return kappa;
}

}  // namespace roughgas
