#pragma once
// A simulated chain of Protocol 1.0 servos: control tables per model (EEPROM, RAM, read-only),
// status return level, motion toward the goal at Moving Speed capped at the no-load speed,
// multi-turn for MX, status error bits, and injected faults. Time is passed in, so the chain
// itself is deterministic; the pty server (pty_sim.hpp) gives it wall time and wire time.
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "executor/dynamixel/control_table.hpp"
#include "executor/dynamixel/protocol1.hpp"
#include "executor/sim/sim_servo.hpp"

namespace scara::executor {

//! One servo's state: its control table memory and its continuous position. Its ID and baud
//! rate are its registers: writing them changes whom it answers and at which bit rate.
class Protocol1SimServo : public SimServoBase<Protocol1SimServo> {
 public:
  explicit Protocol1SimServo(const SimServoSpec& spec);

  //! Moves the shaft to time t_s and applies scheduled faults.
  void advance(double t_s);
  //! Reads length bytes from address; false (range error) past the table.
  bool read(std::uint8_t address, std::uint8_t length, std::vector<std::uint8_t>& out) const;
  //! Writes bytes from address; returns the status error bits the write raised.
  std::uint8_t write(std::uint8_t address, std::span<const std::uint8_t> data);
  //! Holds a write until action() (REG_WRITE); Registered (44) reads 1 meanwhile.
  void register_write(std::span<const std::uint8_t> parameters);
  //! Applies the registered write; false when nothing is registered.
  bool action();
  //! Whether the status return level lets it answer this instruction (PING always, READ at 1).
  bool answers(Instruction code) const;
  //! The error byte a status packet carries now.
  std::uint8_t status_error() const;

  bool torque_enabled() const { return memory_[reg::kTorqueEnable] != 0; }
  //! Return Delay Time in µs (register 5 × 2).
  int return_delay_us() const { return memory_[reg::kReturnDelayTime] * 2; }
  std::uint8_t status_return_level() const { return memory_[reg::kStatusReturnLevel]; }
  //! The ID register.
  std::uint8_t id() const { return memory_[reg::kId]; }
  //! The bit rate the Baud Rate register selects.
  int baud_rate_bps() const;
  //! FACTORY_RESET: every item to the table's factory value (ID 1, the factory baud rate, the
  //! factory angle limits...); torque off, the shaft where it is.
  void factory_reset();
  //! Power off and on: EEPROM kept, RAM to its power-on values (Lock and latched errors cleared).
  void power_cycle();

 private:
  std::uint16_t word(std::uint8_t address) const;
  void set_word(std::uint8_t address, std::uint16_t value);
  bool multi_turn() const;
  //! Resolution Divider register, at least 1.
  double divider() const;
  std::int16_t multi_turn_offset() const;
  void apply_goal(std::uint16_t raw);
  void shutdown_on(std::uint8_t bit);
  void load_factory_table();
  void load_ram_power_on();
  //! Whether an item holds a value it accepts, in memory image m (mode-dependent for goal and speed).
  bool in_range(const RegisterInfo& r, const std::array<std::uint8_t, 80>& m) const;
  //! Present Speed and Present Load from the motion of the last step.
  void update_speed_and_load(double rpm, bool moving, bool stuck);

  std::array<std::uint8_t, 80> memory_{};
  std::array<bool, 80> writable_{};
  std::array<bool, 80> defined_{};
  std::uint8_t hardware_error_ = 0;     //!< latched overload / overheating
  std::uint8_t angle_limit_error_ = 0;  //!< latched until a goal inside the limits arrives
};

//! The chain on one bus.
class Protocol1SimChain : public SimChainBase<Protocol1SimServo> {
 public:
  explicit Protocol1SimChain(std::vector<SimServoSpec> servos, std::uint64_t seed = 1) : SimChainBase(std::move(servos), seed) {}

  //! Executes one instruction at time t_s; returns the status packets to send, in order. With a
  //! line bit rate, only the servos whose baud rate matches it hear the instruction. Servos that
  //! share the addressed ID all execute it, and their statuses collide: one damaged reply.
  std::vector<SimReply> execute(const Packet& instruction, double t_s, std::optional<int> line_bps = std::nullopt);
  //! A packet that arrived with a bad checksum: the servo its ID byte names answers with the
  //! Checksum Error bit (and no data); nobody answers a broadcast.
  std::vector<SimReply> answer_bad_checksum(const Packet& garbled, double t_s, std::optional<int> line_bps = std::nullopt);
  Protocol1SimServo* servo(std::uint8_t id);

 private:
  //! The status servo sends as reply_id (the ID the instruction was addressed to), unless silent or dropped.
  std::optional<SimReply> status(Protocol1SimServo& servo, std::uint8_t reply_id, std::uint8_t extra_error,
                                 std::vector<std::uint8_t> data, double t_s);
  std::vector<SimReply> execute_unicast(Protocol1SimServo& s, const Packet& instruction, double t_s, std::optional<int> line_bps);
};

}  // namespace scara::executor
