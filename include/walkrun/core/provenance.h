#pragma once
/// @file
/// Where an output came from: the content hash of the scenario planned, the walkrun version and the git revision
/// it was built from. Every output file records it (JSON: a `provenance` object; CSV: a last line
/// `# walkrun provenance: …`), so that `walkrun report` can refuse files that do not belong together.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "walkrun/core/scenario.h"

namespace walkrun {

/// The walkrun version (CMake's PROJECT_VERSION), e.g. "0.1.0".
[[nodiscard]] const char* version();
/// The git revision walkrun was configured from (`git rev-parse --short HEAD`; "unknown" outside a checkout).
[[nodiscard]] const char* git_revision();

/// A 64-bit FNV-1a hash of the scenario's content: every field of the validated struct in declaration order (numbers
/// by their bit patterns, enums by value, list lengths before the lists), so that two scenario files that differ
/// only in layout, comments or number spelling have the same hash and any change of a value changes it (up to the
/// 2⁻⁶⁴ chance of a collision). A field added to Scenario must be added here.
[[nodiscard]] std::uint64_t scenario_content_hash(const Scenario& scenario);

/// The provenance of an output file.
struct Provenance {
  std::uint64_t scenario_hash = 0;  ///< scenario_content_hash() of the scenario; 0 for outputs of no one scenario
  std::string version;              ///< walkrun version that wrote the file
  std::string revision;             ///< its git revision
  [[nodiscard]] bool operator==(const Provenance&) const = default;
};

/// The provenance of a file this walkrun writes now for a scenario with this hash (0: none).
[[nodiscard]] Provenance current_provenance(std::uint64_t scenario_hash);

/// "fnv1a64:0123456789abcdef"; "none" for 0.
[[nodiscard]] std::string format_scenario_hash(std::uint64_t hash);
/// The inverse of format_scenario_hash(); nullopt if `text` is not of that form.
[[nodiscard]] std::optional<std::uint64_t> parse_scenario_hash(std::string_view text);

/// The CSV form, one line without the newline: "# walkrun provenance: scenario fnv1a64:…, walkrun 0.1.0, revision abc".
[[nodiscard]] std::string provenance_comment(const Provenance& provenance);
/// The inverse of provenance_comment(); nullopt if `line` is not such a line.
[[nodiscard]] std::optional<Provenance> parse_provenance_comment(std::string_view line);

}  // namespace walkrun
