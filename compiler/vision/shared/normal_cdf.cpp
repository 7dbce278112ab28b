// Φ from erfc, and from a table (see normal_cdf.hpp): nodes every 1/128 over [-9, 9] with Φ,
// φ and φ' = -z φ, between them the quintic Hermite polynomial, whose truncation error is at
// most h⁶ max|Φ⁽⁶⁾| / 46080, under 1e-17 (what remains is rounding); beyond, Φ is within
// 1.2e-19 of 0 or 1.
#include "compiler/vision/shared/normal_cdf.hpp"

#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace scara::compiler::vision {
namespace {

constexpr double kFrom = -9;
constexpr double kPerUnit = 128;
constexpr int kNodes = static_cast<int>(-2 * kFrom * kPerUnit) + 1;

// Per node: Φ, and its first and second derivatives times the node step and its square.
struct Table {
  std::array<std::array<double, 3>, kNodes> node{};
  Table() {
    for (int i = 0; i < kNodes; ++i) {
      const double z = kFrom + i / kPerUnit, density = std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi);
      node[static_cast<std::size_t>(i)] = {0.5 * std::erfc(-z / std::numbers::sqrt2), density / kPerUnit,
                                           -z * density / (kPerUnit * kPerUnit)};
    }
  }
};

const Table kTable;

}  // namespace

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double fast_normal_cdf(double z) {
  const double t = (z - kFrom) * kPerUnit;
  if (!(t > 0)) return std::isnan(z) ? z : 0.0;
  if (t >= kNodes - 1) return 1.0;
  const auto i = static_cast<std::size_t>(t);
  const double f = t - static_cast<double>(i), f2 = f * f, f3 = f2 * f;
  const auto& a = kTable.node[i];
  const auto& b = kTable.node[i + 1];
  const double right = f3 * (10 + f * (-15 + 6 * f));  // the right node's value's weight
  return a[0] + (b[0] - a[0]) * right + a[1] * (f + f3 * (-6 + f * (8 - 3 * f))) +
         b[1] * f3 * (-4 + f * (7 - 3 * f)) + 0.5 * a[2] * f2 * (1 + f * (-3 + f * (3 - f))) +
         0.5 * b[2] * f3 * (1 + f * (-2 + f));
}

}  // namespace scara::compiler::vision
