#include "dem/impact.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "core/initial_state.hpp"
#include "dem/engine.hpp"

namespace roughgas::dem {

namespace {

// The scenario's contacts alone: no body forces, no rolling or twisting torque.
Scenario contact_only(const Scenario& scenario) {
  Scenario s = scenario;
  std::erase_if(s.effects, [](const EffectSpec& e) { return !find_effect(e.name)->shapes_single_impacts; });
  for (ContactLaw* law : {&s.contact, &s.wall})
    law->coefficients.at("rolling_friction") = law->coefficients.at("twisting_friction") = 0.0;
  return s;
}

}  // namespace

ImpactOutcome single_impact(const Scenario& scenario, bool wall, double tan_psi) {
  Scenario s = contact_only(scenario);
  const double d = s.particles.diameter, r = 0.5 * d;
  const double speed = std::sqrt(4.0 * s.initial.translational_energy / s.particles.mass);
  if (!(speed > 0)) throw std::invalid_argument("single_impact: the scenario has no translational energy");
  const double vn = speed / std::sqrt(1 + tan_psi * tan_psi), vt = vn * tan_psi;
  if (!(s.dem.max_impact_speed > 0)) s.dem.max_impact_speed = speed;
  // A box of four diameters: the spheres move a fraction of a millimetre while in contact, and
  // the engine clears its cell grid every step (a box of 20 diameters made that the impact's cost).
  s.box.size = Eigen::Vector3d::Constant(4.0 * d);
  ParticleState st;
  if (wall) {
    s.box.boundary = Boundary::walls;
    s.particles.count = 1;
    st.position = {Eigen::Vector3d(r + 1e-9, 2 * d, 2 * d)};
    st.velocity = {Eigen::Vector3d(-vn, vt, 0)};
    st.angular_velocity = {Eigen::Vector3d::Zero()};
  } else {
    s.box.boundary = Boundary::periodic;
    s.particles.count = 2;
    st.position = {Eigen::Vector3d(2 * d + d + 1e-9, 2 * d, 2 * d), Eigen::Vector3d(2 * d, 2 * d, 2 * d)};
    st.velocity = {Eigen::Vector3d(-vn, vt, 0), Eigen::Vector3d::Zero()};
    st.angular_velocity = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  }
  Simulation sim(s, st, 1);
  Eigen::Vector3d n(1, 0, 0);  // wall: fixed; pair: the last contact normal
  auto touching = [&](const ParticleState& p) {
    if (wall) return p.position[0].x() < r;
    const Eigen::Vector3d dr = p.position[0] - p.position[1];
    if (dr.norm() < d) n = dr.normalized();
    return dr.norm() < d;
  };
  // No face of the box but the wall under test, and no periodic image, may take part.
  auto clear_of_the_box = [&](const ParticleState& p) {
    for (const Eigen::Vector3d& x : p.position)
      for (int a = 0; a < 3; ++a)
        if ((x[a] < r && !(wall && a == 0)) || x[a] > s.box.size[a] - r) return false;
    return true;
  };
  bool touched = false;
  for (long step = 0;; ++step) {
    sim.run(sim.time() + sim.time_step());
    const ParticleState state = sim.state();
    if (!clear_of_the_box(state))
      throw std::runtime_error(fmt::format(
          "single_impact: at tan psi = {} the contact had not ended when the spheres reached the box's other faces "
          "(normal restitution near 0?)",
          tan_psi));
    const bool now = touching(state);
    if (touched && !now) break;
    touched = touched || now;
    // An impact lasts tens of steps (time_step_safety of the contact time). Near e = 0 the damped
    // spheres come to rest in contact and never part: no binary impact, so no beta(chi) there, and
    // the theory that needs one fails (a fit rejects that trial) instead of stepping forever.
    if (step > 20000)
      throw std::runtime_error(
          "single_impact: the contact did not end within 20000 steps (normal restitution near 0?)");
  }
  const ParticleState p = sim.state();
  Eigen::Vector3d g = p.velocity[0] - r * p.angular_velocity[0].cross(n);
  if (!wall) g -= p.velocity[1] + r * p.angular_velocity[1].cross(n);
  const ImpactOutcome outcome{g.dot(n) / vn, -(g - g.dot(n) * n).dot(Eigen::Vector3d(0, 1, 0)) / vt};
  if (!std::isfinite(outcome.normal_restitution) || !std::isfinite(outcome.tangential_restitution))
    throw std::runtime_error(fmt::format("single_impact: at tan psi = {} the outcome is not finite", tan_psi));
  return outcome;
}

std::shared_ptr<const SoftTangentialRestitution> tangential_restitution_curve(const Scenario& scenario, bool wall) {
  Scenario s = scenario;
  // The gas's own time step (its discretization is part of what its contacts do), as the engine
  // sets it for the first realization.
  s.dem.max_impact_speed =
      design_impact_speed(scenario, initial_state(scenario, realization_seed(scenario.initial.seed, 0)));
  const double stretch = 1.0 + 1.0 / s.particles.reduced_inertia();  // K_t/K_n, pair and wall alike
  std::vector<double> chi, beta;
  // From sticking (chi = 0.01) to the sliding limit chi = 1/(1 + beta_0) and past it
  // (gross sliding from first touch, exactly Walton's -1 + 1/chi, from a few times beyond).
  // At the law's own friction: the spring's homogeneity makes beta a function of chi, but a soft
  // pair contact also turns its normal while the spheres slide past each other, by an angle
  // that grows with tan psi itself (glancing impacts gain normal speed: e above its value).
  const ContactLaw law = wall ? wall_contact_law(s) : s.contact;
  const double mu = std::max(law.friction_coefficient, 1e-3);
  for (double x = 0.01; x < 20.0; x *= 1.25) {
    const double tan_psi = x * mu * (1.0 + law.normal_restitution) * stretch;  // chi from the impact's own e below
    const ImpactOutcome o = single_impact(s, wall, tan_psi);
    const double c = tan_psi / (mu * (1.0 + o.normal_restitution) * stretch);
    if (!chi.empty() && c <= chi.back()) continue;
    chi.push_back(c);
    beta.push_back(o.tangential_restitution);
  }
  return SoftTangentialRestitution::shared(std::move(chi), std::move(beta));
}

Scenario with_dem_contact_face(const Scenario& scenario) {
  Scenario s = scenario;
  if (!s.theory.dem_contact_face) return s;
  if (s.contact.tangential == TangentialModel::coulomb)
    s.contact.soft_tangential = tangential_restitution_curve(scenario, false);
  // wall_contact_law() keeps the [wall] table's curve when an effect replaces its numbers.
  if (wall_contact_law(scenario).tangential == TangentialModel::coulomb)
    s.wall.soft_tangential = tangential_restitution_curve(scenario, true);
  return s;
}

}  // namespace roughgas::dem
