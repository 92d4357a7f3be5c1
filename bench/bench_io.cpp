// Reading measured data: a CSV of 10^4 to 10^6 rows (time, translational energy and its sigma, the
// particle collisions; 48 bytes a row) read by read_measured_data and averaged into the fit's 200
// bins (binned_for_fit), rows per second and the file's size. Figures are printed, not asserted.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "compare/measured_data.hpp"
#include "fit/observed.hpp"

using namespace roughgas;

namespace {

// A file of `rows` rows of a cooling gas in the folder of the benchmark's binary.
std::string data_file(long rows) {
  const std::string path = fmt::format("bench_io_{}.csv", rows);
  std::ofstream out(path);
  out << "# roughgas measured-data v1\n# N: 57\n# box: [0.3, 0.3, 0.4]\n# diameter: 0.035\n# mass: 0.0224\n"
         "# moment_of_inertia: 2.74e-6\n# observed_translational_dof: 2\n# observed_rotational_dof: 2\n"
         "# source: bench_io\ntime,translational_energy,translational_energy_sigma,collisions_particle\n";
  for (long i = 0; i < rows; ++i)
    out << fmt::format("{},{:.10g},{:.10g},{}\n", 1e-5 * i, 1e-3 / (1 + 1e-5 * i), 5e-5, i);
  return path;
}

void read_rows(benchmark::State& state, bool binned) {
  const long rows = state.range(0);
  const std::string path = data_file(rows);
  for (auto _ : state) {
    const compare::MeasuredData d = compare::read_measured_data(path);
    if (binned) benchmark::DoNotOptimize(fit::binned_for_fit(d));
    benchmark::DoNotOptimize(d);
  }
  std::ifstream in(path, std::ios::ate | std::ios::binary);
  state.counters["MB"] = static_cast<double>(in.tellg()) / 1e6;
  state.counters["rows_per_s"] =
      benchmark::Counter(static_cast<double>(rows), benchmark::Counter::kIsIterationInvariantRate);
  std::remove(path.c_str());
}

void BM_ReadMeasuredData(benchmark::State& state) { read_rows(state, false); }
void BM_ReadAndBinForFit(benchmark::State& state) { read_rows(state, true); }

}  // namespace

BENCHMARK(BM_ReadMeasuredData)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadAndBinForFit)->Arg(1000000)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
