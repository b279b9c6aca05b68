#pragma once
/// @file
/// Reading a saved plan back (docs/formats.md, "plan.json"): load_plan() rebuilds the Plan from the segments'
/// coefficients and the foot tracks that plan.json records (schema_version ≥ 1), without re-planning; the rebuilt
/// Plan evaluates bit for bit as the one that was written (plan_json() writes every number in its shortest
/// round-trip form).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "walkrun/core/plan.h"

namespace walkrun {

/// A plan.json that is not a plan walkrun can load: names the file, the field (a path such as
/// `phases[3].segment.x[2]`), what was expected and what was found. what() is "FILE: FIELD: expected … (got X)",
/// as ScenarioError's message with the file in front.
class PlanFormatError : public std::invalid_argument {
 public:
  /// @param file the file (or other source) read
  /// @param field the JSON path of the offending value ("" for the whole document)
  /// @param expected what was expected, starting with "expected"
  /// @param got what was found (a short JSON excerpt, or "nothing" for a missing key)
  PlanFormatError(std::string file, std::string field, std::string expected, std::string got);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& expected() const { return expected_; }
  [[nodiscard]] const std::string& got() const { return got_; }

 private:
  std::string file_, field_, expected_, got_;
};

/// Rebuilds a Plan from a parsed plan.json document (kPlanSchemaVersion, walkrun/io/plan_writer.h). Keys that the
/// Plan does not hold (`global_system`, `scenario`, `duration`'s copy of the last t1) are checked where they are
/// redundant and otherwise ignored.
/// @param source names the document in errors (a file name)
/// @throws PlanFormatError for a missing, mistyped or inconsistent field: another schema_version, a non-finite
///         number, phases that are not contiguous from 0, a segment whose type does not fit its phase, a swing whose
///         coefficients are not those of its from/to/apex/duration (Table 6.1)
[[nodiscard]] Plan plan_from_json(const nlohmann::json& document, const std::string& source = "plan.json");

/// Reads plan.json from a file: plan_from_json() of its content.
/// @throws FileError if the file cannot be read; PlanFormatError if it is not JSON (field `byte N`) or not a plan
[[nodiscard]] Plan load_plan(const std::filesystem::path& file);

}  // namespace walkrun
