#include "core/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"

#ifndef ROUGHGAS_SOURCE_DIR
#error "ROUGHGAS_SOURCE_DIR must name the project root"
#endif

namespace roughgas {
namespace {

const std::string kDrop57 = std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop57.toml";
const std::string kDrop88 = std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/drop88.toml";

// The smallest complete scenario: only the required keys. Line numbers matter to the tests.
const std::string kMinimal =
    "[box]\n"                           // 1
    "size = [0.30, 0.30, 0.40]\n"       // 2
    "[particles]\n"                     // 3
    "count = 57\n"                      // 4
    "diameter = 0.035\n"                // 5
    "mass = 0.0224\n"                   // 6
    "moment_of_inertia = 2.74e-6\n"     // 7
    "[contact]\n"                       // 8
    "normal_restitution = 0.8\n"        // 9
    "[initial]\n"                       // 10
    "translational_energy = 0.94e-3\n"  // 11
    "rotational_energy = 0.58e-3\n"     // 12
    "[run]\n"                           // 13
    "duration = 10\n";                  // 14

// The message of the InputError that parsing throws, or a test failure if it parses.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {},
                     const std::string& source = "test.toml") {
  try {
    parse_scenario(text, source, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return {};
}

// Replaces the line `line` (1-based) of kMinimal.
std::string minimal_with_line(int line, const std::string& replacement) {
  std::string out;
  int n = 1;
  std::size_t start = 0;
  while (start < kMinimal.size()) {
    const std::size_t end = kMinimal.find('\n', start);
    out += (n == line ? replacement : kMinimal.substr(start, end - start)) + "\n";
    start = end + 1;
    ++n;
  }
  return out;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

void expect_same(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.box.size, b.box.size);
  EXPECT_EQ(a.box.boundary, b.box.boundary);
  EXPECT_EQ(a.particles.count, b.particles.count);
  EXPECT_EQ(a.particles.diameter, b.particles.diameter);
  EXPECT_EQ(a.particles.mass, b.particles.mass);
  EXPECT_EQ(a.particles.moment_of_inertia, b.particles.moment_of_inertia);
  for (const auto& [x, y] : {std::pair{&a.contact, &b.contact}, std::pair{&a.wall, &b.wall}}) {
    EXPECT_EQ(x->normal_restitution, y->normal_restitution);
    EXPECT_EQ(x->tangential, y->tangential);
    EXPECT_EQ(x->tangential_restitution, y->tangential_restitution);
    EXPECT_EQ(x->friction_coefficient, y->friction_coefficient);
    EXPECT_EQ(x->youngs_modulus, y->youngs_modulus);
    EXPECT_EQ(x->poisson_ratio, y->poisson_ratio);
  }
  EXPECT_EQ(a.initial.translational_energy, b.initial.translational_energy);
  EXPECT_EQ(a.initial.rotational_energy, b.initial.rotational_energy);
  EXPECT_EQ(a.initial.seed, b.initial.seed);
  EXPECT_EQ(a.initial.positions, b.initial.positions);
  EXPECT_EQ(a.run.duration, b.run.duration);
  EXPECT_EQ(a.run.samples, b.run.samples);
  EXPECT_EQ(a.run.spacing, b.run.spacing);
  EXPECT_EQ(a.run.first_sample, b.run.first_sample);
  EXPECT_EQ(a.run.realizations, b.run.realizations);
  EXPECT_EQ(a.output.snapshots, b.output.snapshots);
  EXPECT_EQ(a.output.histogram_times, b.output.histogram_times);
  EXPECT_EQ(a.output.histogram_bins, b.output.histogram_bins);
  EXPECT_EQ(a.output.collision_log, b.output.collision_log);
  EXPECT_EQ(a.edmd.collapse_time, b.edmd.collapse_time);
}

TEST(Scenario, ShippedDrop57) {
  const Scenario s = load_scenario(kDrop57);
  EXPECT_EQ(s.name, "drop57");
  EXPECT_EQ(s.source, kDrop57);
  EXPECT_EQ(s.box.size, Eigen::Vector3d(0.30, 0.30, 0.40));
  EXPECT_EQ(s.box.boundary, Boundary::walls);
  EXPECT_EQ(s.particles.count, 57);
  EXPECT_DOUBLE_EQ(s.particles.diameter, 0.035);
  EXPECT_DOUBLE_EQ(s.particles.mass, 0.0224);
  EXPECT_DOUBLE_EQ(s.particles.moment_of_inertia, 2.74e-6);
  EXPECT_NEAR(s.particles.reduced_inertia(), 0.399, 1e-3);
  EXPECT_DOUBLE_EQ(s.contact.normal_restitution, 0.8);
  EXPECT_EQ(s.contact.tangential, TangentialModel::coulomb);
  EXPECT_DOUBLE_EQ(s.contact.tangential_restitution, 0.4);
  EXPECT_DOUBLE_EQ(s.contact.friction_coefficient, 0.5);
  EXPECT_DOUBLE_EQ(s.contact.youngs_modulus, 50e6);
  EXPECT_DOUBLE_EQ(s.contact.poisson_ratio, 0.45);
  EXPECT_DOUBLE_EQ(s.wall.normal_restitution, 0.9);
  EXPECT_EQ(s.wall.tangential, TangentialModel::coulomb);
  EXPECT_DOUBLE_EQ(s.wall.tangential_restitution, 0.4);
  EXPECT_DOUBLE_EQ(s.wall.friction_coefficient, 0.5);
  EXPECT_DOUBLE_EQ(s.wall.youngs_modulus, 50e6);
  EXPECT_DOUBLE_EQ(s.wall.poisson_ratio, 0.45);
  EXPECT_DOUBLE_EQ(s.initial.translational_energy, 0.94e-3);
  EXPECT_DOUBLE_EQ(s.initial.rotational_energy / s.initial.translational_energy, 0.62);
  EXPECT_EQ(s.initial.seed, 1u);
  EXPECT_EQ(s.initial.positions, InitialPositions::random);
  EXPECT_DOUBLE_EQ(s.run.duration, 10.0);
  EXPECT_EQ(s.run.samples, 200);
  EXPECT_EQ(s.run.spacing, SampleSpacing::log);
  EXPECT_EQ(s.run.realizations, 4);
  EXPECT_EQ(s.output.histogram_times, (std::vector<double>{0.0, 1.0, 5.0}));
  // Theory notes §7: the centres reach 25632 cm^3 and 5273.5 cm^2; the paper quotes phi = 3.6 %.
  EXPECT_NEAR(accessible_volume(s), 0.265 * 0.265 * 0.365, 1e-15);
  EXPECT_NEAR(accessible_volume(s), 25632e-6, 0.5e-6);
  EXPECT_NEAR(accessible_area(s), 5273.5e-4, 1e-8);
  EXPECT_NEAR(packing_fraction(s), 0.0355, 1e-4);
}

TEST(Scenario, ShippedDrop88) {
  const Scenario s = load_scenario(kDrop88);
  EXPECT_EQ(s.name, "drop88");
  EXPECT_EQ(s.particles.count, 88);
  EXPECT_DOUBLE_EQ(s.initial.translational_energy, 0.67e-3);
  EXPECT_DOUBLE_EQ(s.initial.rotational_energy / s.initial.translational_energy, 0.62);
  EXPECT_NEAR(packing_fraction(s), 0.0549, 1e-4);
}

// The header's example: "dotted.key=value" overrides with a TOML value.
TEST(Scenario, HeaderExampleOverride) {
  const Scenario s = parse_scenario(kMinimal, "<string>", {"box.size=[1.2,1.2,1.2]"});
  EXPECT_EQ(s.box.size, Eigen::Vector3d(1.2, 1.2, 1.2));
  EXPECT_EQ(s.source, "<string>");
  EXPECT_NEAR(packing_fraction(s), 57 * (std::numbers::pi / 6) * std::pow(0.035, 3) / (1.2 * 1.2 * 1.2), 1e-15);
}

TEST(Scenario, DefaultsFillIn) {
  const Scenario s = parse_scenario(kMinimal, "dir/minimal.toml");
  EXPECT_EQ(s.name, "minimal");
  const Scenario defaults;
  EXPECT_EQ(s.box.boundary, Boundary::walls);
  EXPECT_EQ(s.contact.tangential, TangentialModel::constant);
  EXPECT_EQ(s.contact.tangential_restitution, defaults.contact.tangential_restitution);
  EXPECT_EQ(s.contact.friction_coefficient, 0.0);
  EXPECT_EQ(s.contact.youngs_modulus, defaults.contact.youngs_modulus);
  EXPECT_EQ(s.contact.poisson_ratio, defaults.contact.poisson_ratio);
  EXPECT_EQ(s.initial.seed, defaults.initial.seed);
  EXPECT_EQ(s.initial.positions, InitialPositions::random);
  EXPECT_EQ(s.run.duration, 10.0);  // an integer where a float is expected
  EXPECT_EQ(s.run.samples, defaults.run.samples);
  EXPECT_EQ(s.run.spacing, SampleSpacing::log);
  EXPECT_EQ(s.run.first_sample, 0.0);
  EXPECT_EQ(s.run.realizations, 1);
  EXPECT_EQ(s.output.snapshots, defaults.output.snapshots);
  EXPECT_TRUE(s.output.histogram_times.empty());
  EXPECT_EQ(s.output.histogram_bins, defaults.output.histogram_bins);
  EXPECT_TRUE(s.output.collision_log);
  EXPECT_LT(s.edmd.collapse_time, 0.0);
  // Every struct key is written out, so the resolved text documents what ran.
  for (const char* key : {"boundary", "tangential_restitution", "friction_coefficient", "youngs_modulus",
                          "poisson_ratio", "seed", "positions", "samples", "spacing", "first_sample", "realizations",
                          "snapshots", "histogram_times", "histogram_bins", "collision_log"})
    EXPECT_CONTAINS(s.resolved_toml, key);
  EXPECT_CONTAINS(s.resolved_toml, "[wall]");
}

TEST(Scenario, WallInheritsUnsetKeysFromContact) {
  const std::string doc = minimal_with_line(9,
                                            "normal_restitution = 0.8\ntangential = 'coulomb'\n"
                                            "tangential_restitution = 0.3\nfriction_coefficient = 0.4\n"
                                            "youngs_modulus = 2e7\npoisson_ratio = 0.3") +
                          "[wall]\nnormal_restitution = 0.9\nyoungs_modulus = 1e9\n";
  const Scenario s = parse_scenario(doc, "w.toml");
  EXPECT_DOUBLE_EQ(s.wall.normal_restitution, 0.9);
  EXPECT_DOUBLE_EQ(s.wall.youngs_modulus, 1e9);
  EXPECT_EQ(s.wall.tangential, TangentialModel::coulomb);
  EXPECT_DOUBLE_EQ(s.wall.tangential_restitution, 0.3);
  EXPECT_DOUBLE_EQ(s.wall.friction_coefficient, 0.4);
  EXPECT_DOUBLE_EQ(s.wall.poisson_ratio, 0.3);

  // Without a [wall] table the walls are made of the spheres' material.
  const Scenario same = parse_scenario(kMinimal, "m.toml", {"contact.normal_restitution=0.7"});
  EXPECT_DOUBLE_EQ(same.wall.normal_restitution, 0.7);
  EXPECT_EQ(same.wall.tangential, same.contact.tangential);
}

TEST(Scenario, Overrides) {
  const Scenario s =
      load_scenario(kDrop57, {"particles.count=4000", "box.boundary=periodic", "box.size=[1.2,1.2,1.2]"});
  EXPECT_EQ(s.particles.count, 4000);
  EXPECT_EQ(s.box.boundary, Boundary::periodic);
  EXPECT_EQ(s.box.size, Eigen::Vector3d(1.2, 1.2, 1.2));
  EXPECT_DOUBLE_EQ(accessible_volume(s), 1.2 * 1.2 * 1.2);
  EXPECT_EQ(accessible_area(s), 0.0);
  // Quoted strings, spaces around '=' and new intermediate tables.
  const Scenario t = load_scenario(
      kDrop57, {"box.boundary = \"periodic\"", "edmd.collapse_time=1e-4", "effects.air_drag_linear.viscosity=2e-5"});
  EXPECT_EQ(t.box.boundary, Boundary::periodic);
  EXPECT_DOUBLE_EQ(t.edmd.collapse_time, 1e-4);
  EXPECT_CONTAINS(t.resolved_toml, "air_drag_linear");
  ASSERT_NE(t.effect("air_drag_linear"), nullptr);
  EXPECT_DOUBLE_EQ((*t.effect("air_drag_linear"))["viscosity"], 2e-5);
  // The last override of a key wins.
  EXPECT_EQ(load_scenario(kDrop57, {"run.samples=10", "run.samples=20"}).run.samples, 20);
}

TEST(Scenario, OverrideOfWrongTypeIsRefused) {
  const std::string m = error_of(kMinimal, {"particles.count=57.5"});
  EXPECT_CONTAINS(m, "--set particles.count=57.5");
  EXPECT_CONTAINS(m, "particles.count = 57.5 has the wrong type: expected an integer");
  const std::string b = error_of(kMinimal, {"box.boundary=3"});
  EXPECT_CONTAINS(b, "box.boundary = 3 has the wrong type");
  const std::string w = error_of(kMinimal, {"box.size=big"});
  EXPECT_CONTAINS(w, "box.size = 'big' has the wrong type");
  const std::string r = error_of(kMinimal, {"contact.normal_restitution=1.3"});
  EXPECT_CONTAINS(r, "--set contact.normal_restitution=1.3");
  EXPECT_CONTAINS(r, "is out of range: allowed [0, 1]");
}

TEST(Scenario, MalformedOverrideIsRefused) {
  EXPECT_CONTAINS(error_of(kMinimal, {"particles.count"}), "particles.count");
  EXPECT_CONTAINS(error_of(kMinimal, {"=5"}), "=5");
  EXPECT_CONTAINS(error_of(kMinimal, {"particles..count=5"}), "empty component");
  EXPECT_CONTAINS(error_of(kMinimal, {"particles.count.x=5"}), "'particles.count' is not a table");
  EXPECT_CONTAINS(error_of(kMinimal, {"box.boundary=\"periodic"}), "not a valid TOML value");
}

TEST(Scenario, OverrideOfUnknownKeyIsRefusedLikeInAFile) {
  const std::string m = error_of(kMinimal, {"contact.normal_restitusion=0.5"});
  EXPECT_CONTAINS(m, "--set contact.normal_restitusion=0.5");
  EXPECT_CONTAINS(m, "unknown key 'contact.normal_restitusion'; did you mean 'normal_restitution'?");
  EXPECT_CONTAINS(error_of(kMinimal, {"partcles.count=5"}), "unknown key 'partcles'; did you mean 'particles'?");
}

TEST(Scenario, SyntaxErrorNamesLineAndColumn) {
  const std::string m = error_of(minimal_with_line(5, "diameter = = 0.035"), {}, "drop57.toml");
  EXPECT_CONTAINS(m, "drop57.toml:5:");
  EXPECT_CONTAINS(m, "TOML syntax error");
}

TEST(Scenario, OutOfRangeNamesFileLineKeyValueAndRange) {
  const std::string m = error_of(minimal_with_line(9, "normal_restitution = 1.3"), {}, "drop57.toml");
  EXPECT_EQ(m, "drop57.toml:9: contact.normal_restitution = 1.3 is out of range: allowed [0, 1]");
  const std::string d = error_of(minimal_with_line(5, "diameter = -0.035"));
  EXPECT_CONTAINS(d, "test.toml:5:");
  EXPECT_CONTAINS(d, "particles.diameter = -0.035");
  EXPECT_CONTAINS(d, "> 0");
  const std::string nu = error_of(kMinimal + "[wall]\npoisson_ratio = 0.5\n");
  EXPECT_CONTAINS(nu, "test.toml:16:");
  EXPECT_CONTAINS(nu, "wall.poisson_ratio = 0.5 is out of range: allowed (-1, 0.5)");
  const std::string s = error_of(kMinimal + "samples = 1\n");
  EXPECT_CONTAINS(s, "test.toml:15: run.samples = 1 is out of range: allowed [2, 1000000]");
  const std::string sz = error_of(minimal_with_line(2, "size = [0.3, 0.0, 0.4]"));
  EXPECT_CONTAINS(sz, "test.toml:2:");
  EXPECT_CONTAINS(sz, "box.size[1] = 0.0 is out of range");
  EXPECT_CONTAINS(error_of(minimal_with_line(2, "size = [0.3, 0.4]")), "box.size = [0.3, 0.4] has 2 elements");
  EXPECT_CONTAINS(error_of(minimal_with_line(4, "count = 0")), "test.toml:4: particles.count = 0 is out of range");
  EXPECT_CONTAINS(error_of(minimal_with_line(12, "rotational_energy = -1")),
                  "test.toml:12: initial.rotational_energy = -1 is out of range: allowed >= 0");
  EXPECT_CONTAINS(error_of(kMinimal + "first_sample = 10\n"), "test.toml:15: run.first_sample = 10");
  EXPECT_CONTAINS(error_of(kMinimal + "[edmd]\ncollapse_time = -1e-5\n"), "edmd.collapse_time = -1e-05");
  EXPECT_CONTAINS(error_of(kMinimal + "[initial.x]\n"), "unknown key 'initial.x'");
}

// The sizes a scenario may ask for are bounded (an output below about 300 MB) and the run finite.
TEST(Scenario, SizesAndDurationHaveStatedBounds) {
  EXPECT_CONTAINS(error_of(kMinimal + "samples = 2000000000\n"),
                  "test.toml:15: run.samples = 2000000000 is out of range: allowed [2, 1000000]");
  EXPECT_CONTAINS(error_of(kMinimal + "realizations = 100001\n"),
                  "run.realizations = 100001 is out of range: allowed [1, 100000]");
  EXPECT_CONTAINS(error_of(kMinimal + "[output]\nhistogram_bins = 100001\n"),
                  "output.histogram_bins = 100001 is out of range: allowed [1, 100000]");
  EXPECT_CONTAINS(error_of(minimal_with_line(14, "duration = inf")),
                  "test.toml:14: run.duration = inf is out of range: allowed > 0 and finite");
  // 9 numbers per sphere and snapshot: 57 spheres at 10^6 snapshots are 5.13e8, 400000 are 2.05e8.
  EXPECT_CONTAINS(error_of(kMinimal + "samples = 1000000\n[output]\nsnapshots = 1000000\n"),
                  "test.toml:17: output.snapshots = 1000000 of particles.count = 57 spheres (run.samples = 1000000) "
                  "hold 5.13e+08 numbers: allowed at most 2.5e+08 (2 GB)");
  EXPECT_NO_THROW(parse_scenario(kMinimal + "samples = 1000000\n[output]\nsnapshots = 400000\n", "test.toml"));
}

TEST(Scenario, WrongTypeNamesFileLineKeyValueAndType) {
  const std::string m = error_of(minimal_with_line(4, "count = 57.5"), {}, "drop57.toml");
  EXPECT_EQ(m, "drop57.toml:4: particles.count = 57.5 has the wrong type: expected an integer");
  EXPECT_CONTAINS(error_of(minimal_with_line(4, "count = 57.0")), "particles.count = 57.0 has the wrong type");
  const std::string e = error_of(minimal_with_line(9, "normal_restitution = '0.8'"));
  EXPECT_CONTAINS(e, "test.toml:9: contact.normal_restitution = '0.8' has the wrong type: expected a number");
  EXPECT_CONTAINS(error_of(kMinimal + "[output]\ncollision_log = 1\n"),
                  "test.toml:16: output.collision_log = 1 has the wrong type: expected a boolean");
  EXPECT_CONTAINS(error_of(kMinimal + "[output]\nhistogram_times = [0, 'a']\n"),
                  "output.histogram_times[1] = 'a' has the wrong type");
}

TEST(Scenario, BadChoiceListsTheAllowedValues) {
  const std::string m = error_of(kMinimal + "spacing = 'logarithmic'\n");
  EXPECT_CONTAINS(m, "test.toml:15: run.spacing = 'logarithmic' is not allowed: expected one of \"log\", \"linear\"");
  EXPECT_CONTAINS(error_of(kMinimal + "[contact]\n"), "test.toml:15:");  // a table defined twice
  EXPECT_CONTAINS(
      error_of(minimal_with_line(9, "normal_restitution = 0.8\ndamping = 'hertz'")),
      "contact.damping = 'hertz' is not allowed: expected one of \"constant_restitution\", \"viscoelastic\"");
}

TEST(Scenario, UnknownKeySuggestsTheClosestKey) {
  const std::string m = error_of(minimal_with_line(9, "normal_restitusion = 0.8"), {}, "drop57.toml");
  EXPECT_EQ(m, "drop57.toml:9: unknown key 'contact.normal_restitusion'; did you mean 'normal_restitution'?");
  const std::string far = error_of(kMinimal + "colour = 'red'\n");
  EXPECT_CONTAINS(far, "test.toml:15: unknown key 'run.colour'; allowed keys: 'duration', 'samples'");
  const std::string table = error_of(kMinimal + "[outptu]\nsnapshots = 3\n");
  EXPECT_CONTAINS(table, "test.toml:15: unknown key 'outptu'; did you mean 'output'?");
  EXPECT_CONTAINS(error_of("title = 'x'\n" + kMinimal), "test.toml:1: unknown key 'title'");
  // A one-letter key is within distance 3 of 'box', but that is no suggestion.
  EXPECT_CONTAINS(error_of("a = 1\n" + kMinimal), "test.toml:1: unknown key 'a'; allowed keys: 'box', 'particles'");
}

TEST(Scenario, MissingRequiredKeyIsNamed) {
  EXPECT_CONTAINS(error_of(minimal_with_line(6, "")), "test.toml:3: missing required key 'particles.mass'");
  EXPECT_CONTAINS(error_of(minimal_with_line(9, "")), "missing required key 'contact.normal_restitution'");
  EXPECT_CONTAINS(error_of(minimal_with_line(14, "")), "missing required key 'run.duration'");
  EXPECT_CONTAINS(error_of(minimal_with_line(1, "[boxx]")), "unknown key 'boxx'; did you mean 'box'?");
  EXPECT_CONTAINS(error_of(kMinimal.substr(kMinimal.find("[particles]"))),
                  "test.toml: missing required key 'box.size'");
  EXPECT_CONTAINS(error_of(kMinimal + "[particles.x]\n"), "test.toml:15: unknown key 'particles.x'");
}

TEST(Scenario, CoulombWithoutFrictionIsRefused) {
  const std::string m = error_of(minimal_with_line(9, "normal_restitution = 0.8\ntangential = 'coulomb'"));
  EXPECT_CONTAINS(m, "test.toml:10:");
  EXPECT_CONTAINS(m, "contact.friction_coefficient is required for the coulomb model");
  // A coulomb wall inherits mu from [contact]; when [contact] has none it is refused too.
  const std::string w = error_of(kMinimal + "[wall]\ntangential = 'coulomb'\n");
  EXPECT_CONTAINS(w, "wall.friction_coefficient is required for the coulomb model");
  const Scenario s = parse_scenario(
      minimal_with_line(9, "normal_restitution = 0.8\nfriction_coefficient = 0.2") + "[wall]\ntangential = 'coulomb'\n",
      "c.toml");
  EXPECT_EQ(s.wall.tangential, TangentialModel::coulomb);
  EXPECT_DOUBLE_EQ(s.wall.friction_coefficient, 0.2);
}

TEST(Scenario, PackingFractionTooHighIsRefused) {
  const std::string m = error_of(kMinimal, {"particles.count=4000"});
  EXPECT_CONTAINS(m, "--set particles.count=4000");
  EXPECT_CONTAINS(m, "particles.count = 4000");
  EXPECT_CONTAINS(m, "box.size = [0.3, 0.3, 0.4]");
  EXPECT_CONTAINS(m, "2.494");  // 4000 (pi/6) 0.035^3 / 0.036
  EXPECT_CONTAINS(m, "allowed < 0.6");
}

TEST(Scenario, BoxMustHoldTheSpheres) {
  const std::string m = error_of(minimal_with_line(2, "size = [0.3, 0.03, 0.4]"));
  EXPECT_CONTAINS(m, "test.toml:2: box.size = [0.3, 0.03, 0.4]: edge 1 (y) = 0.03 m must exceed particles.diameter");
  const std::string p = error_of(kMinimal, {"box.boundary=periodic", "box.size=[0.3,0.1,0.4]"});
  EXPECT_CONTAINS(p, "--set box.size=[0.3,0.1,0.4]");
  EXPECT_CONTAINS(p, "box.boundary = \"periodic\"");
  EXPECT_CONTAINS(p, "allowed >= 3 * particles.diameter");
}

TEST(Scenario, ReducedInertiaAboveOneIsRefused) {
  const std::string m = error_of(minimal_with_line(7, "moment_of_inertia = 1e-5"));
  EXPECT_CONTAINS(m, "test.toml:7: particles.moment_of_inertia = 1e-05");
  EXPECT_CONTAINS(m, "q = 4I/(m d^2) = 1.458");
  EXPECT_CONTAINS(m, "allowed q in (0, 1]");
}

TEST(Scenario, HistogramTimesWithinTheRun) {
  const std::string m = error_of(kMinimal + "[output]\nhistogram_times = [0, 1, 11]\n");
  EXPECT_CONTAINS(m, "test.toml:16: output.histogram_times[2] = 11 is out of range: allowed [0, 10]");
  // Shortening the run by --set re-checks the file's times.
  const std::string o = error_of(kMinimal + "[output]\nhistogram_times = [0, 5]\n", {"run.duration=2"});
  EXPECT_CONTAINS(o, "output.histogram_times[1] = 5 is out of range: allowed [0, 2]");
}

TEST(Scenario, LaterModelKeysAndTablesAreAccepted) {
  const std::string text =
      minimal_with_line(9,
                        "normal_restitution = 0.8\ndamping = 'viscoelastic'\n"
                        "rolling_friction = 0.01\ntwisting_friction = 0\n"
                        "tangential_stiffness_ratio = 0.8") +
      "[dem]\ntime_step_safety = 0.01\nsensor_particles = [0, 2]\n[effects.rolling_resistance]\ncoefficient = 0.01\n"
      "[effects.air_drag_linear]\n[data]\nfile = 'x.json'\n[theory]\n[compare]\n";
  const Scenario s = parse_scenario(text, "later.toml");
  EXPECT_CONTAINS(s.resolved_toml, "rolling_resistance");
  EXPECT_CONTAINS(s.resolved_toml, "time_step_safety");
  EXPECT_DOUBLE_EQ(s.dem.time_step_safety, 0.01);
  EXPECT_EQ(s.dem.sensor_particles, (std::vector<int>{0, 2}));
  EXPECT_EQ(s.contact.submodels.at("damping"), "viscoelastic");
  EXPECT_EQ(s.wall.submodels.at("damping"), "viscoelastic");  // inherited
  EXPECT_DOUBLE_EQ(s.contact.coefficients.at("rolling_friction"), 0.01);
  EXPECT_DOUBLE_EQ(s.contact.coefficients.at("tangential_stiffness_ratio"), 0.8);
  EXPECT_CONTAINS(s.resolved_toml, "damping = 'viscoelastic'");
  EXPECT_CONTAINS(error_of(minimal_with_line(9, "normal_restitution = 0.8\nrolling_friction = -0.1")),
                  "test.toml:10: contact.rolling_friction = -0.1 is out of range: allowed >= 0");
  EXPECT_CONTAINS(error_of(minimal_with_line(9, "normal_restitution = 0.8\ntangential_stiffness_ratio = 0")),
                  "contact.tangential_stiffness_ratio = 0 is out of range: allowed > 0");
  EXPECT_CONTAINS(error_of("effects = 3\n" + kMinimal),
                  "test.toml:1: effects = 3 has the wrong type: expected a table");
}

TEST(Scenario, EffectsAreCheckedAgainstTheLibrary) {
  const Scenario s = parse_scenario(kMinimal +
                                        "[effects.rolling_resistance]\ncoefficient = 0.02\n"
                                        "[effects.air_drag_quadratic]\n",
                                    "fx.toml");
  ASSERT_EQ(s.effects.size(), 2u);
  EXPECT_DOUBLE_EQ((*s.effect("rolling_resistance"))["coefficient"], 0.02);
  EXPECT_DOUBLE_EQ((*s.effect("air_drag_quadratic"))["drag_coefficient"], 0.5);  // the library's default
  EXPECT_EQ(s.effect("clustering"), nullptr);
  EXPECT_CONTAINS(error_of(kMinimal + "[effects.rolling_resistence]\n"),
                  "unknown key 'effects.rolling_resistence'; did you mean 'rolling_resistance'?");
  EXPECT_CONTAINS(error_of(kMinimal + "[effects.rolling_resistance]\nmu_r = 0.01\n"),
                  "unknown key 'effects.rolling_resistance.mu_r'; allowed keys: 'coefficient'");
  EXPECT_CONTAINS(error_of(kMinimal + "[effects.rolling_resistance]\ncoefficient = -1\n"),
                  "effects.rolling_resistance.coefficient = -1 is out of range: allowed [0, 1]");
  // Defaults are written out, so the resolved text says exactly what ran.
  const Scenario again = parse_scenario(s.resolved_toml, "again.toml");
  EXPECT_DOUBLE_EQ((*again.effect("air_drag_quadratic"))["moment_coefficient"], 0.35);
}

TEST(Scenario, ResolvedTomlRoundTrips) {
  for (const auto& [path, overrides] :
       {std::pair<std::string, std::vector<std::string>>{kDrop57, {}},
        {kDrop88, {"box.boundary=periodic", "edmd.collapse_time=2.5e-4", "run.first_sample=0.01"}},
        {kDrop57, {"contact.tangential=constant", "output.collision_log=false", "initial.seed=12345678901"}}}) {
    const Scenario a = load_scenario(path, overrides);
    const Scenario b = parse_scenario(a.resolved_toml, path);
    expect_same(a, b);
    EXPECT_EQ(b.resolved_toml, a.resolved_toml);
  }
  const Scenario m = parse_scenario(kMinimal, "m.toml");
  expect_same(m, parse_scenario(m.resolved_toml, "m.toml"));
}

TEST(Scenario, UnreadableFileIsAnInputError) {
  try {
    load_scenario("/nonexistent/drop57.toml");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "cannot read scenario file '/nonexistent/drop57.toml'");
  }
  EXPECT_THROW(load_scenario(ROUGHGAS_SOURCE_DIR), InputError);
}

}  // namespace
}  // namespace roughgas
