#include "executor/setup/setup_bus.hpp"

#include <sys/ioctl.h>
#include <termios.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "base/number_text.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor {

using scara::concat;

std::optional<std::int32_t> FoundServo::get(Setting s) const {
  for (const SettingValue& v : settings)
    if (v.setting == s) return v.value;
  return std::nullopt;
}

std::string_view setting_name(Setting s) {
  switch (s) {
    case Setting::id: return "ID";
    case Setting::baud_rate: return "Baud Rate";
    case Setting::return_delay: return "Return Delay Time";
    case Setting::cw_angle_limit: return "CW Angle Limit";
    case Setting::ccw_angle_limit: return "CCW Angle Limit";
    case Setting::status_return_level: return "Status Return Level";
    case Setting::multi_turn_offset: return "Multi Turn Offset";
    case Setting::resolution_divider: return "Resolution Divider";
    case Setting::operating_mode: return "Operating Mode";
    case Setting::drive_mode: return "Drive Mode";
    case Setting::homing_offset: return "Homing Offset";
    case Setting::min_position_limit: return "Min Position Limit";
    case Setting::max_position_limit: return "Max Position Limit";
  }
  return "?";
}

Expected<std::array<std::int32_t, 2>, std::string> joint_tick_limits(const robot::JointDescription& joint) {
  const robot::ServoModel& model = *joint.servo.model;
  // Rounded outward, so that a goal at a limit stays inside.
  const double a = robot::joint_to_tick(joint, joint.limits.min).exact_tick;
  const double b = robot::joint_to_tick(joint, joint.limits.max).exact_tick;
  const auto low = static_cast<std::int32_t>(std::floor(std::min(a, b) + 1e-9));
  const auto high = static_cast<std::int32_t>(std::ceil(std::max(a, b) - 1e-9));
  if (low < model.joint_min_tick || high > model.joint_max_tick)
    return Unexpected(concat("the joint limits are ticks ", std::to_string(low), "..", std::to_string(high), ", beyond the ", model.name,
                             "'s ", std::to_string(model.joint_min_tick), "..", std::to_string(model.joint_max_tick)));
  return std::array<std::int32_t, 2>{low, high};
}

std::string describe_plain_value(Setting setting, std::int32_t value) {
  switch (setting) {
    case Setting::return_delay: return concat(std::to_string(value), " (", std::to_string(2 * value), " us)");
    case Setting::status_return_level:
      return concat(std::to_string(value), value == 0 ? " (PING only)" : value == 1 ? " (PING and READ)" : " (every instruction)");
    default: return std::to_string(value);
  }
}

std::optional<std::string> set_line_rate(SerialPort& port, int bps) {
  if (auto e = configure_raw_8n1(port.fd(), bps)) return concat(port.device(), ": cannot set ", std::to_string(bps), " bps: ", *e);
  ioctl(port.fd(), TCFLSH, TCIFLUSH);  // what came at the old rate; every instruction sent has left the wire
  return std::nullopt;
}

namespace {

// The longest Return Delay Time a Protocol 1.0 servo can be set to (254 × 2 µs): a scan must
// not miss a servo someone set slow.
constexpr int kLongestReturnDelayUs = 508;
// Extra wait per PING when a pass at a rate has to be repeated because replies came late.
constexpr int kPatientTurnaroundUs = 20000;
// Tries of a READ, and of a PING whose reply came damaged: a collision stays damaged, noise does not.
constexpr int kAttempts = 3;
// The return delay setup leaves: the shortest (not from the sources: the executor waits what it reads).
constexpr std::int32_t kTargetReturnDelay = 0;
// Status Return Level setup leaves: every instruction answered (the factory value), so a refused
// write is seen as such.
constexpr std::int32_t kTargetStatusReturnLevel = 2;

struct Place {
  std::uint8_t address;
  std::uint8_t size;
  bool is_signed;
};

Place place_of(Setting s) {
  switch (s) {
    case Setting::id: return {reg::kId, 1, false};
    case Setting::baud_rate: return {reg::kBaudRate, 1, false};
    case Setting::return_delay: return {reg::kReturnDelayTime, 1, false};
    case Setting::cw_angle_limit: return {reg::kCwAngleLimit, 2, false};
    case Setting::ccw_angle_limit: return {reg::kCcwAngleLimit, 2, false};
    case Setting::status_return_level: return {reg::kStatusReturnLevel, 1, false};
    case Setting::multi_turn_offset: return {reg::kMultiTurnOffset, 2, true};
    case Setting::resolution_divider: return {reg::kResolutionDivider, 1, false};
    default: break;  // Protocol 2.0 settings: no Protocol 1.0 servo has them
  }
  return {0, 1, false};
}

std::vector<Setting> settings_of(const robot::ServoModel& model) {
  std::vector<Setting> s{Setting::id, Setting::baud_rate, Setting::return_delay, Setting::cw_angle_limit,
                         Setting::ccw_angle_limit, Setting::status_return_level};
  if (model.has_multi_turn) {
    s.push_back(Setting::multi_turn_offset);
    s.push_back(Setting::resolution_divider);
  }
  return s;
}

}  // namespace

