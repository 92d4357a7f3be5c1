#pragma once
// The scenario schema: one table of every key of a scenario file (type, unit, default, allowed
// range, which models read it, whether the fit may free it). It drives the parser and its
// messages, the resolved-TOML writer, the fit's --fix/--free keys, each model's "does not use"
// warning and the reference page docs/user/scenario.md (`roughgas schema`). The contact
// sub-models (core/contact/) and the effects (core/effects/) contribute their own keys.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/scenario.hpp"

namespace roughgas {

struct ScenarioKey {
  std::string key;            // dotted, e.g. "run.duration", "effects.rolling_resistance.coefficient"
  std::string type;           // "number", "integer", "boolean", "string", "array of numbers", ...
  std::string unit;           // SI; "1" for a dimensionless number, empty for other types
  std::string default_value;  // as TOML would write it, "required", or how it is derived
  std::string allowed;        // range or choices
  UsedBy used_by;
  bool fit_may_free = false;  // --fix KEY=VALUE / --free KEY may name it
  std::string meaning;
};

// Every key, table by table in the order of the reference page.
const std::vector<ScenarioKey>& scenario_keys();

// The keys `s` was given that `model` does not read (UsedBy::theory, ::edmd or ::dem).
std::vector<std::string> keys_unused_by(const Scenario& s, bool UsedBy::*model);

// "effects.NAME.PARAM" -> {NAME, PARAM}; empty names for any other key.
std::pair<std::string, std::string> effect_key(const std::string& key);

// The number a fit parameter is stored in. Throws InputError naming the keys the fit may free
// when `key` is not one of them, or names a parameter of an effect the scenario does not switch on.
double& fit_parameter(Scenario& s, const std::string& key);
double fit_parameter(const Scenario& s, const std::string& key);
// Throws InputError naming the key, the value and the allowed range when `value` lies outside
// what a scenario file allows for the fit parameter `key` (--fix KEY=VALUE, before any work).
void check_fit_value(const std::string& key, double value);
// The value of `--fix KEY=TEXT`: TEXT as a number (InputError "'TEXT' is not a number" where it is
// not one, whole), checked by check_fit_value.
double parse_fit_value(const std::string& key, const std::string& text);

// docs/user/scenario.md: the reference page generated from the table.
std::string scenario_reference();

}  // namespace roughgas
