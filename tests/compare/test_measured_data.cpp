// The measured-data reader: the shipped files, the HDF5 variant, and malformed files refused
// with the line and what was expected.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <fmt/format.h>

#include "compare/measured_data.hpp"
#include "compare/synthetic.hpp"
#include "edmd/engine.hpp"
#include "core/error.hpp"
#include "core/h5md.hpp"

using namespace roughgas;
using namespace roughgas::compare;

namespace {

const std::string kDir = ROUGHGAS_BINARY_DIR "/tests";

std::string write(const std::string& name, const std::string& text) {
  const std::string path = kDir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

const std::string kHeader =
    "# roughgas measured-data v1\n# N: 3\n# box: [0.3, 0.3, 0.4]\n# diameter: 0.035\n# mass: 0.0224\n"
    "# moment_of_inertia: 2.74e-6\n# observed_translational_dof: 2\n# observed_rotational_dof: 2\n"
    "# source: test\n";

std::string error_of(const std::string& name, const std::string& text) {
  try {
    read_measured_data(write(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MeasuredData, ShippedReconstructionsParse) {
  for (const char* name : {"drop57", "drop88"}) {
    const MeasuredData d = read_measured_data(std::string(ROUGHGAS_SOURCE_DIR) + "/data/measured/" + name + ".csv");
    EXPECT_EQ(d.particles, std::string(name) == "drop57" ? 57 : 88);
    EXPECT_EQ(d.time().size(), 19u);
    EXPECT_DOUBLE_EQ(d.time().back(), 4.5);
    EXPECT_EQ(d.observed_translational_dof, 2);
    EXPECT_EQ(d.translational_axes(), (std::vector<int>{0, 2}));
    EXPECT_NE(d.source.find("RECONSTRUCTED"), std::string::npos);
    for (const auto& c : measured_columns())  // the reconstruction gives no sigma for its counts
      EXPECT_EQ(d.has(c), c.find("collisions_") != 0 || c.find("_sigma") == std::string::npos) << c;
    // The reconstruction is the paper's fit: N_pp/N_wall = 3.65/2.15.
    EXPECT_NEAR(d["collisions_particle"].back() / d["collisions_wall"].back(), 3.65 / 2.15, 1e-3);
  }
}

TEST(MeasuredData, ColumnsMayBeAbsentButTime) {
  const MeasuredData d =
      read_measured_data(write("partial.csv", kHeader + "time,translational_energy\n0,1e-3\n1,5e-4\n"));
  EXPECT_TRUE(d.has("translational_energy"));
  EXPECT_FALSE(d.has("rotational_energy"));
  EXPECT_EQ(d.translational_axes(), (std::vector<int>{0, 1}));  // no observed_axes: the first ones
}

TEST(MeasuredData, HdfVariantReadsTheSameColumns) {
  const std::string path = kDir + "/measured.h5";
  {
    h5md::Writer w(path);
    w.write_string_attribute("/", "format", "roughgas measured-data v1");
    for (auto [k, v] : {std::pair{"N", "3"},
                        {"box", "[0.3, 0.3, 0.4]"},
                        {"diameter", "0.035"},
                        {"mass", "0.0224"},
                        {"moment_of_inertia", "2.74e-6"},
                        {"observed_translational_dof", "3"},
                        {"observed_rotational_dof", "3"},
                        {"source", "synthetic"}})
      w.write_string_attribute("/", k, v);
    w.write_dataset("/time", std::vector<double>{0.0, 1.0, 2.0});
    w.write_dataset("/translational_energy", std::vector<double>{3e-3, 2e-3, 1e-3});
    w.commit();
  }
  const MeasuredData d = read_measured_data(path);
  EXPECT_EQ(d.particles, 3);
  EXPECT_EQ(d["translational_energy"], (std::vector<double>{3e-3, 2e-3, 1e-3}));
  EXPECT_EQ(d.source, "synthetic");
}

// Data given as header keys and columns (the Python module's arrays) read as the file of the
// same rows is, and refused where the file would be.
TEST(MeasuredData, ColumnsGivenInMemoryAreTheFilesRows) {
  const std::string path = std::string(ROUGHGAS_SOURCE_DIR) + "/data/measured/drop57.csv";
  const MeasuredData file = read_measured_data(path);
  const MeasuredData given = measured_data("<arrays>", file.header, file.columns);
  EXPECT_EQ(given.columns, file.columns);
  EXPECT_EQ(given.particles, file.particles);
  EXPECT_EQ(given.box, file.box);
  EXPECT_EQ(given.observed_axes, file.observed_axes);
  EXPECT_EQ(given.translational_axes(), file.translational_axes());
  auto error_of_columns = [&](std::map<std::string, std::string> header,
                              std::map<std::string, std::vector<double>> columns) {
    try {
      measured_data("<arrays>", std::move(header), std::move(columns));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto columns = file.columns;
  columns["rotational_energy_sigma"][4] = -1.0;
  EXPECT_EQ(error_of_columns(file.header, columns),
            "<arrays> (row 4): rotational_energy_sigma = -1 is negative; expected a positive uncertainty");
  columns = file.columns;
  columns["time"].pop_back();
  EXPECT_EQ(error_of_columns(file.header, columns),
            "<arrays>: column 'collisions_particle' has 19 values where column 'time' has 18");
  columns = file.columns;
  columns["energy"] = file.time();
  EXPECT_NE(error_of_columns(file.header, columns).find("<arrays>: unknown column 'energy'; allowed columns: time"),
            std::string::npos);
  auto header = file.header;
  header.erase("box");
  EXPECT_NE(error_of_columns(header, file.columns).find("<arrays>: missing header key 'box'"), std::string::npos);
}

TEST(MeasuredData, MalformedFilesAreRefusedWithTheLine) {
  EXPECT_NE(error_of("a.csv", "time,translational_energy\n0,1\n")
                .find("a.csv:1: expected the first line '# roughgas measured-data v1'"),
            std::string::npos);
  const std::string no_mass =
      "# roughgas measured-data v1\n# N: 3\n# box: [0.3, 0.3, 0.4]\n# diameter: 0.035\n"
      "# moment_of_inertia: 2.74e-6\n# observed_translational_dof: 2\n"
      "# observed_rotational_dof: 2\n# source: test\ntime\n0\n";
  EXPECT_NE(error_of("b.csv", no_mass).find("missing header key 'mass'"), std::string::npos);
  EXPECT_NE(error_of("c.csv", kHeader + "time,translational_energy\n0,1e-3\n1,abc\n")
                .find("c.csv:12: column 'translational_energy': 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("d.csv", kHeader + "time,translational_energy\n0,1e-3\n2,9e-4\n1,8e-4\n")
                .find("d.csv:13: time = 1 does not increase"),
            std::string::npos);
  EXPECT_NE(error_of("e.csv", kHeader + "time,rotational_energy\n0,1e-3\n1,-2e-4\n")
                .find("e.csv:12: rotational_energy = -0.0002 is negative"),
            std::string::npos);
  EXPECT_NE(error_of("f.csv", kHeader + "time,energy\n0,1\n").find("unknown column 'energy'"), std::string::npos);
  EXPECT_NE(error_of("g.csv", kHeader + "time,translational_energy\n0\n")
                .find("g.csv:11: 1 cells where the column line has 2"),
            std::string::npos);
  EXPECT_NE(error_of("h.csv", kHeader + "translational_energy\n1e-3\n").find("lack 'time'"), std::string::npos);
  std::string fractional = kHeader;
  fractional.replace(fractional.find("# N: 3"), 6, "# N: 3.5");
  EXPECT_NE(error_of("i.csv", fractional + "time\n0\n").find("header 'N: 3.5' is not an integer"), std::string::npos);
  EXPECT_NE(error_of("j.csv", kHeader + "time,translational_energy,translational_energy_sigma\n0,1e-3,0\n")
                .find("translational_energy_sigma = 0 is zero"),
            std::string::npos);
  EXPECT_NE(error_of("k.csv", kHeader + "time,collisions_wall_sigma\n0,0.1\n")
                .find("column 'collisions_wall_sigma' without the column 'collisions_wall'"),
            std::string::npos);
}

TEST(MeasuredData, TimesStartAtZeroOrLater) {
  EXPECT_NE(error_of("neg.csv", kHeader + "time,translational_energy\n-1,1e-3\n1,5e-4\n")
                .find("neg.csv:11: time = -1 is negative; expected times >= 0 that strictly increase"),
            std::string::npos);
}

TEST(MeasuredData, CumulativeCountsNeverDecrease) {
  EXPECT_NE(error_of("dec.csv", kHeader + "time,collisions_particle\n0,0\n1,4\n2,3\n")
                .find("dec.csv:13: collisions_particle = 3 decreases (previous row: 4)"),
            std::string::npos);
}

TEST(MeasuredData, AByteOrderMarkIsDropped) {
  const MeasuredData d = read_measured_data(write("bom.csv", "\xEF\xBB\xBF" + kHeader + "time\n0\n1\n"));
  EXPECT_EQ(d.time().size(), 2u);
}

TEST(MeasuredData, DataOfAnotherGasIsRefusedNamingBothValues) {
  const MeasuredData d = read_measured_data(write("gas.csv", kHeader + "time\n0\n1\n"));
  Scenario s;
  s.source = "s.toml";
  s.particles.count = 3;
  s.box.size = Eigen::Vector3d(0.3, 0.3, 0.4);
  EXPECT_NO_THROW(check_same_gas(d, s));
  s.particles.count = 4;
  try {
    check_same_gas(d, s);
    ADD_FAILURE() << "another N accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("header N = 3, particles.count = 4 in 's.toml'"), std::string::npos);
  }
  s.particles.count = 3;
  s.box.size.z() = 0.5;
  EXPECT_THROW(check_same_gas(d, s), InputError);
}

// How long 10^6 rows take to read (printed; speed is measured, not asserted).
TEST(MeasuredData, AMillionRowsRead) {
  std::string text = kHeader + "time,translational_energy,translational_energy_sigma,collisions_particle\n";
  constexpr int kRows = 1000000;
  for (int i = 0; i < kRows; ++i) text += fmt::format("{},{:.10g},{:.10g},{}\n", 1e-3 * i, 1e-3 / (1 + i), 5e-5, i);
  const std::string path = write("million.csv", text);
  const auto start = std::chrono::steady_clock::now();
  const MeasuredData d = read_measured_data(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ figure   ] %d rows (%.0f MB) read in %.2f s\n", kRows, text.size() / 1e6, seconds);
  ASSERT_EQ(d.time().size(), static_cast<std::size_t>(kRows));
  EXPECT_EQ(d["collisions_particle"].back(), kRows - 1.0);
  std::remove(path.c_str());
}

// Beyond kMaxDataRows rows a file is refused (naming the bound) rather than read into memory.
TEST(MeasuredData, MoreRowsThanTheBoundAreRefused) {
  std::string text = kHeader + "time\n";
  text.reserve(text.size() + 9 * (kMaxDataRows + 1));
  for (std::size_t i = 0; i <= kMaxDataRows; ++i) text += fmt::format("{}\n", i);
  EXPECT_NE(error_of("rows.csv", text).find("more than 10000000 data rows; allowed at most 10000000"),
            std::string::npos);
  std::remove((kDir + "/rows.csv").c_str());
}

// Synthetic data from a particle ensemble: the file reads back, the ensemble mean is what the
// model gives (two EDMD realizations averaged by hand), sigma the standard error floored at 1 %,
// and the file names no effect.
TEST(MeasuredData, SynthesizedEnsembleReadsBackAndIsTheEnsembleMean) {
  Scenario s = load_scenario(
      std::string(ROUGHGAS_SOURCE_DIR) + "/data/scenarios/hidden_effect.toml",
      {"run.duration=1.0", "run.samples=5", "effects.velocity_dependent_restitution.dissipation_time=2e-4"});
  SyntheticOptions o;
  o.model = Model::edmd;
  o.realizations = 2;
  const MeasuredData d = synthesize(s, o);
  const std::string path = std::string(ROUGHGAS_BINARY_DIR) + "/synthetic_roundtrip.csv";
  write_measured_data(d, path);
  const MeasuredData back = read_measured_data(path);
  EXPECT_EQ(back.particles, 57);
  EXPECT_EQ(back.source.find("velocity_dependent"), std::string::npos);
  ASSERT_EQ(back.time().size(), 5u);
  const Series a = edmd::run(s, 0), b = edmd::run(s, 1);
  for (std::size_t i = 0; i < 5; ++i) {
    const double mean = 0.5 * (a.translational_energy[i] + b.translational_energy[i]);
    EXPECT_NEAR(back["translational_energy"][i], mean, 1e-9 * mean);
    const double se = std::abs(a.translational_energy[i] - b.translational_energy[i]) / 2.0;  // sd/sqrt(2) of two
    EXPECT_NEAR(back["translational_energy_sigma"][i], std::max(se, 0.01 * mean), 1e-9 * mean + 1e-9 * se);
    EXPECT_NEAR(back["collisions_particle"][i], 0.5 * (a.collisions_particle[i] + b.collisions_particle[i]), 1e-9);
    // The counts' sigma likewise, floored also by one collision of the ensemble (t = 0 has none).
    const double count_mean = 0.5 * (a.collisions_wall[i] + b.collisions_wall[i]);
    const double count_se = std::abs(a.collisions_wall[i] - b.collisions_wall[i]) / 2.0;
    EXPECT_NEAR(back["collisions_wall_sigma"][i], std::max({count_se, 0.01 * count_mean, 1.0 / (57 * 2)}), 1e-9);
  }
  o.realizations = 1;
  EXPECT_THROW(synthesize(s, o), InputError);
  std::remove(path.c_str());
}