std::vector<int> Protocol1SetupBus::baud_rates() const {
  // The Baud Rate table of the AX-12A and MX-28, and the MX's 2.25, 2.5 and 3 Mbps (docs/dynamixel.md).
  return {9600, 19200, 57600, 115200, 200000, 250000, 400000, 500000, 1000000, 2250000, 2500000, 3000000};
}

std::optional<std::string> Protocol1SetupBus::use_baud(int bps) {
  if (auto e = set_line_rate(port_, bps)) return e;
  bps_ = bps;
  // A new Bus: no instruction at the old rate is waited for any more.
  bus_.emplace(port_, ReplyTiming{bps, kLongestReturnDelayUs, turnaround_us_});
  return std::nullopt;
}

std::string_view Protocol1SetupBus::discovery_method() const {
  return "one PING per ID (Protocol 1.0 has no broadcast PING)";
}

Expected<std::vector<PingHit>, std::string> Protocol1SetupBus::discover(std::span<const std::uint8_t> ids) {
  // One pass at the PING wait (the usual timeouts unless ping_wait_us); `late` says bytes came
  // after their PING's timeout (a slow host or USB link, a long Return Delay Time), so that an
  // answer may have been missed: also one that came while the next ID's PING was answered.
  const auto pass = [&](Bus& bus, bool& late) -> Expected<std::vector<PingHit>, std::string> {
    std::vector<PingHit> hits;
    const auto late_replies = [&] {
      std::size_t n = 0;
      for (std::uint8_t id : ids) n += bus.late_replies(id);
      return n;
    };
    const std::size_t late_before = late_replies();
    for (std::uint8_t id : ids) {
      const std::size_t bytes_before = bus.traffic().bytes_in;
      auto r = bus.ping(id);
      for (int attempt = 1; !r && r.error().kind == BusFailure::Kind::corrupt && attempt < kAttempts; ++attempt) r = bus.ping(id);
      if (r) hits.push_back({id, PingOutcome::answered});
      else if (r.error().kind == BusFailure::Kind::corrupt) hits.push_back({id, PingOutcome::garbled});
      else if (r.error().kind == BusFailure::Kind::io) return Unexpected(r.error().describe());
      else if (bus.traffic().bytes_in > bytes_before || bus.late_replies(id) > 0) late = true;
    }
    if (late_replies() > late_before) late = true;
    return hits;
  };
  bool late = false;
  const ReplyTiming usual{bps_, kLongestReturnDelayUs, turnaround_us_};
  if (ping_wait_us_) bus_.emplace(port_, ReplyTiming{bps_, 0, *ping_wait_us_});
  auto hits = pass(*bus_, late);
  if (ping_wait_us_) bus_.emplace(port_, usual);
  if (!hits || !late) return hits;
  // The pass again, waiting longer: slower, and only when the first one met a late reply.
  bus_.emplace(port_, ReplyTiming{bps_, kLongestReturnDelayUs, kPatientTurnaroundUs + 4 * turnaround_us_});
  hits = pass(*bus_, late);
  bus_.emplace(port_, usual);
  return hits;
}

Expected<FoundServo, std::string> Protocol1SetupBus::read_servo(std::uint8_t id) {
  Bus& bus = *bus_;
  std::string failure;
  auto read = [&](std::uint8_t address, std::uint8_t length) -> std::optional<std::vector<std::uint8_t>> {
    for (int attempt = 1;; ++attempt) {
      auto r = bus.read(id, address, length);
      if (r && !(r->error & (kErrorChecksum | kErrorInstruction | kErrorRange))) return std::move(r->data);
      if (attempt == kAttempts) {
        failure = concat("ID ", std::to_string(id), ": READ of address ", std::to_string(address), " failed ", std::to_string(kAttempts),
                         " times (", r ? "error bits " + describe_status_error(r->error) : r.error().describe(), ")");
        return std::nullopt;
      }
    }
  };
  FoundServo s;
  s.baud_bps = bps_;
  s.id = id;
  // The whole EEPROM in one READ: every Protocol 1.0 servo has addresses 0-23.
  const auto eeprom = read(0, reg::kEepromEnd);
  if (!eeprom) return Unexpected(failure);
  const std::vector<std::uint8_t>& e = *eeprom;
  s.model_number = make_word(e[reg::kModelNumber], e[reg::kModelNumber + 1]);
  s.firmware = e[reg::kFirmwareVersion];
  s.model = robot::find_servo_model(robot::Protocol::v1, s.model_number);
  if (!s.model) return s;
  for (Setting setting : settings_of(*s.model)) {
    const Place p = place_of(setting);
    const std::uint16_t raw = p.size == 2 ? make_word(e[p.address], e[p.address + 1]) : e[p.address];
    s.settings.push_back({setting, p.is_signed ? static_cast<std::int16_t>(raw) : static_cast<std::int32_t>(raw)});
  }
  const auto torque = read(reg::kTorqueEnable, 1);
  const auto lock = torque ? read(reg::kLock, 1) : std::nullopt;
  if (!lock) return Unexpected(failure);
  s.torque_on = (*torque)[0] != 0;
  s.eeprom_locked = (*lock)[0] != 0;
  return s;
}

