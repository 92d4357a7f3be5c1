#include "kinetic_theory/box_model.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>
#include <unordered_map>
#include <numbers>
#include <stdexcept>

#include "core/error.hpp"
#include "core/hertz.hpp"
#include "core/schema.hpp"
#include "core/soft_tangential.hpp"
#include "core/species.hpp"
#include "core/stop.hpp"
#include "kinetic_theory/homogeneous_cooling.hpp"
#include "core/viscoelastic.hpp"

namespace roughgas::kinetic_theory {

struct ImpactTable {
  bool walls = false;                                    // wall geometry, else pair
  std::mutex mutex;                                      // models on several threads may share the table
  std::unordered_map<std::int64_t, EnergyChange> nodes;  // key: temperature node (high 32 bits), theta node (low)
};

namespace {

// The restitution at normal impact speed g: eps(delta_scale g^{1/5}), or the law's constant e.
double restitution_at(const ContactLaw& law, double delta_scale, double g) {
  return delta_scale > 0.0 ? viscoelastic_restitution_at_scale(g, delta_scale) : law.normal_restitution;
}

EnergyChange direct_average(const ParticleSpec& p, bool walls, const ContactLaw& law, double delta_scale, double t_t,
                            double t_r) {
  RestitutionLaw eps;
  if (delta_scale > 0.0) eps = [delta_scale](double g) { return viscoelastic_restitution_at_scale(g, delta_scale); };
  return mean_energy_change(walls ? wall_geometry(p, t_t, t_r) : pair_geometry(p, t_t, t_r), law, eps);
}

// The process's tables, one per (geometry, particles, contact law, speed dependence). The entry
// holds the law's measured beta(chi) too, so that its address, part of the key, is not reused.
std::shared_ptr<ImpactTable> shared_table(const ParticleSpec& p, bool walls, const ContactLaw& law,
                                          bool speed_dependent) {
  using Key = std::tuple<bool, bool, double, double, double, double, int, double, double, const void*>;
  struct Entry {
    std::shared_ptr<ImpactTable> table;
    std::shared_ptr<const SoftTangentialRestitution> soft_tangential;
  };
  static std::mutex mutex;
  static std::map<Key, Entry> tables;
  constexpr std::size_t kMaxTables = 256;  // a long fit moves through many laws; older tables are rebuilt on demand
  const Key key{walls,
                speed_dependent,
                p.mass,
                p.moment_of_inertia,
                p.diameter,
                speed_dependent ? 0.0 : law.normal_restitution,
                static_cast<int>(law.tangential),
                law.tangential_restitution,
                law.friction_coefficient,
                law.soft_tangential.get()};
  const std::lock_guard<std::mutex> lock(mutex);
  auto found = tables.find(key);
  if (found != tables.end()) return found->second.table;
  if (tables.size() >= kMaxTables) tables.clear();
  auto table = std::make_shared<ImpactTable>();
  table->walls = walls;
  tables.emplace(key, Entry{table, law.soft_tangential});
  return table;
}

}  // namespace

// A mixture of kinds of spheres is seen as its mean sphere (core/species.hpp).
BoxModel::BoxModel(const Scenario& mixture)
    : scenario_(single_kind_equivalent(mixture)), pair_law_(scenario_.contact), wall_law_(mean_wall_law(mixture)) {
  const Scenario& s = scenario_;
  for (const ContactLaw* law : {&pair_law_, &wall_law_})
    if (s.theory.dem_contact_face && law->tangential == TangentialModel::coulomb && !law->soft_tangential)
      throw InputError(
          fmt::format("{}: theory.dem_contact_face = true needs the DEM contacts' beta(chi), measured by "
                      "dem::with_dem_contact_face (as roughgas run, compare and fit do) before the theory runs",
                      s.source));
  const ParticleSpec& p = s.particles;
  // Its pair terms are those of a gas of N/V: one sphere has no partner to collide with.
  if (p.count < 2)
    throw InputError(
        fmt::format("{}: particles.count = {}: the kinetic theory's pair collisions need a partner; "
                    "allowed >= 2 with --model theory (one sphere: --model edmd or dem)",
                    s.source, p.count));
  const bool walls = s.box.boundary == Boundary::walls;
  const double volume = accessible_volume(s);
  const double area = walls ? accessible_area(s) : 0.0;
  const double phi = packing_fraction(s);
  const double chi = contact_value(phi);
  const double n = p.count / volume;
  // Enskog: omega = 4 sqrt(pi) n sigma^2 chi sqrt(T/m) (theory notes §1). Near a wall part of
  // the collision sphere lies outside the region centres can reach: averaged over the box the
  // rate loses the fraction A sigma / (4 V) (the spherical caps cut off within sigma of the
  // boundary; derived here, it accounts for the 0.83 x Enskog the notes' §7 measured).
  pair_rate_ = 4.0 * std::sqrt(std::numbers::pi) * n * p.diameter * p.diameter * chi;
  // Effusion onto the walls, nu_w = (A/V) sqrt(T/(2 pi m)) (theory notes §5a), times the
  // contact density of hard spheres at a hard wall, n (1 + 4 phi chi) (contact theorem:
  // p = n T (1 + 4 phi chi) in Enskog theory), the (1 + 4 phi chi) of the notes' §7.
  wall_rate_ = area / volume / std::sqrt(2.0 * std::numbers::pi);
  if (walls && s.theory.box_corrections) {
    pair_rate_ *= 1.0 - area * p.diameter / (4.0 * volume);
    wall_rate_ *= 1.0 + 4.0 * phi * chi;
  }
  for (const auto& e : s.effects)
    if (const auto factor = find_effect(e.name)->pair_rate_factor) pair_rate_ *= factor(e);
  const ViscoelasticScales scales = viscoelastic_scales(s);
  pair_delta_scale_ = scales.pair;
  wall_delta_scale_ = scales.wall;
  pair_table_ = shared_table(p, false, pair_law_, pair_delta_scale_ > 0.0);
  wall_table_ = shared_table(p, true, wall_law_, wall_delta_scale_ > 0.0);
  for (const auto& e : s.effects)
    if (find_effect(e.name)->theory_rates) additive_.push_back(&e);
  wall_motion_ = wall_motions(s);
}

// A wall vibrating at u(t) = A sin(w t + phi), its amplitude small against the mean free path, meets
// the gas at a phase uniform in time, each hit weighted by the relative speed v + u. A sphere of
// normal speed v leaves at e_w v + (1 + e_w) u, so per hit <dE> = (m/2)[(e_w^2 - 1) v^2 +
// (1 + e_w)(1 + 3 e_w) <u^2>] with <u^2> = (A w)^2/2: the first term is the resting wall's
// dissipation (in the wall terms already), the second the drive's power, nu_w (A_w/A) per
// particle and wall. Derived here (the small-amplitude limit of a vibrated wall, cf. Kumaran,
// J. Fluid Mech. 364, 163 (1998)); valid while the gas is faster than the wall (v > A w).
double BoxModel::drive_power(double time, double wall_collision_frequency, double wall_restitution) const {
  double power = 0.0;
  const double e = wall_restitution, m = scenario_.particles.mass;
  for (int w = 0; w < 6; ++w) {
    const WallMotion& motion = wall_motion_[w];
    if (!motion.moves() || time < motion.start || time >= motion.end) continue;
    power += wall_collision_frequency * wall_area_share(scenario_, w / 2) * 0.5 * m * (1.0 + e) * (1.0 + 3.0 * e) *
             0.5 * motion.max_speed() * motion.max_speed();
  }
  return power;
}

double BoxModel::pair_collision_frequency(double t_t) const {
  return pair_rate_ * std::sqrt(std::max(t_t, 0.0) / scenario_.particles.mass);
}

double BoxModel::wall_collision_frequency(double t_t) const {
  return wall_rate_ * std::sqrt(std::max(t_t, 0.0) / scenario_.particles.mass);
}

Derivatives BoxModel::derivatives(double t_t, double t_r, const std::array<double, 3>& bulk, double time) const {
  t_t = std::max(t_t, 0.0);
  t_r = std::max(t_r, 0.0);
  const ParticleSpec& p = scenario_.particles;
  double nu = wall_collision_frequency(t_t);
  double omega = pair_collision_frequency(t_t);
  Derivatives d{0.0, 0.0, omega, nu};
  if (t_t == 0.0) return d;
  double heat_capacity = 0.0;  // TemperatureRates::translational_heat_capacity
  // Effects and the drive see the restitution at the thermal normal impact speed sqrt(pi T/m)
  // (pair; a wall's 1/sqrt(2) of it) for the laws that carry e as a prefactor.
  const double thermal = std::sqrt(std::numbers::pi * t_t / p.mass);
  const double wall_restitution = restitution_at(wall_law_, wall_delta_scale_, thermal / std::sqrt(2.0));
  if (!additive_.empty()) {
    // The homogeneous gas's collision frequencies.
    const TheoryState state{
        t_t, t_r, omega, nu, restitution_at(pair_law_, pair_delta_scale_, thermal), wall_restitution, &scenario_, bulk};
    double enhancement = 0.0, wall_enhancement = 0.0;
    for (const EffectSpec* e : additive_) {
      const TemperatureRates r = find_effect(e->name)->theory_rates(*e, state);
      d.translational_temperature += r.translational;
      d.rotational_temperature += r.rotational;
      for (int i = 0; i < 3; ++i) d.bulk_energy[i] += r.bulk_energy[i];
      enhancement += r.pair_collision_enhancement;
      wall_enhancement += r.wall_collision_enhancement;
      d.wall_collisions += r.wall_collisions;
      heat_capacity += r.translational_heat_capacity;
    }
    omega *= 1.0 + enhancement;
    d.pair_collisions = omega;
    d.wall_collisions += nu * wall_enhancement;
    nu *= 1.0 + wall_enhancement;
  }
  // Per particle dE/dt = (omega/2) <dE>_pair (two partners share a collision) and
  // nu_w <dE>_wall; dT = (2/3) dE.
  const EnergyChange pair = impact_average(*pair_table_, pair_law_, pair_delta_scale_, t_t, t_r);
  d.translational_temperature += omega / 3.0 * pair.translational;
  d.rotational_temperature += omega / 3.0 * pair.rotational;
  d.collisional_loss = -0.5 * omega * (pair.translational + pair.rotational);
  if (nu > 0.0) {
    const EnergyChange wall = impact_average(*wall_table_, wall_law_, wall_delta_scale_, t_t, t_r);
    d.translational_temperature += 2.0 / 3.0 * nu * wall.translational;
    d.rotational_temperature += 2.0 / 3.0 * nu * wall.rotational;
    d.collisional_loss -= nu * (wall.translational + wall.rotational);
    d.drive_power = drive_power(time, nu, wall_restitution);
    d.translational_temperature += 2.0 / 3.0 * d.drive_power;
  }
  d.translational_temperature /= 1.0 + 2.0 / 3.0 * heat_capacity;  // (3/2 + dU/dT_t) dT_t/dt = (3/2) sum
  return d;
}

EnergyChange BoxModel::impact_average(ImpactTable& table, const ContactLaw& law, double delta_scale, double t_t,
                                      double t_r) const {
  const ParticleSpec& p = scenario_.particles;
  const bool speed_dependent = delta_scale > 0.0;
  // Grid spacings in ln(theta) and ln(reduced temperature). With a speed-dependent restitution
  // each node costs three adaptive quadratures of eps(g), so that grid is coarser (relative
  // error below 1e-6, tests/kinetic_theory/test_box_model.cpp; eps depends on T_t^{1/10} only).
  const double step = speed_dependent ? 1.0 / 8.0 : 1.0 / 64.0;
  constexpr double kTemperatureStep = 1.0 / 2.0;
  const double theta = t_r / t_t;
  const double ln_reduced = std::log(t_t) + 10.0 * std::log(speed_dependent ? delta_scale : 1.0);
  const bool tabulated = law.tangential == TangentialModel::coulomb || speed_dependent;
  if (!tabulated || !(theta > 1e-8 && theta < 1e8) || !(std::abs(ln_reduced) < 690.0))
    return direct_average(p, table.walls, law, delta_scale, t_t, t_r);
  // Cubic Lagrange weights on the nodes k-1, k, k+1, k+2 around the fractional grid position u.
  auto lagrange = [](double u, long& k, double w[4]) {
    k = static_cast<long>(std::floor(u));
    const double x = u - static_cast<double>(k);  // in [0, 1)
    w[0] = -x * (x - 1) * (x - 2) / 6;
    w[1] = (x + 1) * (x - 1) * (x - 2) / 2;
    w[2] = -(x + 1) * x * (x - 2) / 2;
    w[3] = (x + 1) * x * (x - 1) / 6;
  };
  long k_theta = 0, k_t = 0;
  double w_theta[4], w_t[4] = {1.0, 0.0, 0.0, 0.0};
  lagrange(std::log(theta) / step, k_theta, w_theta);
  if (speed_dependent) lagrange(ln_reduced / kTemperatureStep, k_t, w_t);
  const int temperature_nodes = speed_dependent ? 4 : 1;
  EnergyChange out{0.0, 0.0};
  const std::lock_guard<std::mutex> lock(table.mutex);
  for (int i = 0; i < temperature_nodes; ++i) {
    const long it_index = speed_dependent ? k_t - 1 + i : 0;
    // A node is computed at delta_scale 1 and the reduced temperature as T_t: the same E/T_t as
    // at any delta_scale, since eps depends on (delta_scale^10 T_t)^{1/10} alone.
    const double tt = speed_dependent ? std::exp(static_cast<double>(it_index) * kTemperatureStep) : 1.0;
    for (int j = 0; j < 4; ++j) {
      const long ith = k_theta - 1 + j;
      const std::int64_t key =
          (static_cast<std::int64_t>(it_index) << 32) ^ static_cast<std::int64_t>(static_cast<std::uint32_t>(ith));
      auto node = table.nodes.find(key);
      if (node == table.nodes.end()) {
        const EnergyChange e = direct_average(p, table.walls, law, speed_dependent ? 1.0 : 0.0, tt,
                                              tt * std::exp(static_cast<double>(ith) * step));
        node = table.nodes.emplace(key, EnergyChange{e.translational / tt, e.rotational / tt}).first;
      }
      out.translational += w_t[i] * w_theta[j] * node->second.translational;
      out.rotational += w_t[i] * w_theta[j] * node->second.rotational;
    }
  }
  out.translational *= t_t;
  out.rotational *= t_t;
  return out;
}

SteadyBalance BoxModel::steady_state(double time, double t_t, double t_r) const {
  // F(x) = (d ln T_t/dt, d ln T_r/dt) at x = (ln T_t, ln T_r), the rates of derivatives(); its
  // Jacobian by central differences.
  auto rates = [&](const Eigen::Vector2d& x) {
    const Derivatives d = derivatives(std::exp(x[0]), std::exp(x[1]), {}, time);
    return Eigen::Vector2d(d.translational_temperature / std::exp(x[0]), d.rotational_temperature / std::exp(x[1]));
  };
  SteadyBalance out;
  if (!(t_t > 0.0 && t_r > 0.0)) return out;
  Eigen::Vector2d x(std::log(t_t), std::log(t_r));
  constexpr double kStep = 1e-6, kTolerance = 1e-10;  // in ln T: relative steps
  for (int iteration = 0; iteration < 100 && !out.converged; ++iteration) {
    const Eigen::Vector2d f = rates(x);
    Eigen::Matrix2d jacobian;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d h = kStep * Eigen::Vector2d::Unit(k);
      jacobian.col(k) = (rates(x + h) - rates(x - h)) / (2.0 * kStep);
    }
    Eigen::Vector2d dx = -jacobian.partialPivLu().solve(f);
    if (!dx.allFinite()) return out;
    if (dx.norm() > 1.0) dx /= dx.norm();  // at most a factor e per step, far from the root
    x += dx;
    out.converged = dx.norm() < kTolerance;
  }
  const Derivatives d = derivatives(std::exp(x[0]), std::exp(x[1]), {}, time);
  out.translational_temperature = std::exp(x[0]);
  out.rotational_temperature = std::exp(x[1]);
  out.drive_power = d.drive_power;
  out.collisional_loss = d.collisional_loss;
  return out;
}

