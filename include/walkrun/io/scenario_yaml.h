#pragma once
/// @file
/// The scenario YAML format (docs/formats.md): parsing with every key checked.

#include <filesystem>
#include <stdexcept>
#include <string>

#include "walkrun/core/scenario.h"
#include "walkrun/core/format.h"

namespace walkrun {

/// Parses and validates a scenario from YAML text.
/// @throws ScenarioError for unknown, missing or mistyped keys, YAML syntax errors (field
///         `line L, column C`) and every rule of validate()
[[nodiscard]] Scenario parse_scenario(const std::string& yaml);

/// Reads, parses and validates a scenario file.
/// @throws FileError if the file cannot be read; ScenarioError as parse_scenario()
[[nodiscard]] Scenario load_scenario(const std::filesystem::path& file);

/// Writes a scenario in the YAML format, every key explicit and numbers in their shortest round-trip form (format_number()), so that
/// parse_scenario(scenario_yaml(s)) reproduces s exactly (a sweep's failing scenario can be replayed).
[[nodiscard]] std::string scenario_yaml(const Scenario& scenario);

}  // namespace walkrun
