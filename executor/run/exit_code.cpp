#include "base/exit_codes.hpp"
#include "executor/run/failure.hpp"

namespace scara::executor {

int exit_code(FailureKind kind) {
  switch (kind) {
    case FailureKind::bad_input: return kExitBadInput;
    case FailureKind::program_invalid: return kExitValidation;
    case FailureKind::log_unwritable: return kExitOutput;
    case FailureKind::preflight_refused: return kExitPreflight;
    case FailureKind::servo_silent: return kExitServoSilent;
    case FailureKind::io: return kExitServoSilent;  // a port that fails is a bus without servos
    case FailureKind::corrupt_replies: return kExitCorruptReplies;
    case FailureKind::servo_error: return kExitServoError;
    case FailureKind::following_error: return kExitFollowingError;
    case FailureKind::interrupted: return kExitInterrupted;
    case FailureKind::stalled: return kExitStalled;
    case FailureKind::setup_write: return kExitSetupWrite;
  }
  return kExitInternal;
}

int exit_code(std::optional<FailureKind> kind) { return kind ? exit_code(*kind) : kExitOk; }

}  // namespace scara::executor
