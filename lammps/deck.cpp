#include "lammps/deck.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <numbers>
#include <sstream>
#include <type_traits>
#include <variant>

#include "core/effects.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/hertz.hpp"
#include "core/initial_state.hpp"
#include "core/model.hpp"
#include "core/drive.hpp"
#include "core/species.hpp"
#include "dem/engine.hpp"
#include "dem/jitter.hpp"

namespace roughgas::lammps {

namespace {

using namespace roughgas::contact;
using dem::ContactModel;

// The spheres' moment of inertia LAMMPS's atom_style sphere gives them, (2/5) m R^2, may differ
// from the scenario's by this fraction at most.
constexpr double kInertiaTolerance = 0.01;
// The overlaps, as fractions of R*, at which a damping's ratio to LAMMPS's normal damping is
// read; they must agree to this relative tolerance for the ratio to be one coefficient.
constexpr double kProbeOverlaps[2] = {1e-4, 1e-2};
constexpr double kSameRatio = 1e-9;
// The rolling and twisting springs LAMMPS's sds models carry beside their dashpot, as a fraction of
// I/dt^2 (per R*^2 in rolling): stiff, so that a contact reaches its torque cap within a few
// steps as the DEM's dashpot-only torque does, and stable (a period of 20 steps). A weak spring
// leaves LAMMPS's capped torque near zero (measured with 29 Sep 2021).
constexpr double kTorqueSpring = 0.1;
// Samples of the touching spheres per contact time at the design speed.
constexpr int kContactSamples = 10;

std::string number(double v) { return fmt::format("{:.17g}", v); }

[[noreturn]] void refuse(const std::string& what, const std::string& allowed) {
  throw InputError(
      fmt::format("export {}: {}: LAMMPS cannot express it; allowed {}", model_name(Model::lammps), what, allowed));
}

// The ratio f(delta)/g(delta), one number at every overlap, or a refusal naming `what`.
template <class F, class G>
double constant_ratio(F f, G g, double effective_radius, const std::string& what) {
  double ratio[2];
  for (int k = 0; k < 2; ++k) {
    const double delta = kProbeOverlaps[k] * effective_radius;
    const double num = f(delta), den = g(delta);
    if (num == 0.0) {
      ratio[k] = 0.0;
      continue;
    }
    if (den == 0.0) refuse(what, "a damped normal law (normal_restitution < 1) beside a damped tangential law");
    ratio[k] = num / den;
  }
  if (std::abs(ratio[0] - ratio[1]) > kSameRatio * std::abs(ratio[0]))
    refuse(what,
           "a tangential damping that scales as LAMMPS's normal damping: damping = \"constant_restitution\", or "
           "\"viscoelastic\" with normal_model = \"hertz\"");
  return ratio[0];
}

// What LAMMPS is told of one contact type.
struct ContactText {
  const ContactModel& model;
  bool wall;
  double poisson;     // of the spheres' material, which LAMMPS's hertz/material reads
  double time_step;   // s
  std::string label;  // "[contact]" or "[wall]", for messages
};

// The normal law and its damping: pair_style granular's hertz/material takes the spheres' E and nu
// and mixes E* = E/(2(1 - nu^2)) for a pair; fix wall/gran (29 Sep 2021) computes E*_wall =
// E/(2(1 - nu)) from the E it is given (fix_wall_gran.cpp), so a wall of effective modulus E* is
// given E = 2(1 - nu) E*. Tsuji's dashpot alpha sqrt(m* F(delta)/delta) is the DEM's
// constant_restitution dashpot (core/contact/submodels/normal_hertz.hpp) for the same alpha;
// LAMMPS's viscoelastic damping eta a m* d(delta)/dt, a = sqrt(R* delta), is the DEM's
// (3/2) A K sqrt(delta) for eta = (3/2) A K/(sqrt(R*) m*).
std::string normal_text(const ContactText& c) {
  const ContactModel& m = c.model;
  struct NormalDamping {
    double coefficient;
    const char* model;
  };
  const NormalDamping damping = std::visit(
      [&](const auto& d) -> NormalDamping {
        if constexpr (std::is_same_v<std::decay_t<decltype(d)>, DampingConstantRestitution>) {
          if (d.alpha == 0.0) return {0.0, "velocity"};
          return {tsuji_coefficient(d.alpha, c.label + " normal_restitution"), "tsuji"};
        } else {
          return {d.dashpot / (std::sqrt(m.effective_radius) * m.effective_mass), "viscoelastic"};
        }
      },
      m.submodels.damping);
  return std::visit(
      [&](const auto& n) -> std::string {
        if constexpr (std::is_same_v<std::decay_t<decltype(n)>, NormalHertz>) {
          const double e_star = 0.75 * n.hertz_constant / std::sqrt(m.effective_radius), nu = c.poisson;
          const double modulus = (c.wall ? 2.0 * (1.0 - nu) : 2.0 * (1.0 - nu * nu)) * e_star;
          return fmt::format("hertz/material {} {} {} damping {}", number(modulus), number(damping.coefficient),
                             number(nu), damping.model);
        } else {
          return fmt::format("hooke {} {} damping {}", number(n.stiffness_constant), number(damping.coefficient),
                             damping.model);
        }
      },
      m.submodels.normal);
}

// LAMMPS's normal damping per unit approach rate at overlap delta, which its tangential damping
// multiplies: the DEM's own, where normal_text maps it exactly.
double normal_damping_rate(const ContactModel& m, double delta) {
  return std::visit([&](const auto& n, const auto& d) { return d.force(n, delta, 1.0); }, m.submodels.normal,
                    m.submodels.damping);
}

// The tangential law: the DEM's spring k_t = ratio k_n(delta) is Mindlin's k a with k = ratio
// k_n/a for a Hertz contact (k_n = 2 E* a) and linear_history's constant k_t for a linear one;
// its damping, tangential_damping times the normal damping's rate at k_n, and the viscous law's
// 2 tangential_damping sqrt(m* k_n) are LAMMPS's x_gamma,t times its normal damping
// (pair_granular.cpp: damp_tangential = x_gamma,t damp_normal_prefactor).
std::string tangential_text(const ContactText& c) {
  const ContactModel& m = c.model;
  const double r = m.effective_radius;
  return std::visit(
      [&](const auto& t, const auto& n, const auto& d) -> std::string {
        using T = std::decay_t<decltype(t)>;
        using N = std::decay_t<decltype(n)>;
        auto lammps_rate = [&](double delta) { return normal_damping_rate(m, delta); };
        const std::string what = c.label + " tangential_damping";
        if constexpr (std::is_same_v<T, TangentialSpring>) {
          auto rate = [&](double delta) { return t.damping_ratio * d.rate_at_stiffness(n.stiffness(delta)); };
          const double x = constant_ratio(rate, lammps_rate, r, what);
          if constexpr (std::is_same_v<N, NormalHertz>) {
            const double delta = kProbeOverlaps[1] * r;
            return fmt::format("tangential mindlin {} {} {}",
                               number(t.stiffness_ratio * n.stiffness(delta) / std::sqrt(r * delta)), number(x),
                               number(m.friction_coefficient));
          } else {
            return fmt::format("tangential linear_history {} {} {}", number(t.stiffness_ratio * n.stiffness(0.0)),
                               number(x), number(m.friction_coefficient));
          }
        } else {
          auto rate = [&](double delta) {
            return 2.0 * t.damping_ratio * std::sqrt(m.effective_mass * n.stiffness(delta));
          };
          return fmt::format("tangential linear_nohistory {} {}", number(constant_ratio(rate, lammps_rate, r, what)),
                             number(m.friction_coefficient));
        }
      },
      m.submodels.tangential, m.submodels.normal, m.submodels.damping);
}

// Rolling and twisting: the DEM's torques min(mu_r R* F_n, I w/dt) against the relative rolling w
// (core/contact/submodels/rolling_constant_torque.hpp) are LAMMPS's sds models with the dashpot
// I/(dt R*^2) on the rolling velocity R* w (I/dt on the twisting rate), capped at mu_r F_n (times
// R*: LAMMPS's torque is R* n x F_r), and the spring kTorqueSpring I/dt^2. The sliding disc's (3 pi/16) mu a F_n takes
// a = sqrt(R* delta) at the impulse-weighted mean of a Hertz impact at the reference speed, kappa a_max
// (core/hertz.hpp).
std::string torque_text(const ContactText& c, double reference_speed) {
  const ContactModel& m = c.model;
  const double r = m.effective_radius, cap = m.rotational_inertia / c.time_step;
  const double spring = kTorqueSpring * cap / c.time_step;
  std::string out;
  const auto& rolling = std::get<RollingConstantTorque>(m.submodels.rolling);
  if (rolling.coefficient > 0.0)
    out += fmt::format(" rolling sds {} {} {}", number(spring / (r * r)), number(cap / (r * r)),
                       number(rolling.coefficient));
  const auto& twisting = std::get<TwistingSlidingDisc>(m.submodels.twisting);
  if (twisting.coefficient > 0.0) {
    const double delta_max = m.impact_overlap(reference_speed);
    const double mean_radius = hertz_twist_factor() * std::sqrt(r * delta_max);
    out += fmt::format(" twisting sds {} {} {}", number(spring), number(cap),
                       number(3.0 * std::numbers::pi / 16.0 * twisting.coefficient * mean_radius));
  }
  return out;
}

std::string contact_text(const ContactText& c, double reference_speed) {
  return normal_text(c) + " " + tangential_text(c) + torque_text(c, reference_speed);
}

// The effects' DEM faces as fixes: Stokes drag F = -c v, M = -c_r w is fix langevin at zero
// temperature (no random force), whose friction m/damp on v comes with (10/3)(2/5) m R^2/damp =
// (4/3) R^2 m/damp on w (fix_langevin.cpp, omega yes): Stokes's own ratio c_r/c = (4/3) R^2; a
// steady field is fix gravity, a jittering one fix addforce m a of the jitter files' current
// line (jitter_table). Each effect is checked alone, so a refusal names it.
struct EffectFixes {
  std::string text;
  double jitter_rms = 0.0, jitter_time = 0.0;  // a jittering field's, m/s^2 and s; 0: none
};

EffectFixes effect_fixes(const Scenario& s) {
  EffectFixes out;
  const double r = s.particles.radius();
  for (const EffectSpec& e : s.effects) {
    const EffectInfo& info = *find_effect(e.name);
    if (!info.dem_setup) continue;
    DemSettings d;
    info.dem_setup(e, s, d);
    const std::string what = "effects." + e.name;
    if (d.quadratic_drag > 0.0 || d.quadratic_spin_drag > 0.0)
      refuse(what + " (drag -c |v| v, torque -c_r |w| w)",
             "effects whose DEM face LAMMPS has a fix for: linear drag (fix langevin at T = 0), "
             "residual_acceleration (fix gravity, fix addforce), contact sub-models");
    if (d.linear_drag > 0.0 || d.linear_spin_drag > 0.0) {
      if (std::abs(d.linear_spin_drag - 4.0 / 3.0 * r * r * d.linear_drag) > 1e-9 * d.linear_spin_drag)
        refuse(what + " (a spin drag other than (4/3) R^2 times the drag)", "Stokes's ratio of the two");
      if (!s.species.empty())
        refuse(fmt::format("{} with [species.{}] (fix langevin's friction m/damp follows each sphere's mass, the "
                           "drag's does not)",
                           what, s.species.front().name),
               "linear drag on one kind of sphere ([particles] alone)");
      out.text += fmt::format("fix drag all langevin 0.0 0.0 {} 1 omega yes  # {}: F = -c v, M = -(4/3) R^2 c w\n",
                              number(s.particles.mass / d.linear_drag), e.name);
    }
    if (!d.container_jitter || d.jitter_rms <= 0.0) continue;
    if (std::isinf(d.jitter_time)) {
      out.text += fmt::format("fix field all gravity {} vector 0 0 -1  # {}\n", number(d.jitter_rms), e.name);
      continue;
    }
    out.jitter_rms = d.jitter_rms;
    out.jitter_time = d.jitter_time;
    out.text += fmt::format("# {}: the DEM's Ornstein-Uhlenbeck draws, one mean per stretch of the run\n", e.name);
    for (int a = 0; a < 3; ++a)
      out.text += fmt::format("variable jitter_{0} file {1}\nvariable jitter_f{0} atom mass*v_jitter_{0}\n", "xyz"[a],
                              kJitterFiles[a]);
    out.text += "fix jitter all addforce v_jitter_fx v_jitter_fy v_jitter_fz\n";
  }
  return out;
}

// What a deck cannot hold of a scenario, refused before the deck is written: spheres that
// atom_style sphere does not make (solid, I = (2/5) m R^2, within kInertiaTolerance).
void check_expressible(const Scenario& s) {
  const double r = s.particles.radius();
  for (const ParticleKind& k : particle_kinds(s)) {
    const double sphere = 0.4 * k.body.mass * r * r;
    if (std::abs(k.body.moment_of_inertia / sphere - 1.0) <= kInertiaTolerance) continue;
    const std::string key = k.name == "particles" ? "particles" : "species." + k.name;
    refuse(fmt::format("{}.moment_of_inertia = {} kg m^2 (atom_style sphere has (2/5) m R^2 = {:.6g})", key,
                       k.body.moment_of_inertia, sphere),
           fmt::format("within {} % of (2/5) m R^2", 100 * kInertiaTolerance));
  }
}

std::string data_file(const Scenario& s, const ParticleState& st, std::uint64_t realization) {
  const double d = s.particles.diameter;
  const std::vector<ParticleKind> kinds = particle_kinds(s);
  const std::vector<std::uint8_t> kind = kind_of_particles(s);
  // Fixed boundaries hold the box's walls with a radius and the drive's stroke to spare (fix
  // wall/gran keeps the spheres in); a periodic box is the box itself.
  const double margin =
      s.box.boundary == Boundary::walls ? 0.5 * d + (s.drive.active() ? s.drive.amplitude : 0.0) : 0.0;
  std::ostringstream out;
  out << fmt::format("# {}: the initial state of realization {} (roughgas {})\n\n{} atoms\n{} atom types\n\n", s.source,
                     realization, ROUGHGAS_VERSION, st.position.size(), kinds.size());
  for (int a = 0; a < 3; ++a)
    out << fmt::format("{} {} {}lo {}hi\n", number(-margin), number(s.box.size[a] + margin), "xyz"[a], "xyz"[a]);
  out << "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < st.position.size(); ++i) {
    const Eigen::Vector3d& x = st.position[i];
    const double density = kinds[kind[i]].body.mass / (std::numbers::pi / 6.0 * d * d * d);
    out << fmt::format("{} {} {} {} {} {} {}\n", i + 1, kind[i] + 1, number(d), number(density), number(x[0]),
                       number(x[1]), number(x[2]));
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < st.position.size(); ++i) {
    const Eigen::Vector3d &v = st.velocity[i], &w = st.angular_velocity[i];
    out << fmt::format("{} {} {} {} {} {} {}\n", i + 1, number(v[0]), number(v[1]), number(v[2]), number(w[0]),
                       number(w[1]), number(w[2]));
  }
  return out.str();
}

// Commands due at a LAMMPS step, issued before the run from it (fixes made and unmade).
using Events = std::map<long, std::string>;

// The LAMMPS steps of the deck: LAMMPS's step first + n is the DEM's step n (first > 0 gives the
// driven walls' wiggles their phases at t = 0, walls_text).
struct Clock {
  long first = 0;  // LAMMPS's step of the DEM's t = 0
  long steps = 0;  // the DEM's steps of the run
  double dt = 0.0;
};

// LAMMPS's wiggle puts a plane of coordinate c at c + A - A cos(w tau), tau the time since the step
// its fix was made (fix_wall_gran.cpp, 29 Sep 2021): given c = rest - A that is the DEM's
// A sin(w (t - start) + phi) (core/drive.hpp) once w tau = w (t - start) + phi + pi/2. The lead,
// tau at the drive's start, in [0, period).
double wiggle_lead(const WallMotion& m) {
  const double lead = std::fmod(m.phase + 0.5 * std::numbers::pi, 2.0 * std::numbers::pi);
  return (lead < 0.0 ? lead + 2.0 * std::numbers::pi : lead) / m.angular_frequency;
}

// One fix wall/gran: one or both planes of an axis for one kind of sphere (a group), its plane
// driven by `motion` when that moves.
struct WallFix {
  std::string id, group, model;
  int axis = 0;
  int side = -1;  // 0: the plane at 0, 1: the plane at the box's edge, -1: both, at rest
  WallMotion motion;
};

// The fix's command with its plane standing at `displacement` from rest, or wiggling.
std::string wall_command(const Scenario& s, const WallFix& f, double displacement, bool wiggle) {
  const double edge = s.box.size[f.axis];
  std::string planes = "0.0 " + number(edge);
  if (f.side >= 0) {
    const double c = (f.side == 0 ? 0.0 : edge) + (wiggle ? -f.motion.amplitude : displacement);
    planes = f.side == 0 ? number(c) + " NULL" : "NULL " + number(c);
  }
  const std::string motion = wiggle ? fmt::format(" wiggle {} {} {}", "xyz"[f.axis], number(f.motion.amplitude),
                                                  number(2.0 * std::numbers::pi / f.motion.angular_frequency))
                                    : "";
  return fmt::format("fix {} {} wall/gran granular {} {}plane {}{} contacts\n", f.id, f.group, f.model, "xyz"[f.axis],
                     planes, motion);
}

// The walls' fixes: per kind of sphere and axis one of both planes at rest, or one per plane where
// a plane is driven.
std::vector<WallFix> wall_fixes(const Scenario& s, const std::vector<std::string>& models) {
  std::vector<WallFix> out;
  if (s.box.boundary == Boundary::periodic) return out;
  const std::array<WallMotion, 6> motion = wall_motions(s);
  for (std::size_t k = 0; k < models.size(); ++k) {
    const std::string group = models.size() == 1 ? "all" : fmt::format("kind{}", k + 1);
    const std::string suffix = models.size() == 1 ? "" : fmt::format("_kind{}", k + 1);
    for (int a = 0; a < 3; ++a) {
      if (!motion[2 * a].moves() && !motion[2 * a + 1].moves()) {
        out.push_back({fmt::format("wall_{}{}", "xyz"[a], suffix), group, models[k], a, -1, {}});
        continue;
      }
      for (int side = 0; side < 2; ++side)
        out.push_back({fmt::format("wall_{}{}{}", "xyz"[a], side == 0 ? "lo" : "hi", suffix), group, models[k], a, side,
                       motion[static_cast<std::size_t>(2 * a + side)]});
    }
  }
  return out;
}

// LAMMPS's step of t = 0: the longest lead of a wiggle that drives from t = 0.
long first_step(const std::vector<WallFix>& walls, double dt) {
  long first = 0;
  for (const WallFix& f : walls)
    if (f.motion.moves() && f.motion.start <= 0.0) first = std::max(first, std::lround(wiggle_lead(f.motion) / dt));
  return first;
}

// The walls at the start: a wiggle that drives from t = 0 made at the step first - lead, by
// reset_timestep (which keeps a fix's time origin), so that its phase at t = 0 is the DEM's; a
// later drive's walls standing where the DEM's wait (u(start)), its wiggles made at the start,
// where the fix's own phase must be the drive's (within half a step), or the drive is refused;
// after a drive's end the walls stand where they stopped. fix wall/gran of 29 Sep 2021 applies
// Tsuji's polynomial to its damping coefficient at each run's set-up (FixWallGran::init), so an
// event's run makes every wall's fix anew: each sees one set-up (its contacts' springs restart).
std::string walls_text(const Scenario& s, const std::vector<WallFix>& walls, const Clock& c, Events& events) {
  std::string out, wiggles;
  const DriveSpec& d = s.drive;
  const long start = d.start > 0.0 ? sample_step(d.start, c.dt) : 0;
  const long end = std::isfinite(d.end) ? sample_step(d.end, c.dt) : c.steps;
  for (const WallFix& f : walls) {
    if (!f.motion.moves()) {
      out += wall_command(s, f, 0.0, false);
      continue;
    }
    const long lead = std::lround(wiggle_lead(f.motion) / c.dt);
    if (start == 0) {
      wiggles += fmt::format("reset_timestep {}\n", c.first - lead) + wall_command(s, f, 0.0, true);
    } else {
      if (lead != 0 && lead != std::lround(2.0 * std::numbers::pi / f.motion.angular_frequency / c.dt))
        refuse(fmt::format("drive.phase = {} with drive.start = {} s (a wiggle made during the run starts from its "
                           "stroke's extreme)",
                           f.motion.phase, d.start),
               "drive.start = 0 with any phase, or a phase of -pi/2 (3 pi/2) with a later start");
      out += wall_command(s, f, f.motion.displacement(d.start), false);
    }
  }
  if (!wiggles.empty()) out += wiggles + fmt::format("reset_timestep {}\n", c.first);
  auto remake = [&](long step, bool driving) {
    if (step <= 0 || step >= c.steps) return;
    std::string& commands = events[c.first + step];
    for (const WallFix& f : walls) commands += "unfix " + f.id + "\n";
    for (const WallFix& f : walls)
      commands +=
          wall_command(s, f, f.motion.moves() ? f.motion.displacement(d.end) : 0.0, driving && f.motion.moves());
  };
  if (d.active()) {
    remake(start, true);
    remake(end, false);
  }
  return out;
}

// A jitter's stretch: LAMMPS holds one acceleration over kJitterStretches of its correlation
// time, the mean of the DEM's forces of the stretch's steps: `run every` (pre no) changes fix
// addforce's value from a stretch's first step after its start, and the DEM's force at step n
// holds the field drawn after it (dem::Simulation::compute_forces), a_(n+1). The sums of the
// forces over the stretches are then the DEM's, and the velocities at any step differ from the
// DEM's by at most dt/2 times the field's change within a stretch, not accumulating. Within a
// stretch of t_j/50 the DEM's field departs from the mean by a_rms sqrt(1/150) in rms (8 %),
// a_rms sqrt(2/150) at the stretch's ends (an Ornstein-Uhlenbeck field over t_j/50).
constexpr double kJitterStretches = 50.0;

struct Stretch {
  long begin, end;  // DEM steps
};

// The pieces that run between events, cut into stretches of k steps (the last of each shorter).
std::vector<Stretch> stretches(const Clock& c, const Events& events, long k) {
  std::vector<long> bounds{0};
  for (const auto& [step, commands] : events)
    if (step > c.first && step - c.first < c.steps) bounds.push_back(step - c.first);
  bounds.push_back(c.steps);
  std::vector<Stretch> out;
  for (std::size_t b = 0; b + 1 < bounds.size(); ++b)
    for (long s = bounds[b]; s < bounds[b + 1]; s += k) out.push_back({s, std::min(s + k, bounds[b + 1])});
  return out;
}

// The three jitter files: each stretch's mean of the DEM's draws (dem/jitter.hpp) of the seed.
std::vector<DeckFile> jitter_table(const EffectFixes& e, const std::vector<Stretch>& parts, double dt,
                                   std::uint64_t seed) {
  std::mt19937_64 rng = dem::jitter_generator(seed);
  Eigen::Vector3d field = dem::jitter_start(e.jitter_rms, rng);
  field = dem::jitter_step(field, e.jitter_rms, e.jitter_time, dt, rng);  // the force at step 0
  std::vector<DeckFile> out;
  for (int a = 0; a < 3; ++a) out.push_back({kJitterFiles[a], ""});
  for (const Stretch& p : parts) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (long n = p.begin + 1; n <= p.end; ++n)
      sum += field = dem::jitter_step(field, e.jitter_rms, e.jitter_time, dt, rng);
    for (int a = 0; a < 3; ++a) out[a].text += number(sum[a] / static_cast<double>(p.end - p.begin)) + "\n";
  }
  return out;
}

