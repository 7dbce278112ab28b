#pragma once
// Catching up after goals arrived late (a USB stack that held the host's writes back, a bus that
// stalled): the servo behind moves at the planned speed and would never close the gap. A servo
// read behind its goal by more than kHoldShare of its following-error limit (far more than the
// lag of a servo at full speed) holds the timeline:
// the streamer sends the same sample's goals again, each servo behind at its joint's velocity
// limit, until every servo behind has been read within kReleaseShare of its limit. The tool
// keeps to its path (every joint waits at one sample); only the rest of the timeline moves.
#include <array>
#include <cstdint>

#include "robot/description.hpp"
#include "robot/joints.hpp"

namespace scara::executor {

inline constexpr double kHoldShare = 0.5;      //!< of a joint's following-error limit: a hold starts
inline constexpr double kReleaseShare = 0.25;  //!< ... and ends when every servo behind is within this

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

}  // namespace scara::executor
