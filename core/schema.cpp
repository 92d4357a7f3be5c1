#include "core/schema.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include "core/contact/composition.hpp"
#include "core/drive.hpp"
#include "core/error.hpp"
#include "core/scenario_reader.hpp"

namespace roughgas {

using namespace scenario_reader;

namespace {

constexpr UsedBy kAll{true, true, true};
constexpr UsedBy kParticleModels{false, true, true};
constexpr UsedBy kRigidBodies{true, true, false};  // the hard-sphere models: theory and EDMD
constexpr UsedBy kTheory{true, false, false};
constexpr UsedBy kEdmd{false, true, false};
constexpr UsedBy kDem{false, false, true};

// One key: its documentation and how it is read from, and written to, its table.
struct Field {
  ScenarioKey doc;
  std::string leaf;  // the key inside its table
  std::function<void(const Section&, Scenario&)> read = {};
  std::function<void(toml::table&, const Scenario&)> write = {};
  std::function<double&(Scenario&)> number = {};  // where a fit parameter is stored (null: not one)
  Range range = {};                               // a number key's allowed values (the fit's --fix is held to it)
};

struct Table {
  std::string name;
  std::vector<Field> fields;
  std::string description = {};                                    // one paragraph of the reference page
  std::function<void(Scenario&)> before = nullptr;                 // e.g. [wall] inherits [contact]
  std::function<void(const Section&, Scenario&)> after = nullptr;  // checks across its keys
  bool written_when_empty = true;  // the resolved TOML shows the table even when it writes no key
};

template <class T>
using Ref = std::function<T&(Scenario&)>;

std::string unit_suffix(const std::string& unit) { return unit.empty() || unit == "1" ? "" : ", " + unit; }

std::string number_text(const Range& r) {
  const std::string d = r.describe();
  return d.front() == '[' || d.front() == '(' ? "a number in " + d : "a number " + d;
}

enum class Need { optional, required };

Field number(std::string table, std::string leaf, std::string unit, Range range, UsedBy used, std::string meaning,
             Ref<double> ref, Need need = Need::optional, bool fit = false) {
  Scenario defaults;
  const std::string def = need == Need::required ? "required" : fmt_number(ref(defaults));
  const std::string what = number_text(range) + unit_suffix(unit);
  Field f{{table + "." + leaf, "number", unit, def, range.describe(), used, fit, std::move(meaning)}, leaf};
  f.read = [leaf, range, ref, need, what](const Section& t, Scenario& s) {
    const auto x = t.number(leaf, range);
    if (x)
      ref(s) = *x;
    else if (need == Need::required)
      t.missing(leaf, what);
  };
  f.write = [leaf, ref](toml::table& t, const Scenario& s) { t.insert_or_assign(leaf, ref(const_cast<Scenario&>(s))); };
  if (fit) f.number = ref;
  f.range = range;
  return f;
}

template <class I>
Field integer(std::string table, std::string leaf, std::int64_t lo, std::int64_t hi, UsedBy used, std::string meaning,
              Ref<I> ref, Need need = Need::optional) {
  Scenario defaults;
  const std::string allowed =
      hi == kIntMax || hi == kInt64Max ? fmt::format(">= {}", lo) : fmt::format("[{}, {}]", lo, hi);
  Field f{{table + "." + leaf, "integer", "", need == Need::required ? "required" : fmt::format("{}", ref(defaults)),
           allowed, used, false, std::move(meaning)},
          leaf};
  f.read = [leaf, lo, hi, ref, need, allowed](const Section& t, Scenario& s) {
    if (const auto x = t.integer(leaf, lo, hi))
      ref(s) = static_cast<I>(*x);
    else if (need == Need::required)
      t.missing(leaf, "an integer " + allowed);
  };
  f.write = [leaf, ref](toml::table& t, const Scenario& s) {
    t.insert_or_assign(leaf, static_cast<std::int64_t>(ref(const_cast<Scenario&>(s))));
  };
  return f;
}

Field boolean(std::string table, std::string leaf, UsedBy used, std::string meaning, Ref<bool> ref) {
  Scenario defaults;
  Field f{{table + "." + leaf, "boolean", "", ref(defaults) ? "true" : "false", "true, false", used, false,
           std::move(meaning)},
          leaf};
  f.read = [leaf, ref](const Section& t, Scenario& s) {
    if (const auto b = t.boolean(leaf)) ref(s) = *b;
  };
  f.write = [leaf, ref](toml::table& t, const Scenario& s) { t.insert_or_assign(leaf, ref(const_cast<Scenario&>(s))); };
  return f;
}

// A string key with a fixed set of values, stored as E.
template <class E>
Field choice(std::string table, std::string leaf, std::vector<std::pair<std::string_view, E>> options, UsedBy used,
             std::string meaning, Ref<E> ref) {
  Keys names;
  for (const auto& o : options) names.push_back(o.first);
  Scenario defaults;
  std::string def;
  for (const auto& o : options)
    if (o.second == ref(defaults)) def = fmt::format("\"{}\"", o.first);
  Field f{{table + "." + leaf, "string", "", def, join_quoted(names, '"'), used, false, std::move(meaning)}, leaf};
  f.read = [leaf, names, options, ref](const Section& t, Scenario& s) {
    if (const auto v = t.choice(leaf, names))
      for (const auto& o : options)
        if (o.first == *v) ref(s) = o.second;
  };
  f.write = [leaf, options, ref](toml::table& t, const Scenario& s) {
    for (const auto& o : options)
      if (o.second == ref(const_cast<Scenario&>(s))) t.insert_or_assign(leaf, std::string(o.first));
  };
  return f;
}

// An array of numbers whose allowed range and description may depend on keys read before it.
Field numbers(std::string table, std::string leaf, std::string unit, std::string allowed, UsedBy used,
              std::string meaning, Ref<std::vector<double>> ref, std::function<Range(const Scenario&)> range,
              std::function<std::string(const Scenario&)> what) {
  Scenario defaults;
  std::vector<std::string> def;
  for (double x : ref(defaults)) def.push_back(fmt_number(x));
  Field f{{table + "." + leaf, "array of numbers", unit, "[" + fmt::format("{}", fmt::join(def, ", ")) + "]", allowed,
           used, false, std::move(meaning)},
          leaf};
  f.read = [leaf, ref, range, what](const Section& t, Scenario& s) {
    if (auto v = t.numbers(leaf, range(s), 0, what(s))) ref(s) = std::move(*v);
  };
  f.write = [leaf, ref](toml::table& t, const Scenario& s) {
    toml::array a;
    for (double x : ref(const_cast<Scenario&>(s))) a.push_back(x);
    t.insert_or_assign(leaf, std::move(a));
  };
  return f;
}

Table box_table() {
  Field size{{"box.size", "array of 3 numbers", "m", "required", "> 0 each", kAll, false,
              "edge lengths along x, y, z (z is the drop axis)"},
             "size"};
  size.read = [](const Section& t, Scenario& s) {
    const auto v = t.required(t.numbers("size", positive(), 3, "an array of 3 numbers > 0 (m)"), "size",
                              "an array of 3 numbers > 0, m");
    s.box.size = Eigen::Vector3d(v[0], v[1], v[2]);
  };
  size.write = [](toml::table& t, const Scenario& s) {
    t.insert_or_assign("size", toml::array{s.box.size.x(), s.box.size.y(), s.box.size.z()});
  };
  return {"box",
          {std::move(size),
           choice<Boundary>("box", "boundary", {{"walls", Boundary::walls}, {"periodic", Boundary::periodic}}, kAll,
                            "hard walls, or periodic images (homogeneous cooling)",
                            [](Scenario& s) -> Boundary& { return s.box.boundary; })}};
}

Table particles_table() {
  Table t{"particles",
          {integer<int>(
               "particles", "count", 1, kIntMax, kAll, "number of spheres N",
               [](Scenario& s) -> int& { return s.particles.count; }, Need::required),
           number(
               "particles", "diameter", "m", positive(), kAll, "sphere diameter sigma",
               [](Scenario& s) -> double& { return s.particles.diameter; }, Need::required),
           number(
               "particles", "mass", "kg", positive(), kAll, "sphere mass m",
               [](Scenario& s) -> double& { return s.particles.mass; }, Need::required),
           number(
               "particles", "moment_of_inertia", "kg m^2", positive(), kAll,
               "I about a diameter; q = 4I/(m sigma^2) in (0, 1] (solid sphere 0.4, thin shell 2/3)",
               [](Scenario& s) -> double& { return s.particles.moment_of_inertia; }, Need::required)}};
  t.after = [](const Section& sec, Scenario& s) {
    if (const double q = s.particles.reduced_inertia(); !(q <= 1.0))
      sec.ctx->fail("particles.moment_of_inertia", sec.get("moment_of_inertia"),
                    fmt::format("particles.moment_of_inertia = {} gives a reduced moment of inertia q = 4I/(m d^2) = "
                                "{:.4g} with particles.mass = {} and particles.diameter = {}: allowed q in (0, 1] "
                                "(solid sphere 0.4, thin shell 2/3)",
                                fmt_number(s.particles.moment_of_inertia), q, fmt_number(s.particles.mass),
                                fmt_number(s.particles.diameter)));
  };
  return t;
}

// A soft-contact sub-model choice of `role`, stored by role key in the law.
Field submodel_field(const std::string& table, ContactLaw Scenario::*law, contact::Role role) {
  const contact::RoleInfo& info = contact::role_info(role);
  const std::string leaf(info.key);
  const std::vector<std::string_view> names = contact::names(role);
  Field f{{table + "." + leaf, "string", "", fmt::format("\"{}\"", names.front()), join_quoted(names, '"'), kDem, false,
           std::string(info.meaning) + " (DEM sub-model)"},
          leaf};
  f.read = [leaf, names, law](const Section& t, Scenario& s) {
    if (const auto v = t.choice(leaf, names)) (s.*law).submodels.at(leaf) = *v;
  };
  f.write = [leaf, law](toml::table& t, const Scenario& s) { t.insert_or_assign(leaf, (s.*law).submodels.at(leaf)); };
  return f;
}

// A sub-model coefficient; a NaN value (derived at set-up) is left out of the resolved TOML.
Field coefficient_field(const std::string& table, ContactLaw Scenario::*law, const contact::Coefficient& c,
                        const std::string& meaning) {
  const std::string leaf(c.key);
  const Range range{c.minimum, c.maximum, c.minimum_open, false};
  Field f{
      {table + "." + leaf, "number", std::string(c.unit),
       std::isnan(c.default_value) ? "derived" : fmt_number(c.default_value), range.describe(), kDem, false, meaning},
      leaf};
  f.read = [leaf, range, law](const Section& t, Scenario& s) {
    if (const auto x = t.number(leaf, range)) (s.*law).coefficients.at(leaf) = *x;
  };
  f.write = [leaf, law](toml::table& t, const Scenario& s) {
    if (const double x = (s.*law).coefficients.at(leaf); !std::isnan(x)) t.insert_or_assign(leaf, x);
  };
  return f;
}

// Every registered coefficient once; a key two sub-models share says what each makes of it.
std::vector<Field> coefficient_fields(const std::string& table, ContactLaw Scenario::*law) {
  std::vector<std::pair<contact::Coefficient, std::string>> unique;
  for (const auto& entry : contact::catalogue())
    for (const auto& c : entry.coefficients) {
      const std::string said = fmt::format("{} ({}): {}", entry.name, contact::role_info(entry.role).key, c.meaning);
      auto it = std::find_if(unique.begin(), unique.end(), [&](const auto& u) { return u.first.key == c.key; });
      if (it == unique.end())
        unique.push_back({c, said});
      else
        it->second += "; " + said;
    }
  std::vector<Field> out;
  for (const auto& [c, meaning] : unique) out.push_back(coefficient_field(table, law, c, meaning));
  return out;
}

// [contact] (sphere-sphere) or [wall] (sphere-wall, every key inherited from [contact]).
Table law_table(const std::string& name, ContactLaw Scenario::*law, bool inherits) {
  auto ref = [law](double ContactLaw::*member) {
    return [law, member](Scenario& s) -> double& { return (s.*law).*member; };
  };
  const Need restitution_need = inherits ? Need::optional : Need::required;
  Table t{name,
          {number(name, "normal_restitution", "1", closed(0.0, 1.0), kAll, "normal restitution e",
                  ref(&ContactLaw::normal_restitution), restitution_need, true),
           choice<TangentialModel>(name, "tangential",
                                   {{"constant", TangentialModel::constant}, {"coulomb", TangentialModel::coulomb}},
                                   kRigidBodies, "tangential law: constant beta, or Walton's Coulomb law",
                                   [law](Scenario& s) -> TangentialModel& { return (s.*law).tangential; }),
           number(name, "tangential_restitution", "1", closed(-1.0, 1.0), kRigidBodies,
                  "beta of the constant law, or the sticking beta_0 of the coulomb law",
                  ref(&ContactLaw::tangential_restitution), Need::optional, true),
           number(name, "friction_coefficient", "1", non_negative(), kAll,
                  "Coulomb friction mu; required by the coulomb law, the DEM's tangential limit",
                  ref(&ContactLaw::friction_coefficient), Need::optional, true),
           number(name, "youngs_modulus", "Pa", positive(), kAll,
                  "Young's modulus: the Hertz contact time (EDMD collapse protection, DEM stiffness)",
                  ref(&ContactLaw::youngs_modulus)),
           number(name, "poisson_ratio", "1", Range{-1.0, 0.5, true, true}, kAll, "Poisson ratio nu",
                  ref(&ContactLaw::poisson_ratio))}};
  for (const contact::RoleInfo& r : contact::kRoleKeys) t.fields.push_back(submodel_field(name, law, r.role));
  for (Field& f : coefficient_fields(name, law)) t.fields.push_back(std::move(f));
  if (inherits) {
    t.before = [law](Scenario& s) { s.*law = s.contact; };
    for (Field& f : t.fields) f.doc.default_value = "[contact]'s";
  }
  t.after = [law, inherits](const Section& sec, Scenario& s) {
    if ((s.*law).tangential != TangentialModel::coulomb) return;
    const bool given = sec.has("friction_coefficient") ||
                       (inherits && !given_keys_matching(s, {"contact.friction_coefficient"}).empty());
    if (given) return;
    const toml::node* t = sec.get("tangential");
    const std::string key = sec.dotted("friction_coefficient");
    const std::string msg =
        inherits ? fmt::format(
                       "{} is required for the coulomb model ({}.tangential = \"coulomb\"); [contact] gives "
                       "none to inherit",
                       key, sec.name)
                 : fmt::format("{} is required for the coulomb model ({}.tangential = \"coulomb\")", key, sec.name);
    sec.ctx->fail(t ? sec.dotted("tangential") : sec.name, t ? t : sec.table, msg);
  };
  return t;
}

Table initial_table() {
  return {"initial",
          {number(
               "initial", "translational_energy", "J", positive(), kAll,
               "translational kinetic energy per particle at t = 0, (1/N) sum m v^2/2",
               [](Scenario& s) -> double& { return s.initial.translational_energy; }, Need::required, true),
           number(
               "initial", "rotational_energy", "J", non_negative(), kAll,
               "rotational kinetic energy per particle at t = 0, (1/N) sum I w^2/2",
               [](Scenario& s) -> double& { return s.initial.rotational_energy; }, Need::required, true),
           integer<std::uint64_t>("initial", "seed", 0, kInt64Max, kParticleModels,
                                  "random seed of positions and velocities (realization r uses a seed derived from it)",
                                  [](Scenario& s) -> std::uint64_t& { return s.initial.seed; }),
           choice<InitialPositions>(
               "initial", "positions", {{"random", InitialPositions::random}, {"lattice", InitialPositions::lattice}},
               kParticleModels, "random placement, or a shuffled simple cubic lattice (dense systems)",
               [](Scenario& s) -> InitialPositions& { return s.initial.positions; })}};
}

Table run_table() {
  Field first = number("run", "first_sample", "s", Range{0.0, kInf, false, true}, kAll,
                       "first nonzero time of a log schedule; 0: duration/1000",
                       [](Scenario& s) -> double& { return s.run.first_sample; });
  first.doc.allowed = "[0, run.duration)";
  first.read = [](const Section& t, Scenario& s) {
    if (const auto x = t.number("first_sample", Range{0.0, s.run.duration, false, true})) s.run.first_sample = *x;
  };
  return {
      "run",
      {number(
           "run", "duration", "s", Range{0.0, kInf, true, true}, kAll, "simulated time",
           [](Scenario& s) -> double& { return s.run.duration; }, Need::required),
       integer<int>("run", "samples", 2, kMaxSamples, kAll,
                    "sample times, t = 0 included (10^6: about 300 MB of output per realization)",
                    [](Scenario& s) -> int& { return s.run.samples; }),
       choice<SampleSpacing>("run", "spacing", {{"log", SampleSpacing::log}, {"linear", SampleSpacing::linear}}, kAll,
                             "spacing of the sample times",
                             [](Scenario& s) -> SampleSpacing& { return s.run.spacing; }),
       std::move(first),
       integer<int>("run", "realizations", 1, kMaxRealizations, kAll, "independent realizations (particle models)",
                    [](Scenario& s) -> int& { return s.run.realizations; }),
       choice<TimeOrigin>("run", "origin", {{"start", TimeOrigin::start}, {"drive_end", TimeOrigin::drive_end}}, kAll,
                          "the samples' t = 0: the run's start, or drive.end (the cooling after a drive, "
                          "observed and counted from its start, as in the drop tower)",
                          [](Scenario& s) -> TimeOrigin& { return s.run.origin; })}};
}

Table output_table() {
  return {"output",
          {integer<int>("output", "snapshots", 0, kIntMax, kParticleModels,
                        "particle snapshots spread over the samples (first and last included)",
                        [](Scenario& s) -> int& { return s.output.snapshots; }),
           numbers(
               "output", "histogram_times", "s", "[0, run.duration] each", kParticleModels,
               "velocity and spin histograms at the samples nearest these times",
               [](Scenario& s) -> std::vector<double>& { return s.output.histogram_times; },
               [](const Scenario& s) { return closed(0.0, s.run.duration); },
               [](const Scenario& s) {
                 return fmt::format("an array of times in [0, run.duration = {}] s", fmt_number(s.run.duration));
               }),
           integer<int>("output", "histogram_bins", 1, kMaxHistogramBins, kParticleModels, "bins of each histogram",
                        [](Scenario& s) -> int& { return s.output.histogram_bins; }),
           boolean("output", "collision_log", kParticleModels, "every collision's time and partners",
                   [](Scenario& s) -> bool& { return s.output.collision_log; })}};
}

Table edmd_table() {
  const std::string edmd = model_name(Model::edmd);  // the model's own table
  Field collapse = number(edmd, "collapse_time", "s", non_negative(), kEdmd,
                          "TC-model time (Luding & McNamara 1998): a collision within it of either sphere's last is "
                          "elastic; default: the Hertz contact time of [contact] (e = 0: docs/user/models.md)",
                          [](Scenario& s) -> double& { return s.edmd.collapse_time; });
  collapse.doc.default_value = "derived";
  // A negative time ("use the Hertz time") has no spelling the schema accepts: the key is left out.
  collapse.write = [](toml::table& t, const Scenario& s) {
    if (s.edmd.collapse_time >= 0.0) t.insert_or_assign("collapse_time", s.edmd.collapse_time);
  };
  Field budget = integer<std::int64_t>(edmd, "max_events", 0, kInt64Max, kEdmd,
                                       "events a realization may take: past them it stops as a watchdog stops it "
                                       "(status 3, the samples so far); 0: no limit",
                                       [](Scenario& s) -> std::int64_t& { return s.edmd.max_events; });
  // Left out where unlimited: a checkpoint's scenario then reads as one written without the key.
  budget.write = [](toml::table& t, const Scenario& s) {
    if (s.edmd.max_events > 0) t.insert_or_assign("max_events", s.edmd.max_events);
  };
  return {edmd, {std::move(collapse), std::move(budget)}};
}

Table dem_table() {
  const std::string dem = model_name(Model::dem);  // the model's own table
  Field sensors{{dem + ".sensor_particles", "array of integers", "", "[]", "[0, particles.count - 1] each", kDem, false,
                 "particles carrying an embedded IMU (acceleration and spin in the body frame)"},
                "sensor_particles"};
  sensors.read = [](const Section& t, Scenario& s) {
    const auto ids = t.numbers("sensor_particles", closed(0.0, s.particles.count - 1.0), 0,
                               fmt::format("an array of particle indices in [0, {}]", s.particles.count - 1));
    if (!ids) return;
    for (std::size_t k = 0; k < ids->size(); ++k) {
      if ((*ids)[k] != std::floor((*ids)[k]))
        t.ctx->fail(
            "dem.sensor_particles", t.get("sensor_particles"),
            fmt::format("dem.sensor_particles[{}] = {} is not an integer particle index", k, fmt_number((*ids)[k])));
      s.dem.sensor_particles.push_back(static_cast<int>((*ids)[k]));
    }
  };
  sensors.write = [](toml::table& t, const Scenario& s) {
    toml::array a;
    for (int i : s.dem.sensor_particles) a.push_back(static_cast<std::int64_t>(i));
    t.insert_or_assign("sensor_particles", std::move(a));
  };
  Table t{dem,
          {number(dem, "time_step_safety", "1", Range{0.0, 0.5, true, false}, kDem,
                  "time step over the Hertz contact time at the largest impact speed",
                  [](Scenario& s) -> double& { return s.dem.time_step_safety; }),
           number(dem, "max_impact_speed", "m/s", non_negative(), kDem,
                  "largest impact speed the time step resolves; 0: twice the fastest contact point at t = 0",
                  [](Scenario& s) -> double& { return s.dem.max_impact_speed; }),
           number(dem, "neighbour_skin", "diameters", Range{0.0, 1.0, false, false}, kDem,
                  "shell of the Verlet neighbour list beyond contact; the list is rebuilt once a sphere has moved "
                  "half of it",
                  [](Scenario& s) -> double& { return s.dem.neighbour_skin; }),
           integer<int>(dem, "sort_interval", 0, kIntMax, kDem,
                        "steps between reorderings of the spheres in memory along the cell grid, from 4096 spheres "
                        "on (partners then lie near in memory); 0: never. A reordering changes the order of the "
                        "force sums, so a run differs from an unsorted one in its last bits",
                        [](Scenario& s) -> int& { return s.dem.sort_interval; }),
           std::move(sensors),
           number(dem, "sensor_rate", "Hz", positive(), kDem, "IMU sample rate",
                  [](Scenario& s) -> double& { return s.dem.sensor_rate; }),
           number(dem, "sensor_noise", "m/s^2", non_negative(), kDem,
                  "accelerometer white noise, rms per axis, of the sensor logs (docs/user/sensor-logs.md)",
                  [](Scenario& s) -> double& { return s.dem.sensor_noise; }),
           number(dem, "sensor_gyro_noise", "rad/s", non_negative(), kDem,
                  "gyroscope white noise, rms per axis, of the sensor logs",
                  [](Scenario& s) -> double& { return s.dem.sensor_gyro_noise; }),
           number(dem, "sensor_clip", "m/s^2", positive(), kDem,
                  "accelerometer full scale per axis of the sensor logs (50 g); readings beyond it are clipped",
                  [](Scenario& s) -> double& { return s.dem.sensor_clip; }),
           number(dem, "sensor_gyro_range", "rad/s", positive(), kDem,
                  "gyroscope full scale per axis of the sensor logs (2000 deg/s); readings beyond it are clipped",
                  [](Scenario& s) -> double& { return s.dem.sensor_gyro_range; }),
           number(dem, "sensor_bandwidth", "Hz", non_negative(), kDem,
                  "cutoff of the sensor logs' second-order Butterworth low-pass, below sensor_rate/2; 0: none "
                  "beyond the mean over each sample period",
                  [](Scenario& s) -> double& { return s.dem.sensor_bandwidth; })}};
  t.after = [](const Section& sec, Scenario& s) {
    if (s.dem.sensor_bandwidth > 0.0 && !(s.dem.sensor_bandwidth < 0.5 * s.dem.sensor_rate))
      sec.ctx->fail("dem.sensor_bandwidth", sec.get("sensor_bandwidth"),
                    fmt::format("dem.sensor_bandwidth = {} Hz with dem.sensor_rate = {} Hz: allowed 0 (no low-pass) "
                                "or below the Nyquist frequency sensor_rate/2 = {} Hz",
                                fmt_number(s.dem.sensor_bandwidth), fmt_number(s.dem.sensor_rate),
                                fmt_number(0.5 * s.dem.sensor_rate)));
  };
  return t;
}

Table data_table() {
  Field file{{"data.file", "string", "", "none", "a path", kAll, false,
              "measured data (CSV or HDF5) for compare: relative to the working directory, else to the scenario's "
              "folder or the first folder above it that holds it"},
             "file"};
  file.read = [](const Section& t, Scenario& s) {
    const toml::node* f = t.get("file");
    if (!f) return;
    if (!f->is_string()) t.wrong_type("file", *f, "a string (path of a measured-data CSV or HDF5 file)");
    s.data.file = f->as_string()->get();
  };
  file.write = [](toml::table& t, const Scenario& s) {
    if (!s.data.file.empty()) t.insert_or_assign("file", s.data.file);
  };
  Table t{"data", {std::move(file)}};
  t.written_when_empty = false;
  return t;
}

// compare.interval_window: [start, end] within the run; left out of the resolved TOML when not given.
Field interval_window_field() {
  Field f{{"compare.interval_window", "array of 2 numbers", "s", "the whole run", "0 <= start < end <= run.duration",
           kAll, false,
           "window of compare's collision intervals: both collisions of an interval lie in [start, end]; either key "
           "of the intervals adds their comparison with the theory (docs/user/outputs.md)"},
          "interval_window"};
  f.read = [](const Section& t, Scenario& s) {
    const auto w =
        t.numbers("interval_window", closed(0.0, s.run.duration), 2,
                  fmt::format("[start, end] in s, 0 <= start < end <= run.duration = {}", fmt_number(s.run.duration)));
    if (!w) return;
    if (!((*w)[0] < (*w)[1]))
      t.ctx->fail("compare.interval_window", t.get("interval_window"),
                  fmt::format("compare.interval_window = [{}, {}]: allowed a start before the end", fmt_number((*w)[0]),
                              fmt_number((*w)[1])));
    s.compare.interval_window = std::array<double, 2>{(*w)[0], (*w)[1]};
  };
  f.write = [](toml::table& t, const Scenario& s) {
    if (!s.compare.interval_window) return;
    t.insert_or_assign("interval_window",
                       toml::array{(*s.compare.interval_window)[0], (*s.compare.interval_window)[1]});
  };
  return f;
}

// compare.interval_particles; left out of the resolved TOML when not given.
Field interval_particles_field() {
  static const std::vector<std::pair<std::string_view, IntervalParticles>> options = {
      {"all", IntervalParticles::all}, {"sensors", IntervalParticles::sensors}};
  Field f{{"compare.interval_particles", "string", "", "\"all\"", "\"all\", \"sensors\"", kAll, false,
           "whose collision intervals compare collects: every particle's, or the sensor particles' "
           "(dem.sensor_particles and species with sensors = true)"},
          "interval_particles"};
  f.read = [](const Section& t, Scenario& s) {
    if (const auto v = t.choice("interval_particles", {"all", "sensors"}))
      for (const auto& [name, value] : options)
        if (name == *v) s.compare.interval_particles = value;
  };
  f.write = [](toml::table& t, const Scenario& s) {
    for (const auto& [name, value] : options)
      if (s.compare.interval_particles == value) t.insert_or_assign("interval_particles", std::string(name));
  };
  return f;
}

Table compare_table() {
  Field steady = number("compare", "steady_start", "s", non_negative(), kAll,
                        "start of the steady window of a drive that lasts the whole run (its end: the run's); "
                        "default: half of run.duration",
                        [](Scenario& s) -> double& { return s.compare.steady_start; });
  steady.doc.default_value = "run.duration / 2";
  steady.doc.allowed = "[0, run.duration)";
  steady.read = [](const Section& t, Scenario& s) {
    if (const auto x = t.number("steady_start", Range{0.0, s.run.duration, false, true})) s.compare.steady_start = *x;
  };
  // The default ("half of the run") has no spelling the schema accepts: the key is left out.
  steady.write = [](toml::table& t, const Scenario& s) {
    if (s.compare.steady_start >= 0.0) t.insert_or_assign("steady_start", s.compare.steady_start);
  };
  return {"compare",
          {numbers(
               "compare", "ratio_times", "s", ">= 0 each", kAll, "times at which compare reports E_R/E_T",
               [](Scenario& s) -> std::vector<double>& { return s.compare.ratio_times; },
               [](const Scenario&) { return non_negative(); }, [](const Scenario&) { return "an array of numbers"; }),
           std::move(steady), interval_window_field(), interval_particles_field()}};
}

Table theory_table() {
  const std::string theory = model_name(Model::theory);  // the model's own table
  return {theory,
          {boolean(theory, "box_corrections", kTheory,
                   "finite-box corrections of the collision rates (excluded volume at the walls, contact density)",
                   [](Scenario& s) -> bool& { return s.theory.box_corrections; }),
           number(theory, "relative_tolerance", "1", Range{0.0, 1e-2, true, false}, kTheory,
                  "error control of the ODE integration (GSL odeiv2)",
                  [](Scenario& s) -> double& { return s.theory.relative_tolerance; }),
           boolean(theory, "dem_contact_face", kTheory,
                   "coulomb laws with the DEM contact's measured beta(chi) in place of Walton's beta_0",
                   [](Scenario& s) -> bool& { return s.theory.dem_contact_face; })}};
}

// [drive]: which walls, and their common oscillation (core/drive.hpp).
Field drive_walls_field() {
  const std::string names = join_quoted(Keys(kWallNames.begin(), kWallNames.end()), '"');
  Field f{{"drive.walls", "array of strings", "", "[]", names, kAll, false,
           "the driven walls: x-, x+ (at x = 0 and x = box.size[0]), y-, y+, z-, z+"},
          "walls"};
  f.read = [names](const Section& t, Scenario& s) {
    const toml::node* n = t.get("walls");
    if (!n) return;
    const auto* a = n->as_array();
    if (!a) t.wrong_type("walls", *n, "an array of wall names");
    for (std::size_t k = 0; k < a->size(); ++k) {
      const auto* name = (*a)[k].as_string();
      const auto it = name ? std::find(kWallNames.begin(), kWallNames.end(), name->get()) : kWallNames.end();
      if (it == kWallNames.end())
        t.ctx->fail("drive.walls", &(*a)[k],
                    fmt::format("drive.walls[{}] = {} is not a wall: expected one of {}", k, render((*a)[k]), names));
      const int wall = static_cast<int>(it - kWallNames.begin());
      if (std::find(s.drive.walls.begin(), s.drive.walls.end(), wall) != s.drive.walls.end())
        t.ctx->fail("drive.walls", &(*a)[k], fmt::format("drive.walls names {} twice", render((*a)[k])));
      s.drive.walls.push_back(wall);
    }
  };
  f.write = [](toml::table& t, const Scenario& s) {
    toml::array a;
    for (int w : s.drive.walls) a.push_back(std::string(kWallNames[static_cast<std::size_t>(w)]));
    t.insert_or_assign("walls", std::move(a));
  };
  return f;
}

// A number for every driven wall, or an array of one per wall of drive.walls.
Field drive_phase_field() {
  Field f{{"drive.phase", "number or array of numbers", "rad", "0", "any number; an array: one per wall of drive.walls",
           kParticleModels, false,
           "phase phi of u(t) = A sin(2 pi f (t - start) + phi): one for every wall, or one each (the theory "
           "averages over it)"},
          "phase"};
  f.read = [](const Section& t, Scenario& s) {
    const toml::node* n = t.get("phase");
    if (!n) return;
    if (n->is_array()) {
      s.drive.phase = *t.numbers("phase", Range{}, 0, "a number, or an array of numbers (rad)");
      if (s.drive.phase.size() != s.drive.walls.size())
        t.ctx->fail("drive.phase", n,
                    fmt::format("drive.phase = {} has {} elements: expected one per wall of drive.walls ({})",
                                render(*n), s.drive.phase.size(), s.drive.walls.size()));
    } else {
      s.drive.phase = {*t.number("phase", Range{})};
    }
  };
  f.write = [](toml::table& t, const Scenario& s) {
    if (s.drive.phase.size() == 1) return t.insert_or_assign("phase", s.drive.phase[0]), void();
    toml::array a;
    for (double x : s.drive.phase) a.push_back(x);
    t.insert_or_assign("phase", std::move(a));
  };
  return f;
}

Table drive_table() {
  Table t{"drive",
          {drive_walls_field(),
           number("drive", "amplitude", "m", non_negative(), kAll, "amplitude A of the walls' oscillation",
                  [](Scenario& s) -> double& { return s.drive.amplitude; }),
           number("drive", "frequency", "Hz", non_negative(), kAll, "frequency f of the walls' oscillation",
                  [](Scenario& s) -> double& { return s.drive.frequency; }),
           drive_phase_field(),
           number("drive", "start", "s", non_negative(), kAll, "time the drive starts",
                  [](Scenario& s) -> double& { return s.drive.start; }),
           number("drive", "end", "s", positive(), kAll,
                  "time the drive stops (the walls stand where it leaves them); inf: never",
                  [](Scenario& s) -> double& { return s.drive.end; })}};
  t.after = [](const Section& sec, Scenario& s) {
    const DriveSpec& d = s.drive;
    if (s.run.origin == TimeOrigin::drive_end && !(d.active() && std::isfinite(d.end)))
      sec.ctx->fail("run.origin", nullptr,
                    "run.origin = \"drive_end\" needs a drive that ends: drive.walls and a finite drive.end");
    if (!d.active()) return;
    if (s.box.boundary == Boundary::periodic)
      sec.ctx->fail("drive.walls", sec.get("walls"), "drive.walls needs walls: box.boundary is \"periodic\"");
    for (const auto& [key, value] : {std::pair{"amplitude", d.amplitude}, std::pair{"frequency", d.frequency}})
      if (value <= 0.0)
        sec.ctx->fail(sec.dotted(key), sec.get(key),
                      fmt::format("drive.{} = {} with drive.walls given: allowed > 0", key, fmt_number(value)));
    if (!(d.end > d.start))
      sec.ctx->fail(
          "drive.end", sec.get("end"),
          fmt::format("drive.end = {} must come after drive.start = {}", fmt_number(d.end), fmt_number(d.start)));
    // The two walls of an axis, both driven towards each other, must leave the spheres room.
    for (int axis = 0; axis < 3; ++axis) {
      const auto driven = std::count_if(d.walls.begin(), d.walls.end(), [&](int w) { return w / 2 == axis; });
      const double room = 0.5 * (s.box.size[axis] - s.particles.diameter);
      if (static_cast<double>(driven) * d.amplitude >= room)
        sec.ctx->fail("drive.amplitude", sec.get("amplitude"),
                      fmt::format("drive.amplitude = {} m on {} wall(s) of axis {} would close the box: allowed "
                                  "< {} m there (half of box.size[{}] - particles.diameter, over the walls driven)",
                                  fmt_number(d.amplitude), driven, "xyz"[axis], fmt_number(room / driven), axis));
    }
  };
  t.written_when_empty = false;
  return t;
}

Table described(Table t, std::string description) {
  t.description = std::move(description);
  return t;
}

const std::vector<Table>& tables() {
  static const std::vector<Table> all = [] {
    std::vector<Table> t;
    t.push_back(described(box_table(),
                          "The container: a rectangular box with hard walls (the drop tower's cell) or "
                          "periodic images."));
    t.push_back(described(particles_table(), "Identical spheres."));
    t.push_back(described(law_table("contact", &Scenario::contact, false),
                          "The sphere-sphere contact law. The hard-sphere models (theory, EDMD) read the restitution "
                          "and the tangential law; the DEM reads the material, the friction and its soft-contact "
                          "sub-models (see \"Contact sub-models\" below)."));
    t.push_back(described(law_table("wall", &Scenario::wall, true),
                          "The sphere-wall contact law: the keys of [contact], each inherited from [contact] unless "
                          "given."));
    t.push_back(described(initial_table(),
                          "The initial state: Maxwellian velocities and spins of the given energies; "
                          "positions at random without overlap, or on a shuffled lattice."));
    t.push_back(described(run_table(), "The run schedule: the sample times and the number of realizations."));
    t.push_back(described(output_table(),
                          "What the particle models write beside the sampled observables "
                          "(docs/user/outputs.md)."));
    t.push_back(described(drive_table(),
                          "Walls driven along their normals, each at u(t) = A sin(2 pi f (t - start) + phi) over "
                          "[start, end] and at rest where the drive leaves it before and after."));
    t.push_back(described(edmd_table(), "Settings of the event-driven hard-sphere model."));
    t.push_back(described(
        dem_table(), "Settings of the soft-sphere model: its time step, its neighbour list and its embedded sensors."));
    t.push_back(described(data_table(),
                          "The measured data that `roughgas compare` and `roughgas fit` read "
                          "(docs/user/measured-data.md)."));
    t.push_back(described(compare_table(), "Settings of `roughgas compare`."));
    t.push_back(described(theory_table(), "Settings of the kinetic theory of the box (docs/user/models.md)."));
    return t;
  }();
  return all;
}

// The models that read a parameter of an effect: those with a face of it that reads it.
UsedBy effect_use(const EffectInfo& e, const EffectParameter& p) {
  return {p.used_by.theory, p.used_by.edmd && !e.edmd_face.empty(), p.used_by.dem && !e.dem_face.empty()};
}

std::vector<ScenarioKey> effect_keys() {
  std::vector<ScenarioKey> out;
  for (const EffectInfo& e : effect_library())
    for (const EffectParameter& p : e.parameters) {
      const Range range = closed(p.minimum, p.maximum);
      out.push_back({fmt::format("effects.{}.{}", e.name, p.name), "number", p.unit, fmt_number(p.default_value),
                     range.describe(), effect_use(e, p), true, p.meaning});
    }
  return out;
}

void read_effects(const Section& effects, Scenario& s) {
  Keys names;
  for (const auto& info : effect_library()) names.push_back(info.name);
  effects.check_keys(names);
  for (const auto& info : effect_library()) {
    const Section e = effects.sub(info.name);
    if (!e.table) continue;
    Keys parameter_names;
    for (const auto& p : info.parameters) parameter_names.push_back(p.name);
    e.check_keys(parameter_names);
    EffectSpec spec{info.name, {}};
    for (const auto& p : info.parameters)
      spec.parameters[p.name] = e.number(p.name, closed(p.minimum, p.maximum)).value_or(p.default_value);
    s.effects.push_back(std::move(spec));
  }
}

toml::table& ensure_table(toml::table& parent, std::string_view key) {
  toml::node* n = parent.get(key);
  if (!n) n = &parent.insert(key, toml::table{}).first->second;
  return *n->as_table();
}

const Keys kSpeciesKeys{"count", "mass", "moment_of_inertia", "wall_restitution", "sensors"};

std::vector<ScenarioKey> species_keys() {
  const std::string t = "species.NAME.";
  return {{t + "count", "integer", "", "required", "[1, particles.count - 1], all species together", kAll, false,
           "spheres of this species: the last indices of particles.count"},
          {t + "mass", "number", "kg", "required", "> 0", kAll, false, "its mass"},
          {t + "moment_of_inertia", "number", "kg m^2", "required", "> 0, q = 4I/(m sigma^2) in (0, 1]", kAll, false,
           "its moment of inertia about a diameter"},
          {t + "wall_restitution", "number", "1", "[wall]'s", "[0, 1]", kAll, false,
           "its normal restitution against the walls"},
          {t + "sensors", "boolean", "", "false", "true, false", kDem, false,
           "every sphere of it carries an IMU, as if listed in dem.sensor_particles"}};
}

SpeciesSpec read_one_species(const Section& t, const std::string& name, const Scenario& s) {
  t.check_keys(kSpeciesKeys);
  SpeciesSpec sp{name};
  const std::int64_t most = std::max(1, s.particles.count - 1);
  sp.count =
      static_cast<int>(t.required(t.integer("count", 1, most), "count", fmt::format("an integer in [1, {}]", most)));
  sp.mass = t.required(t.number("mass", positive()), "mass", "a number > 0, kg");
  sp.moment_of_inertia =
      t.required(t.number("moment_of_inertia", positive()), "moment_of_inertia", "a number > 0, kg m^2");
  sp.wall_restitution = t.number("wall_restitution", closed(0.0, 1.0)).value_or(sp.wall_restitution);
  sp.sensors = t.boolean("sensors").value_or(false);
  const double d = s.particles.diameter, q = 4.0 * sp.moment_of_inertia / (sp.mass * d * d);
  if (!(q <= 1.0))
    t.ctx->fail(t.dotted("moment_of_inertia"), t.get("moment_of_inertia"),
                fmt::format("{} = {} gives q = 4I/(m d^2) = {:.4g} with {}.mass = {} and particles.diameter = {}: "
                            "allowed q in (0, 1]",
                            t.dotted("moment_of_inertia"), fmt_number(sp.moment_of_inertia), q, t.name,
                            fmt_number(sp.mass), fmt_number(d)));
  return sp;
}

// [species.NAME] tables, in the order of their names (a TOML table keeps no other order).
void read_species(const Section& species, Scenario& s) {
  if (!species.table) return;
  int total = 0;
  for (const auto& [key, node] : *species.table) {
    const Section t = species.sub(key.str());
    s.species.push_back(read_one_species(t, std::string(key.str()), s));
    total += s.species.back().count;
    if (total >= s.particles.count || s.species.size() > 254)
      t.ctx->fail(t.dotted("count"), t.get("count"),
                  fmt::format("the species hold {} of particles.count = {} spheres in {} species: allowed at most {} "
                              "spheres (at least one of [particles] itself) in at most 254 species",
                              total, s.particles.count, s.species.size(), s.particles.count - 1));
  }
}

void write_species(toml::table& root, const Scenario& s) {
  for (const SpeciesSpec& sp : s.species) {
    toml::table t;
    t.insert_or_assign("count", static_cast<std::int64_t>(sp.count));
    t.insert_or_assign("mass", sp.mass);
    t.insert_or_assign("moment_of_inertia", sp.moment_of_inertia);
    if (!std::isnan(sp.wall_restitution)) t.insert_or_assign("wall_restitution", sp.wall_restitution);
    t.insert_or_assign("sensors", sp.sensors);
    ensure_table(root, "species").insert_or_assign(sp.name, std::move(t));
  }
}

const Field* find_field(std::string_view key) {
  for (const Table& t : tables())
    for (const Field& f : t.fields)
      if (f.doc.key == key) return &f;
  return nullptr;
}

std::string fit_keys_text() {
  std::vector<std::string> keys;
  for (const Table& t : tables())
    for (const Field& f : t.fields)
      if (f.number) keys.push_back(f.doc.key);
  return fmt::format("{}, effects.NAME.PARAM", fmt::join(keys, ", "));
}

}  // namespace

namespace scenario_reader {

void read_tables(const Section& root, Scenario& s) {
  Keys names;
  for (const Table& t : tables()) names.push_back(t.name);
  names.push_back("effects");
  names.push_back("species");
  root.check_keys(names);
  for (const Table& t : tables()) {
    const Section sec = root.sub(t.name);
    Keys leaves;
    for (const Field& f : t.fields) leaves.push_back(f.leaf);
    sec.check_keys(leaves);
    if (t.before) t.before(s);
    for (const Field& f : t.fields) f.read(sec, s);
    if (t.after) t.after(sec, s);
  }
  read_species(root.sub("species"), s);
  read_effects(root.sub("effects"), s);
}

void write_tables(toml::table& root, const Scenario& s) {
  for (const Table& t : tables()) {
    toml::table written;
    for (const Field& f : t.fields) f.write(written, s);
    if (written.empty() && !t.written_when_empty) continue;
    toml::table& table = ensure_table(root, t.name);
    for (auto&& [k, v] : written) table.insert_or_assign(k, std::move(v));
  }
  write_species(root, s);
  for (const auto& e : s.effects) {
    auto& table = ensure_table(ensure_table(root, "effects"), e.name);
    for (const auto& [k, v] : e.parameters) table.insert_or_assign(k, v);
  }
}

}  // namespace scenario_reader

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = [] {
    std::vector<ScenarioKey> out;
    for (const Table& t : tables())
      for (const Field& f : t.fields) out.push_back(f.doc);
    for (ScenarioKey& k : species_keys()) out.push_back(std::move(k));
    for (ScenarioKey& k : effect_keys()) out.push_back(std::move(k));
    return out;
  }();
  return keys;
}

