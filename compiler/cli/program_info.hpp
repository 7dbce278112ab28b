#pragma once
// `scara-prog info`: a program's header and summary as readable text.
#include <string>

#include "formats/program.hpp"

namespace scara::compiler::cli {

//! Multi-line text: provenance, options, period, samples and segments, summary with units.
std::string program_info_text(const formats::Program& program);

}  // namespace scara::compiler::cli
