#include "executor/sim/sim_faults.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace scara::executor {
namespace {

struct FaultForm {
  const char* kind;
  const char* form;  // after KIND=
  const char* does;
};

constexpr FaultForm kFaults[] = {
    {"absent", "ID", "never answers anything"},
    {"drop", "ID:RATE[:FROM_S]", "drops that share of its replies (from FROM_S on)"},
    {"corrupt", "ID:RATE[:FROM_S]", "damages that share of its replies (from FROM_S on)"},
    {"babble", "ID:FROM_S:UNTIL_S", "garbage jams the bus: no reply gets through"},
    {"stall", "ID:FROM_S:MS", "the host side holds every reply for MS ms, then delivers them in order"},
    {"backlog", "ID:FROM_S:MS", "the host's writes are held for MS ms, then reach the servos at once"},
    {"garble", "ID:FROM_S:COUNT", "COUNT instructions arrive with a bad checksum (Checksum Error bit)"},
    {"reject", "ID:FROM_S", "answers every instruction with the Instruction Error bit"},
    {"write-error", "ID:BITS", "answers every WRITE with these status error bits and executes none"},
    {"silent", "ID:T_S", "stops answering from T_S on"},
    {"overload", "ID:T_S", "raises Overload (and shuts down) at T_S"},
    {"overheat", "ID:T_S", "raises Overheating at T_S"},
    {"stuck", "ID:T_S", "blocked from T_S on: stops moving, no error bit"},
    {"position", "ID:TICK", "where it starts (default its zero tick)"},
    {"delay", "ID:RAW", "its Return Delay Time register (default 250 = 500 us, as from the factory)"},
    {"baud", "ID:RAW", "its Baud Rate register (default the bus's rate)"},
    {"factory", "ID", "starts as from the factory (ID 1, the model's factory rate and limits)"},
    {"eeprom_lost", "ID", "an EEPROM WRITE is answered without error but not kept (a worn EEPROM)"},
    {"voltage", "ID:DV", "Present Voltage, 0.1 V"},
    {"temperature", "ID:C", "Present Temperature, deg C"},
    {"model", "ID:NUMBER", "answers this model number"},
    {"limits", "ID:CW:CCW", "angle limits (2.0: Min/Max Position Limit)"},
    {"offset", "ID:TICKS", "Multi Turn Offset (MX), Homing Offset (2.0)"},
    {"divider", "ID:N", "Resolution Divider (MX)"},
    {"opmode", "ID:N", "Operating Mode (2.0)"},
    {"drive", "ID:BITS", "Drive Mode (2.0)"},
    {"vlimit", "ID:N", "Velocity Limit (2.0)"},
};

std::string fault_kinds() {
  std::string kinds;
  for (const FaultForm& f : kFaults) kinds += (kinds.empty() ? "" : ", ") + std::string(f.kind);
  return kinds;
}

std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(by, start);
    parts.push_back(text.substr(start, at == std::string::npos ? std::string::npos : at - start));
    if (at == std::string::npos) return parts;
    start = at + 1;
  }
}

std::optional<double> number(const std::string& text) {
  double v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

}  // namespace

