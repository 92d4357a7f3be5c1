#include "kinetic_theory/impact_averages.hpp"

#include "core/soft_tangential.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace roughgas::kinetic_theory {

ImpactGeometry pair_geometry(const ParticleSpec& p, double t_t, double t_r) {
  const double r2_over_i = p.radius() * p.radius() / p.moment_of_inertia;
  return {2.0 / p.mass, 2.0 / p.mass + 2.0 * r2_over_i, 2.0 * t_t / p.mass, 2.0 * r2_over_i * t_r};
}

ImpactGeometry wall_geometry(const ParticleSpec& p, double t_t, double t_r) {
  const double r2_over_i = p.radius() * p.radius() / p.moment_of_inertia;
  return {1.0 / p.mass, 1.0 / p.mass + r2_over_i, t_t / p.mass, r2_over_i * t_r};
}

namespace {

struct Moments {
  double normal_loss;  // <(1 - e^2) x^2>
  double t1, t2;       // <(1+beta) u^2>, <(1+beta)^2 u^2>
};

// The u-integrals at one normal speed x (Walton: sticking below U = c x / b0, sliding above).
void tangential_at(double x, double e, const ImpactGeometry& g, const ContactLaw& law, double& t1, double& t2) {
  const double b0 = 1.0 + law.tangential_restitution;
  const double sg2 = g.velocity_variance + g.spin_variance;
  if (law.tangential == TangentialModel::constant) {
    t1 = b0 * 2.0 * sg2;
    t2 = b0 * b0 * 2.0 * sg2;
    return;
  }
  const double c = law.friction_coefficient * (1.0 + e) * g.inverse_mass_tangential / g.inverse_mass_normal;
  if ((b0 == 0.0 && !law.soft_tangential) || sg2 == 0.0) {  // no tangential impulse ever, or no tangential velocity
    t1 = t2 = 0.0;
    return;
  }
  if (law.soft_tangential) {
    // The soft contact's beta(chi), chi = u/(c x): t_k = s_g^2 g_k(c x / s_g) (core/soft_tangential.hpp).
    const double r = c * x / std::sqrt(sg2);
    const SoftTangentialRestitution::Moments soft = law.soft_tangential->moments(r);
    t1 = sg2 * soft.first;
    t2 = sg2 * soft.second;
    return;
  }
  const double u_switch = c * x / b0;
  const double w = u_switch * u_switch / (2.0 * sg2);
  const double tail = std::exp(-w);
  const double stick_u2 = 2.0 * sg2 * (1.0 - (1.0 + w) * tail);  // int_0^U u^2 p du
  const double slide_u = std::sqrt(sg2 * std::numbers::pi / 2.0) * std::erfc(u_switch / std::sqrt(2.0 * sg2)) +
                         u_switch * tail;  // int_U^inf u p du
  t1 = b0 * stick_u2 + c * x * slide_u;
  t2 = b0 * b0 * stick_u2 + c * c * x * x * tail;
}

// Walton's rule at a constant e, averaged over both speeds in closed form: with X = x/s_v and
// U = u/s_g independent Rayleigh variates and k = c s_v/(b0 s_g) (c as in tangential_at),
// T1 = b0 s_g^2 <min(U^2, k X U)> = b0 s_g^2 [k arccot k + k^2/(1+k^2)] and
// T2 = b0^2 s_g^2 <min(U^2, k^2 X^2)> = b0^2 s_g^2 2k^2/(1+k^2) (polar coordinates in (X, U);
// derived here, the X and Y of theory notes §3 rewritten).
void walton_flux_moments(const ImpactGeometry& g, const ContactLaw& law, double& t1, double& t2) {
  const double b0 = 1.0 + law.tangential_restitution;
  const double sg2 = g.velocity_variance + g.spin_variance;
  if (b0 == 0.0 || sg2 == 0.0) {  // no tangential impulse ever, or no tangential velocity
    t1 = t2 = 0.0;
    return;
  }
  const double c =
      law.friction_coefficient * (1.0 + law.normal_restitution) * g.inverse_mass_tangential / g.inverse_mass_normal;
  const double k = c * std::sqrt(g.velocity_variance / sg2) / b0;
  const double k2 = k * k;
  t1 = b0 * sg2 * (k * std::atan2(1.0, k) + k2 / (1.0 + k2));
  t2 = b0 * b0 * sg2 * 2.0 * k2 / (1.0 + k2);
}

// The integrands at one w.
struct Point {
  double weight, x, e;
  double t1 = 0.0, t2 = 0.0;
  bool tangential = false;  // t1 and t2 computed
};

// The points of one average. Its quadratures run the same Kronrod rule over mostly the same
// intervals, so most points coincide: each is computed once. An open-addressing table that the
// thread's averages reuse (a generation number marks the current average's entries), since an
// allocation per point cost as much as the points it saved.
class PointCache {
 public:
  void next_average() {
    ++generation_;
    used_ = 0;
  }
  // The point at w, `fresh` where it is new (the caller fills it in); nullptr once half full,
  // where the caller computes the point without keeping it.
  Point* find(double w, bool& fresh) {
    if (2 * used_ >= kSlots) return nullptr;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(w);
    for (std::size_t i = (bits * 0x9E3779B97F4A7C15ull) >> (64 - kLog2Slots);; i = (i + 1) & (kSlots - 1)) {
      Slot& slot = slots_[i];
      if (slot.generation != generation_) {
        slot = Slot{bits, generation_, Point{}};
        ++used_;
        fresh = true;
        return &slot.point;
      }
      if (slot.bits == bits) {
        fresh = false;
        return &slot.point;
      }
    }
  }

