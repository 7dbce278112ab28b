#include "executor/control_table.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace scara::executor {
namespace {

using namespace reg;

// The items both models share; defaults that differ are overwritten per model below.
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

}  // namespace

std::span<const RegisterInfo> control_table(const robot::ServoModel& model) {
  if (model.model_number == robot::model_number::kAx12a) return kAx12a;
  if (model.model_number == robot::model_number::kMx28) return kMx28;
  return {};
}

const RegisterInfo* find_register(std::span<const RegisterInfo> table, std::uint8_t address) {
  for (const RegisterInfo& r : table)
    if (r.address == address) return &r;
  return nullptr;
}

int baud_rate_bps(std::uint8_t value, const robot::ServoModel& model) {
  if (model.model_number == robot::model_number::kMx28 && value >= 250 && value <= 252) return std::array{2250000, 2500000, 3000000}[value - 250];
  return static_cast<int>(std::lround(2000000.0 / (value + 1)));
}

std::uint8_t baud_register_for(int bps) {
  if (bps == 2250000) return 250;
  if (bps == 2500000) return 251;
  if (bps == 3000000) return 252;
  return static_cast<std::uint8_t>(std::clamp(std::lround(2000000.0 / bps - 1), 0L, 254L));
}

std::uint8_t control_table_end(std::span<const RegisterInfo> table) {
  std::uint8_t end = 0;
  for (const RegisterInfo& r : table) end = std::max<std::uint8_t>(end, static_cast<std::uint8_t>(r.address + r.size));
  return end;
}

}  // namespace scara::executor
