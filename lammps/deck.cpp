#include "lammps/deck.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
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
#include "dem/engine.hpp"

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
// steady field is fix gravity. Each effect is checked alone, so a refusal names it.
std::string effect_fixes(const Scenario& s) {
  std::string out;
  const double r = s.particles.radius();
  for (const EffectSpec& e : s.effects) {
    const EffectInfo& info = *find_effect(e.name);
    if (!info.dem_setup) continue;
    DemSettings d;
    info.dem_setup(e, s, d);
    const std::string what = "effects." + e.name;
    if (d.quadratic_drag > 0.0 || d.quadratic_spin_drag > 0.0)
      refuse(what + " (drag -c |v| v, torque -c_r |w| w)",
             "effects whose DEM face LAMMPS has a fix for: linear drag (fix langevin at T = 0), a steady "
             "residual_acceleration (fix gravity), contact sub-models");
    if (d.linear_drag > 0.0 || d.linear_spin_drag > 0.0) {
      if (std::abs(d.linear_spin_drag - 4.0 / 3.0 * r * r * d.linear_drag) > 1e-9 * d.linear_spin_drag)
        refuse(what + " (a spin drag other than (4/3) R^2 times the drag)", "Stokes's ratio of the two");
      out += fmt::format("fix drag all langevin 0.0 0.0 {} 1 omega yes  # {}: F = -c v, M = -(4/3) R^2 c w\n",
                         number(s.particles.mass / d.linear_drag), e.name);
    }
    if (d.container_jitter && d.jitter_rms > 0.0) {
      if (!std::isinf(d.jitter_time))
        refuse(fmt::format("{}.correlation_time = {} (the DEM's Ornstein-Uhlenbeck jitter, one draw per step)", what,
                           d.jitter_time),
               fmt::format("{}.correlation_time = inf (a steady field: fix gravity)", what));
      out += fmt::format("fix field all gravity {} vector 0 0 -1  # {}\n", number(d.jitter_rms), e.name);
    }
  }
  return out;
}

// What a deck cannot hold of a scenario, refused before the deck is written.
void check_expressible(const Scenario& s) {
  if (!s.species.empty())
    refuse(fmt::format("[species.{}] (spheres of another mass and wall restitution)", s.species.front().name),
           "one kind of sphere ([particles] alone)");
  if (s.drive.active()) refuse("[drive] (walls oscillating with their own phases and window)", "fixed walls");
  const ParticleSpec& p = s.particles;
  const double sphere = 0.4 * p.mass * p.radius() * p.radius();
  if (std::abs(p.moment_of_inertia / sphere - 1.0) > kInertiaTolerance)
    refuse(fmt::format("particles.moment_of_inertia = {} kg m^2 (atom_style sphere has (2/5) m R^2 = {:.6g})",
                       p.moment_of_inertia, sphere),
           fmt::format("within {} % of (2/5) m R^2", 100 * kInertiaTolerance));
}

std::string data_file(const Scenario& s, const ParticleState& st, std::uint64_t realization) {
  const double d = s.particles.diameter;
  const double density = s.particles.mass / (std::numbers::pi / 6.0 * d * d * d);
  // Fixed boundaries hold the box's walls with a radius to spare (fix wall/gran keeps the spheres
  // in); a periodic box is the box itself.
  const double margin = s.box.boundary == Boundary::walls ? 0.5 * d : 0.0;
  std::ostringstream out;
  out << fmt::format("# {}: the initial state of realization {} (roughgas {})\n\n{} atoms\n1 atom types\n\n", s.source,
                     realization, ROUGHGAS_VERSION, st.position.size());
  for (int a = 0; a < 3; ++a)
    out << fmt::format("{} {} {}lo {}hi\n", number(-margin), number(s.box.size[a] + margin), "xyz"[a], "xyz"[a]);
  out << "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < st.position.size(); ++i) {
    const Eigen::Vector3d& x = st.position[i];
    out << fmt::format("{} 1 {} {} {} {} {}\n", i + 1, number(d), number(density), number(x[0]), number(x[1]),
                       number(x[2]));
  }
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < st.position.size(); ++i) {
    const Eigen::Vector3d &v = st.velocity[i], &w = st.angular_velocity[i];
    out << fmt::format("{} {} {} {} {} {} {}\n", i + 1, number(v[0]), number(v[1]), number(v[2]), number(w[0]),
                       number(w[1]), number(w[2]));
  }
  return out.str();
}