// The samples' steps in the order dump_modify every v_ reads them: it reads the next line at
// every set-up of a run or of run every's stretch (the first writes t = 0 with first yes) and
// after every sample it writes, a sample due at a set-up's step written by the run before; each
// read gets the first sample after its step, and one beyond the run's end once none is left. The
// samples are the Recorder's schedule on the DEM's clock (from run.origin), in LAMMPS's steps.
std::string sample_steps(const Scenario& s, const Clock& c, const std::vector<Stretch>& parts) {
  std::vector<long> samples;
  for (double t : sample_times(s.run)) {
    const long step = c.first + sample_step(time_origin(s) + t, c.dt);
    if (step > (samples.empty() ? c.first : samples.back())) samples.push_back(step);
  }
  std::vector<std::pair<long, int>> reads;  // (step, 0 for a sample written, 1 for a set-up)
  for (long step : samples) reads.push_back({step, 0});
  for (const Stretch& p : parts) reads.push_back({c.first + p.begin, 1});
  std::sort(reads.begin(), reads.end());
  std::string out;
  for (const auto& [step, kind] : reads) {
    const auto next = std::upper_bound(samples.begin(), samples.end(), step);
    out += fmt::format("{}\n", next == samples.end() ? 2 * (c.first + c.steps) + 1 : *next);
  }
  return out;
}

