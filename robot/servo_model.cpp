#include "robot/servo_model.hpp"

#include <array>
#include <numbers>

#include "robot/units.hpp"

namespace scara::robot {
namespace {

constexpr double kRpmToRadS = 2.0 * std::numbers::pi / 60.0;

constexpr std::array<ServoModel, 2> kModels{{
    {.name = "AX-12A",
     .model_number = model_number::kAx12a,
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
