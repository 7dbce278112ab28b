#pragma once
// Control tables of the servo models in robot/servo_model.hpp, as data (docs/dynamixel.md):
// address, size, access, factory default, Protocol 1.0 (reg::) and 2.0 (reg2::). The executor
// reads and writes by these addresses; the simulator builds its memory from the same tables.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "robot/servo_model.hpp"

namespace scara::executor {

namespace reg {
inline constexpr std::uint8_t kModelNumber = 0;
inline constexpr std::uint8_t kFirmwareVersion = 2;
inline constexpr std::uint8_t kId = 3;
inline constexpr std::uint8_t kBaudRate = 4;
inline constexpr std::uint8_t kReturnDelayTime = 5;
inline constexpr std::uint8_t kCwAngleLimit = 6;
inline constexpr std::uint8_t kCcwAngleLimit = 8;
inline constexpr std::uint8_t kTemperatureLimit = 11;
inline constexpr std::uint8_t kMinVoltageLimit = 12;
inline constexpr std::uint8_t kMaxVoltageLimit = 13;
inline constexpr std::uint8_t kMaxTorque = 14;
inline constexpr std::uint8_t kStatusReturnLevel = 16;
inline constexpr std::uint8_t kAlarmLed = 17;
inline constexpr std::uint8_t kShutdown = 18;
inline constexpr std::uint8_t kMultiTurnOffset = 20;
inline constexpr std::uint8_t kResolutionDivider = 22;
inline constexpr std::uint8_t kTorqueEnable = 24;
inline constexpr std::uint8_t kLed = 25;
inline constexpr std::uint8_t kGoalPosition = 30;
inline constexpr std::uint8_t kMovingSpeed = 32;
//! Goal Position and Moving Speed, written together each cycle: two 2-byte registers.
inline constexpr std::uint8_t kGoalAndSpeedBytes = 4;
inline constexpr std::uint8_t kTorqueLimit = 34;
inline constexpr std::uint8_t kPresentPosition = 36;
inline constexpr std::uint8_t kPresentSpeed = 38;
inline constexpr std::uint8_t kPresentLoad = 40;
inline constexpr std::uint8_t kPresentVoltage = 42;
inline constexpr std::uint8_t kPresentTemperature = 43;
inline constexpr std::uint8_t kRegistered = 44;
inline constexpr std::uint8_t kMoving = 46;
inline constexpr std::uint8_t kLock = 47;
inline constexpr std::uint8_t kPunch = 48;
inline constexpr std::uint8_t kGoalAcceleration = 73;
//! Addresses below this are EEPROM (kept across power cycles), the rest RAM.
inline constexpr std::uint8_t kEepromEnd = 24;
//! CW = CCW = this selects multi-turn on an MX servo.
inline constexpr std::uint16_t kMultiTurnAngleLimit = 4095;
}  // namespace reg

//! Protocol 2.0 control table addresses (X series and MX 2.0 firmware; docs/dynamixel.md).
namespace reg2 {
inline constexpr std::uint8_t kModelNumber = 0;
inline constexpr std::uint8_t kFirmwareVersion = 6;
inline constexpr std::uint8_t kId = 7;
inline constexpr std::uint8_t kBaudRate = 8;
inline constexpr std::uint8_t kReturnDelayTime = 9;
inline constexpr std::uint8_t kDriveMode = 10;
inline constexpr std::uint8_t kOperatingMode = 11;
inline constexpr std::uint8_t kHomingOffset = 20;
inline constexpr std::uint8_t kTemperatureLimit = 31;
inline constexpr std::uint8_t kMaxVoltageLimit = 32;
inline constexpr std::uint8_t kMinVoltageLimit = 34;
inline constexpr std::uint8_t kVelocityLimit = 44;
inline constexpr std::uint8_t kMaxPositionLimit = 48;
inline constexpr std::uint8_t kMinPositionLimit = 52;
inline constexpr std::uint8_t kShutdown = 63;
inline constexpr std::uint8_t kTorqueEnable = 64;
inline constexpr std::uint8_t kLed = 65;
inline constexpr std::uint8_t kStatusReturnLevel = 68;
inline constexpr std::uint8_t kRegisteredInstruction = 69;
inline constexpr std::uint8_t kHardwareErrorStatus = 70;
inline constexpr std::uint8_t kProfileAcceleration = 108;
inline constexpr std::uint8_t kProfileVelocity = 112;
inline constexpr std::uint8_t kGoalPosition = 116;
//! Profile Velocity (112) and Goal Position (116), adjacent: one 8-byte SYNC_WRITE per cycle.
inline constexpr std::uint8_t kProfileAndGoalBytes = 8;
inline constexpr std::uint8_t kMoving = 122;
inline constexpr std::uint8_t kPresentLoad = 126;  //!< Present Current on an XM430
inline constexpr std::uint8_t kPresentVelocity = 128;
inline constexpr std::uint8_t kPresentPosition = 132;
inline constexpr std::uint8_t kPositionBytes = 4;
inline constexpr std::uint8_t kPresentInputVoltage = 144;
inline constexpr std::uint8_t kPresentTemperature = 146;
//! Addresses below this are EEPROM (writable only with torque off), the rest RAM.
inline constexpr std::uint8_t kEepromEnd = 64;
//! Operating Mode values.
inline constexpr std::uint8_t kPositionMode = 3;
inline constexpr std::uint8_t kExtendedPositionMode = 4;
//! Drive Mode bits: reverse direction, and time-based (not velocity-based) profile.
inline constexpr std::uint8_t kDriveModeReverse = 0x01;
inline constexpr std::uint8_t kDriveModeTimeBasedProfile = 0x04;
//! Hardware Error Status bits (the Alert bit of a status says one is set).
inline constexpr std::uint8_t kHardwareInputVoltage = 0x01;
inline constexpr std::uint8_t kHardwareOverheating = 0x04;
inline constexpr std::uint8_t kHardwareEncoder = 0x08;
inline constexpr std::uint8_t kHardwareElectricalShock = 0x10;
inline constexpr std::uint8_t kHardwareOverload = 0x20;
}  // namespace reg2

//! The registers the executor drives each servo with, per protocol.
struct MotionRegisters {
  std::uint16_t torque_enable;
  std::uint16_t goal_write;        //!< first address of the per-cycle SYNC_WRITE
  std::uint16_t goal_write_bytes;  //!< 1.0: Goal Position + Moving Speed; 2.0: Profile Velocity + Goal Position
  std::uint16_t present_position;
  std::uint16_t position_bytes;    //!< 1.0: 2 (signed in multi-turn mode), 2.0: 4 (signed)
};
const MotionRegisters& motion_registers(robot::Protocol protocol);

//! "overload+overheating" for the set Hardware Error Status bits, "none" for 0.
std::string describe_hardware_error(std::uint8_t bits);

//! One control-table item.
struct RegisterInfo {
  std::uint8_t address = 0;
  std::uint8_t size = 1;          //!< bytes, 1, 2 or 4 (little-endian)
  bool writable = true;           //!< false: read-only
  std::uint16_t factory_default = 0;
  std::string_view name;
  //! Values a write may set (an item with min < 0 is signed); outside: the Range error bit (1.0)
  //! or the data range error (2.0).
  //! Goal Position and Moving Speed depend on the mode as well (see the simulator).
  std::int32_t min = 0;
  std::int32_t max = 0;
};

//! The control table of a model (by model number), empty if the model has none here.
std::span<const RegisterInfo> control_table(const robot::ServoModel& model);

//! The item starting at an address, or nothing.
const RegisterInfo* find_register(std::span<const RegisterInfo> table, std::uint8_t address);

//! The bit rate a Baud Rate register value selects. Protocol 1.0: 2 000 000 / (value + 1), on
//! an MX also 250, 251, 252 for 2.25, 2.5 and 3 Mbps. Protocol 2.0: 0..7 = 9600, 57 600,
//! 115 200, 1M, 2M, 3M, 4M, 4.5M bps (0 for another value).
int baud_rate_bps(std::uint8_t value, const robot::ServoModel& model);

//! The Baud Rate register value of a bit rate (the nearest 2 000 000 / (value + 1)).
std::uint8_t baud_register_for(int bps);
//! The same for a model: Protocol 1.0 as above, 2.0 the nearest rate of its table.
std::uint8_t baud_register_for(int bps, const robot::ServoModel& model);

}  // namespace scara::executor