std::optional<std::string> Protocol1SetupBus::write(std::uint8_t id, Setting setting, std::int32_t value,
                                                    const robot::ServoModel& model) {
  (void)model;  // one control table layout for both Protocol 1.0 models
  Bus& bus = *bus_;
  const Place p = place_of(setting);
  const auto raw = static_cast<std::uint16_t>(value);
  std::vector<std::uint8_t> data{low_byte(raw)};
  if (p.size == 2) data.push_back(high_byte(raw));
  // Below level 2 a WRITE gets no status (perhaps also the one that sets the level): the
  // caller's read-back is the proof either way.
  std::uint8_t level = 2;
  if (auto r = bus.read(id, reg::kStatusReturnLevel, 1); r && r->data.size() == 1) level = r->data[0];
  const bool expect_reply = level >= 2 && !(setting == Setting::status_return_level && value < 2);
  auto r = bus.write(id, p.address, data, expect_reply);
  // Whether the status of a WRITE that changes the ID or the rate comes under the old or new ID,
  // at the old or new rate, is not documented: a missing one is left to the read-back to judge.
  const bool moves = setting == Setting::id || setting == Setting::baud_rate;
  if (!r && moves && r.error().kind != BusFailure::Kind::io) return std::nullopt;
  if (!r) return expect_reply ? r.error().describe() : concat("the WRITE could not be sent: ", bus.port_error());
  if (expect_reply && r->error != 0) return concat("the servo refused it (", describe_status_error(r->error), ")");
  return std::nullopt;
}

Expected<std::vector<SettingValue>, std::string> Protocol1SetupBus::targets(const robot::JointDescription& joint,
                                                                            int bus_bps) const {
  const robot::ServoModel& model = *joint.servo.model;
  const std::uint8_t baud_raw = baud_register_for(bus_bps);
  if (!same_rate(executor::baud_rate_bps(baud_raw, model), bus_bps))
    return Unexpected(concat("bus.baud_rate ", std::to_string(bus_bps), " bps is not a rate an ", model.name,
                             " can be set to (its Baud Rate register selects 2 000 000 / (value + 1) bps)"));
  std::int32_t cw = reg::kMultiTurnAngleLimit, ccw = reg::kMultiTurnAngleLimit;
  if (joint.servo.mode == robot::ServoMode::multi_turn) {
    if (!model.has_multi_turn) return Unexpected(concat("an ", model.name, " has no multi-turn mode"));
  } else {
    // The servo itself then refuses a goal beyond the joint's limits (Angle Limit error bit).
    const auto ticks = joint_tick_limits(joint);
    if (!ticks) return Unexpected(ticks.error());
    cw = (*ticks)[0];
    ccw = (*ticks)[1];
  }
  std::vector<SettingValue> t{{Setting::id, joint.servo.id},
                              {Setting::baud_rate, baud_raw},
                              {Setting::return_delay, kTargetReturnDelay},
                              {Setting::cw_angle_limit, cw},
                              {Setting::ccw_angle_limit, ccw},
                              {Setting::status_return_level, kTargetStatusReturnLevel}};
  if (model.has_multi_turn) {
    // What pre-flight requires (and the factory values): no offset, no divider.
    t.push_back({Setting::multi_turn_offset, 0});
    t.push_back({Setting::resolution_divider, 1});
  }
  return t;
}

int Protocol1SetupBus::baud_bps(std::int32_t baud_raw, const robot::ServoModel& model) const {
  const int servo_bps = executor::baud_rate_bps(static_cast<std::uint8_t>(baud_raw), model);
  for (int host : baud_rates())
    if (same_rate(host, servo_bps)) return host;
  return servo_bps;
}

std::string Protocol1SetupBus::describe_mode(const FoundServo& servo) const {
  if (!servo.model) return concat(robot::model_number_text(robot::Protocol::v1, servo.model_number), ", not a model scara-exec drives");
  const std::int32_t cw = servo.get(Setting::cw_angle_limit).value_or(0);
  const std::int32_t ccw = servo.get(Setting::ccw_angle_limit).value_or(0);
  const std::string limits = concat("CW ", std::to_string(cw), ", CCW ", std::to_string(ccw));
  if (cw == 0 && ccw == 0) return concat("wheel mode (", limits, ")");
  if (servo.model->has_multi_turn && cw == reg::kMultiTurnAngleLimit && ccw == reg::kMultiTurnAngleLimit)
    return concat("multi-turn mode (", limits, ")");
  return concat("joint mode (", limits, ")");
}

std::string Protocol1SetupBus::describe_value(Setting setting, std::int32_t value, const robot::ServoModel& model) const {
  if (setting == Setting::baud_rate)
    return concat(std::to_string(value), " (", std::to_string(executor::baud_rate_bps(static_cast<std::uint8_t>(value), model)), " bps)");
  return describe_plain_value(setting, value);
}

}  // namespace scara::executor
