#pragma once
// Little-endian integers, lowest byte first, as Dynamixel packets and control tables hold them
// (both protocols): the one decoder and encoder of the executor and the simulator.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace scara::executor {

inline std::uint8_t low_byte(std::uint16_t v) { return static_cast<std::uint8_t>(v & 0xFF); }
inline std::uint8_t high_byte(std::uint16_t v) { return static_cast<std::uint8_t>(v >> 8); }
inline std::uint16_t make_word(std::uint8_t low, std::uint8_t high) {
  return static_cast<std::uint16_t>(low | (high << 8));
}

//! The size bytes (1 to 4) from at, as an unsigned number. Precondition: they are inside bytes.
inline std::uint32_t unsigned_le(std::span<const std::uint8_t> bytes, std::size_t at, std::size_t size) {
  std::uint32_t raw = 0;
  for (std::size_t i = size; i-- > 0;) raw = (raw << 8) | bytes[at + i];
  return raw;
}

//! The 4 bytes from at as a signed number (positions, offsets, limits of Protocol 2.0).
inline std::int32_t int32_le(std::span<const std::uint8_t> bytes, std::size_t at = 0) {
  return static_cast<std::int32_t>(unsigned_le(bytes, at, 4));
}

//! Writes the low size bytes (1 to 4) of value from out[0].
inline void store_le(std::span<std::uint8_t> out, std::uint32_t value, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) out[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

//! Appends the low size bytes (1 to 4) of value.
inline void append_le(std::vector<std::uint8_t>& out, std::uint32_t value, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

}  // namespace scara::executor
