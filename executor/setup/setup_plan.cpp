#include "executor/setup/setup_plan.hpp"

#include <algorithm>
#include <chrono>
#include <utility>

#include "base/number_text.hpp"
#include "robot/joints.hpp"

namespace scara::executor {

using scara::concat;
using scara::format_fixed;

std::string rate_text(int bps) { return concat(std::to_string(bps), " bps"); }

std::string joint_label(const robot::RobotDescription& robot, std::size_t joint) {
  const robot::ServoConfig& s = robot.joints[joint].servo;
  return concat(robot::kJointNames[joint], " (", s.model->name, ", ID ", std::to_string(s.id), ")");
}

std::vector<std::uint8_t> scan_ids(const robot::RobotDescription& robot) {
  std::vector<std::uint8_t> ids;
  for (int id = 0; id <= 252; ++id) ids.push_back(static_cast<std::uint8_t>(id));
  for (const robot::JointDescription& j : robot.joints)
    if (j.servo.id > 252 && std::find(ids.begin(), ids.end(), j.servo.id) == ids.end())
      ids.push_back(static_cast<std::uint8_t>(j.servo.id));
  return ids;
}

Expected<ScanResult, SetupFailure> scan_bus(SetupBus& bus, const ScanScope& scope) {
  ScanResult scan;
  scan.ids_per_rate = scope.ids.size();
  for (int bps : scope.rates) {
    const auto start = std::chrono::steady_clock::now();
    if (auto e = bus.use_baud(bps)) return Unexpected(SetupFailure{FailureKind::bad_input, *e});
    auto hits = bus.discover(scope.ids);
    if (!hits) return Unexpected(SetupFailure{FailureKind::bad_input, concat(hits.error(), " at ", rate_text(bps))});
    for (const PingHit& hit : *hits) {
      if (hit.outcome == PingOutcome::garbled) {
        scan.garbled.push_back({bps, hit.id});
        continue;
      }
      auto servo = bus.read_servo(hit.id);
      if (servo) scan.servos.push_back(std::move(*servo));
      else scan.unreadable.push_back(concat(servo.error(), " at ", rate_text(bps)));
    }
    scan.rates.push_back({bps, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
  return scan;
}

std::string format_scan(const SetupBus& bus, const ScanResult& scan) {
  std::string out = concat("scan (", bus.protocol(), ", ", bus.discovery_method(), "), ",
                           std::to_string(scan.ids_per_rate), " IDs per rate:\n");
  double total_s = 0;
  for (const ScanResult::Rate& r : scan.rates) {
    std::size_t found = 0;
    for (const FoundServo& s : scan.servos) found += s.baud_bps == r.bps;
    out += concat("  ", rate_text(r.bps), ": ", format_fixed(r.seconds, 2), " s, ", std::to_string(found), " servo(s)\n");
    total_s += r.seconds;
  }
  out += concat("  all rates: ", format_fixed(total_s, 2), " s\n");
  if (scan.servos.empty() && scan.garbled.empty()) out += "found: no servo\n";
  for (const FoundServo& s : scan.servos) {
    out += concat("found: ID ", std::to_string(s.id), " at ", rate_text(s.baud_bps), ": ");
    if (!s.model) {
      out += concat(bus.describe_mode(s), "\n");
      continue;
    }
    out += concat(s.model->name, ", firmware ", std::to_string(s.firmware), ", ", bus.describe_mode(s));
    for (Setting setting : {Setting::return_delay, Setting::status_return_level, Setting::multi_turn_offset,
                            Setting::resolution_divider, Setting::drive_mode, Setting::homing_offset})
      if (auto v = s.get(setting)) out += concat(", ", setting_name(setting), " ", bus.describe_value(setting, *v, *s.model));
    out += concat(s.torque_on ? ", torque ON" : ", torque off", s.eeprom_locked ? ", EEPROM LOCKED" : "",
                  s.alarm.empty() ? "" : ", ", s.alarm, "\n");
  }
  for (const ScanResult::Garbled& g : scan.garbled)
    out += concat("found: ID ", std::to_string(g.id), " at ", rate_text(g.bps),
                  ": damaged replies only (more than one servo answers as this ID)\n");
  for (const std::string& u : scan.unreadable) out += concat("found: ", u, "\n");
  return out;
}

bool SetupPlan::nothing_to_do() const {
  return one_at_a_time_reasons.empty() && std::all_of(joints.begin(), joints.end(), [](const JointPlan& j) { return j.ready(); });
}

std::vector<Change> changes_to(const FoundServo& servo, const std::vector<SettingValue>& targets) {
  std::vector<Change> changes;
  for (const SettingValue& t : targets) {
    const auto now = servo.get(t.setting);
    if (now && *now != t.value) changes.push_back({t.setting, *now, t.value});
  }
  // The ID first, so that every later write and read-back already uses the final ID; the Baud
  // Rate last, so that the rate changes once.
  std::stable_partition(changes.begin(), changes.end(), [](const Change& c) { return c.setting == Setting::id; });
  std::stable_partition(changes.begin(), changes.end(), [](const Change& c) { return c.setting != Setting::baud_rate; });
  // A lower limit above the old upper one would leave low > high between the two writes: then
  // the upper one goes first (CW/CCW Angle Limit, Min/Max Position Limit).
  const auto find = [&](Setting s) { return std::find_if(changes.begin(), changes.end(), [&](const Change& c) { return c.setting == s; }); };
  for (const auto& [low_setting, high_setting] : {std::pair{Setting::cw_angle_limit, Setting::ccw_angle_limit},
                                                  std::pair{Setting::min_position_limit, Setting::max_position_limit}}) {
    const auto low = find(low_setting);
    const auto high = find(high_setting);
    if (low != changes.end() && high != changes.end() && low < high && low->to > high->from) std::iter_swap(low, high);
  }
  return changes;
}

namespace {

struct Position {
  int bps;
  std::int32_t id;
};

// An order of the in-place changes in which no servo passes through, or ends at, an ID that
// another servo holds at that rate; nothing when there is none.
std::optional<std::vector<std::size_t>> collision_free_order(const SetupBus& bus, const ScanResult& scan,
                                                             const std::vector<JointPlan>& joints) {
  std::vector<Position> held;  // where every servo answers now, updated as the plan proceeds
  for (const FoundServo& s : scan.servos) held.push_back({s.baud_bps, s.id});
  for (const ScanResult::Garbled& g : scan.garbled) held.push_back({g.bps, g.id});
  const auto taken = [&](Position p, std::size_t except) {
    for (std::size_t i = 0; i < held.size(); ++i)
      if (i != except && same_rate(held[i].bps, p.bps) && held[i].id == p.id) return true;
    return false;
  };
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < joints.size(); ++k)
    if (joints[k].servo && !joints[k].changes.empty()) pending.push_back(k);
  std::vector<std::size_t> order;
  while (!pending.empty()) {
    bool moved = false;
    for (auto it = pending.begin(); it != pending.end(); ++it) {
      const JointPlan& j = joints[*it];
      const std::size_t index = *j.servo;
      const FoundServo& s = scan.servos[index];
      Position after_id{s.baud_bps, s.id};
      Position final_place = after_id;
      for (const Change& c : j.changes) {
        if (c.setting == Setting::id) after_id.id = final_place.id = c.to;
        if (c.setting == Setting::baud_rate) final_place.bps = bus.baud_bps(c.to, *s.model);
      }
      if (taken(after_id, index) || taken(final_place, index)) continue;
      held[index] = final_place;
      order.push_back(*it);
      pending.erase(it);
      moved = true;
      break;
    }
    if (!moved) return std::nullopt;
  }
  return order;
}

std::string ids_text(const std::vector<const FoundServo*>& servos) {
  std::string out;
  for (const FoundServo* s : servos)
    out += concat(out.empty() ? "" : ", ", "ID ", std::to_string(s->id), " at ", rate_text(s->baud_bps));
  return out;
}

}  // namespace

std::optional<SetupFailure> refuse_to_change(const SetupBus& bus, const FoundServo& s, const std::string& who) {
  const std::string at = concat(who, ", answering as ID ", std::to_string(s.id), " at ", rate_text(s.baud_bps));
  if (!s.model)
    return SetupFailure{FailureKind::preflight_refused, concat(at, ", is ", bus.describe_mode(s), " (", bus.protocol(), "): take it off the bus")};
  if (s.torque_on)
    return SetupFailure{FailureKind::preflight_refused, concat(at, ", has torque on: setup changes nothing while a servo may be holding the "
                                                   "arm (switch the servo power off and on, then run setup again)")};
  if (s.eeprom_locked)
    return SetupFailure{FailureKind::preflight_refused, concat(at, ", has its EEPROM locked (Lock = 1 until the power is switched off): "
                                                   "switch the servo power off and on, then run setup again")};
  return std::nullopt;
}

Expected<SetupPlan, SetupFailure> plan_setup(const SetupBus& bus, const robot::RobotDescription& robot, const ScanResult& scan) {
  const auto fail = [](FailureKind kind, std::string message) { return Unexpected(SetupFailure{kind, std::move(message)}); };
  for (const FoundServo& s : scan.servos)
    if (!s.model) return Unexpected(*refuse_to_change(bus, s, "the servo"));
  if (!scan.unreadable.empty())
    return fail(FailureKind::preflight_refused, concat(scan.unreadable.front(), ": it answers PING but its settings cannot be read "
                                                                "(Status Return Level 0 answers PING only)"));
  if (scan.servos.empty() && scan.garbled.empty())
    return fail(FailureKind::servo_silent, concat("no servo answered at any of the ", std::to_string(scan.rates.size()),
                                         " rates scanned: check the power supply, the cable and the port"));

  SetupPlan plan;
  std::vector<bool> taken(scan.servos.size(), false);
  for (std::size_t k = 0; k < robot.joints.size(); ++k) {
    auto targets = bus.targets(robot.joints[k], robot.bus.baud_rate);
    if (!targets) return fail(FailureKind::bad_input, concat(joint_label(robot, k), ": ", targets.error()));
    plan.joints.push_back({k, std::nullopt, std::move(*targets), {}});
  }
  const auto garbled_id = [&](int id) {
    return std::any_of(scan.garbled.begin(), scan.garbled.end(), [&](const ScanResult::Garbled& g) { return g.id == id; });
  };
  for (const ScanResult::Garbled& g : scan.garbled)
    plan.one_at_a_time_reasons.push_back(
        concat("more than one servo answers as ID ", std::to_string(g.id), " at ", rate_text(g.bps)));
  // The servo with the joint's ID and model, when there is exactly one.
  for (JointPlan& j : plan.joints) {
    const robot::ServoConfig& want = robot.joints[j.joint].servo;
    std::vector<std::size_t> same;
    for (std::size_t i = 0; i < scan.servos.size(); ++i)
      if (scan.servos[i].id == want.id && scan.servos[i].model == want.model) same.push_back(i);
    if (same.size() == 1 && !taken[same[0]] && !garbled_id(want.id)) {
      j.servo = same[0];
      taken[same[0]] = true;
    }
  }
  // Else the only servo left of the joint's model for the only joint left of it, if no damaged
  // reply can hide another one.
  for (const robot::ServoModel& model : robot::servo_models()) {
    std::vector<JointPlan*> joints;
    for (JointPlan& j : plan.joints)
      if (!j.servo && robot.joints[j.joint].servo.model == &model) joints.push_back(&j);
    std::vector<std::size_t> servos;
    for (std::size_t i = 0; i < scan.servos.size(); ++i)
      if (!taken[i] && scan.servos[i].model == &model) servos.push_back(i);
    if (joints.empty()) continue;
    if (servos.size() < joints.size() && scan.garbled.empty()) {
      std::string names;
      for (const JointPlan* j : joints) names += concat(names.empty() ? "" : ", ", joint_label(robot, j->joint));
      return fail(FailureKind::servo_silent, concat("no ", model.name, " servo on the bus for ", names, " (",
                                           std::to_string(servos.size()), " ", model.name,
                                           " found that no other joint has): connect it and run setup again"));
    }
    if (joints.size() == 1 && servos.size() == 1 && scan.garbled.empty()) {
      joints[0]->servo = servos[0];
      taken[servos[0]] = true;
    } else {
      std::vector<const FoundServo*> candidates;
      for (std::size_t i : servos) candidates.push_back(&scan.servos[i]);
      std::string names;
      for (const JointPlan* j : joints) names += concat(names.empty() ? "" : ", ", robot::kJointNames[j->joint]);
      plan.one_at_a_time_reasons.push_back(concat(
          names, " (", model.name, "): ", candidates.empty() ? std::string("none found") : ids_text(candidates),
          scan.garbled.empty() ? "" : " and the damaged replies may hide more", "; which is which cannot be told from the bus"));
    }
  }

  for (JointPlan& j : plan.joints) {
    if (!j.servo) continue;
    const FoundServo& s = scan.servos[*j.servo];
    j.changes = changes_to(s, j.targets);
    if (j.changes.empty()) continue;
    if (auto refusal = refuse_to_change(bus, s, joint_label(robot, j.joint))) return Unexpected(*refusal);
  }
  if (plan.one_at_a_time_reasons.empty()) {
    if (auto order = collision_free_order(bus, scan, plan.joints)) plan.order = std::move(*order);
    else plan.one_at_a_time_reasons.push_back("the changes would pass through IDs that other servos hold");
  }
  return plan;
}

std::string format_plan(const SetupBus& bus, const robot::RobotDescription& robot, const ScanResult& scan,
                        const SetupPlan& plan) {
  std::string out = concat("plan (bus at ", rate_text(robot.bus.baud_rate), "):\n");
  for (const JointPlan& j : plan.joints) {
    const robot::ServoModel& model = *robot.joints[j.joint].servo.model;
    out += concat("  ", joint_label(robot, j.joint), ": ");
    if (!j.servo) {
      out += "not identified on the bus; to be set up alone on the bus\n";
      continue;
    }
    const FoundServo& s = scan.servos[*j.servo];
    out += concat("the ", model.name, " answering as ID ", std::to_string(s.id), " at ", rate_text(s.baud_bps));
    if (j.changes.empty()) {
      out += ": matches the description\n";
      continue;
    }
    out += "\n";
    for (const Change& c : j.changes)
      out += concat("      ", setting_name(c.setting), ": ", bus.describe_value(c.setting, c.from, model), " -> ",
                    bus.describe_value(c.setting, c.to, model), "\n");
  }
  for (std::size_t i = 0; i < scan.servos.size(); ++i) {
    const bool someones = std::any_of(plan.joints.begin(), plan.joints.end(), [&](const JointPlan& j) { return j.servo == i; });
    const FoundServo& s = scan.servos[i];
    if (!someones && plan.one_at_a_time_reasons.empty())
      out += concat("  not in the description: the ", s.model->name, " answering as ID ", std::to_string(s.id), " at ",
                    rate_text(s.baud_bps), " (left as it is)\n");
  }
  for (const std::string& r : plan.one_at_a_time_reasons) out += concat("  one servo at a time: ", r, "\n");
  if (plan.nothing_to_do()) out += "the chain matches the description: nothing to change\n";
  return out;
}

}  // namespace scara::executor
