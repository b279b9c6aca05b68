#pragma once
/// @file
/// The error policy of walkrun (Drake's THROW_UNLESS vs DEMAND):
/// - invalid user input throws ScenarioError (which field, what was expected, what was found);
/// - a valid scenario the planner cannot follow throws PlanningError (which sequence, which stance or phase,
///   why, and the limit that was hit);
/// - a bad argument to any other public function throws std::invalid_argument / std::out_of_range;
/// - a broken internal invariant aborts loudly (WALKRUN_CHECK, walkrun/core/check.h) — never on input a
///   caller can pass.
/// The CLI maps ScenarioError, PlanningError and FileError to exit status 2, a failed verification or a fall to 1, and
/// anything else to 3 ("internal error").

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>

namespace walkrun {

/// An invalid scenario: names the field (a path such as `sequences[1].footsteps[0].foot`),
/// what is wrong ("expected …") and the value found. what() is "FIELD: what is wrong (got X)".
class ScenarioError : public std::invalid_argument {
 public:
  ScenarioError(std::string field, std::string expected, std::string got);
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& expected() const { return expected_; }
  [[nodiscard]] const std::string& got() const { return got_; }

 private:
  std::string field_, expected_, got_;
};

/// A file or directory that cannot be read, written or created; what() names it and the reason. (Raised by the
/// I/O parts of walkrun; the core does no I/O.)
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A valid scenario that the planner cannot follow: an apex target below the lowest reachable apex, a stance
/// that would need a pulling leg force, a flight that never reaches its touchdown height, a takeoff into a
/// falling CoM, a singular system.
/// what() is "sequences[S] (run): stance I: REASON (limit: LIMIT)"; the parts that are unknown are left out.
class PlanningError : public std::domain_error {
 public:
  /// @param sequence index of the scenario sequence (nullopt when the failing function does not know it)
  /// @param where the stance or phase within it, e.g. "stance 3" ("" if not specific)
  /// @param reason what is wrong, in the form "expected …, got …"
  /// @param limit the limit that was hit, with its value and unit (e.g. "lowest reachable apex 0.93 m")
  PlanningError(std::optional<std::size_t> sequence, std::string where, std::string reason, std::string limit);

  [[nodiscard]] const std::optional<std::size_t>& sequence() const { return sequence_; }
  [[nodiscard]] const std::string& where() const { return where_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }
  [[nodiscard]] const std::string& limit() const { return limit_; }
  /// The same error attributed to a scenario sequence (and gait, for the message).
  [[nodiscard]] PlanningError in_sequence(std::size_t sequence, const std::string& gait) const;

 private:
  PlanningError(std::optional<std::size_t> sequence, std::string gait, std::string where, std::string reason,
                std::string limit);
  static std::string message(const std::optional<std::size_t>& sequence, const std::string& gait,
                             const std::string& where, const std::string& reason, const std::string& limit);
  std::optional<std::size_t> sequence_;
  std::string gait_, where_, reason_, limit_;
};

}  // namespace walkrun