std::vector<std::string> keys_unused_by(const Scenario& s, bool UsedBy::*model) {
  std::vector<std::string> unused;
  for (const ScenarioKey& k : scenario_keys())
    if (!(k.used_by.*model)) unused.push_back(k.key);
  return given_keys_matching(s, unused);
}

std::pair<std::string, std::string> effect_key(const std::string& key) {
  if (key.rfind("effects.", 0) != 0) return {};
  const auto dot = key.find('.', 8);
  return {key.substr(8, dot - 8), dot == std::string::npos ? std::string() : key.substr(dot + 1)};
}

double& fit_parameter(Scenario& s, const std::string& key) {
  if (const auto [name, param] = effect_key(key); !name.empty()) {
    for (auto& e : s.effects)
      if (e.name == name)
        if (auto it = e.parameters.find(param); it != e.parameters.end()) return it->second;
    throw InputError(fmt::format("--fix {}: no such parameter of an active effect", key));
  }
  if (const Field* f = find_field(key); f && f->number) return f->number(s);
  throw InputError(fmt::format("--fix {}: not a fit parameter; allowed {}", key, fit_keys_text()));
}

double parse_fit_value(const std::string& key, const std::string& text) {
  double value = 0.0;
  try {
    std::size_t used = 0;
    value = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument("trailing characters");
  } catch (const std::exception&) {
    throw InputError(fmt::format("--fix {0}={1}: '{1}' is not a number", key, text));
  }
  check_fit_value(key, value);
  return value;
}

