#include "walkrun/core/format.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace walkrun {

std::string format_number(double v) {
  // %.{p}g with the smallest p that round-trips. std::to_chars' shortest scientific form has exactly that many
  // significant digits (it is the shortest round-trip representation), so count them instead of trying p = 1 … 17
  // with a strtod each (sim.csv writes 1.3 million numbers per 10 s).
  char buf[64];
  if (!std::isfinite(v)) {
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
  }
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  int digits = 0;
  for (const char* c = buf; c != r.ptr && *c != 'e'; ++c) digits += *c >= '0' && *c <= '9';
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace walkrun
