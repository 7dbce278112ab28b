#pragma once
// One run of a program on the arm: pre-flight → torque → approach → stream → controlled stop.
//
// Contract: nothing is written to a servo until every pre-flight check has passed. On any stop
// before the end (fault or signal) streaming ends at once, every servo still answering is told
// to hold its present position, the pen is lifted when the d1 servo is healthy, and torque is
// left as it is. The outcome carries what failed and a one-line reason.
#include <atomic>
#include <cstdio>
#include <optional>
#include <string>

#include "executor/dynamixel/protocol1.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "executor/run/failure.hpp"
#include "executor/run/streamer.hpp"
#include "formats/program.hpp"
#include "robot/description.hpp"

namespace scara::executor {

//! --approach-fraction's range: below it an approach or a lift would crawl for minutes.
inline constexpr double kMinApproachFraction = 0.01;
//! Pre-flight refuses an approach that would take longer (at most this many samples are planned).
inline constexpr double kMaxApproachS = 300;
//! The pen lift after a stop takes at most this long: faster than --approach-fraction if need be.
inline constexpr double kMaxLiftS = 2;

struct ExecuteOptions {
  std::size_t from_sample = 0;        //!< resume: the first sample streamed (approached pen up)
  double approach_fraction = 0.25;    //!< of the velocity and acceleration limits, approach and lift
  std::string log_path;               //!< CSV, one row per cycle; empty for none
  std::FILE* progress = nullptr;      //!< progress output, null for none
  bool progress_is_terminal = false;
  const std::atomic<bool>* stop_requested = nullptr;  //!< set by SIGINT / SIGTERM
  const std::atomic<bool>* abort_lift = nullptr;      //!< set by a second signal: stop the pen lift too
  int turnaround_us = 3000;           //!< allowance for USB and OS latency per reply
  int silent_reads_limit = 3;
  int corrupt_reads_limit = 3;
  double max_stall_s = 0.25;          //!< longest host stall or whole-bus silence ridden through
  int realtime_priority = 0;          //!< SCHED_FIFO priority while running, 0 for none
};

struct ExecuteOutcome {
  std::optional<FailureKind> failure;  //!< none when the program ran to its end
  std::string reason;   //!< one line; empty on success
  std::string summary;  //!< lateness and following-error summary, empty if nothing streamed
  std::size_t samples_streamed = 0;
  StallStats stalls;           //!< host stalls and bus silences ridden through (approach and program)
  double max_lateness_us = 0;  //!< of the program's cycles
  std::string note;     //!< e.g. real-time scheduling unavailable; empty when nothing to say
};

//! The outcome's exit code: 0, or its failure's.
inline int exit_code(const ExecuteOutcome& outcome) { return exit_code(outcome.failure); }

ExecuteOutcome execute_program(SerialPort& port, const robot::RobotDescription& robot, const formats::Program& program,
                               const ExecuteOptions& options);

//! --dry-run: the schedule, the bus budget per cycle against the baud rate and the program checks.
ExecuteOutcome dry_run(const robot::RobotDescription& robot, const formats::Program& program,
                       const ExecuteOptions& options, int baud_rate, std::string& report);

}  // namespace scara::executor