void check_fit_value(const std::string& key, double value) {
  Range range;
  if (const auto [name, parameter] = effect_key(key); !name.empty()) {
    if (const EffectInfo* e = find_effect(name))
      for (const EffectParameter& p : e->parameters)
        if (p.name == parameter) range = closed(p.minimum, p.maximum);
  } else if (const Field* f = find_field(key); f && f->number) {
    range = f->range;
  }
  if (!range.contains(value))
    throw InputError(
        fmt::format("--fix {0}={1}: {0} = {1} is out of range: allowed {2}", key, fmt_number(value), range.describe()));
}

namespace {

std::string models_text(const UsedBy& u) {
  std::vector<std::string> m;
  if (u.theory) m.push_back(model_name(Model::theory));
  if (u.edmd) m.push_back(model_name(Model::edmd));
  if (u.dem) m.push_back(model_name(Model::dem));
  return m.empty() ? "none" : fmt::format("{}", fmt::join(m, ", "));
}

std::string key_rows(const std::vector<ScenarioKey>& keys, std::size_t prefix) {
  std::string out =
      "| key | type | unit | default | allowed | read by | fit | meaning |\n|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioKey& k : keys)
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} | {} |\n", k.key.substr(prefix), k.type, k.unit,
                       k.default_value, k.allowed, models_text(k.used_by), k.fit_may_free ? "yes" : "", k.meaning);
  return out;
}

