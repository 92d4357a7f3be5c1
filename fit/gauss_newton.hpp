#pragma once
// Least squares without derivatives, for residuals that each evaluation measures as a particle
// ensemble does.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "fit/least_squares.hpp"

namespace roughgas::fit {

// A derivative-free Gauss-Newton least-squares fit (Cartis & Roberts, Math. Program. Comput. 11,
// 631 (2019)) of a residual that each evaluation measures, as a particle ensemble does: the
// Jacobian from central differences of `step` about x0, then kept up to date by Broyden's update
// (Math. Comp. 19, 577 (1965)) from each step; each least-squares step of the linearized residual
// is cut to a trust region in its largest component (2 step at first, doubled after a step that
// lowers |r|^2, halved after one that does not). Ends after `budget` evaluations or when the
// region is below step/4. `residual` returns nothing where it cannot be evaluated; its second
// argument says what the point is, for progress lines. Returns the best point evaluated.
struct DifferenceGaussNewton {
  Eigen::VectorXd x;
  double objective = 0.0;  // |r(x)|^2
  int evaluations = 0;
};
DifferenceGaussNewton difference_gauss_newton(
    const Eigen::VectorXd& x0, const Eigen::VectorXd& r0,
    const std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&, const std::string&)>& residual,
    double step, int budget);

// For a refinement whose space mapping did not converge: difference_gauss_newton on the particle
// model itself, the theory left out (fit/gauss_newton.cpp).
FitResult particle_gauss_newton(FitResult current, const MeasuredData& data, const std::vector<std::string>& effects,
                                const FitOptions& options);

}  // namespace roughgas::fit
