#pragma once
// `scara-exec setup`, reading side: scan every standard rate for servos, then match what answered
// to the description's joints and plan the setting changes. Nothing here writes to a servo.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "executor/run/failure.hpp"
#include "executor/setup/setup_bus.hpp"
#include "robot/description.hpp"

namespace scara::executor {

//! Why setup stops.
struct SetupFailure {
  FailureKind kind = FailureKind::bad_input;
  std::string message;
};

struct ScanResult {
  struct Rate {
    int bps = 0;
    double seconds = 0;  //!< how long this rate's scan took
  };
  struct Garbled {
    int bps = 0;
    std::uint8_t id = 0;
  };
  std::vector<Rate> rates;
  std::size_t ids_per_rate = 0;
  std::vector<FoundServo> servos;
  std::vector<Garbled> garbled;          //!< damaged replies: more than one servo answers as this ID
  std::vector<std::string> unreadable;   //!< answered PING, but its settings could not be read
};

//! What a scan covers.
struct ScanScope {
  std::vector<int> rates;          //!< host rates, e.g. the protocol's standard ones
  std::vector<std::uint8_t> ids;
};
//! IDs 0-252 and any higher ID the description uses.
std::vector<std::uint8_t> scan_ids(const robot::RobotDescription& robot);
//! Every rate and ID of the scope; a port failure stops it.
Expected<ScanResult, SetupFailure> scan_bus(SetupBus& bus, const ScanScope& scope);
//! The servos found, one line each, and what each rate's scan took.
std::string format_scan(const SetupBus& bus, const ScanResult& scan);

struct Change {
  Setting setting = Setting::id;
  std::int32_t from = 0;
  std::int32_t to = 0;
};

struct JointPlan {
  std::size_t joint = 0;
  std::optional<std::size_t> servo;   //!< index into ScanResult::servos; nothing: not identified
  std::vector<SettingValue> targets;
  std::vector<Change> changes;        //!< ID first, Baud Rate last (see setup_apply.hpp)
  bool ready() const { return servo && changes.empty(); }
};

struct SetupPlan {
  std::vector<JointPlan> joints;      //!< in joint order
  //! Why the joints not ready must be set up with one servo on the bus at a time; empty: in place.
  std::vector<std::string> one_at_a_time_reasons;
  //! In place: the joints to change, in an order where no write makes two servos share an ID at a rate.
  std::vector<std::size_t> order;
  bool nothing_to_do() const;
};

//! The changes of a found servo's settings to targets, ID first and Baud Rate last (and the
//! angle limits in the order that never has CW above CCW).
std::vector<Change> changes_to(const FoundServo& servo, const std::vector<SettingValue>& targets);

//! Why a found servo may not be changed (pre-flight code): an unknown model, torque on, EEPROM
//! locked; or nothing. who names it in the message.
std::optional<SetupFailure> refuse_to_change(const SetupBus& bus, const FoundServo& servo, const std::string& who);

//! Matches found servos to joints (same ID and model; else the only servo of the joint's model)
//! and plans. Refuses: an unknown model or an unreadable servo (pre-flight code), a joint with
//! no servo that could be its own (silent code), a servo with torque on or its EEPROM locked
//! that would need a change (pre-flight code), a description no servo can be set to (bad input).
Expected<SetupPlan, SetupFailure> plan_setup(const SetupBus& bus, const robot::RobotDescription& robot, const ScanResult& scan);

//! What will change, joint by joint.
std::string format_plan(const SetupBus& bus, const robot::RobotDescription& robot, const ScanResult& scan,
                        const SetupPlan& plan);

//! "theta2 (MX-28, ID 2)"
std::string joint_label(const robot::RobotDescription& robot, std::size_t joint);
//! "1000000 bps"
std::string rate_text(int bps);

}  // namespace scara::executor
