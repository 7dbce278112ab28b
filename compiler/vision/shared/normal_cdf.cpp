// Φ from erfc, and its table (see normal_cdf.hpp): nodes every 1/128 over [-9, 9] with Φ, φ and
// φ' = -z φ, between them the quintic Hermite polynomial, whose truncation error is at most
// h⁶ max|Φ⁽⁶⁾| / 46080, under 1e-17 (what remains is rounding); beyond, Φ is within 1.2e-19 of
// 0 or 1.
#include "compiler/vision/shared/normal_cdf.hpp"

#include <numbers>

namespace scara::compiler::vision {

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

namespace normal_cdf_table {

Table::Table() {
  for (int i = 0; i < kNodes; ++i) {
    const double z = kFrom + i / kPerUnit, density = std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi);
    node[static_cast<std::size_t>(i)] = {0.5 * std::erfc(-z / std::numbers::sqrt2), density / kPerUnit,
                                         -z * density / (kPerUnit * kPerUnit)};
  }
}

const Table kTable;

}  // namespace normal_cdf_table

}  // namespace scara::compiler::vision
