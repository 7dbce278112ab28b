#pragma once
// What `scara-exec setup` needs from a bus, whatever its protocol: the standard rates, finding
// the servos at one rate, reading a servo's settings, writing one setting. Settings are named,
// not addressed, so the planner (setup_plan.hpp) never sees a control table; each protocol maps
// them to its own registers. Protocol1SetupBus is the Protocol 1.0 one (AX-12A, MX-28);
// Protocol2SetupBus (protocol2_setup_bus.hpp) the Protocol 2.0 one.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "executor/dynamixel/baud.hpp"
#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "robot/description.hpp"
#include "base/expected.hpp"

namespace scara::executor {

//! A servo setting that setup reads, compares with the description and writes.
enum class Setting {
  id,
  baud_rate,            //!< the register's raw value (the protocol knows the bit rate it selects)
  return_delay,         //!< raw, the protocol's units
  cw_angle_limit,       //!< ticks
  ccw_angle_limit,      //!< ticks
  status_return_level,
  multi_turn_offset,    //!< ticks (MX)
  resolution_divider,   //!< (MX)
  // Protocol 2.0: the mode is a register of its own, the limits are position limits.
  operating_mode,       //!< 3 Position, 4 Extended Position, ...
  drive_mode,           //!< bits: reverse direction, time-based profile, ...
  homing_offset,        //!< ticks, added to the present position
  min_position_limit,   //!< ticks (Position mode)
  max_position_limit,   //!< ticks (Position mode)
};

struct SettingValue {
  Setting setting = Setting::id;
  std::int32_t value = 0;
};

//! One servo that answered, and what it reported.
struct FoundServo {
  int baud_bps = 0;                        //!< the host rate it answered at
  std::uint8_t id = 0;
  std::uint16_t model_number = 0;
  const robot::ServoModel* model = nullptr;  //!< nothing: a model scara-exec does not know
  std::uint8_t firmware = 0;
  bool torque_on = false;
  bool eeprom_locked = false;
  std::string alarm;                       //!< a latched hardware error as text (2.0 Hardware Error Status), or empty
  std::vector<SettingValue> settings;      //!< the settings its model has (empty for an unknown model)

  std::optional<std::int32_t> get(Setting s) const;
};

//! What a PING (or the protocol's discovery) met at one ID.
enum class PingOutcome { answered, garbled };
struct PingHit {
  std::uint8_t id = 0;
  PingOutcome outcome = PingOutcome::answered;
};

class SetupBus {
 public:
  virtual ~SetupBus() = default;
  //! "Protocol 1.0"
  virtual std::string_view protocol() const = 0;
  //! The standard rates of the protocol's servos, as the host sets its port, slowest first.
  virtual std::vector<int> baud_rates() const = 0;
  //! Switches the host's side of the line (nothing is sent); the error text on failure.
  virtual std::optional<std::string> use_baud(int bps) = 0;
  //! Every ID of ids that answers at the present rate, and every ID whose reply came damaged
  //! (two servos answering at once); or the port's failure as text. Protocol 2.0 can do this
  //! with one broadcast PING.
  virtual Expected<std::vector<PingHit>, std::string> discover(std::span<const std::uint8_t> ids) = 0;
  //! How discover() finds servos, for the listing ("one PING per ID").
  virtual std::string_view discovery_method() const = 0;
  //! Model, firmware, torque, lock and settings of the servo id at the present rate.
  virtual Expected<FoundServo, std::string> read_servo(std::uint8_t id) = 0;
  //! Writes one setting; the servo's refusal (its error bits) or the link failure as text.
  virtual std::optional<std::string> write(std::uint8_t id, Setting setting, std::int32_t value,
                                           const robot::ServoModel& model) = 0;
  //! The settings a joint's servo must hold on a bus at bus_bps, or why none can.
  virtual Expected<std::vector<SettingValue>, std::string> targets(const robot::JointDescription& joint,
                                                                   int bus_bps) const = 0;
  //! The host rate a Baud Rate value selects on this model (within the UART tolerance).
  virtual int baud_bps(std::int32_t baud_raw, const robot::ServoModel& model) const = 0;
  //! "joint (CW 0, CCW 1023)" and the like: the mode the settings select.
  virtual std::string describe_mode(const FoundServo& servo) const = 0;
  //! A value as the listing shows it: "34 (57 600 bps)", "250 (500 us)".
  virtual std::string describe_value(Setting setting, std::int32_t value, const robot::ServoModel& model) const = 0;
};

std::string_view setting_name(Setting s);
//! A value whose meaning is the same in both protocols: "250 (500 us)", "2 (every instruction)", else the number.
std::string describe_plain_value(Setting setting, std::int32_t value);

//! A joint's limits in its servo's ticks, lowest first, rounded outward (a goal at a limit stays
//! inside); or why they do not fit the model's range.
Expected<std::array<std::int32_t, 2>, std::string> joint_tick_limits(const robot::JointDescription& joint);

//! Sets the host's side of the line to bps and drops what came at the old rate; the error text on failure.
std::optional<std::string> set_line_rate(SerialPort& port, int bps);

//! Protocol 1.0 through the Bus (executor/dynamixel/bus.hpp) on an open serial port.
class Protocol1SetupBus final : public SetupBus {
 public:
  //! turnaround_us: USB and OS allowance per reply, as for scara-exec. ping_wait_us: how long
  //! each PING of discover() waits beyond its and its status's wire time; nothing: the longest
  //! Return Delay Time plus the turnaround.
  Protocol1SetupBus(SerialPort& port, int turnaround_us, std::optional<int> ping_wait_us = std::nullopt)
      : port_(port), turnaround_us_(turnaround_us), ping_wait_us_(ping_wait_us) {}
  std::string_view protocol() const override { return "Protocol 1.0"; }
  std::vector<int> baud_rates() const override;
  std::optional<std::string> use_baud(int bps) override;
  Expected<std::vector<PingHit>, std::string> discover(std::span<const std::uint8_t> ids) override;
  std::string_view discovery_method() const override;
  Expected<FoundServo, std::string> read_servo(std::uint8_t id) override;
  std::optional<std::string> write(std::uint8_t id, Setting setting, std::int32_t value,
                                   const robot::ServoModel& model) override;
  Expected<std::vector<SettingValue>, std::string> targets(const robot::JointDescription& joint,
                                                           int bus_bps) const override;
  int baud_bps(std::int32_t baud_raw, const robot::ServoModel& model) const override;
  std::string describe_mode(const FoundServo& servo) const override;
  std::string describe_value(Setting setting, std::int32_t value, const robot::ServoModel& model) const override;

 private:
  SerialPort& port_;
  int turnaround_us_;
  std::optional<int> ping_wait_us_;
  int bps_ = 0;
  std::optional<Bus> bus_;  //!< at bps_; set by use_baud(), which comes first
};

}  // namespace scara::executor
