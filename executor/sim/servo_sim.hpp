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
#include "robot/description.hpp"
#include "robot/servo_model.hpp"

namespace scara::executor {

//! Faults one simulated servo can show.
struct SimFaults {
  bool absent = false;                      //!< never answers anything
  double drop_rate = 0;                     //!< probability a reply is not sent
  double corrupt_rate = 0;                  //!< probability a sent reply has a damaged byte
  double rates_from_s = 0;                  //!< drop and corrupt rates apply from this time on
  std::optional<double> silent_after_s;     //!< stops answering from this time on
  std::optional<double> overload_at_s;      //!< raises overload (and shuts down) at this time
  std::optional<double> overheat_at_s;      //!< raises overheating at this time
  std::optional<double> stuck_at_s;         //!< blocked from this time on: stops moving, no error bit
  std::optional<std::array<double, 2>> babble_s;  //!< from, until: floods the bus with garbage (pty server)
  std::optional<std::array<double, 2>> backlog_s;  //!< from, until: the host's writes are held, then reach the servos at once (a stalled USB stack's write side)
  std::optional<std::array<double, 2>> stall_s;   //!< from, until: the pty server holds its replies (a stalled tty worker or USB stack), then sends them in order
  std::optional<double> garbled_from_s;     //!< from this time on, the next garbled_count instructions to this servo arrive with a bad checksum (it answers with the Checksum Error bit)
  int garbled_count = 0;
  std::optional<double> rejects_from_s;     //!< from this time on answers every instruction to it with the Instruction Error bit and executes none
  std::optional<std::uint8_t> write_error;  //!< answers every WRITE to it with these error bits and executes none (reads stay clean)
  bool eeprom_writes_lost = false;          //!< a WRITE to the EEPROM is answered without error but not kept (a worn EEPROM)
};

struct SimServoSpec {
  std::uint8_t id = 1;
  const robot::ServoModel* model = nullptr;
  bool multi_turn = false;                  //!< angle limits CW = CCW = 4095 (MX only)
  std::int32_t initial_position_tick = 0;
  std::uint8_t voltage_dv = 120;            //!< Present Voltage, 0.1 V
  std::uint8_t temperature_c = 35;          //!< Present Temperature
  std::uint8_t return_delay = 250;          //!< Return Delay Time register, 2 µs units (factory 250 = 500 µs)
  std::optional<std::uint8_t> baud_register;  //!< Baud Rate register; unset: the model's factory value (the pty server sets its bus's)
  std::optional<std::uint16_t> model_number;  //!< reported instead of the model's (a wrong servo)
  std::optional<std::array<std::uint16_t, 2>> angle_limits;  //!< CW, CCW instead of the mode's
  std::int16_t multi_turn_offset = 0;       //!< Multi Turn Offset register (MX), ticks
  std::uint8_t resolution_divider = 1;      //!< Resolution Divider register (MX), 1..4
  //! Protocol 2.0 servos: angle_limits are the Min/Max Position Limit, multi_turn_offset the
  //! Homing Offset, multi_turn selects Operating Mode 4 unless operating_mode says otherwise.
  std::optional<std::uint8_t> operating_mode;
  std::uint8_t drive_mode = 0;              //!< Drive Mode register (2.0)
  //! Starts as from the factory (ID 1, the model's factory baud rate and angle limits); id then
  //! only names the servo (for faults), the ID register reads 1.
  bool factory_default = false;
  std::optional<std::int32_t> velocity_limit;  //!< Velocity Limit register (2.0) instead of the factory value
  SimFaults faults;
};

//! The servos of a robot description at their zero ticks, matching the description's modes.
std::vector<SimServoSpec> sim_servos_for(const robot::RobotDescription& robot);

//! One servo's state: its control table memory and its continuous position. Its ID and baud
//! rate are its registers: writing them changes whom it answers and at which bit rate.
class SimServo {
 public:
  explicit SimServo(const SimServoSpec& spec);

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
  //! Whether an instruction to it arriving at t_s is one the garble fault damages (counted).
  bool take_garbled(double t_s);
  //! Whether the status return level lets it answer this instruction (PING always, READ at 1).
  bool answers(Instruction code) const;
  //! The error byte a status packet carries now.
  std::uint8_t status_error() const;

