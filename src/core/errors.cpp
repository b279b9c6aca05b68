#include "walkrun/core/errors.h"

#include <utility>

namespace walkrun {

ScenarioError::ScenarioError(std::string field, std::string expected, std::string got)
    : std::invalid_argument(field + ": " + expected + " (got " + got + ")"),
      field_(std::move(field)),
      expected_(std::move(expected)),
      got_(std::move(got)) {}

PlanningError::PlanningError(std::optional<std::size_t> sequence, std::string where, std::string reason,
                             std::string limit)
    : PlanningError(sequence, "", std::move(where), std::move(reason), std::move(limit)) {}

PlanningError::PlanningError(std::optional<std::size_t> sequence, std::string gait, std::string where,
                             std::string reason, std::string limit)
    : std::domain_error(message(sequence, gait, where, reason, limit)),
      sequence_(sequence),
      gait_(std::move(gait)),
      where_(std::move(where)),
      reason_(std::move(reason)),
      limit_(std::move(limit)) {}

PlanningError PlanningError::in_sequence(std::size_t sequence, const std::string& gait) const {
  return PlanningError(sequence, gait, where_, reason_, limit_);
}

std::string PlanningError::message(const std::optional<std::size_t>& sequence, const std::string& gait,
                                   const std::string& where, const std::string& reason, const std::string& limit) {
  std::string m;
  if (sequence) m = "sequences[" + std::to_string(*sequence) + "]" + (gait.empty() ? "" : " (" + gait + ")");
  if (!where.empty()) m += (m.empty() ? "" : ": ") + where;
  m += (m.empty() ? "" : ": ") + reason;
  if (!limit.empty()) m += " (limit: " + limit + ")";
  return m;
}

}  // namespace walkrun