// The runs from the DEM's t = 0 to its end with the events between them, by run every over the
// jitter's stretches of k steps (k = 0: no jitter).
std::string runs_text(const Clock& c, const Events& events, long k) {
  std::string out;
  long at = c.first;
  auto run = [&](long until) {
    if (until <= at) return;
    out += k > 0 ? fmt::format("run {} pre no post no every {} \"next jitter_x jitter_y jitter_z\"\n", until - at, k)
                 : fmt::format("run {}\n", until - at);
    at = until;
  };
  for (const auto& [step, commands] : events) {
    if (step <= c.first || step >= c.first + c.steps) continue;
    run(step);
    out += commands;
  }
  run(c.first + c.steps);
  return out;
}

struct DeckParts {
  std::string pair, walls, effects, runs;
  std::vector<std::string> wall_ids;
};

std::string deck_text(const Scenario& s, const dem::Simulation& sim, const DeckParts& p, const Clock& c) {
  const double dt = sim.time_step();
  const int every = std::max(1, static_cast<int>(sim.statistics().contact_time / (kContactSamples * dt)));
  const std::size_t kinds = particle_kinds(s).size();
  std::string groups;
  for (std::size_t k = 0; kinds > 1 && k < kinds; ++k) groups += fmt::format("group kind{0} type {0}\n", k + 1);
  std::string out = fmt::format(
      "# {0}: {1} through LAMMPS (29 Sep 2021: fix wall/gran reads its modulus as that version does), written by "
      "roughgas {2} (export {3}).\n"
      "# The DEM's contact laws, initial state and time step; run it as: lmp -in {0}\n"
      "units si\natom_style sphere\natom_modify map array\nboundary {4}\nnewton off\ncomm_modify vel yes\n"
      "read_data {5}\n{6}\n"
      "# The DEM's contacts (core/contact/) in LAMMPS's granular sub-models, no limit_damping: the DEM's\n"
      "# normal force turns tensile before a damped contact ends, as LAMMPS's does without it.\n"
      "pair_style granular\n{7}{8}\n",
      kDeckFile, s.source, ROUGHGAS_VERSION, model_name(Model::lammps),
      s.box.boundary == Boundary::walls ? "f f f" : "p p p", kDataFile, groups, p.pair, p.walls);
  out += p.effects;
  out += fmt::format(
      "neighbor {} bin\nneigh_modify delay 0 every 1 check yes\nfix integrate all nve/sphere\ntimestep {}\n\n",
      number(s.dem.neighbour_skin * s.particles.diameter), number(dt));
  out += fmt::format(
      "# Every sphere at the samples' steps, and every {} steps the spheres touching a sphere or a wall.\n"
      "compute touching all contact/atom\n"
      "variable sample_steps file {}\nvariable next_sample equal next(sample_steps)\n"
      "dump samples all custom 1 {} id x y z vx vy vz omegax omegay omegaz\n"
      "dump_modify samples every v_next_sample first yes sort id format float %.17g\n",
      every, kSampleStepsFile, kSamplesFile);
  std::string contacts = "c_touching";
  for (const std::string& id : p.wall_ids) contacts += "+f_" + id + "[1]";
  out += fmt::format("variable contacts atom {}\n", contacts);
  out += fmt::format(
      "dump contacts all custom {} {} id x y z\ndump_modify contacts thresh v_contacts > 0 sort id format float "
      "%.17g\n\nthermo_style custom step time ke\nthermo {}\n{}",
      every, kContactsFile, std::max(1L, c.steps / 20), p.runs);
  return out;
}

