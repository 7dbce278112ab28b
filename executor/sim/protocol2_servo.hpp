#pragma once
// A simulated chain of Protocol 2.0 servos (XL430-W250, XM430-W350, MX-28 2.0): their control
// tables (executor/dynamixel/control_table.hpp, reg2::), Operating Mode 3 (Position) and 4 (Extended
// Position), motion toward Goal Position at Profile Velocity capped at the no-load speed,
// Homing Offset, Hardware Error Status with the Alert bit and Shutdown, the status error
// numbers, and the same injected faults as the Protocol 1.0 chain (protocol1_servo.hpp) where they
// mean something. Time is passed in; the pty server (pty_sim.hpp) gives it wall and wire time.
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "executor/dynamixel/control_table.hpp"
#include "executor/dynamixel/protocol2.hpp"
#include "executor/sim/sim_servo.hpp"

namespace scara::executor {

class Protocol2SimServo : public SimServoBase<Protocol2SimServo> {
 public:
  explicit Protocol2SimServo(const SimServoSpec& spec);

  void advance(double t_s);
  //! The error field of an instruction's status: an error number, or 0; the Alert bit is added by status_alert().
  std::uint8_t read(std::uint16_t address, std::uint16_t length, std::vector<std::uint8_t>& out) const;
  std::uint8_t write(std::uint16_t address, std::span<const std::uint8_t> data);
  void register_write(std::span<const std::uint8_t> parameters);
  bool action();
  //! REBOOT: RAM to power-on values, hardware errors cleared, torque off.
  void reboot();
  //! FACTORY_RESET with its option (0xFF all, 0x01 all but ID, 0x02 all but ID and baud rate).
  void factory_reset(std::uint8_t option);
  bool answers(protocol2::Instruction code) const;
  //! A PING status's data: model number and firmware version.
  std::vector<std::uint8_t> ping_data() const;
  //! The Alert bit when a Hardware Error Status bit is set.
  std::uint8_t status_alert() const;

  bool torque_enabled() const { return memory_[reg2::kTorqueEnable] != 0; }
  int return_delay_us() const { return memory_[reg2::kReturnDelayTime] * 2; }
  std::uint8_t status_return_level() const { return memory_[reg2::kStatusReturnLevel]; }
  std::uint8_t id() const { return memory_[reg2::kId]; }
  int baud_rate_bps() const;

 private:
  static constexpr std::size_t kMemoryBytes = 148;
  std::int64_t value(std::uint16_t address, std::uint8_t size, const std::array<std::uint8_t, kMemoryBytes>& m) const;
  void set_value(std::uint16_t address, std::uint8_t size, std::int64_t v);
  bool extended() const { return memory_[reg2::kOperatingMode] == reg2::kExtendedPositionMode; }
  void load_factory_table(bool keep_id, bool keep_baud);
  void load_ram_power_on();
  void raise_hardware_error(std::uint8_t bit);

  std::array<std::uint8_t, kMemoryBytes> memory_{};
  std::array<bool, kMemoryBytes> writable_{};
  std::array<bool, kMemoryBytes> defined_{};
  std::array<bool, kMemoryBytes> item_start_{};
};

//! The Protocol 2.0 chain on one bus.
class Protocol2SimChain : public SimChainBase<Protocol2SimServo> {
 public:
  explicit Protocol2SimChain(std::vector<SimServoSpec> servos, std::uint64_t seed = 1) : SimChainBase(std::move(servos), seed) {}

  //! Executes one instruction at time t_s; the statuses to send, in bus order.
  std::vector<SimReply> execute(const protocol2::Packet& instruction, double t_s, std::optional<int> line_bps = std::nullopt);
  //! A packet that arrived with a bad CRC: the servo its ID names answers with the CRC error.
  std::vector<SimReply> answer_bad_crc(const protocol2::Packet& garbled, double t_s, std::optional<int> line_bps = std::nullopt);
  Protocol2SimServo* servo(std::uint8_t id);

 private:
  std::optional<SimReply> status(Protocol2SimServo& servo, std::uint8_t error, std::vector<std::uint8_t> data, double t_s);
  //! Servos that share an instruction's ID all execute it; their statuses overlap on the wire.
  std::vector<SimReply> execute_colliding(const protocol2::Packet& instruction, double t_s, std::optional<int> line_bps);
  Protocol2SimServo* alone_ = nullptr;  //!< while set, servo(id) finds this one (execute_colliding)
};

}  // namespace scara::executor
