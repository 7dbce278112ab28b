// How a vision failure is told (see vision_failure.hpp; the CLI maps it to an exit code).
#include "compiler/vision/vision_failure.hpp"

namespace scara::compiler {

std::string VisionFailure::describe() const { return message; }

}  // namespace scara::compiler
