#pragma once
// Small helpers shared by the test files: scenarios from TOML text, a least-squares line,
// readable names of parameterized cases and a walk over the library's sources.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.hpp"

namespace roughgas::testing {

inline Scenario scenario_from(const std::string& toml, const std::vector<std::string>& overrides = {}) {
  return parse_scenario(toml, "test.toml", overrides);
}

// A parameterized case's name from its parameters in hundredths, "e80_betam50" for e = 0.8,
// beta = -0.5 (gtest names allow letters, digits and underscores only).
inline std::string case_name(std::initializer_list<std::pair<const char*, double>> parameters) {
  std::string name;
  for (const auto& [key, value] : parameters) {
    if (!name.empty()) name += "_";
    const long hundredths = std::lround(100 * value);
    name += std::string(key) + (hundredths < 0 ? "m" : "") + std::to_string(std::labs(hundredths));
  }
  return name;
}

struct Line {
  double intercept, slope;
};
inline Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {(sy - slope * sx) / n, slope};
}

// The paper's rubber spheres as a [particles] table (d = 3.5 cm, m = 22.4 g, I = 27.4 g cm^2).
inline std::string rubber_spheres(int count) {
  return "[particles]\ncount = " + std::to_string(count) +
         "\ndiameter = 0.035\nmass = 0.0224\nmoment_of_inertia = 2.74e-6\n";
}

// Haff's law E = E0/(1 + t/tau)^2 fitted over t in [t_min, t_max] as the straight line
// sqrt(E(0)/E(t)) = c (1 + t/tau): tau = intercept/slope, E0 free through c. Not the
// comparison's compare::fit_haff (nonlinear least squares weighted by the ensemble's sigmas): the
// physics tests state their tolerances for this closed-form estimate, which needs no sigmas.
struct HaffLine {
  double initial_energy, tau;
};
inline HaffLine haff_line(const std::vector<double>& time, const std::vector<double>& energy, double t_min,
                          double t_max) {
  std::vector<double> t, y;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] >= t_min && time[i] <= t_max) {
      t.push_back(time[i]);
      y.push_back(std::sqrt(energy.front() / energy[i]));
    }
  const Line line = fit_line(t, y);
  return {energy.front() / (line.intercept * line.intercept), line.intercept / line.slope};
}

// Calls `visit` with the path below the source root (e.g. "fit/diagnosis.cpp") and the text of
// every C++ and Python source of the libraries, the command line and the benchmarks; returns
// how many it read.
inline int for_each_source(const std::function<void(const std::string& file, const std::string& text)>& visit) {
  namespace fs = std::filesystem;
  const fs::path root = ROUGHGAS_SOURCE_DIR;
  int files = 0;
  for (const char* folder : {"core", "edmd", "dem", "lammps", "kinetic_theory", "compare", "fit", "cli", "bench"})
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".py")) continue;
      std::ifstream in(entry.path());
      std::stringstream text;
      text << in.rdbuf();
      visit(fs::relative(entry.path(), root).generic_string(), text.str());
      ++files;
    }
  return files;
}

// A periodic box of N spheres of diameter 1 cm at packing fraction phi.
inline std::string periodic_gas(int n, double phi, double e, double beta, double energy_ratio, double duration,
                                const std::string& extra = "") {
  const double d = 0.01;
  const double edge = std::cbrt(n * 3.14159265358979323846 / 6.0 * d * d * d / phi);
  const double mass = 1e-3;
  const double inertia = 0.4 * mass * d * d / 4.0;  // solid sphere, q = 0.4
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "[box]\nsize = [%.17g, %.17g, %.17g]\nboundary = \"periodic\"\n"
                "[particles]\ncount = %d\ndiameter = %.17g\nmass = %.17g\nmoment_of_inertia = %.17g\n"
                "[contact]\nnormal_restitution = %.17g\ntangential = \"constant\"\ntangential_restitution = %.17g\n"
                "[initial]\ntranslational_energy = 1.5e-3\nrotational_energy = %.17g\nseed = 3\n"
                "[run]\nduration = %.17g\nsamples = 41\nspacing = \"linear\"\n[output]\ncollision_log = false\n"
                "snapshots = 0\n",
                edge, edge, edge, n, d, mass, inertia, e, beta, 1.5e-3 * energy_ratio, duration);
  return std::string(buf) + extra;
}

}  // namespace roughgas::testing
