#pragma once
// The blurred models' integrals written out at each point, for the tests of their fast forms:
// Simpson's rule on many intervals, Φ from erfc.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "compiler/vision/shared/normal_cdf.hpp"

namespace scara::testing {

//! ∫ f over [a, b] by Simpson's rule on `intervals` (even) intervals; 0 when b <= a.
template <class F>
double simpson(F f, double a, double b, int intervals) {
  if (b <= a) return 0;
  const double step = (b - a) / intervals;
  double sum = f(a) + f(b);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4 : 2) * f(a + i * step);
  return sum * step / 3;
}

//! The share of a wedge of opening wedge_rad (vertex at the origin, bisector along +x) blurred
//! with σ at (x, y): the Gaussian across it exact, along u within 9σ of x.
inline double wedge_share_written_out(double wedge_rad, double sigma, double x, double y, int intervals) {
  const double slope = std::tan(wedge_rad / 2);
  const auto f = [&](double u) {
    const double z = (u - x) / sigma;
    return std::exp(-0.5 * z * z) *
           (compiler::vision::normal_cdf((u * slope - y) / sigma) + compiler::vision::normal_cdf((u * slope + y) / sigma) - 1);
  };
  return simpson(f, std::max(0.0, x - 9 * sigma), x + 9 * sigma, intervals) / (sigma * std::sqrt(2 * std::numbers::pi));
}

}  // namespace scara::testing
