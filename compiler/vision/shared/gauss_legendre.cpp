// Gauss-Legendre nodes and weights (see gauss_legendre.hpp): each node by Newton's method on the
// Legendre polynomial P_n from Tricomi's first guess, its weight 2 / ((1 - x²) P_n'(x)²)
// (Abramowitz and Stegun 25.4.29).
#include "compiler/vision/shared/gauss_legendre.hpp"

#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>

namespace scara::compiler::vision {
namespace {

GaussLegendre rule(int n) {
  GaussLegendre r;
  r.nodes = n;
  for (int i = 0; i < n; ++i) {
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double derivative = 1;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (z * p1 - p0) / (z * z - 1);
      const double step = p1 / derivative;
      z -= step;
      if (std::abs(step) < 1e-15) break;
    }
    r.x[static_cast<std::size_t>(i)] = z;
    r.w[static_cast<std::size_t>(i)] = 2 / ((1 - z * z) * derivative * derivative);
  }
  return r;
}

}  // namespace

const GaussLegendre& gauss_legendre(int n) {
  if (n < 1 || n > GaussLegendre::kMaxNodes) throw std::out_of_range("gauss_legendre: node count out of range");
  static std::array<GaussLegendre, GaussLegendre::kMaxNodes + 1> rules;
  static std::array<std::once_flag, GaussLegendre::kMaxNodes + 1> made;
  std::call_once(made[static_cast<std::size_t>(n)], [n] { rules[static_cast<std::size_t>(n)] = rule(n); });
  return rules[static_cast<std::size_t>(n)];
}

}  // namespace scara::compiler::vision
