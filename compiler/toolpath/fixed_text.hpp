#pragma once
// Numbers as text independent of the locale: fixed decimals out, plain decimal in.
#include <optional>
#include <string>
#include <string_view>

namespace scara::compiler {

//! v with exactly `decimals` digits after the point ("-0.000" printed as "0.000").
std::string fixed_text(double v, int decimals);

//! The whole of `text` as a finite decimal number, or nothing.
std::optional<double> parse_number(std::string_view text);

}  // namespace scara::compiler
