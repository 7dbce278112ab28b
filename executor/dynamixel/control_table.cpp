#include "executor/dynamixel/control_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace scara::executor {
namespace {

using namespace reg;

// Protocol 1.0: the AX-12A's items, then the MX-28's (the same items with its own defaults, and more).
constexpr std::array<RegisterInfo, 32> kAx12a{{
    {kModelNumber, 2, false, robot::model_number::kAx12a, "Model Number"},
    {kFirmwareVersion, 1, false, 24, "Firmware Version"},
    {kId, 1, true, 1, "ID", 0, 253},
    {kBaudRate, 1, true, 1, "Baud Rate", 0, 254},
    {kReturnDelayTime, 1, true, 250, "Return Delay Time", 0, 254},
    {kCwAngleLimit, 2, true, 0, "CW Angle Limit", 0, 1023},
    {kCcwAngleLimit, 2, true, 1023, "CCW Angle Limit", 0, 1023},
    {kTemperatureLimit, 1, true, 70, "Temperature Limit", 0, 99},
    {kMinVoltageLimit, 1, true, 60, "Min Voltage Limit", 50, 250},
    {kMaxVoltageLimit, 1, true, 140, "Max Voltage Limit", 50, 250},
    {kMaxTorque, 2, true, 1023, "Max Torque", 0, 1023},
    {kStatusReturnLevel, 1, true, 2, "Status Return Level", 0, 2},
    {kAlarmLed, 1, true, 36, "Alarm LED", 0, 127},
    {kShutdown, 1, true, 36, "Shutdown", 0, 127},
    {kTorqueEnable, 1, true, 0, "Torque Enable", 0, 1},
    {kLed, 1, true, 0, "LED", 0, 1},
    {26, 1, true, 1, "CW Compliance Margin", 0, 255},
    {27, 1, true, 1, "CCW Compliance Margin", 0, 255},
    {28, 1, true, 32, "CW Compliance Slope", 1, 254},
    {29, 1, true, 32, "CCW Compliance Slope", 1, 254},
    {kGoalPosition, 2, true, 0, "Goal Position", 0, 1023},
    {kMovingSpeed, 2, true, 0, "Moving Speed", 0, 1023},
    {kTorqueLimit, 2, true, 1023, "Torque Limit", 0, 1023},
    {kPresentPosition, 2, false, 0, "Present Position"},
    {kPresentSpeed, 2, false, 0, "Present Speed"},
    {kPresentLoad, 2, false, 0, "Present Load"},
    {kPresentVoltage, 1, false, 120, "Present Voltage"},
    {kPresentTemperature, 1, false, 30, "Present Temperature"},
    {kRegistered, 1, false, 0, "Registered"},
    {kMoving, 1, false, 0, "Moving"},
    {kLock, 1, true, 0, "Lock", 0, 1},
    {kPunch, 2, true, 32, "Punch", 32, 1023},
}};

constexpr std::array<RegisterInfo, 34> kMx28{{
    {kModelNumber, 2, false, robot::model_number::kMx28, "Model Number"},
    {kFirmwareVersion, 1, false, 36, "Firmware Version"},
    {kId, 1, true, 1, "ID", 0, 253},
    {kBaudRate, 1, true, 34, "Baud Rate", 0, 254},
    {kReturnDelayTime, 1, true, 250, "Return Delay Time", 0, 254},
    {kCwAngleLimit, 2, true, 0, "CW Angle Limit", 0, 4095},
    {kCcwAngleLimit, 2, true, 4095, "CCW Angle Limit", 0, 4095},
    {kTemperatureLimit, 1, true, 80, "Temperature Limit", 0, 99},
    {kMinVoltageLimit, 1, true, 60, "Min Voltage Limit", 50, 160},
    {kMaxVoltageLimit, 1, true, 160, "Max Voltage Limit", 50, 160},
    {kMaxTorque, 2, true, 1023, "Max Torque", 0, 1023},
    {kStatusReturnLevel, 1, true, 2, "Status Return Level", 0, 2},
    {kAlarmLed, 1, true, 36, "Alarm LED", 0, 127},
    {kShutdown, 1, true, 36, "Shutdown", 0, 127},
    {kMultiTurnOffset, 2, true, 0, "Multi Turn Offset", -24576, 24576},
    {kResolutionDivider, 1, true, 1, "Resolution Divider", 1, 4},
    {kTorqueEnable, 1, true, 0, "Torque Enable", 0, 1},
    {kLed, 1, true, 0, "LED", 0, 1},
    {26, 1, true, 0, "D Gain", 0, 254},
    {27, 1, true, 0, "I Gain", 0, 254},
    {28, 1, true, 32, "P Gain", 0, 254},
    {kGoalPosition, 2, true, 0, "Goal Position", 0, 4095},
    {kMovingSpeed, 2, true, 0, "Moving Speed", 0, 1023},
    {kTorqueLimit, 2, true, 1023, "Torque Limit", 0, 1023},
    {kPresentPosition, 2, false, 0, "Present Position"},
    {kPresentSpeed, 2, false, 0, "Present Speed"},
    {kPresentLoad, 2, false, 0, "Present Load"},
    {kPresentVoltage, 1, false, 120, "Present Voltage"},
    {kPresentTemperature, 1, false, 30, "Present Temperature"},
    {kRegistered, 1, false, 0, "Registered"},
    {kMoving, 1, false, 0, "Moving"},
    {kLock, 1, true, 0, "Lock", 0, 1},
    {kPunch, 2, true, 0, "Punch", 0, 1023},
    {kGoalAcceleration, 1, true, 0, "Goal Acceleration", 0, 254},
}};

// Protocol 2.0: the items the XL430-W250, XM430-W350 and MX-28 (2.0) share, with the XL430's
// defaults; each model's differences below replace or add items by address. Goal Position's
// range depends on the Operating Mode (see the simulator); Firmware Version, Present Input
// Voltage and Present Temperature are the simulator's starting values, not factory facts.
constexpr std::array<RegisterInfo, 46> kX430Common{{
    {reg2::kModelNumber, 2, false, robot::model_number::kXl430W250, "Model Number"},
    {2, 4, false, 0, "Model Information"},
    {reg2::kFirmwareVersion, 1, false, 46, "Firmware Version"},
    {reg2::kId, 1, true, 1, "ID", 0, 252},
    {reg2::kBaudRate, 1, true, 1, "Baud Rate", 0, 7},
    {reg2::kReturnDelayTime, 1, true, 250, "Return Delay Time", 0, 254},
    {reg2::kDriveMode, 1, true, 0, "Drive Mode", 0, 13},
    {reg2::kOperatingMode, 1, true, reg2::kPositionMode, "Operating Mode", 0, 16},
    {12, 1, true, 255, "Secondary(Shadow) ID", 0, 255},
    {13, 1, true, 2, "Protocol Type", 1, 2},
    {reg2::kHomingOffset, 4, true, 0, "Homing Offset", -1044479, 1044479},
    {24, 4, true, 10, "Moving Threshold", 0, 1023},
    {reg2::kTemperatureLimit, 1, true, 72, "Temperature Limit", 0, 100},
    {reg2::kMaxVoltageLimit, 2, true, 140, "Max Voltage Limit", 60, 140},
    {reg2::kMinVoltageLimit, 2, true, 60, "Min Voltage Limit", 60, 140},
    {36, 2, true, 885, "PWM Limit", 0, 885},
    {reg2::kVelocityLimit, 4, true, 265, "Velocity Limit", 0, 1023},
    {reg2::kMaxPositionLimit, 4, true, 4095, "Max Position Limit", 0, 4095},
    {reg2::kMinPositionLimit, 4, true, 0, "Min Position Limit", 0, 4095},
    {reg2::kShutdown, 1, true, 52, "Shutdown", 0, 255},
    {reg2::kTorqueEnable, 1, true, 0, "Torque Enable", 0, 1},
    {reg2::kLed, 1, true, 0, "LED", 0, 1},
    {reg2::kStatusReturnLevel, 1, true, 2, "Status Return Level", 0, 2},
    {reg2::kRegisteredInstruction, 1, false, 0, "Registered Instruction"},
    {reg2::kHardwareErrorStatus, 1, false, 0, "Hardware Error Status"},
    {76, 2, true, 1000, "Velocity I Gain", 0, 16383},
    {78, 2, true, 100, "Velocity P Gain", 0, 16383},
    {80, 2, true, 4000, "Position D Gain", 0, 16383},
    {82, 2, true, 0, "Position I Gain", 0, 16383},
    {84, 2, true, 640, "Position P Gain", 0, 16383},
    {88, 2, true, 0, "Feedforward 2nd Gain", 0, 16383},
    {90, 2, true, 0, "Feedforward 1st Gain", 0, 16383},
    {98, 1, true, 0, "Bus Watchdog", 0, 127},
    {100, 2, true, 0, "Goal PWM", -885, 885},
    {104, 4, true, 0, "Goal Velocity", -1023, 1023},
    {reg2::kProfileAcceleration, 4, true, 0, "Profile Acceleration", 0, 32767},
    {reg2::kProfileVelocity, 4, true, 0, "Profile Velocity", 0, 32767},
    {reg2::kGoalPosition, 4, true, 0, "Goal Position", 0, 4095},
    {120, 2, false, 0, "Realtime Tick"},
    {reg2::kMoving, 1, false, 0, "Moving"},
    {123, 1, false, 0, "Moving Status"},
    {124, 2, false, 0, "Present PWM"},
    {reg2::kPresentLoad, 2, false, 0, "Present Load"},
    {reg2::kPresentVelocity, 4, false, 0, "Present Velocity"},
    {reg2::kPresentPosition, 4, false, 0, "Present Position"},
    {reg2::kPresentInputVoltage, 2, false, 120, "Present Input Voltage"},
}};
constexpr std::array<RegisterInfo, 1> kXl430Own{{
    {reg2::kPresentTemperature, 1, false, 30, "Present Temperature"},
}};
constexpr std::array<RegisterInfo, 14> kXm430Own{{
    {reg2::kModelNumber, 2, false, robot::model_number::kXm430W350, "Model Number"},
    {reg2::kTemperatureLimit, 1, true, 80, "Temperature Limit", 0, 100},
    {reg2::kMaxVoltageLimit, 2, true, 160, "Max Voltage Limit", 95, 160},
    {reg2::kMinVoltageLimit, 2, true, 95, "Min Voltage Limit", 95, 160},
    {38, 2, true, 1193, "Current Limit", 0, 1193},
    {40, 4, true, 32767, "Acceleration Limit", 0, 32767},
    {reg2::kVelocityLimit, 4, true, 350, "Velocity Limit", 0, 1023},
    {76, 2, true, 1920, "Velocity I Gain", 0, 16383},
    {80, 2, true, 0, "Position D Gain", 0, 16383},
    {84, 2, true, 800, "Position P Gain", 0, 16383},
    {102, 2, true, 0, "Goal Current", -1193, 1193},
    {reg2::kPresentLoad, 2, false, 0, "Present Current"},
    {reg2::kPresentTemperature, 1, false, 30, "Present Temperature"},
    {reg2::kPresentInputVoltage, 2, false, 120, "Present Input Voltage"},
}};
constexpr std::array<RegisterInfo, 11> kMx28v2Own{{
    {reg2::kModelNumber, 2, false, robot::model_number::kMx28Protocol2, "Model Number"},
    {reg2::kTemperatureLimit, 1, true, 80, "Temperature Limit", 0, 100},
    {reg2::kMaxVoltageLimit, 2, true, 160, "Max Voltage Limit", 95, 160},
    {reg2::kMinVoltageLimit, 2, true, 95, "Min Voltage Limit", 95, 160},
    {40, 4, true, 32767, "Acceleration Limit", 0, 32767},
    {reg2::kVelocityLimit, 4, true, 380, "Velocity Limit", 0, 1023},
    {76, 2, true, 1920, "Velocity I Gain", 0, 16383},
    {80, 2, true, 0, "Position D Gain", 0, 16383},
    {84, 2, true, 850, "Position P Gain", 0, 16383},
    {reg2::kPresentTemperature, 1, false, 30, "Present Temperature"},
    {reg2::kPresentInputVoltage, 2, false, 120, "Present Input Voltage"},
}};

// The common items with a model's own replacing those at the same address, by address.
std::vector<RegisterInfo> merged(std::span<const RegisterInfo> common, std::span<const RegisterInfo> own) {
  std::vector<RegisterInfo> table(own.begin(), own.end());
  for (const RegisterInfo& r : common)
    if (!find_register(own, r.address)) table.push_back(r);
  std::sort(table.begin(), table.end(), [](const RegisterInfo& a, const RegisterInfo& b) { return a.address < b.address; });
  return table;
}

}  // namespace

