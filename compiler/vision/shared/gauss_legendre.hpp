#pragma once
// Gauss-Legendre quadrature rules on [-1, 1] (internal): exact for polynomials of degree up to
// 2n - 1, and for the smooth blurred-shape integrands (a Gaussian times Φ differences) their
// error falls exponentially with n once the nodes are closer than about a σ.
#include <array>
#include <cstddef>

namespace scara::compiler::vision {

struct GaussLegendre {
  static constexpr int kMaxNodes = 128;
  int nodes = 0;
  std::array<double, kMaxNodes> x{}, w{};  //!< the first `nodes` entries: abscissae and weights
};

//! The n-node rule, 1 <= n <= GaussLegendre::kMaxNodes, worked out on first use (thread-safe).
const GaussLegendre& gauss_legendre(int n);

}  // namespace scara::compiler::vision
