#pragma once
// The exit codes every scara-* command shares (documented in README.md).

namespace scara {

enum ExitCode : int {
  kExitOk = 0,
  kExitDifferent = 1,         //!< scara-prog diff: programs differ; other tools: generic failure
  kExitUsage = 2,             //!< bad command line
  kExitBadInput = 3,          //!< an input file is missing, unreadable or malformed; out of memory; the port cannot be had
  kExitNothingFound = 4,      //!< no object in the photo (or none above the minimum area)
  kExitUnreachable = 5,       //!< a pose is out of reach or a joint limit is violated
  kExitValidation = 6,        //!< a program failed validation (limits, integrity, fingerprint)
  kExitOutput = 7,            //!< the output could not be written
  kExitOverTolerance = 8,     //!< scara-verify: the measured max error is over --max-error-mm
  kExitPreflight = 10,        //!< scara-exec: pre-flight refused (servo, mode, voltage, temperature)
  kExitServoSilent = 11,      //!< scara-exec: a servo stopped answering
  kExitCorruptReplies = 12,   //!< scara-exec: repeated corrupt replies
  kExitServoError = 13,       //!< scara-exec: a servo raised an error bit
  kExitFollowingError = 14,   //!< scara-exec: following error over its limit, or a servo that does not close the gap
  kExitInterrupted = 15,      //!< scara-exec: stopped by SIGINT or SIGTERM
  kExitStalled = 16,          //!< scara-exec: the host or the serial link stalled past the survivable limit
  kExitSetupWrite = 17,       //!< scara-exec setup: a servo refused a setting, or it did not read back as written
  kExitInternal = 70,         //!< a bug: please report it
};

}  // namespace scara