std::span<const RegisterInfo> control_table(const robot::ServoModel& model) {
  static const std::vector<RegisterInfo> xl430 = merged(kX430Common, kXl430Own);
  static const std::vector<RegisterInfo> xm430 = merged(kX430Common, kXm430Own);
  static const std::vector<RegisterInfo> mx28v2 = merged(kX430Common, kMx28v2Own);
  switch (model.model_number) {
    case robot::model_number::kAx12a: return kAx12a;
    case robot::model_number::kMx28: return kMx28;
    case robot::model_number::kXl430W250: return xl430;
    case robot::model_number::kXm430W350: return xm430;
    case robot::model_number::kMx28Protocol2: return mx28v2;
  }
  return {};
}

const MotionRegisters& motion_registers(robot::Protocol protocol) {
  static constexpr MotionRegisters kV1{reg::kTorqueEnable, reg::kGoalPosition, reg::kGoalAndSpeedBytes, reg::kPresentPosition, 2};
  static constexpr MotionRegisters kV2{reg2::kTorqueEnable, reg2::kProfileVelocity, reg2::kProfileAndGoalBytes,
                                       reg2::kPresentPosition, reg2::kPositionBytes};
  return protocol == robot::Protocol::v2 ? kV2 : kV1;
}

std::string describe_hardware_error(std::uint8_t bits) {
  static constexpr std::array<std::pair<std::uint8_t, const char*>, 5> kNames{{
      {reg2::kHardwareInputVoltage, "input voltage"},
      {reg2::kHardwareOverheating, "overheating"},
      {reg2::kHardwareEncoder, "motor encoder"},
      {reg2::kHardwareElectricalShock, "electrical shock"},
      {reg2::kHardwareOverload, "overload"},
  }};
  std::string text;
  for (const auto& [bit, name] : kNames) {
    if (!(bits & bit)) continue;
    if (!text.empty()) text += "+";
    text += name;
  }
  return text.empty() ? "none" : text;
}