  const SimServoSpec& spec() const { return spec_; }
  double position_tick() const { return position_tick_; }
  bool torque_enabled() const { return memory_[reg::kTorqueEnable] != 0; }
  //! Return Delay Time in µs (register 5 × 2).
  int return_delay_us() const { return memory_[reg::kReturnDelayTime] * 2; }
  std::uint8_t status_return_level() const { return memory_[reg::kStatusReturnLevel]; }
  //! The ID register.
  std::uint8_t id() const { return memory_[reg::kId]; }
  //! The bit rate the Baud Rate register selects.
  int baud_rate_bps() const;
  //! Whether a line at this bit rate is within a UART's tolerance (3 %) of the servo's.
  bool hears(int line_bps) const;
  //! Answers nothing at time t_s (absent, disconnected, or gone silent).
  bool silent_at(double t_s) const;
  //! Plugs the servo into the bus or takes it off (it keeps its state meanwhile).
  void set_connected(bool connected) { connected_ = connected; }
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

  SimServoSpec spec_;
  std::array<std::uint8_t, 80> memory_{};
  std::array<bool, 80> writable_{};
  std::array<bool, 80> defined_{};
  double position_tick_ = 0;
  double goal_tick_ = 0;
  double last_t_s_ = 0;
  std::uint8_t hardware_error_ = 0;     //!< latched overload / overheating
  std::uint8_t angle_limit_error_ = 0;  //!< latched until a goal inside the limits arrives
  std::vector<std::uint8_t> registered_;  //!< REG_WRITE parameters waiting for ACTION
  int garbled_taken_ = 0;                 //!< instructions the garble fault has damaged
  bool connected_ = true;
};

//! The drop fault: whether a reply sent at t_s is lost (one draw of random).
bool drops_reply(const SimFaults& faults, double t_s, std::mt19937_64& random);
//! The corrupt fault: damages one byte at or after first (past the header) of a reply sent at t_s.
void corrupt_reply(std::vector<std::uint8_t>& bytes, std::size_t first, const SimFaults& faults, double t_s,
                   std::mt19937_64& random);

//! A status packet the chain sends, and the servo that sends it.
struct SimReply {
  std::uint8_t id = 0;
  std::vector<std::uint8_t> bytes;
  int return_delay_us = 0;  //!< the sender's Return Delay Time before the reply
};

//! The chain on one bus.
class ServoChain {
 public:
  ServoChain(std::vector<SimServoSpec> servos, std::uint64_t seed = 1);

  //! Executes one instruction at time t_s; returns the status packets to send, in order. With a
  //! line bit rate, only the servos whose baud rate matches it hear the instruction. Servos that
  //! share the addressed ID all execute it, and their statuses collide: one damaged reply.
  std::vector<SimReply> execute(const Packet& instruction, double t_s, std::optional<int> line_bps = std::nullopt);
  //! A packet that arrived with a bad checksum: the servo its ID byte names answers with the
  //! Checksum Error bit (and no data); nobody answers a broadcast.
  std::vector<SimReply> answer_bad_checksum(const Packet& garbled, double t_s, std::optional<int> line_bps = std::nullopt);
  //! Whether any servo talks at this bit rate.
  bool anyone_hears(int line_bps) const;

  SimServo* servo(std::uint8_t id);
  std::vector<SimServo>& servos() { return servos_; }

 private:
  //! The status servo sends as reply_id (the ID the instruction was addressed to), unless silent or dropped.
  std::optional<SimReply> status(SimServo& servo, std::uint8_t reply_id, std::uint8_t extra_error,
                                 std::vector<std::uint8_t> data, double t_s);
  bool listening(const SimServo& servo, double t_s, std::optional<int> line_bps) const;
  std::vector<SimReply> execute_unicast(SimServo& s, const Packet& instruction, double t_s, std::optional<int> line_bps);
  std::vector<SimServo> servos_;
  std::mt19937_64 random_;
};

}  // namespace scara::executor
