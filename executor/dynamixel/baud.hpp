#pragma once
// Bit rates: how far apart two UARTs' rates may be and still hear each other.
#include <algorithm>
#include <cstdlib>

namespace scara::executor {

//! A UART hears a line within 3 % of its own rate (ROBOTIS e-Manual, Baud Rate).
inline constexpr double kUartTolerance = 0.03;

//! Whether a UART at own_bps hears a line at line_bps.
inline bool uart_hears(int own_bps, int line_bps) {
  return std::abs(line_bps - own_bps) <= kUartTolerance * own_bps;
}

//! Whether two bit rates are within the tolerance of each other (of the larger one).
inline bool same_rate(int a_bps, int b_bps) { return std::abs(a_bps - b_bps) <= kUartTolerance * std::max(a_bps, b_bps); }

}  // namespace scara::executor
