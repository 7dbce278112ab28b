#pragma once
// Dynamixel servo models as data: resolution, tick ranges and speed units (docs/dynamixel.md).
// Ticks become angles here and in servo_conversion.hpp, nowhere else.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace scara::robot {

//! Model numbers (control-table address 0) as the servos report them (docs/dynamixel.md).
namespace model_number {
inline constexpr std::uint16_t kAx12a = 12;
inline constexpr std::uint16_t kMx28 = 29;
inline constexpr std::uint16_t kMx28Protocol2 = 30;  //!< an MX-28 with Protocol 2.0 firmware
inline constexpr std::uint16_t kXm430W350 = 1020;
inline constexpr std::uint16_t kXl430W250 = 1060;
}  // namespace model_number

//! The Dynamixel protocol a servo's firmware speaks: packets, control table and units differ.
enum class Protocol : std::uint8_t { v1 = 1, v2 = 2 };
//! "1.0" or "2.0".
inline const char* protocol_name(Protocol p) { return p == Protocol::v2 ? "2.0" : "1.0"; }

struct ServoModel {
  std::string_view name;           //!< as written in a robot description, e.g. "MX-28"
  std::uint16_t model_number;      //!< control-table address 0
  Protocol protocol;               //!< what its firmware speaks
  int ticks_per_range;             //!< ticks spanning range_deg (AX-12A: 1024 over 300 deg)
  double range_deg;                //!< angle covered by ticks_per_range in joint mode
  std::int32_t joint_min_tick;     //!< goal position range in joint (2.0: Position Control) mode
  std::int32_t joint_max_tick;
  bool has_multi_turn;             //!< 1.0: MX, CW = CCW = 4095; 2.0: Extended Position Control mode
  std::int32_t multi_turn_min_tick;
  std::int32_t multi_turn_max_tick;
  //! One unit of the speed streamed with each goal: Moving Speed (1.0, address 32) or Profile
  //! Velocity (2.0, address 112, velocity-based profile).
  double moving_speed_unit_rpm;
  std::uint16_t moving_speed_max;  //!< largest such value the program may stream (2.0: the factory Velocity Limit)
  double no_load_speed_rpm;        //!< the servo never turns faster than this (at 12 V)
  std::uint8_t temperature_limit_c;   //!< factory Temperature Limit
  std::uint8_t min_voltage_limit_dv;  //!< factory Min Voltage Limit, 0.1 V units
  std::uint8_t max_voltage_limit_dv;  //!< factory Max Voltage Limit, 0.1 V units

  double ticks_per_rad() const;
  //! Moving Speed units per rad/s of motor speed.
  double speed_units_per_rad_s() const;
  double no_load_speed_rad_s() const;
};

//! Every servo model the project knows.
std::span<const ServoModel> servo_models();
//! The model with this name, or nothing.
const ServoModel* find_servo_model(std::string_view name);
//! The model with this model number (as read from address 0), or nothing.
const ServoModel* find_servo_model(std::uint16_t model_number);
//! The same when the model speaks this protocol (an MX-28 with 2.0 firmware is not a Protocol
//! 1.0 servo), else nothing.
const ServoModel* find_servo_model(Protocol protocol, std::uint16_t model_number);
//! How messages name a model number: "XL430-W250 (model number 1060)", or "model number 30" for a
//! model the project does not drive on this protocol.
std::string model_number_text(Protocol protocol, std::uint16_t model_number);

}  // namespace scara::robot
