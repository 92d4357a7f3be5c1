// Fuzz target of the scenario reader: parse_scenario with --set overrides, as `roughgas run
// SCENARIO --set KEY=VALUE ...` reads them. The input is the TOML text, then each override after a
// NUL byte (an argument of a command line holds none). Bad input must end in InputError; a
// scenario that reads must read again from its resolved TOML to the same text, since that text
// documents what ran (core/scenario.hpp).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::size_t nul = input.find('\0');
  const std::string toml(input.substr(0, nul));
  std::vector<std::string> overrides;
  while (nul != std::string_view::npos) {
    const std::size_t next = input.find('\0', nul + 1);
    overrides.emplace_back(input.substr(nul + 1, next == std::string_view::npos ? next : next - nul - 1));
    nul = next;
  }
  const std::string source = "fuzz.toml";
  std::optional<roughgas::Scenario> s;
  try {
    s = roughgas::parse_scenario(toml, source, overrides);
  } catch (const roughgas::InputError&) {
    return 0;
  }
  const roughgas::Scenario again = roughgas::parse_scenario(s->resolved_toml, source);
  if (again.resolved_toml != s->resolved_toml) {
    std::fprintf(stderr, "the resolved TOML reads to another scenario:\n%s\n---\n%s\n", s->resolved_toml.c_str(),
                 again.resolved_toml.c_str());
    std::abort();
  }
  return 0;
}
