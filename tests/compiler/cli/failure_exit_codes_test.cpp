#include "compiler/cli/failure_exit_codes.hpp"

#include <gtest/gtest.h>

#include "base/exit_codes.hpp"

namespace scara::compiler::cli {
namespace {

// The table in base/exit_codes.hpp and the READMEs: bad options 2, bad input 3, nothing found 4,
// out of reach 5, failed validation 6; never 70 for a failure a stage reports.
TEST(FailureExitCodes, PlanningFailuresMapToTheDocumentedCodes) {
  const std::pair<PlanFailure::Kind, int> table[] = {
      {PlanFailure::Kind::bad_option, kExitUsage},           {PlanFailure::Kind::bad_input, kExitBadInput},
      {PlanFailure::Kind::compensation, kExitBadInput},      {PlanFailure::Kind::unreachable, kExitUnreachable},
      {PlanFailure::Kind::unreachable_anywhere, kExitUnreachable}, {PlanFailure::Kind::validation, kExitValidation},
      {PlanFailure::Kind::path_error, kExitValidation}};
  for (const auto& [kind, code] : table) {
    PlanFailure f;
    f.kind = kind;
    EXPECT_EQ(exit_code(f), code) << static_cast<int>(kind);
  }
}

TEST(FailureExitCodes, VisionFailuresMapToTheDocumentedCodes) {
  const std::pair<VisionFailure::Kind, int> table[] = {
      {VisionFailure::Kind::kBadImage, kExitBadInput},       {VisionFailure::Kind::kBadMapping, kExitBadInput},
      {VisionFailure::Kind::kBadOptions, kExitUsage},        {VisionFailure::Kind::kEmptyMask, kExitNothingFound},
      {VisionFailure::Kind::kFullMask, kExitNothingFound},   {VisionFailure::Kind::kNoObject, kExitNothingFound},
      {VisionFailure::Kind::kBorderObject, kExitNothingFound}, {VisionFailure::Kind::kOutlineFailed, kExitNothingFound}};
  for (const auto& [kind, code] : table) {
    VisionFailure f;
    f.kind = kind;
    EXPECT_EQ(exit_code(f), code) << static_cast<int>(kind);
  }
}

}  // namespace
}  // namespace scara::compiler::cli