 private:
  static constexpr int kLog2Slots = 14;
  static constexpr std::size_t kSlots = std::size_t{1} << kLog2Slots;
  struct Slot {
    std::uint64_t bits = 0;
    std::uint64_t generation = 0;
    Point point{};
  };
  std::vector<Slot> slots_ = std::vector<Slot>(kSlots);
  std::uint64_t generation_ = 0;
  std::size_t used_ = 0;
};

struct Integrand {
  const ImpactGeometry* g;
  const ContactLaw* law;
  const RestitutionLaw* restitution;
  int which;  // 0: normal loss, 1: T1, 2: T2
  PointCache* points;
};

// Over w = x^2/(2 s_v^2) the flux-weighted density is exp(-w).
double integrand(double w, void* params) {
  const auto& p = *static_cast<const Integrand*>(params);
  bool fresh = true;
  Point uncached;
  Point* point = p.points->find(w, fresh);
  if (point == nullptr) point = &uncached;
  if (fresh) {
    point->weight = std::exp(-w);
    point->x = std::sqrt(2.0 * p.g->velocity_variance * w);
    point->e = *p.restitution ? (*p.restitution)(point->x) : p.law->normal_restitution;
  }
  if (p.which == 0) return point->weight * ((1.0 - point->e * point->e) * point->x * point->x);
  if (!point->tangential) {
    tangential_at(point->x, point->e, *p.g, *p.law, point->t1, point->t2);
    point->tangential = true;
  }
  return point->weight * (p.which == 1 ? point->t1 : point->t2);
}

double integrate(const Integrand& f) {
  struct Workspace {
    gsl_integration_workspace* w = gsl_integration_workspace_alloc(512);
    ~Workspace() { gsl_integration_workspace_free(w); }
  };
  thread_local Workspace ws;
  gsl_function fn{&integrand, const_cast<Integrand*>(&f)};
  double result = 0.0, error = 0.0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int status = gsl_integration_qagiu(&fn, 0.0, 0.0, 1e-11, 512, ws.w, &result, &error);
  gsl_set_error_handler(old);
  if (status != GSL_SUCCESS && status != GSL_EROUND)
    throw std::runtime_error(std::string("impact average quadrature failed: ") + gsl_strerror(status));
  return result;
}

Moments moments(const ImpactGeometry& g, const ContactLaw& law, const RestitutionLaw& restitution) {
  const double sv2 = g.velocity_variance;
  const bool closed_normal = !restitution;
  const bool closed_tangential = law.tangential == TangentialModel::constant;
  Moments m;
  thread_local PointCache points;
  points.next_average();
  // <x^2> = 2 s_v^2 for the flux-weighted normal speed.
  m.normal_loss = closed_normal ? (1.0 - law.normal_restitution * law.normal_restitution) * 2.0 * sv2
                                : integrate({&g, &law, &restitution, 0, &points});
  const double sg2 = g.velocity_variance + g.spin_variance;
  if (closed_tangential) {
    tangential_at(0.0, law.normal_restitution, g, law, m.t1, m.t2);
  } else if (law.soft_tangential && closed_normal && sg2 > 0.0) {
    // r = c x / s_g with x^2 = 2 s_v^2 w, w exponential: the tabulated flux moments at a = c sqrt(2 s_v^2) / s_g.
    const double c =
        law.friction_coefficient * (1.0 + law.normal_restitution) * g.inverse_mass_tangential / g.inverse_mass_normal;
    const double a = c * std::sqrt(2.0 * sv2 / sg2);
    const SoftTangentialRestitution::Moments flux = law.soft_tangential->flux_moments(a);
    m.t1 = sg2 * flux.first;
    m.t2 = sg2 * flux.second;
  } else if (sv2 == 0.0) {
    m.t1 = m.t2 = 0.0;
  } else if (!law.soft_tangential && closed_normal) {
    walton_flux_moments(g, law, m.t1, m.t2);
  } else {
    m.t1 = integrate({&g, &law, &restitution, 1, &points});
    m.t2 = integrate({&g, &law, &restitution, 2, &points});
  }
  return m;
}

}  // namespace

EnergyChange mean_energy_change(const ImpactGeometry& g, const ContactLaw& law, const RestitutionLaw& restitution) {
  const Moments m = moments(g, law, restitution);
  const double sg2 = g.velocity_variance + g.spin_variance;
  const double lambda = sg2 > 0.0 ? g.velocity_variance / sg2 : 1.0;
  const double kn = g.inverse_mass_normal, kt = g.inverse_mass_tangential;
  return {-m.normal_loss / (2.0 * kn) - lambda * m.t1 / kt + kn * m.t2 / (2.0 * kt * kt),
          -(1.0 - lambda) * m.t1 / kt + (kt - kn) * m.t2 / (2.0 * kt * kt)};
}

}  // namespace roughgas::kinetic_theory
