// The fit of the sparse-solve scaling study (issue 7): the least-squares exponent of y ∝ x^e on log–log axes that
// run_scaling_study() reports for every stage and method (scaling.cpp) and the report draws.
#include "walkrun/verify/scaling.h"

#include <cmath>
#include <stdexcept>

namespace walkrun {

std::optional<double> fitted_exponent(const std::vector<double>& x, const std::vector<double>& y, double min_x) {
  if (x.size() != y.size()) throw std::invalid_argument("fitted_exponent: x and y differ in length");
  std::vector<double> lx, ly;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] >= min_x && x[i] > 0.0 && y[i] > 0.0 && std::isfinite(y[i])) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
    }
  if (lx.size() < 2) return std::nullopt;
  const double n = static_cast<double>(lx.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    mx += lx[i] / n;
    my += ly[i] / n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < lx.size(); ++i) {
    sxx += (lx[i] - mx) * (lx[i] - mx);
    sxy += (lx[i] - mx) * (ly[i] - my);
  }
  if (!(sxx > 0.0)) return std::nullopt;
  return sxy / sxx;
}

}  // namespace walkrun