// pair_coeff of every pair of kinds (atom types), one line for all when there is one kind.
std::string pair_text(const dem::Simulation& sim, std::size_t kinds, double nu, double dt, double reference) {
  if (kinds == 1)
    return "pair_coeff * * " + contact_text({sim.pair_model(), false, nu, dt, "[contact]"}, reference) + "\n";
  std::string out;
  for (std::size_t a = 0; a < kinds; ++a)
    for (std::size_t b = a; b < kinds; ++b)
      out += fmt::format("pair_coeff {} {} {}\n", a + 1, b + 1,
                         contact_text({sim.pair_model(a, b), false, nu, dt, "[contact]"}, reference));
  return out;
}

}  // namespace

double tsuji_alpha(double c) {
  return 1.2728 - 4.2783 * c + 11.087 * c * c - 22.348 * std::pow(c, 3) + 27.467 * std::pow(c, 4) -
         18.022 * std::pow(c, 5) + 4.8218 * std::pow(c, 6);
}

double tsuji_coefficient(double alpha, const std::string& what) {
  double lo = 0.0, hi = 1.0;
  if (!(alpha <= tsuji_alpha(lo) && alpha >= tsuji_alpha(hi)))
    refuse(fmt::format("{} with the dashpot factor {:.6g} (LAMMPS's damping tsuji reaches {:.6g} to {:.6g})", what,
                       alpha, tsuji_alpha(hi), tsuji_alpha(lo)),
           "a restitution whose dashpot factor lies in that range (about 0.114 to 0.9995 for a Hertz contact)");
  for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tsuji_alpha(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<DeckFile> export_deck(const Scenario& s, std::uint64_t realization) {
  return export_deck(s, initial_state(s, realization_seed(s.initial.seed, realization)), realization);
}

std::vector<DeckFile> export_deck(const Scenario& s, const ParticleState& state, std::uint64_t realization) {
  check_expressible(s);
  const std::uint64_t seed = realization_seed(s.initial.seed, realization);
  const dem::Simulation sim(s, state, seed);
  const double dt = sim.time_step();
  const double reference = std::sqrt(4.0 * s.initial.translational_energy / s.particles.mass);
  const double nu = s.contact.poisson_ratio;
  const std::size_t kinds = particle_kinds(s).size();
  std::vector<std::string> wall_models;
  for (std::size_t k = 0; k < kinds; ++k)
    wall_models.push_back(contact_text({sim.wall_model(k), true, nu, dt, "[wall]"}, reference));
  const std::vector<WallFix> walls = wall_fixes(s, wall_models);
  const Clock clock{first_step(walls, dt), std::lround(run_end_time(s) / dt), dt};
  Events events;
  DeckParts parts;
  parts.pair = pair_text(sim, kinds, nu, dt, reference);
  parts.walls = walls_text(s, walls, clock, events);
  for (const WallFix& f : walls) parts.wall_ids.push_back(f.id);
  const EffectFixes effects = effect_fixes(s);
  parts.effects = effects.text;
  const long stretch =
      effects.jitter_time > 0.0 ? std::max(1L, std::lround(effects.jitter_time / kJitterStretches / dt)) : 0;
  parts.runs = runs_text(clock, events, stretch);
  const std::vector<Stretch> pieces = stretches(clock, events, stretch > 0 ? stretch : clock.steps);
  std::vector<DeckFile> out = {
      {kDeckFile, deck_text(s, sim, parts, clock)},
      {kDataFile, data_file(s, state, realization)},
      {kSampleStepsFile, sample_steps(s, clock, pieces)},
      {kScenarioFile, s.resolved_toml},
      {kExportFile, fmt::format("realization {}\ntime_step {}\nfirst_step {}\n", realization, number(dt), clock.first)},
  };
  if (stretch > 0)
    for (DeckFile& f : jitter_table(effects, pieces, dt, seed)) out.push_back(std::move(f));
  return out;
}

void write_deck(const std::vector<DeckFile>& files, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(fmt::format("-o {}: cannot make the folder: {}", folder, ec.message()));
  for (const DeckFile& f : files) write_file((std::filesystem::path(folder) / f.name).string(), f.text);
}

}  // namespace roughgas::lammps
