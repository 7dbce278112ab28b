#pragma once
// The streaming loop: one SYNC_WRITE of the goals per sample on absolute CLOCK_MONOTONIC
// deadlines, then the present positions: one READ per cycle in turn (Protocol 1.0) or one
// SYNC_READ of every servo (2.0); and the faults that stop it (silent servo, repeated corrupt
// replies, error bits, following error, a stop request).
//
// Stalls (README "Stalls"): the host may stop this thread, and the kernel's tty layer may hold
// received bytes, for tens of ms. A cycle that wakes more than a period late shifts the rest of
// the timeline by its lateness (the arm waits at the last goal; no sample is skipped or crammed);
// after any wait the timeline resumes slower than planned (catch_up.hpp).
// A servo is declared silent only while another servo answers (a witness read in the same
// cycle): when every servo is silent at once, the bus or the host is stalled, and that is ridden
// through up to max_stall_s, then stopped as a stall.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "executor/dynamixel/bus.hpp"
#include "executor/run/failure.hpp"
#include "robot/description.hpp"
#include "robot/program.hpp"

namespace scara::executor {

//! Why streaming stopped early.
struct StopReason {
  using Kind = FailureKind;  //!< interrupted, servo_silent, corrupt_replies, servo_error, following_error, io, stalled
  Kind kind = Kind::interrupted;
  std::optional<std::size_t> joint;  //!< index of the faulty servo's joint; none for a signal or a port failure
  std::size_t sample = 0;     //!< program sample index being sent when it stopped
  std::string message;        //!< one line naming the servo and the sample
};

//! What happened in one cycle, for the log and the summary.
struct CycleRecord {
  std::size_t sample = 0;           //!< program sample index
  double t_s = 0;                   //!< planned time of the sample within its stream
  double lateness_us = 0;           //!< wake-up time minus the deadline
  std::array<std::int32_t, robot::kJointCount> goal_tick{};
  std::optional<std::size_t> read_joint;   //!< the (first) joint read this cycle, if a read succeeded
  std::int32_t present_tick = 0;           //!< of read_joint
  double following_error = 0;       //!< |present - previous goal| of read_joint, mm or rad
  std::size_t bus_bytes = 0;        //!< bytes out and in during the cycle
  //! Every joint read this cycle (1.0: read_joint only; 2.0: each servo the SYNC_READ answered for).
  std::array<std::optional<std::int32_t>, robot::kJointCount> present{};
  std::array<double, robot::kJointCount> joint_following_error{};
  bool pen_down = false;  //!< the sample's pen state
};

//! Receives every cycle whose goals were sent (log, progress); called outside the time-critical
//! part of the cycle.
class CycleObserver {
 public:
  virtual ~CycleObserver() = default;
  virtual void on_cycle(const CycleRecord& record) = 0;
};

struct StreamOptions {
  double period_s = 0.01;
  std::size_t first_sample_index = 0;          //!< index of samples[0] in the program (for names)
  std::string sample_label = "sample";         //!< how a stop names the cycle: "sample", "approach step"
  const std::atomic<bool>* stop_requested = nullptr;
  int silent_reads_limit = 3;                  //!< consecutive unanswered reads of one servo
  int corrupt_reads_limit = 3;                 //!< consecutive corrupt replies of one servo
  double max_stall_s = 0.25;                   //!< longest host stall or whole-bus silence ridden through
  bool check_following_error = true;
  std::array<bool, robot::kJointCount> active{true, true, true, true};  //!< servos written and read
};

//! The stalls a stream rode through.
struct StallStats {
  std::size_t host_stalls = 0;       //!< cycles that woke more than a period late
  double longest_host_stall_s = 0;   //!< their largest lateness
  double timeline_shift_s = 0;       //!< how much later the stream ended than planned
  std::size_t catch_up_holds = 0;    //!< times the timeline waited for a servo behind its goal (catch_up.hpp)
  double longest_catch_up_s = 0;     //!< the longest such wait
  std::size_t resume_ramps = 0;      //!< times the timeline resumed slower after a wait (catch_up.hpp)
  double longest_resume_ramp_s = 0;  //!< the longest such ramp (shorter when a wait or the end cut it)
  double resume_delay_s = 0;         //!< what the ramps added to the timeline (part of timeline_shift_s)
  std::size_t bus_silences = 0;      //!< episodes with no servo answering (witness failed too)
  double longest_bus_silence_s = 0;  //!< time from the last reply to the next, over those episodes
  //! Counts add up, longest of each kind kept.
  void add(const StallStats& other);
};

//! What the stream left behind.
struct StreamResult {
  std::size_t samples_sent = 0;
  std::optional<StopReason> stop;
  std::array<std::int32_t, robot::kJointCount> last_goal_tick{};
  StallStats stalls;
};

//! Streams samples until the end, a fault or a stop request. Precondition: samples are checked.
StreamResult stream_samples(Bus& bus, const robot::RobotDescription& robot,
                            std::span<const robot::ProgramSample> samples, const StreamOptions& options,
                            CycleObserver* observer);

//! The SYNC_WRITE entries of one sample for the active servos, into entries (reusing its
//! storage): Goal Position and Moving Speed (1.0), or Profile Velocity and Goal Position (2.0),
//! as motion_registers() lays them out.
void goal_entries(const robot::RobotDescription& robot, const std::array<std::int32_t, robot::kJointCount>& goal_tick,
                  const std::array<std::uint16_t, robot::kJointCount>& moving_speed, const std::array<bool, robot::kJointCount>& active,
                  std::vector<SyncWriteEntry>& entries);
//! Sends them as the cycle's SYNC_WRITE, built in entries; false on an I/O error.
bool send_goals(Bus& bus, const robot::RobotDescription& robot, const std::array<std::int32_t, robot::kJointCount>& goal_tick,
                const std::array<std::uint16_t, robot::kJointCount>& moving_speed, const std::array<bool, robot::kJointCount>& active,
                std::vector<SyncWriteEntry>& entries);
//! The same with entries of its own (the hold and the goal before torque: once a run).
bool send_goals(Bus& bus, const robot::RobotDescription& robot, const std::array<std::int32_t, robot::kJointCount>& goal_tick,
                const std::array<std::uint16_t, robot::kJointCount>& moving_speed, const std::array<bool, robot::kJointCount>& active);

}  // namespace scara::executor
