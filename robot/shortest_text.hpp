#pragma once
// The one text form of a double that reads back exactly, independent of the global locale
// (std::to_chars): for canonical files, fingerprints and messages that must not round.
#include <string>

namespace scara::robot {

//! The shortest text that reads back as exactly `value` ("0.1", "1e+300"; "-0" is written "0").
//! Precondition: finite.
std::string format_shortest(double value);

}  // namespace scara::robot