std::string submodel_section() {
  std::string out =
      "## Contact sub-models (DEM)\n\nA soft contact is composed of one sub-model per role, chosen in [contact] and "
      "[wall] by the role's key; each is a type of `core/contact/submodels/` (docs/dev/adding-a-contact-submodel.md). "
      "Its coefficients are keys of the same tables (above).\n\n| role key | value | what it is | coefficients |\n"
      "|---|---|---|---|\n";
  for (const contact::RoleInfo& r : contact::kRoleKeys)
    for (const contact::CatalogueEntry& e : contact::catalogue()) {
      if (e.role != r.role) continue;
      std::vector<std::string> keys;
      for (const contact::Coefficient& c : e.coefficients) keys.push_back(fmt::format("`{}`", c.key));
      const bool first = e.name == contact::names(r.role).front();
      out += fmt::format("| `{}` | `\"{}\"`{} | {} | {} |\n", r.key, e.name, first ? " (default)" : "", e.summary,
                         keys.empty() ? "none" : fmt::format("{}", fmt::join(keys, ", ")));
    }
  return out;
}

std::string species_section() {
  return "## [species.NAME]\n\nFurther kinds of spheres in the gas, each a table named by the user (e.g. "
         "`[species.smart]` for the paper's Smart Particles). A species takes the last `count` indices of "
         "particles.count (species in the order of their names) and shares the diameter and the pair law "
         "[contact]; it has its own mass, moment of inertia and restitution at the walls. The kinetic theory, a "
         "theory of one species, is given the number-weighted mean sphere.\n\n" +
         key_rows(species_keys(), 8);
}

