#pragma once
// Numbers as text independent of the global locale: std::to_chars / std::from_chars only. Integers
// are written with std::to_string (its "%d" has no locale-dependent form).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace scara {

//! The parts joined, in order. (Avoids `"literal" + std::string(...)`, which GCC 12 warns about.)
template <class... Parts>
std::string concat(const Parts&... parts) {
  std::string out;
  (out.append(std::string_view(parts)), ...);
  return out;
}

//! value with exactly `decimals` places ("-0.000" is written "0.000"). Precondition: finite.
std::string format_fixed(double value, int decimals);

//! The shortest text that reads back as exactly `value` ("0.1", "1e+300"; "-0" is written "0"), for
//! canonical files, fingerprints and messages that must not round. Precondition: finite.
std::string format_shortest(double value);

//! `text` right-aligned in `width` columns (unchanged when it is wider): table columns.
std::string right_aligned(std::string_view text, std::size_t width);

//! `text` left-aligned in `width` columns (unchanged when it is wider): table columns.
std::string left_aligned(std::string_view text, std::size_t width);

//! Parses `-?[0-9]{1,8}\.[0-9]{decimals}` exactly as format_fixed writes it (no '+', no exponent,
//! no leading zeros, no "-0.000"), or nothing. At most 8 whole digits keep 15 significant digits,
//! so format_fixed(parse_fixed(s)) == s.
std::optional<double> parse_fixed(std::string_view text, int decimals);

//! The whole of `text` as a finite number in any decimal form ("20", "+1.5", "1e-3"), or nothing:
//! for values typed by a person (options), not for file fields.
std::optional<double> parse_number(std::string_view text);

//! Parses `-?[0-9]+` within [min, max] (no '+', no leading zeros except "0"), or nothing.
std::optional<std::int64_t> parse_int(std::string_view text, std::int64_t min, std::int64_t max);

}  // namespace scara
