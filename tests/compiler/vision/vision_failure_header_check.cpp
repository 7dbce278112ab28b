// Compiled with the repository's include path only (no OpenCV): the failure header stands alone.
#include "compiler/vision/vision_failure.hpp"

namespace scara::compiler {

bool names_an_object(const VisionFailure& failure) { return failure.object > 0; }

}  // namespace scara::compiler
