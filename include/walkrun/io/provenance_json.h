#pragma once
/// @file
/// The JSON form of a Provenance (walkrun/core/provenance.h): the `provenance` object of plan.json, verify.json,
/// sim.json, sweep.json and scaling.json — {"scenario": "fnv1a64:…" | "none", "walkrun": "0.1.0", "revision": "…"}.
/// Header-only, so that every part that writes JSON (io, verify, sim, reports) shares it.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "walkrun/core/provenance.h"

namespace walkrun {

/// {"scenario": …, "walkrun": …, "revision": …}.
[[nodiscard]] inline nlohmann::json provenance_json(const Provenance& p) {
  return {{"scenario", format_scenario_hash(p.scenario_hash)}, {"walkrun", p.version}, {"revision", p.revision}};
}

/// The provenance of a JSON output file (its top-level `provenance` object); nullopt if it has none or it is malformed.
[[nodiscard]] inline std::optional<Provenance> provenance_from_json(const nlohmann::json& file) {
  if (!file.is_object() || !file.contains("provenance")) return std::nullopt;
  const nlohmann::json& j = file["provenance"];
  if (!j.is_object() || !j.contains("scenario") || !j.contains("walkrun") || !j.contains("revision") ||
      !j["scenario"].is_string() || !j["walkrun"].is_string() || !j["revision"].is_string())
    return std::nullopt;
  const std::optional<std::uint64_t> hash = parse_scenario_hash(j["scenario"].get<std::string>());
  if (!hash) return std::nullopt;
  return Provenance{*hash, j["walkrun"].get<std::string>(), j["revision"].get<std::string>()};
}

}  // namespace walkrun
