#pragma once
// Φ, the standard normal distribution function: the share of a Gaussian blur's weight on one
// side of a straight edge, used by every blurred-shape model (corner, wedge, bar).
#include <cmath>
#include <numbers>

namespace scara::compiler::vision {

inline double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

}  // namespace scara::compiler::vision
