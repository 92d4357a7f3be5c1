// The sensor-log format (docs/user/sensor-logs.md): a log read back equals the one written, bit
// for bit, in CSV and HDF5; each kind of malformed log is refused naming the file, the line, the
// field, the value and what is allowed.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <random>

#include "core/error.hpp"
#include "sensors/sensor_log.hpp"

using namespace roughgas;
using namespace roughgas::sensors;

namespace {

std::string temp_path(const std::string& name) { return std::string(ROUGHGAS_BINARY_DIR) + "/tests/" + name; }

// Values with every bit of the mantissa in use, so that a lost digit shows.
SensorLog random_log(int samples) {
  SensorLog log;
  log.header = {7, 0.0175, 0.035, 1600.0, 490.3325, "test log"};
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-600.0, 600.0);
  for (int k = 1; k <= samples; ++k) {
    log.time.push_back(k / 1600.0);
    log.acceleration.emplace_back(u(rng), u(rng) * 1e-7, u(rng));
    log.angular_velocity.emplace_back(u(rng) / 17, u(rng) / 3, 1e-300 * u(rng));
  }
  return log;
}

void expect_equal(const SensorLog& a, const SensorLog& b) {
  EXPECT_EQ(a.header.particle, b.header.particle);
  EXPECT_EQ(a.header.mass, b.header.mass);
  EXPECT_EQ(a.header.diameter, b.header.diameter);
  EXPECT_EQ(a.header.rate, b.header.rate);
  EXPECT_EQ(a.header.acceleration_range, b.header.acceleration_range);
  EXPECT_EQ(a.header.source, b.header.source);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.acceleration, b.acceleration);
  EXPECT_EQ(a.angular_velocity, b.angular_velocity);
}

constexpr const char* kHeader =
    "# roughgas sensor log\n# particle: 3\n# mass: 0.0175\n# diameter: 0.035\n# rate: 1000\n"
    "# units: s, m/s^2, rad/s\n";
constexpr const char* kColumns = "time,a_x,a_y,a_z,omega_x,omega_y,omega_z\n";
constexpr const char* kRows = "0.001,0,0,0,1,2,3\n0.002,0,0,0,1,2,3\n0.003,0,0,0,1,2,3\n";

// Reading `text` throws an InputError whose message holds each of `parts`. The file is the
// test's own: ctest runs the tests as processes side by side.
void expect_refused(const std::string& text, const std::vector<std::string>& parts) {
  const std::string path = temp_path(std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                                     "_malformed_sensor_log.csv");
  std::ofstream(path) << text;
  try {
    read_sensor_log(path);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " in " << e.what();
  }
  std::remove(path.c_str());
}

}  // namespace

TEST(SensorLog, CsvRoundTripIsBitExact) {
  const SensorLog log = random_log(500);
  const std::string path = temp_path("round_trip_sensor_log.csv");
  write_sensor_log(log, path, LogFormat::csv);
  expect_equal(read_sensor_log(path), log);
  std::remove(path.c_str());
}

TEST(SensorLog, Hdf5RoundTripIsBitExact) {
  const SensorLog log = random_log(500);
  const std::string path = temp_path("round_trip_sensor_log.h5");
  write_sensor_log(log, path, LogFormat::h5);
  expect_equal(read_sensor_log(path), log);
  std::remove(path.c_str());
}

TEST(SensorLog, AWellFormedLogReads) {
  const std::string path = temp_path("good_sensor_log.csv");
  std::ofstream(path) << kHeader << kColumns << kRows;
  const SensorLog log = read_sensor_log(path);
  EXPECT_EQ(log.header.particle, 3);
  EXPECT_EQ(log.time.size(), 3u);
  EXPECT_EQ(log.angular_velocity[2], Eigen::Vector3d(1, 2, 3));
  std::remove(path.c_str());
}

// A spreadsheet's UTF-8 byte-order mark before the first line is dropped, as in the other readers.
TEST(SensorLog, AByteOrderMarkIsDropped) {
  const std::string path = temp_path("bom_sensor_log.csv");
  std::ofstream(path) << "\xEF\xBB\xBF" << kHeader << kColumns << kRows;
  const SensorLog log = read_sensor_log(path);
  EXPECT_EQ(log.header.particle, 3);
  EXPECT_EQ(log.time.size(), 3u);
  std::remove(path.c_str());
}

TEST(SensorLog, RefusesAMissingColumn) {
  expect_refused(
      std::string(kHeader) + "time,a_x,a_y,a_z,omega_x,omega_y\n0.001,0,0,0,1,2\n",
      {"malformed_sensor_log.csv:7", "missing column 'omega_z'", "time,a_x,a_y,a_z,omega_x,omega_y,omega_z"});
}

TEST(SensorLog, RefusesATimeThatDoesNotIncrease) {
  expect_refused(std::string(kHeader) + kColumns + "0.001,0,0,0,1,2,3\n0.002,0,0,0,1,2,3\n0.0015,0,0,0,1,2,3\n",
                 {"malformed_sensor_log.csv:10", "time = '0.0015'", "allowed a time after the previous"});
}

TEST(SensorLog, RefusesARateThatDoesNotMatchTheHeader) {
  // 1 kHz in the header, samples 1.25 ms apart (800 Hz).
  expect_refused(std::string(kHeader) + kColumns + "0.00125,0,0,0,1,2,3\n0.0025,0,0,0,1,2,3\n",
                 {"malformed_sensor_log.csv:9", "time = '0.0025'", "rate = 1000 Hz", "allowed"});
}

TEST(SensorLog, RefusesANonNumber) {
  expect_refused(std::string(kHeader) + kColumns + "0.001,0,0,0,1,2,3\n0.002,0,abc,0,1,2,3\n",
                 {"malformed_sensor_log.csv:9", "a_y = 'abc'", "allowed a finite number"});
}

TEST(SensorLog, RefusesAMissingHeaderKey) {
  expect_refused(
      "# particle: 3\n# mass: 0.0175\n# diameter: 0.035\n# units: s, m/s^2, rad/s\n" + std::string(kColumns) + kRows,
      {"malformed_sensor_log.csv:5", "missing header key 'rate'", "particle, mass, diameter, rate, units"});
}

TEST(SensorLog, RefusesOtherUnits) {
  expect_refused("# particle: 3\n# mass: 0.0175\n# diameter: 0.035\n# rate: 1000\n# units: s, g, deg/s\n" +
                     std::string(kColumns) + kRows,
                 {"malformed_sensor_log.csv:5", "units = 's, g, deg/s'", "allowed 's, m/s^2, rad/s'"});
}

TEST(SensorLog, RefusesAnUnknownHeaderKey) {
  expect_refused(std::string(kHeader) + "# sample_rate: 1000\n" + kColumns + kRows,
                 {"malformed_sensor_log.csv:7", "header key = 'sample_rate'", "allowed one of particle, mass"});
}

TEST(SensorLog, RefusesANegativeMass) {
  expect_refused("# particle: 3\n# mass: -1\n# diameter: 0.035\n# rate: 1000\n# units: s, m/s^2, rad/s\n" +
                     std::string(kColumns) + kRows,
                 {"malformed_sensor_log.csv:2", "mass = '-1'", "allowed a number > 0 in kg"});
}

TEST(SensorLog, RefusesARowOfTheWrongLength) {
  expect_refused(std::string(kHeader) + kColumns + "0.001,0,0,0,1,2,3\n0.002,0,0,0,1,2\n",
                 {"malformed_sensor_log.csv:9", "row = '0.002,0,0,0,1,2'", "allowed 7 comma-separated fields"});
}
