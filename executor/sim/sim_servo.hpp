#pragma once
// What every simulated servo and chain shares, whatever its protocol: the spec a servo starts
// from and its faults, its shaft, whether it is on the bus and hears the line's bit rate, the
// faults that silence it or damage what it hears and sends; a chain's servos and its random draws.
// Each protocol's servo and chain (protocol1_servo.hpp, protocol2_servo.hpp) derive from these.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "executor/dynamixel/baud.hpp"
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

//! The part of a servo that does not depend on its protocol. Servo is the derived class, which
//! gives baud_rate_bps() from its own Baud Rate register.
template <class Servo>
class SimServoBase {
 public:
  const SimServoSpec& spec() const { return spec_; }
  double position_tick() const { return position_tick_; }
  //! Whether a line at this bit rate is within a UART's tolerance of the servo's.
  bool hears(int line_bps) const { return uart_hears(static_cast<const Servo&>(*this).baud_rate_bps(), line_bps); }
  //! Answers nothing at time t_s (absent, disconnected, or gone silent).
  bool silent_at(double t_s) const {
    return !connected_ || spec_.faults.absent || (spec_.faults.silent_after_s && t_s >= *spec_.faults.silent_after_s);
  }
  //! Plugs the servo into the bus or takes it off (it keeps its state meanwhile).
  void set_connected(bool connected) { connected_ = connected; }
  //! Whether an instruction to it arriving at t_s is one the garble fault damages (counted).
  bool take_garbled(double t_s) {
    const SimFaults& f = spec_.faults;
    if (!f.garbled_from_s || t_s < *f.garbled_from_s || garbled_taken_ >= f.garbled_count) return false;
    ++garbled_taken_;
    return true;
  }

 protected:
  explicit SimServoBase(const SimServoSpec& spec)
      : spec_(spec), position_tick_(spec.initial_position_tick), goal_tick_(spec.initial_position_tick) {}

  SimServoSpec spec_;
  double position_tick_ = 0;  //!< the shaft, in ticks
  double goal_tick_ = 0;
  double last_t_s_ = 0;
  std::vector<std::uint8_t> registered_;  //!< REG_WRITE parameters waiting for ACTION
  int garbled_taken_ = 0;                 //!< instructions the garble fault has damaged
  bool connected_ = true;
};

//! The part of a chain that does not depend on its protocol: its servos, in the spec's order,
//! and the random draws of the drop and corrupt faults.
template <class Servo>
class SimChainBase {
 public:
  //! Whether any servo talks at this bit rate.
  bool anyone_hears(int line_bps) const {
    return std::any_of(servos_.begin(), servos_.end(), [&](const Servo& s) { return s.hears(line_bps); });
  }
  std::vector<Servo>& servos() { return servos_; }

 protected:
  SimChainBase(std::vector<SimServoSpec> servos, std::uint64_t seed) : random_(seed) {
    for (const SimServoSpec& s : servos) servos_.emplace_back(s);
  }
  //! Whether the servo hears an instruction at t_s: on the bus, not silent, at the line's rate.
  bool listening(const Servo& servo, double t_s, std::optional<int> line_bps) const {
    return !servo.silent_at(t_s) && (!line_bps || servo.hears(*line_bps));
  }

  std::vector<Servo> servos_;
  std::mt19937_64 random_;
};

}  // namespace scara::executor
