#pragma once
// Shared helpers of the walkrun tests: seeded random scenarios and repository paths.
#include <Eigen/Core>
#include <filesystem>
#include <random>
#include <vector>

#include "walkrun/core/scenario.h"
#include "walkrun/verify/random_scenario.h"

namespace walkrun::test {

using walkrun::random_walk;
using walkrun::random_walk_run;

/// The shipped scenarios (scenarios/*.yaml).
inline std::vector<std::filesystem::path> shipped_scenarios() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(WALKRUN_SCENARIO_DIR))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace walkrun::test