std::string effect_section() {
  std::string out =
      "## [effects.NAME]\n\nAn effect of the library is switched on by its table (an empty table takes every default), "
      "e.g. `[effects.rolling_resistance]` with `coefficient = 0.05`. Every parameter may be fixed or freed by "
      "`roughgas fit` when the effect is on. `roughgas fit --list-effects` prints each effect's faces.\n";
  for (const EffectInfo& e : effect_library()) {
    std::vector<ScenarioKey> keys;
    for (const ScenarioKey& k : scenario_keys())
      if (k.key.rfind("effects." + e.name + ".", 0) == 0) keys.push_back(k);
    out += fmt::format("\n### [effects.{}]\n\n{}. {}.\n\n", e.name, e.summary, e.citation);
    out += key_rows(keys, e.name.size() + 9);
  }
  return out;
}

}  // namespace

std::string scenario_reference() {
  std::string out =
      "# Scenario files\n\n<!-- Generated by `roughgas schema` from core/schema.cpp, core/contact/ and core/effects/; "
      "CI fails when this page differs from what the build prints. -->\n\n"
      "A scenario describes one experiment: the box, the spheres and their material, the contact laws with the "
      "particles and with the walls, the initial state, the sample schedule, the outputs and the settings of each "
      "model. It is a TOML file in SI units, and every model (kinetic theory, EDMD, DEM) reads the same file; "
      "`data/scenarios/drop57.toml` is a complete example. Unknown keys, wrong types and values out of range are "
      "refused with a message naming the file line, the key, the value and what is allowed (exit status 2). "
      "`--set key=value` overrides any key on the command line, the value read as TOML "
      "(`--set box.size=[1.2,1.2,1.2]`; a bare word is a string: `--set box.boundary=periodic`). Each model says on "
      "stderr which of the keys given it does not read (column \"read by\"). Column \"fit\" marks the keys "
      "`roughgas fit --fix KEY=VALUE` and `--free KEY` accept.\n";
  for (const Table& t : tables()) {
    std::vector<ScenarioKey> keys;
    for (const Field& f : t.fields) keys.push_back(f.doc);
    out += fmt::format("\n## [{}]\n\n{}\n\n", t.name, t.description) + key_rows(keys, t.name.size() + 1);
  }
  return out + "\n" + species_section() + "\n" + submodel_section() + "\n" + effect_section();
}

double fit_parameter(const Scenario& s, const std::string& key) { return fit_parameter(const_cast<Scenario&>(s), key); }

}  // namespace roughgas