HomogeneousCooling BoxModel::homogeneous_cooling() const {
  const double t0 = 2.0 / 3.0 * scenario_.initial.translational_energy;
  const double theta0 = scenario_.initial.rotational_energy / scenario_.initial.translational_energy;
  // F(theta) = d ln T_r/dt - d ln T_t/dt; theta grows where F > 0.
  auto f = [&](double theta) {
    const Derivatives d = derivatives(t0, theta * t0);
    return d.rotational_temperature / (theta * t0) - d.translational_temperature / t0;
  };
  HomogeneousCooling h;
  const int points = 600;
  const double lo = std::log(1e-4), hi = std::log(1e4);
  double x_prev = std::exp(lo), f_prev = f(x_prev);
  for (int k = 1; k <= points; ++k) {
    const double x = std::exp(lo + (hi - lo) * k / points);
    const double fx = f(x);
    if ((f_prev > 0) != (fx > 0)) {
      double a = x_prev, b = x, fa = f_prev;
      for (int it = 0; it < 200 && (b - a) > 1e-13 * b; ++it) {  // bisection: F is cheap and smooth
        const double m = 0.5 * (a + b);
        const double fm = f(m);
        if ((fm > 0) == (fa > 0)) {
          a = m;
          fa = fm;
        } else {
          b = m;
        }
      }
      h.fixed_points.push_back({0.5 * (a + b), f_prev > 0});  // F falls through a stable root
    }
    x_prev = x;
    f_prev = fx;
  }
  h.spin_freezes = f_prev > 0;
  h.ratio = std::numeric_limits<double>::quiet_NaN();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& fp : h.fixed_points)
    if (fp.stable && std::abs(std::log(fp.ratio / theta0)) < best) {
      best = std::abs(std::log(fp.ratio / theta0));
      h.ratio = fp.ratio;
    }
  // Without a finite stable ratio (smooth spheres, frozen spins) the translational decay is
  // still Haff-like: take it at the initial ratio.
  const double theta = std::isfinite(h.ratio) ? h.ratio : theta0;
  const Derivatives d = derivatives(t0, theta * t0);
  // T_t = T_t0/(1 + t/tau)^2 has dT_t/dt = -(2/tau) T_t0 at t = 0.
  h.haff_time = -2.0 * t0 / d.translational_temperature;
  h.pair_collision_coefficient = d.pair_collisions * h.haff_time;  // int omega dt = omega0 tau ln(1 + t/tau)
  h.wall_collision_coefficient = d.wall_collisions * h.haff_time;
  return h;
}

