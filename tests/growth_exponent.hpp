#pragma once
// How a bench's cost grows: the exponent k of cost ~ size^k, shared by the benches that state it.
#include <cmath>
#include <utility>
#include <vector>

namespace scara::testing {

//! Least-squares slope of log(cost) against log(size) over (size, cost) points.
inline double growth_exponent(const std::vector<std::pair<double, double>>& size_and_cost) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [size, cost] : size_and_cost) {
    const double x = std::log(size), y = std::log(cost);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const auto n = static_cast<double>(size_and_cost.size());
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace scara::testing
