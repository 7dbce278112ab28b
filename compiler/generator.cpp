#include "compiler/generator.hpp"

namespace scara::compiler {

std::string generator_name() { return std::string("scara-cc ") + SCARA_VERSION; }

}  // namespace scara::compiler
