// How a vision failure is told (see pipeline.hpp; the CLI maps it to an exit code).
#include "compiler/vision/pipeline.hpp"

namespace scara::compiler {

std::string VisionFailure::describe() const { return message; }

}  // namespace scara::compiler