// The step of each sample after t = 0 (the Recorder's schedule on the DEM's clock), and a last
// one beyond the run that ends LAMMPS's list of dump steps.
std::string sample_steps(const Scenario& s, double dt, long steps) {
  std::string out;
  long last = 0;
  for (double t : sample_times(s.run)) {
    const long step = sample_step(t, dt);
    if (step > last) out += fmt::format("{}\n", last = step);
  }
  return out + fmt::format("{}\n", 2 * steps + 1);
}

std::string walls_text(const Scenario& s, const std::string& wall_model) {
  if (s.box.boundary == Boundary::periodic) return "";
  std::string out;
  for (int a = 0; a < 3; ++a)
    out += fmt::format("fix wall_{0} all wall/gran granular {1} {0}plane 0.0 {2} contacts\n", "xyz"[a], wall_model,
                       number(s.box.size[a]));
  return out;
}

std::string deck_text(const Scenario& s, const dem::Simulation& sim, const std::string& pair, const std::string& wall,
                      long steps) {
  const double dt = sim.time_step();
  const bool walls = s.box.boundary == Boundary::walls;
  const int every = std::max(1, static_cast<int>(sim.statistics().contact_time / (kContactSamples * dt)));
  std::string out = fmt::format(
      "# {0}: {1} through LAMMPS (29 Sep 2021: fix wall/gran reads its modulus as that version does), written by "
      "roughgas {2} (export {3}).\n"
      "# The DEM's contact laws, initial state and time step; run it as: lmp -in {0}\n"
      "units si\natom_style sphere\natom_modify map array\nboundary {4}\nnewton off\ncomm_modify vel yes\n"
      "read_data {5}\n\n"
      "# The DEM's contacts (core/contact/) in LAMMPS's granular sub-models, no limit_damping: the DEM's\n"
      "# normal force turns tensile before a damped contact ends, as LAMMPS's does without it.\n"
      "pair_style granular\npair_coeff * * {6}\n{7}\n",
      kDeckFile, s.source, ROUGHGAS_VERSION, model_name(Model::lammps), walls ? "f f f" : "p p p", kDataFile, pair,
      walls_text(s, wall));
  out += effect_fixes(s);
  out += fmt::format(
      "neighbor {} bin\nneigh_modify delay 0 every 1 check yes\nfix integrate all nve/sphere\ntimestep {}\n\n"
      "# Every sphere at the samples' steps, and every {} steps the spheres touching a sphere or a wall.\n"
      "compute touching all contact/atom\n"
      "variable sample_steps file {}\nvariable next_sample equal next(sample_steps)\n"
      "dump samples all custom 1 {} id x y z vx vy vz omegax omegay omegaz\n"
      "dump_modify samples every v_next_sample first yes sort id format float %.17g\n",
      number(s.dem.neighbour_skin * s.particles.diameter), number(dt), every, kSampleStepsFile, kSamplesFile);
  out += fmt::format("variable contacts atom c_touching{}\n",
                     walls ? "+f_wall_x[1]+f_wall_y[1]+f_wall_z[1]" : std::string());
  out += fmt::format(
      "dump contacts all custom {} {} id x y z\ndump_modify contacts thresh v_contacts > 0 sort id format float "
      "%.17g\n\nthermo_style custom step time ke\nthermo {}\nrun {}\n",
      every, kContactsFile, std::max(1L, steps / 20), steps);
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
           "a restitution whose dashpot factor lies in that range (about 0.12 to 0.9999)");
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
  const dem::Simulation sim(s, state, realization_seed(s.initial.seed, realization));
  const double dt = sim.time_step();
  const long steps = std::lround(s.run.duration / dt);
  const double reference = std::sqrt(4.0 * s.initial.translational_energy / s.particles.mass);
  const double nu = s.contact.poisson_ratio;
  const std::string pair = contact_text({sim.pair_model(), false, nu, dt, "[contact]"}, reference);
  const std::string wall = contact_text({sim.wall_model(), true, nu, dt, "[wall]"}, reference);
  return {
      {kDeckFile, deck_text(s, sim, pair, wall, steps)},
      {kDataFile, data_file(s, state, realization)},
      {kSampleStepsFile, sample_steps(s, dt, steps)},
      {kScenarioFile, s.resolved_toml},
      {kExportFile, fmt::format("realization {}\ntime_step {}\n", realization, number(dt))},
  };
}

void write_deck(const std::vector<DeckFile>& files, const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError(fmt::format("-o {}: cannot make the folder: {}", folder, ec.message()));
  for (const DeckFile& f : files) write_file((std::filesystem::path(folder) / f.name).string(), f.text);
}

}  // namespace roughgas::lammps
