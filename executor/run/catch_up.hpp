#pragma once
// Catching up after goals arrived late (a USB stack that held the host's writes back, a bus that
// stalled): the servo behind moves at the planned speed and would never close the gap. A servo
// read behind its goal by more than kHoldShare of its following-error limit (far more than the
// lag of a servo at full speed) holds the timeline:
// the streamer sends the same sample's goals again, each servo behind at its joint's velocity
// limit, until every servo behind has been read within kReleaseShare of its limit. The tool
// keeps to its path (every joint waits at one sample); only the rest of the timeline moves.
//
// Resuming (ResumeRamp): after the timeline waited (a host stall, a cycle no servo answered, a
// hold), a servo restarts from rest, or from behind when the link delivers goals late, and at
// no more than the planned speed it would trail by that gap until the move slows. So the
// timeline restarts at half the planned rate, rising to it over kResumeRampPeriods: some samples
// are sent for two cycles, none is skipped, every goal and Moving Speed is the program's own. The
// servos close the gap at the planned speed while the goals advance slower.
#include <array>
#include <cstdint>

#include "robot/description.hpp"
#include "robot/joints.hpp"

namespace scara::executor {

inline constexpr double kHoldShare = 0.5;      //!< of a joint's following-error limit: a hold starts
inline constexpr double kReleaseShare = 0.25;  //!< ... and ends when every servo behind is within this
//! The resume's length in periods. Over it the goals fall 5 periods behind the plan, which a servo
//! at the planned speed gains: more than one released at kReleaseShare trails (1.4 periods at the
//! sample arm's full speed) plus the 2 of a bus still draining goals held back.
inline constexpr int kResumeRampPeriods = 20;

class CatchUp {
 public:
  explicit CatchUp(const robot::RobotDescription& robot);

  //! A reading of joint k's following error (mm or rad): a servo behind, or back on its goal.
  void on_error(std::size_t k, double error);

  //! Whether some servo is behind: the timeline is held.
  bool holding() const;

  //! Whether joint k is behind.
  bool behind(std::size_t k) const { return behind_[k]; }

  //! The Moving Speeds to send with held goals: the planned ones, the servos behind raised to the
  //! speed of their joint's velocity limit.
  std::array<std::uint16_t, robot::kJointCount> speeds(const std::array<std::uint16_t, robot::kJointCount>& planned) const;

 private:
  std::array<double, robot::kJointCount> limit_{};
  std::array<std::uint16_t, robot::kJointCount> catch_up_speed_{};
  std::array<bool, robot::kJointCount> behind_{};
};

//! The timeline's rate after a wait: cycle n of the ramp moves on by (N + n) / 2N of a sample
//! (N = kResumeRampPeriods), in whole samples: an accumulator decides each cycle whether the next
//! sends the next sample or this one again. Integer arithmetic: the same pattern on every run.
class ResumeRamp {
 public:
  //! The timeline waited: the ramp starts (again) from half the rate.
  void start();
  //! One cycle on: true to send the next sample, false to send this one again. Always true
  //! outside a ramp.
  bool advance();
  //! Whether a ramp is running.
  bool active() const { return cycle_ < kResumeRampPeriods; }
  //! Cycles into the present ramp (kResumeRampPeriods outside one).
  int cycles() const { return cycle_; }

 private:
  int cycle_ = kResumeRampPeriods;
  int progress_ = 0;  //!< in 1/2N of a sample
};

}  // namespace scara::executor