namespace {

int rhs(double t, const double y[], double dydt[], void* params) {
  const auto& model = *static_cast<const BoxModel*>(params);
  const Derivatives d = model.derivatives(y[0], y[1], {y[4], y[5], y[6]}, t);
  dydt[0] = d.translational_temperature;
  dydt[1] = d.rotational_temperature;
  dydt[2] = d.pair_collisions;
  dydt[3] = d.wall_collisions;
  for (int i = 0; i < 3; ++i) dydt[4 + i] = d.bulk_energy[i];
  return GSL_SUCCESS;
}

}  // namespace

std::vector<std::string> ignored_keys(const Scenario& s) { return keys_unused_by(s, &UsedBy::theory); }

Series run(const Scenario& s) { return run(s, sample_times(s.run)); }

Series run(const Scenario& s, const std::vector<double>& times) {
  // A fit integrates thousands of these: each looks for a signal first, so SIGINT ends it within one.
  throw_if_stop_requested();
  const BoxModel model(s);
  // The initial state is at rest as a whole: no centre-of-mass flow.
  double y[7] = {
      2.0 / 3.0 * s.initial.translational_energy, 2.0 / 3.0 * s.initial.rotational_energy, 0.0, 0.0, 0.0, 0.0, 0.0};
  gsl_odeiv2_system system{rhs, nullptr, 7, const_cast<BoxModel*>(&model)};
  // Absolute tolerance far below any temperature that matters, relative control does the work.
  const double abs_tol = 1e-30;
  gsl_odeiv2_driver* driver = gsl_odeiv2_driver_alloc_y_new(
      &system, gsl_odeiv2_step_rk8pd, 1e-6 * (times.size() > 1 ? times[1] : 1.0), abs_tol, s.theory.relative_tolerance);
  // The cooling's rates fall with time, so a sample interval takes tens of steps; a stiff corner
  // of parameter space (a fit's trial with a strongly damped driven flow) would take millions.
  // It fails instead (GSL_EMAXITER, the error below), which the fit treats as a rejected trial.
  constexpr unsigned long kMaxStepsPerSample = 10000;
  gsl_odeiv2_driver_set_nmax(driver, kMaxStepsPerSample);
  Series out;
  double t = 0.0;
  const double origin = time_origin(s);  // run.origin: the samples from the end of the drive on
  double counted[2] = {0.0, 0.0};        // the collisions before it
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (origin + times[k] > t) {
      const int status = gsl_odeiv2_driver_apply(driver, &t, origin + times[k], y);
      if (status != GSL_SUCCESS) {
        gsl_odeiv2_driver_free(driver);
        throw InputError(fmt::format("kinetic theory: the ODE integration failed at t = {} s ({}) for '{}'", t,
                                     gsl_strerror(status), s.source));
      }
    }
    // The particle models measure E_T in the box's frame: the thermal part (isotropic) and the flow.
    const Eigen::Vector3d flow(y[4], y[5], y[6]);
    const double e_r = 1.5 * y[1];
    out.time.push_back(times[k]);
    out.step.push_back(static_cast<std::int64_t>(k));
    out.translational_energy.push_back(1.5 * y[0] + flow.sum());
    out.rotational_energy.push_back(e_r);
    out.translational_energy_components.push_back(Eigen::Vector3d::Constant(0.5 * y[0]) + flow);
    out.rotational_energy_components.push_back(Eigen::Vector3d::Constant(e_r / 3.0));
    if (k == 0) counted[0] = y[2], counted[1] = y[3];
    out.collisions_particle.push_back(y[2] - counted[0]);
    out.collisions_wall.push_back(y[3] - counted[1]);
    // The theory assumes Maxwellian velocities and spins: every Sonine coefficient is zero.
    out.sonine_a20.push_back(0.0);
    out.sonine_a02.push_back(0.0);
    out.sonine_a11.push_back(0.0);
  }
  gsl_odeiv2_driver_free(driver);
  return out;
}

}  // namespace roughgas::kinetic_theory