const RegisterInfo* find_register(std::span<const RegisterInfo> table, std::uint8_t address) {
  for (const RegisterInfo& r : table)
    if (r.address == address) return &r;
  return nullptr;
}

int baud_rate_bps(std::uint8_t value, const robot::ServoModel& model) {
  if (model.protocol == robot::Protocol::v2) {
    static constexpr std::array<int, 8> kRates{9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000};
    return value < kRates.size() ? kRates[value] : 0;
  }
  if (model.model_number == robot::model_number::kMx28 && value >= 250 && value <= 252) return std::array{2250000, 2500000, 3000000}[value - 250];
  return static_cast<int>(std::lround(2000000.0 / (value + 1)));
}

std::uint8_t baud_register_for(int bps) {
  if (bps == 2250000) return 250;
  if (bps == 2500000) return 251;
  if (bps == 3000000) return 252;
  return static_cast<std::uint8_t>(std::clamp(std::lround(2000000.0 / bps - 1), 0L, 254L));
}

std::uint8_t baud_register_for(int bps, const robot::ServoModel& model) {
  if (model.protocol == robot::Protocol::v1) return baud_register_for(bps);
  std::uint8_t best = 0;
  for (std::uint8_t v = 1; v < 8; ++v)
    if (std::abs(baud_rate_bps(v, model) - bps) < std::abs(baud_rate_bps(best, model) - bps)) best = v;
  return best;
}

}  // namespace scara::executor
