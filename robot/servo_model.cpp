#include "robot/servo_model.hpp"

#include <array>
#include <numbers>

#include "robot/units.hpp"

namespace scara::robot {
namespace {

constexpr double kRpmToRadS = 2.0 * std::numbers::pi / 60.0;

// What the X series and MX (2.0) share; the rest from each model's e-Manual page.
constexpr ServoModel protocol2_model(std::string_view name, std::uint16_t number, std::uint16_t velocity_limit,
                                     double no_load_rpm, std::uint8_t temperature_limit_c, std::uint8_t min_dv,
                                     std::uint8_t max_dv) {
  return {.name = name,
          .model_number = number,
          .protocol = Protocol::v2,
          .ticks_per_range = 4096,
          .range_deg = 360.0,
          .joint_min_tick = 0,
          .joint_max_tick = 4095,
          .has_multi_turn = true,
          .multi_turn_min_tick = -1048575,
          .multi_turn_max_tick = 1048575,
          .moving_speed_unit_rpm = 0.229,
          .moving_speed_max = velocity_limit,
          .no_load_speed_rpm = no_load_rpm,
          .temperature_limit_c = temperature_limit_c,
          .min_voltage_limit_dv = min_dv,
          .max_voltage_limit_dv = max_dv};
}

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
    protocol2_model("MX-28(2.0)", model_number::kMx28Protocol2, 380, 55.0, 80, 95, 160),
    protocol2_model("XL430-W250", model_number::kXl430W250, 265, 61.0, 72, 60, 140),
    protocol2_model("XM430-W350", model_number::kXm430W350, 350, 46.0, 80, 95, 160),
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

const ServoModel* find_servo_model(Protocol protocol, std::uint16_t model_number) {
  const ServoModel* m = find_servo_model(model_number);
  return m && m->protocol == protocol ? m : nullptr;
}

std::string model_number_text(Protocol protocol, std::uint16_t model_number) {
  const ServoModel* m = find_servo_model(protocol, model_number);
  const std::string number = "model number " + std::to_string(model_number);
  return m ? std::string(m->name) + " (" + number + ")" : number;
}

}  // namespace scara::robot
