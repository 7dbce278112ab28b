#pragma once
// What made a run or a set-up fail. A failure carries its kind and a message saying where (the
// servo, the sample) and why; its exit code comes from exit_code(), in one place.
#include <optional>

namespace scara::executor {

enum class FailureKind {
  bad_input,          //!< setup: the description, the port or a rate no servo can be set to
  program_invalid,    //!< the program: edited, for another robot, past a limit, a bad resume sample
  log_unwritable,     //!< the log could not be opened or written
  preflight_refused,  //!< a servo, its settings or the approach from its pose; setup: a servo that may not be changed
  servo_silent,       //!< a servo stopped answering; setup: no servo found, or none for a joint
  io,                 //!< the serial port failed
  corrupt_replies,    //!< repeated damaged replies
  servo_error,        //!< a servo reported an error
  following_error,    //!< a joint fell behind its goal by more than its limit
  interrupted,        //!< a signal, or a person at a setup prompt
  stalled,            //!< the host or the serial link stalled past the survivable limit
  setup_write,        //!< setup: a servo refused a setting, or it did not read back as written
};

//! The documented exit code of a failure of this kind (base/exit_codes.hpp).
int exit_code(FailureKind kind);
//! The same, 0 (kExitOk) when nothing failed.
int exit_code(std::optional<FailureKind> kind);

}  // namespace scara::executor
