#pragma once
// The name and version every program and file scara-cc writes carries.
#include <string>

namespace scara::compiler {

//! "scara-cc <version>"
std::string generator_name();

}  // namespace scara::compiler
