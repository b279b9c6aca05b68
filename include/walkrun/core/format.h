#pragma once
/// @file
/// Number formatting shared by every writer and error message: the shortest form that reads back to the
/// same double.

#include <string>

namespace walkrun {

/// Formats a number in the shortest `%.{p}g` form that round-trips (p ≤ 17); `inf`, `-inf`, `nan` for
/// non-finite values.
[[nodiscard]] std::string format_number(double v);

}  // namespace walkrun
