#include "executor/control_table.hpp"

#include <algorithm>
#include <array>

namespace scara::executor {
namespace {

using namespace reg;

// The items both models share; defaults that differ are overwritten per model below.
constexpr std::array<RegisterInfo, 31> kAx12a{{
    {kModelNumber, 2, false, 12, "Model Number"},
    {kFirmwareVersion, 1, false, 24, "Firmware Version"},
    {kId, 1, true, 1, "ID"},
    {kBaudRate, 1, true, 1, "Baud Rate"},
    {kReturnDelayTime, 1, true, 250, "Return Delay Time"},
    {kCwAngleLimit, 2, true, 0, "CW Angle Limit"},
    {kCcwAngleLimit, 2, true, 1023, "CCW Angle Limit"},
    {kTemperatureLimit, 1, true, 70, "Temperature Limit"},
    {kMinVoltageLimit, 1, true, 60, "Min Voltage Limit"},
    {kMaxVoltageLimit, 1, true, 140, "Max Voltage Limit"},
    {kMaxTorque, 2, true, 1023, "Max Torque"},
    {kStatusReturnLevel, 1, true, 2, "Status Return Level"},
    {kAlarmLed, 1, true, 36, "Alarm LED"},
    {kShutdown, 1, true, 36, "Shutdown"},
    {kTorqueEnable, 1, true, 0, "Torque Enable"},
    {kLed, 1, true, 0, "LED"},
    {26, 1, true, 1, "CW Compliance Margin"},
    {27, 1, true, 1, "CCW Compliance Margin"},
    {28, 1, true, 32, "CW Compliance Slope"},
    {29, 1, true, 32, "CCW Compliance Slope"},
    {kGoalPosition, 2, true, 0, "Goal Position"},
    {kMovingSpeed, 2, true, 0, "Moving Speed"},
    {kTorqueLimit, 2, true, 1023, "Torque Limit"},
    {kPresentPosition, 2, false, 0, "Present Position"},
    {kPresentSpeed, 2, false, 0, "Present Speed"},
    {kPresentLoad, 2, false, 0, "Present Load"},
    {kPresentVoltage, 1, false, 120, "Present Voltage"},
    {kPresentTemperature, 1, false, 30, "Present Temperature"},
    {kRegistered, 1, false, 0, "Registered"},
    {kMoving, 1, false, 0, "Moving"},
    {kLock, 1, true, 0, "Lock"},
}};

constexpr std::array<RegisterInfo, 33> kMx28{{
    {kModelNumber, 2, false, 29, "Model Number"},
    {kFirmwareVersion, 1, false, 36, "Firmware Version"},
    {kId, 1, true, 1, "ID"},
    {kBaudRate, 1, true, 34, "Baud Rate"},
    {kReturnDelayTime, 1, true, 250, "Return Delay Time"},
    {kCwAngleLimit, 2, true, 0, "CW Angle Limit"},
    {kCcwAngleLimit, 2, true, 4095, "CCW Angle Limit"},
    {kTemperatureLimit, 1, true, 80, "Temperature Limit"},
    {kMinVoltageLimit, 1, true, 60, "Min Voltage Limit"},
    {kMaxVoltageLimit, 1, true, 160, "Max Voltage Limit"},
    {kMaxTorque, 2, true, 1023, "Max Torque"},
    {kStatusReturnLevel, 1, true, 2, "Status Return Level"},
    {kAlarmLed, 1, true, 36, "Alarm LED"},
    {kShutdown, 1, true, 36, "Shutdown"},
    {kMultiTurnOffset, 2, true, 0, "Multi Turn Offset"},
    {kResolutionDivider, 1, true, 1, "Resolution Divider"},
    {kTorqueEnable, 1, true, 0, "Torque Enable"},
    {kLed, 1, true, 0, "LED"},
    {26, 1, true, 0, "D Gain"},
    {27, 1, true, 0, "I Gain"},
    {28, 1, true, 32, "P Gain"},
    {kGoalPosition, 2, true, 0, "Goal Position"},
    {kMovingSpeed, 2, true, 0, "Moving Speed"},
    {kTorqueLimit, 2, true, 1023, "Torque Limit"},
    {kPresentPosition, 2, false, 0, "Present Position"},
    {kPresentSpeed, 2, false, 0, "Present Speed"},
    {kPresentLoad, 2, false, 0, "Present Load"},
    {kPresentVoltage, 1, false, 120, "Present Voltage"},
    {kPresentTemperature, 1, false, 30, "Present Temperature"},
    {kRegistered, 1, false, 0, "Registered"},
    {kMoving, 1, false, 0, "Moving"},
    {kLock, 1, true, 0, "Lock"},
    {kGoalAcceleration, 1, true, 0, "Goal Acceleration"},
}};

}  // namespace

std::span<const RegisterInfo> control_table(const robot::ServoModel& model) {
  if (model.model_number == 12) return kAx12a;
  if (model.model_number == 29) return kMx28;
  return {};
}

const RegisterInfo* find_register(std::span<const RegisterInfo> table, std::uint8_t address) {
  for (const RegisterInfo& r : table)
    if (r.address == address) return &r;
  return nullptr;
}

std::uint8_t control_table_end(std::span<const RegisterInfo> table) {
  std::uint8_t end = 0;
  for (const RegisterInfo& r : table) end = std::max<std::uint8_t>(end, static_cast<std::uint8_t>(r.address + r.size));
  return end;
}

}  // namespace scara::executor
