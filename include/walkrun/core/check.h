#pragma once
/// @file
/// Always-on invariant checks: a broken internal invariant aborts loudly with its location,
/// in Release builds too (never a silent NaN). User input errors throw std::invalid_argument instead.

#include <cstdio>
#include <cstdlib>

/// Aborts with file, line, the failed condition and a message when `cond` is false.
#define WALKRUN_CHECK(cond, msg)                                                                        \
  do {                                                                                                  \
    if (!(cond)) {                                                                                      \
      std::fprintf(stderr, "walkrun: internal invariant failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, \
                   #cond, msg);                                                                         \
      std::abort();                                                                                     \
    }                                                                                                   \
  } while (false)
