#include "robot/servo_model.hpp"

#include <array>
#include <numbers>

#include "robot/units.hpp"

namespace scara::robot {
namespace {

constexpr double kRpmToRadS = 2.0 * std::numbers::pi / 60.0;

constexpr std::array<ServoModel, 5> kModels{{
    {.name = "AX-12A",
     .model_number = model_number::kAx12a,
     .protocol = Protocol::v1,
     .ticks_per_range = 1024,
     .range_deg = 300.0,
     .joint_min_tick = 0,
     .joint_max_tick = 1023,
     .has_multi_turn = false,
     .multi_turn_min_tick = 0,
     .multi_turn_max_tick = 0,
     .moving_speed_unit_rpm = 0.111,
     .moving_speed_max = 1023,
     .no_load_speed_rpm = 59.0,
     .temperature_limit_c = 70,
     .min_voltage_limit_dv = 60,
     .max_voltage_limit_dv = 140},
    {.name = "MX-28",
     .model_number = model_number::kMx28,
     .protocol = Protocol::v1,
     .ticks_per_range = 4096,
     .range_deg = 360.0,
     .joint_min_tick = 0,
     .joint_max_tick = 4095,
     .has_multi_turn = true,
     .multi_turn_min_tick = -28672,
     .multi_turn_max_tick = 28672,
     .moving_speed_unit_rpm = 0.114,
     .moving_speed_max = 1023,
     .no_load_speed_rpm = 55.0,
     .temperature_limit_c = 80,
     .min_voltage_limit_dv = 60,
     .max_voltage_limit_dv = 160},
    // Protocol 2.0 servos: 4096 ticks per turn, Extended Position Control mode for multi-turn,
    // Profile Velocity in 0.229 rpm (docs/dynamixel.md, Protocol 2.0 servos).
    {.name = "MX-28(2.0)",
     .model_number = model_number::kMx28Protocol2,
     .protocol = Protocol::v2,
     .ticks_per_range = 4096,
     .range_deg = 360.0,
     .joint_min_tick = 0,
     .joint_max_tick = 4095,
     .has_multi_turn = true,
     .multi_turn_min_tick = -1048575,
     .multi_turn_max_tick = 1048575,
     .moving_speed_unit_rpm = 0.229,
     .moving_speed_max = 380,
     .no_load_speed_rpm = 55.0,
     .temperature_limit_c = 80,
     .min_voltage_limit_dv = 95,
     .max_voltage_limit_dv = 160},
    {.name = "XL430-W250",
     .model_number = model_number::kXl430W250,
     .protocol = Protocol::v2,
     .ticks_per_range = 4096,
     .range_deg = 360.0,
     .joint_min_tick = 0,
     .joint_max_tick = 4095,
     .has_multi_turn = true,
     .multi_turn_min_tick = -1048575,
     .multi_turn_max_tick = 1048575,
     .moving_speed_unit_rpm = 0.229,
     .moving_speed_max = 265,
     .no_load_speed_rpm = 61.0,
     .temperature_limit_c = 72,
     .min_voltage_limit_dv = 60,
     .max_voltage_limit_dv = 140},
    {.name = "XM430-W350",
     .model_number = model_number::kXm430W350,
     .protocol = Protocol::v2,
     .ticks_per_range = 4096,
     .range_deg = 360.0,
     .joint_min_tick = 0,
     .joint_max_tick = 4095,
     .has_multi_turn = true,
     .multi_turn_min_tick = -1048575,
     .multi_turn_max_tick = 1048575,
     .moving_speed_unit_rpm = 0.229,
     .moving_speed_max = 350,
     .no_load_speed_rpm = 46.0,
     .temperature_limit_c = 80,
     .min_voltage_limit_dv = 95,
     .max_voltage_limit_dv = 160},
}};

}  // namespace

double ServoModel::ticks_per_rad() const {
  return ticks_per_range / deg_to_rad(range_deg);
}

double ServoModel::speed_units_per_rad_s() const {
  return 1.0 / (moving_speed_unit_rpm * kRpmToRadS);
}

double ServoModel::no_load_speed_rad_s() const { return no_load_speed_rpm * kRpmToRadS; }

std::span<const ServoModel> servo_models() { return kModels; }

const ServoModel* find_servo_model(std::string_view name) {
  for (const ServoModel& m : kModels)
    if (m.name == name) return &m;
  return nullptr;
}

const ServoModel* find_servo_model(std::uint16_t model_number) {
  for (const ServoModel& m : kModels)
    if (m.model_number == model_number) return &m;
  return nullptr;
}

}  // namespace scara::robot
