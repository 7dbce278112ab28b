#pragma once
// Φ, the standard normal distribution function: the share of a Gaussian blur's weight on one
// side of a straight edge, used by every blurred-shape model (corner, wedge, bar, fillet).
#include <array>
#include <cmath>
#include <cstddef>

namespace scara::compiler::vision {

//! Φ(z) = erfc(-z/√2) / 2.
double normal_cdf(double z);

namespace normal_cdf_table {

// Nodes every 1/kPerUnit over [kFrom, -kFrom] (normal_cdf.cpp), each with Φ and its first and
// second derivatives times the node step and its square.
inline constexpr double kFrom = -9;
inline constexpr double kPerUnit = 128;
inline constexpr int kNodes = static_cast<int>(-2 * kFrom * kPerUnit) + 1;
struct Table {
  Table();  // computed at start-up by the C library's erfc and exp (the compiler's own folding differs in the last bits)
  std::array<std::array<double, 3>, kNodes> node{};
};
extern const Table kTable;

}  // namespace normal_cdf_table

//! Φ(z) from a table of quintic Hermite pieces, within 6e-16 of normal_cdf and a few times
//! faster: for the fillet and thin-bar models (tens of millions of terms a photo), inline so
//! that a model's independent terms overlap. The wedge fit and the corner model keep
//! normal_cdf: there a change of 1e-16 moves the sample programs' last digits (samples/golden),
//! here it does not.
inline double fast_normal_cdf(double z) {
  using namespace normal_cdf_table;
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
