// How a vision failure is told and which exit code it gets (see pipeline.hpp).
#include "compiler/vision/pipeline.hpp"
#include "robot/exit_codes.hpp"

namespace scara::compiler {

std::string VisionFailure::describe() const { return message; }

int VisionFailure::exit_code() const {
  switch (kind) {
    case Kind::kBadImage:
    case Kind::kBadMapping: return kExitBadInput;
    case Kind::kBadOptions: return kExitUsage;
    case Kind::kEmptyMask:
    case Kind::kFullMask:
    case Kind::kNoObject:
    case Kind::kBorderObject:
    case Kind::kOutlineFailed: return kExitNothingFound;
  }
  return kExitInternal;
}

}  // namespace scara::compiler