std::optional<std::string> apply_sim_fault(std::vector<SimServoSpec>& servos, const std::string& option) {
  const std::size_t eq = option.find('=');
  if (eq == std::string::npos) return "fault '" + option + "' must be KIND=ID[:VALUE...]";
  const std::string kind = option.substr(0, eq);
  const std::vector<std::string> args = split(option.substr(eq + 1), ':');
  const auto id = number(args[0]);
  SimServoSpec* servo = nullptr;
  for (SimServoSpec& s : servos)
    if (id && s.id == *id) servo = &s;
  if (!servo) return "fault '" + option + "': no simulated servo with ID '" + args[0] + "'";
  std::vector<double> values;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const auto v = number(args[i]);
    if (!v) return "fault '" + option + "': '" + args[i] + "' is not a number";
    values.push_back(*v);
  }
  auto need = [&](std::size_t n) -> std::optional<std::string> {
    if (values.size() != n) return "fault '" + option + "' needs " + std::to_string(n) + " value(s) after the ID";
    return std::nullopt;
  };
  // One value after the ID, a whole number within lo..hi.
  auto whole = [&](double lo, double hi, const char* what) -> std::optional<std::string> {
    if (auto e = need(1)) return e;
    if (values[0] != std::floor(values[0]) || values[0] < lo || values[0] > hi)
      return "fault '" + option + "': " + what + " must be a whole number within " + std::to_string(static_cast<long>(lo)) +
             ".." + std::to_string(static_cast<long>(hi));
    return std::nullopt;
  };
  auto rate = [&](double& field) -> std::optional<std::string> {
    if (auto e = need(1)) return e;
    if (values[0] < 0 || values[0] > 1) return "fault '" + option + "': rate must be within 0..1";
    field = values[0];
    return std::nullopt;
  };
  if (kind == "absent") {
    if (auto e = need(0)) return e;
    servo->faults.absent = true;
  } else if (kind == "drop" || kind == "corrupt") {
    if (values.size() == 2) {  // ID:RATE:FROM_S
      if (values[1] < 0) return "fault '" + option + "': start time must be >= 0";
      servo->faults.rates_from_s = values[1];
      values.pop_back();
    }
    return rate(kind == "drop" ? servo->faults.drop_rate : servo->faults.corrupt_rate);
  } else if (kind == "silent" || kind == "overload" || kind == "overheat" || kind == "stuck") {
    if (auto e = need(1)) return e;
    if (values[0] < 0) return "fault '" + option + "': the time must be >= 0 s";
    auto& field = kind == "silent"     ? servo->faults.silent_after_s
                  : kind == "overload" ? servo->faults.overload_at_s
                  : kind == "overheat" ? servo->faults.overheat_at_s
                                       : servo->faults.stuck_at_s;
    field = values[0];
  } else if (kind == "babble") {
    if (auto e = need(2)) return e;
    if (values[0] < 0 || values[1] < values[0]) return "fault '" + option + "': needs 0 <= FROM_S <= UNTIL_S";
    servo->faults.babble_s = std::array<double, 2>{values[0], values[1]};
  } else if (kind == "stall") {
    if (auto e = need(2)) return e;
    if (values[0] < 0 || values[1] <= 0 || values[1] > 60000) return "fault '" + option + "': needs FROM_S >= 0 and 0 < MS <= 60000";
    servo->faults.stall_s = std::array<double, 2>{values[0], values[0] + values[1] * 1e-3};
  } else if (kind == "backlog") {
    if (auto e = need(2)) return e;
    if (values[0] < 0 || values[1] <= 0 || values[1] > 60000) return "fault '" + option + "': needs FROM_S >= 0 and 0 < MS <= 60000";
    servo->faults.backlog_s = std::array<double, 2>{values[0], values[0] + values[1] * 1e-3};
  } else if (kind == "garble") {
    if (auto e = need(2)) return e;
    if (values[0] < 0 || values[1] < 1 || values[1] != std::floor(values[1])) return "fault '" + option + "': needs FROM_S >= 0 and a COUNT >= 1";
    servo->faults.garbled_from_s = values[0];
    servo->faults.garbled_count = static_cast<int>(std::min(values[1], 1e9));
  } else if (kind == "reject") {
    if (auto e = need(1)) return e;
    servo->faults.rejects_from_s = values[0];
  } else if (kind == "opmode") {
    if (auto e = whole(0, 255, "the Operating Mode (Protocol 2.0)")) return e;
    servo->operating_mode = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "vlimit") {
    if (auto e = whole(0, 1023, "the Velocity Limit (Protocol 2.0)")) return e;
    servo->velocity_limit = static_cast<std::int32_t>(values[0]);
  } else if (kind == "drive") {
    if (auto e = whole(0, 255, "the Drive Mode (Protocol 2.0)")) return e;
    servo->drive_mode = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "write-error") {
    if (auto e = whole(1, 255, "the error bits")) return e;
    servo->faults.write_error = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "eeprom_lost") {
    if (auto e = need(0)) return e;
    servo->faults.eeprom_writes_lost = true;
  } else if (kind == "factory") {
    if (auto e = need(0)) return e;
    servo->factory_default = true;
  } else if (kind == "baud") {
    if (auto e = need(1)) return e;
    if (values[0] < 0 || values[0] > 254) return "fault '" + option + "': the Baud Rate register is 0..254";
    servo->baud_register = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "position") {
    const robot::ServoModel& m = *servo->model;
    const bool multi = servo->multi_turn;
    if (auto e = whole(multi ? m.multi_turn_min_tick : m.joint_min_tick, multi ? m.multi_turn_max_tick : m.joint_max_tick,
                       "the position tick"))
      return e;
    servo->initial_position_tick = static_cast<std::int32_t>(values[0]);
  } else if (kind == "delay") {
    if (auto e = whole(0, 254, "Return Delay Time")) return e;
    servo->return_delay = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "voltage") {
    if (auto e = whole(0, 255, "the voltage (0.1 V)")) return e;
    servo->voltage_dv = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "temperature") {
    if (auto e = whole(0, 255, "the temperature (deg C)")) return e;
    servo->temperature_c = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "model") {
    if (auto e = whole(0, 65535, "the model number")) return e;
    servo->model_number = static_cast<std::uint16_t>(values[0]);
  } else if (kind == "offset") {
    if (auto e = need(1)) return e;
    if (values[0] < -32768 || values[0] > 32767) return "fault '" + option + "': offset must be within -32768..32767";
    servo->multi_turn_offset = static_cast<std::int16_t>(values[0]);
  } else if (kind == "divider") {
    if (auto e = need(1)) return e;
    if (values[0] < 0 || values[0] > 255) return "fault '" + option + "': divider must be within 0..255";
    servo->resolution_divider = static_cast<std::uint8_t>(values[0]);
  } else if (kind == "limits") {
    if (auto e = need(2)) return e;
    for (double v : values)
      if (v != std::floor(v) || v < 0 || v > 4095) return "fault '" + option + "': angle limits must be whole numbers within 0..4095";
    servo->angle_limits = std::array<std::uint16_t, 2>{static_cast<std::uint16_t>(values[0]), static_cast<std::uint16_t>(values[1])};
  } else {
    return "unknown fault kind '" + kind + "' (" + fault_kinds() + ")";
  }
  return std::nullopt;
}

std::string sim_fault_help() {
  std::string help;
  for (const FaultForm& f : kFaults) help += "  " + std::string(f.kind) + "=" + f.form + "  " + f.does + "\n";
  return help;
}

}  // namespace scara::executor
