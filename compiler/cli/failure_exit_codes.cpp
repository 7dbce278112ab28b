#include "compiler/cli/failure_exit_codes.hpp"

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string_view>

#include "base/exit_codes.hpp"

namespace scara::compiler::cli {

std::optional<std::string> opencv_out_of_memory(const std::exception& e) {
  const auto* cv_error = dynamic_cast<const cv::Exception*>(&e);
  if (cv_error && cv_error->code == cv::Error::StsNoMem) return "OpenCV: " + cv_error->err;
  // OpenCV's thread pool throws a plain std::runtime_error when it cannot start a thread.
  const std::string_view what = e.what();
  if (dynamic_cast<const std::runtime_error*>(&e) && what.starts_with("pthread_create has failed"))
    return "OpenCV: " + std::string(what);
  return std::nullopt;
}

int exit_code(const VisionFailure& failure) {
  switch (failure.kind) {
    case VisionFailure::Kind::kBadImage:
    case VisionFailure::Kind::kBadMapping: return kExitBadInput;
    case VisionFailure::Kind::kBadOptions: return kExitUsage;
    case VisionFailure::Kind::kEmptyMask:
    case VisionFailure::Kind::kFullMask:
    case VisionFailure::Kind::kNoObject:
    case VisionFailure::Kind::kBorderObject:
    case VisionFailure::Kind::kOutlineFailed: return kExitNothingFound;
  }
  return kExitInternal;
}

int exit_code(const PlanFailure& failure) {
  switch (failure.kind) {
    case PlanFailure::Kind::bad_option: return kExitUsage;
    case PlanFailure::Kind::bad_input:
    case PlanFailure::Kind::compensation: return kExitBadInput;
    case PlanFailure::Kind::unreachable:
    case PlanFailure::Kind::unreachable_anywhere: return kExitUnreachable;
    case PlanFailure::Kind::validation:
    case PlanFailure::Kind::path_error: return kExitValidation;
  }
  return kExitInternal;
}

}  // namespace scara::compiler::cli
