#include "executor/setup/protocol2_setup_bus.hpp"

#include <algorithm>
#include <array>
#include <chrono>

#include "executor/dynamixel/control_table.hpp"
#include "executor/dynamixel/protocol2.hpp"
#include "base/number_text.hpp"

namespace scara::executor {

using scara::concat;

namespace {

// The longest Return Delay Time a servo can be set to (254 × 2 µs).
constexpr int kLongestReturnDelayUs = 508;
// Tries of a READ, and of a PING whose reply came damaged: a collision stays damaged, noise does not.
constexpr int kAttempts = 3;
// What setup leaves: the shortest return delay (a choice, as for Protocol 1.0), every instruction
// answered, the factory Drive Mode (normal direction, velocity-based profile, which pre-flight
// requires) and no Homing Offset (pre-flight requires 0).
constexpr std::int32_t kTargetReturnDelay = 0;
constexpr std::int32_t kTargetStatusReturnLevel = 2;
constexpr std::int32_t kTargetDriveMode = 0;
constexpr std::int32_t kTargetHomingOffset = 0;
// The status of a PING: header, ID, length, instruction, error, model number, firmware, CRC.
constexpr std::size_t kPingStatusBytes = 14;
// DynamixelSDK's broadcast PING allowance once, beside the slot per ID (Protocol2PacketHandler::broadcastPing).
constexpr double kBroadcastExtraUs = 16000;
constexpr int kPossibleIds = protocol2::kMaxServoId + 1;

struct Place {
  std::uint16_t address = 0;
  std::uint8_t size = 0;  //!< 0: not a Protocol 2.0 setting
};

Place place_of(Setting s) {
  switch (s) {
    case Setting::id: return {reg2::kId, 1};
    case Setting::baud_rate: return {reg2::kBaudRate, 1};
    case Setting::return_delay: return {reg2::kReturnDelayTime, 1};
    case Setting::drive_mode: return {reg2::kDriveMode, 1};
    case Setting::operating_mode: return {reg2::kOperatingMode, 1};
    case Setting::homing_offset: return {reg2::kHomingOffset, 4};
    case Setting::max_position_limit: return {reg2::kMaxPositionLimit, 4};
    case Setting::min_position_limit: return {reg2::kMinPositionLimit, 4};
    case Setting::status_return_level: return {reg2::kStatusReturnLevel, 1};
    default: return {};  // Protocol 1.0 settings
  }
}

// Settings held in the EEPROM (addresses 0-63), read in one READ.
constexpr std::array<Setting, 8> kEepromSettings{Setting::id,
                                                 Setting::baud_rate,
                                                 Setting::return_delay,
                                                 Setting::drive_mode,
                                                 Setting::operating_mode,
                                                 Setting::homing_offset,
                                                 Setting::max_position_limit,
                                                 Setting::min_position_limit};

std::int32_t value_at(const std::vector<std::uint8_t>& bytes, std::size_t at, std::uint8_t size) {
  return static_cast<std::int32_t>(unsigned_le(bytes, at, size));  // the 4-byte items are signed
}

std::string_view operating_mode_name(std::int32_t mode) {
  switch (mode) {
    case 0: return "Current";
    case 1: return "Velocity";
    case reg2::kPositionMode: return "Position";
    case reg2::kExtendedPositionMode: return "Extended Position";
    case 5: return "Current-based Position";
    case 16: return "PWM";
    default: return "unknown";
  }
}

std::string drive_mode_text(std::int32_t bits) {
  std::string text;
  if (bits & reg2::kDriveModeReverse) text += "reverse";
  if (bits & reg2::kDriveModeTimeBasedProfile) text += concat(text.empty() ? "" : ", ", "time-based profile");
  return text.empty() ? "normal, velocity-based profile" : text;
}

}  // namespace

std::vector<int> Protocol2SetupBus::baud_rates() const {
  // The Baud Rate table of the X series and MX-28 (2.0) (docs/dynamixel.md).
  return {9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000};
}

double Protocol2SetupBus::broadcast_window_us(int bps, int slot_us) {
  return kPossibleIds * (wire_time_us(kPingStatusBytes, bps) + slot_us) + kBroadcastExtraUs;
}

std::optional<std::string> Protocol2SetupBus::use_baud(int bps) {
  if (auto e = set_line_rate(port_, bps)) return e;
  bps_ = bps;
  bus_.emplace(port_, ReplyTiming{bps, kLongestReturnDelayUs, turnaround_us_}, robot::Protocol::v2);
  return std::nullopt;
}

std::string_view Protocol2SetupBus::discovery_method() const {
  return "one broadcast PING per rate, every servo answering in turn";
}

std::optional<std::vector<PingHit>> Protocol2SetupBus::broadcast_ping() {
  const std::vector<std::uint8_t> ping = protocol2::encode_ping(protocol2::kBroadcastId);
  const auto start = MonotonicClock::now();
  if (!port_.write_all(ping)) return std::nullopt;
  const auto deadline = start + std::chrono::microseconds(static_cast<std::int64_t>(
                                    wire_time_us(ping.size(), bps_) +
                                    broadcast_window_us(bps_, broadcast_slot_us_.value_or(kBroadcastSlotUs)) + turnaround_us_));
  // The servo's framing: a status whose CRC fails is still returned, with the ID it names, so
  // that two servos answering at once are told from silence.
  protocol2::PacketFramer framer(protocol2::PacketFramer::Mode::consume);
  std::vector<PingHit> hits;
  std::array<std::uint8_t, 512> buffer{};
  for (;;) {
    const auto n = port_.read_some(buffer, deadline);
    if (!n) return std::nullopt;
    if (*n == 0) break;
    framer.feed(std::span(buffer.data(), *n), std::chrono::duration<double>(MonotonicClock::now() - start).count());
    while (auto f = framer.next()) {
      if (!f->packet.is_status()) continue;
      const std::uint8_t id = f->packet.id;
      const auto known = std::find_if(hits.begin(), hits.end(), [&](const PingHit& h) { return h.id == id; });
      const PingOutcome outcome = f->crc_ok ? PingOutcome::answered : PingOutcome::garbled;
      if (known == hits.end()) hits.push_back({id, outcome});
      else if (outcome == PingOutcome::garbled) known->outcome = outcome;  // another servo answers as this ID too
    }
  }
  return hits;
}

Expected<std::vector<PingHit>, std::string> Protocol2SetupBus::discover(std::span<const std::uint8_t> ids) {
  const auto wanted = [&](std::uint8_t id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };
  std::string port_failure;
  // Nothing: no answer (or the port failed, port_failure says so).
  const auto unicast = [&](std::uint8_t id) -> std::optional<PingOutcome> {
    auto r = bus_->ping(id);
    for (int attempt = 1; !r && r.error().kind == BusFailure::Kind::corrupt && attempt < kAttempts; ++attempt) r = bus_->ping(id);
    if (r) return PingOutcome::answered;
    if (r.error().kind == BusFailure::Kind::corrupt) return PingOutcome::garbled;
    if (r.error().kind == BusFailure::Kind::io) port_failure = r.error().describe();
    return std::nullopt;
  };
  std::vector<PingHit> hits;
  if (ids.size() == 1) {  // one servo asked for: its own PING is quicker than every ID's turn
    if (auto outcome = unicast(ids[0])) hits.push_back({ids[0], *outcome});
    if (!port_failure.empty()) return Unexpected(port_failure);
    return hits;
  }
  const auto heard = broadcast_ping();
  // A new Bus: the broadcast's statuses went past the old one.
  bus_.emplace(port_, ReplyTiming{bps_, kLongestReturnDelayUs, turnaround_us_}, robot::Protocol::v2);
  if (!heard) return Unexpected(concat("serial port I/O error (", port_.last_error(), ") during the broadcast PING"));
  for (const PingHit& h : *heard) {
    if (!wanted(h.id)) continue;
    if (h.outcome == PingOutcome::answered) {
      hits.push_back(h);
      continue;
    }
    // A damaged status: two servos at once stay damaged when asked alone; noise does not.
    if (auto outcome = unicast(h.id)) hits.push_back({h.id, *outcome});
    if (!port_failure.empty()) return Unexpected(port_failure);
  }
  std::sort(hits.begin(), hits.end(), [](const PingHit& a, const PingHit& b) { return a.id < b.id; });
  return hits;
}

Expected<FoundServo, std::string> Protocol2SetupBus::read_servo(std::uint8_t id) {
  Bus& bus = *bus_;
  std::string failure;
  auto read = [&](std::uint16_t address, std::uint16_t length) -> std::optional<std::vector<std::uint8_t>> {
    for (int attempt = 1;; ++attempt) {
      auto r = bus.read(id, address, length);
      // The Alert bit only says a hardware error is latched; the data is good.
      if (r && protocol2::error_number(r->error) == protocol2::ErrorNumber::none) return std::move(r->data);
      if (attempt == kAttempts) {
        failure = concat("ID ", std::to_string(id), ": READ of address ", std::to_string(address), " failed ", std::to_string(kAttempts),
                         " times (", r ? describe_status_error(robot::Protocol::v2, r->error) : r.error().describe(), ")");
        return std::nullopt;
      }
    }
  };
  FoundServo s;
  s.baud_bps = bps_;
  s.id = id;
  const auto eeprom = read(0, reg2::kEepromEnd);
  if (!eeprom) return Unexpected(failure);
  const std::vector<std::uint8_t>& e = *eeprom;
  s.model_number = make_word(e[reg2::kModelNumber], e[reg2::kModelNumber + 1]);
  s.firmware = e[reg2::kFirmwareVersion];
  s.model = robot::find_servo_model(robot::Protocol::v2, s.model_number);
  if (!s.model) return s;
  for (Setting setting : kEepromSettings) {
    const Place p = place_of(setting);
    s.settings.push_back({setting, value_at(e, p.address, p.size)});
  }
  // Torque Enable (64) to Hardware Error Status (70). No Lock: the EEPROM is writable whenever torque is off.
  const auto ram = read(reg2::kTorqueEnable, reg2::kHardwareErrorStatus - reg2::kTorqueEnable + 1);
  if (!ram) return Unexpected(failure);
  const auto at = [&](std::uint16_t address) { return (*ram)[address - reg2::kTorqueEnable]; };
  s.torque_on = at(reg2::kTorqueEnable) != 0;
  s.settings.push_back({Setting::status_return_level, at(reg2::kStatusReturnLevel)});
  if (const std::uint8_t bits = at(reg2::kHardwareErrorStatus))
    s.alarm = concat("hardware error ", describe_hardware_error(bits), " (pre-flight refuses it; a REBOOT or power cycle clears it)");
  return s;
}

std::optional<std::string> Protocol2SetupBus::write(std::uint8_t id, Setting setting, std::int32_t value,
                                                    const robot::ServoModel& model) {
  (void)model;  // one layout of these items for every Protocol 2.0 model
  const Place p = place_of(setting);
  if (p.size == 0) return concat(setting_name(setting), " is not a Protocol 2.0 setting");
  Bus& bus = *bus_;
  std::vector<std::uint8_t> data;
  append_le(data, static_cast<std::uint32_t>(value), p.size);
  // Below level 2 a WRITE gets no status: the caller's read-back is the proof either way.
  std::uint8_t level = 2;
  if (auto r = bus.read(id, reg2::kStatusReturnLevel, 1); r && r->data.size() == 1) level = r->data[0];
  const bool expect_reply = level >= 2 && !(setting == Setting::status_return_level && value < 2);
  auto r = bus.write(id, p.address, data, expect_reply);
  // As for Protocol 1.0: whether the status of a WRITE that changes the ID or the rate comes
  // under the old or new ID, at the old or new rate, is not documented.
  const bool moves = setting == Setting::id || setting == Setting::baud_rate;
  if (!r && moves && r.error().kind != BusFailure::Kind::io) return std::nullopt;
  if (!r) return expect_reply ? r.error().describe() : concat("the WRITE could not be sent: ", bus.port_error());
  if (expect_reply && protocol2::error_number(r->error) != protocol2::ErrorNumber::none)
    return concat("the servo refused it (", describe_status_error(robot::Protocol::v2, r->error), ")");
  return std::nullopt;
}

Expected<std::vector<SettingValue>, std::string> Protocol2SetupBus::targets(const robot::JointDescription& joint,
                                                                            int bus_bps) const {
  const robot::ServoModel& model = *joint.servo.model;
  const std::uint8_t baud_raw = baud_register_for(bus_bps, model);
  if (!same_rate(executor::baud_rate_bps(baud_raw, model), bus_bps))
    return Unexpected(concat("bus.baud_rate ", std::to_string(bus_bps), " bps is not a rate an ", model.name,
                             " can be set to (its Baud Rate register selects 9600, 57600, 115200, 1000000, 2000000, 3000000, "
                             "4000000 or 4500000 bps)"));
  std::vector<SettingValue> t{{Setting::id, joint.servo.id},
                              {Setting::baud_rate, baud_raw},
                              {Setting::return_delay, kTargetReturnDelay},
                              {Setting::drive_mode, kTargetDriveMode},
                              {Setting::homing_offset, kTargetHomingOffset}};
  if (joint.servo.mode == robot::ServoMode::multi_turn) {
    if (!model.has_multi_turn) return Unexpected(concat("an ", model.name, " has no Extended Position mode"));
    // Extended Position mode does not use the position limits: they are left as they are.
    t.push_back({Setting::operating_mode, reg2::kExtendedPositionMode});
  } else {
    // The servo itself then refuses a goal beyond the joint's limits (data limit error).
    const auto ticks = joint_tick_limits(joint);
    if (!ticks) return Unexpected(ticks.error());
    t.push_back({Setting::operating_mode, reg2::kPositionMode});
    t.push_back({Setting::min_position_limit, (*ticks)[0]});
    t.push_back({Setting::max_position_limit, (*ticks)[1]});
  }
  t.push_back({Setting::status_return_level, kTargetStatusReturnLevel});
  return t;
}

int Protocol2SetupBus::baud_bps(std::int32_t baud_raw, const robot::ServoModel& model) const {
  const int servo_bps = executor::baud_rate_bps(static_cast<std::uint8_t>(baud_raw), model);
  for (int host : baud_rates())
    if (same_rate(host, servo_bps)) return host;
  return servo_bps;
}

std::string Protocol2SetupBus::describe_mode(const FoundServo& servo) const {
  if (!servo.model) return concat(robot::model_number_text(robot::Protocol::v2, servo.model_number), ", not a model scara-exec drives");
  const std::int32_t mode = servo.get(Setting::operating_mode).value_or(-1);
  std::string text = concat(operating_mode_name(mode), " mode (Operating Mode ", std::to_string(mode));
  if (mode == reg2::kPositionMode)
    text += concat(", position limits ", std::to_string(servo.get(Setting::min_position_limit).value_or(0)), "..",
                   std::to_string(servo.get(Setting::max_position_limit).value_or(0)));
  return text + ")";
}

std::string Protocol2SetupBus::describe_value(Setting setting, std::int32_t value, const robot::ServoModel& model) const {
  switch (setting) {
    case Setting::baud_rate:
      return concat(std::to_string(value), " (", std::to_string(executor::baud_rate_bps(static_cast<std::uint8_t>(value), model)), " bps)");
    case Setting::operating_mode: return concat(std::to_string(value), " (", operating_mode_name(value), ")");
    case Setting::drive_mode: return concat(std::to_string(value), " (", drive_mode_text(value), ")");
    default: return describe_plain_value(setting, value);
  }
}

}  // namespace scara::executor
