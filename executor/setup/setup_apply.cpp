#include "executor/setup/setup_apply.hpp"

#include <algorithm>

#include "base/number_text.hpp"
#include "robot/joints.hpp"

namespace scara::executor {

using scara::concat;

namespace {

SetupFailure failure(FailureKind kind, std::string message) { return SetupFailure{kind, std::move(message)}; }

std::string where(int id, int bps) { return concat("ID ", std::to_string(id), " at ", rate_text(bps)); }

// "theta2's servo (MX-28; it becomes ID 2 at 1000000 bps)"
std::string servo_to_connect(const robot::RobotDescription& robot, std::size_t joint) {
  const robot::ServoConfig& s = robot.joints[joint].servo;
  return concat(robot::kJointNames[joint], "'s servo (", s.model->name, "; it becomes ", where(s.id, robot.bus.baud_rate), ")");
}

}  // namespace

std::optional<SetupFailure> configure_servo(SetupBus& bus, const robot::RobotDescription& robot, std::size_t joint,
                                            const FoundServo& servo, const std::vector<SettingValue>& targets,
                                            SetupOperator& person) {
  const robot::ServoModel& model = *servo.model;
  const std::string name = joint_label(robot, joint);
  int bps = servo.baud_bps;
  std::uint8_t id = servo.id;
  if (auto e = bus.use_baud(bps)) return failure(FailureKind::bad_input, *e);
  for (const Change& c : changes_to(servo, targets)) {
    const std::string what = concat(setting_name(c.setting), " = ", bus.describe_value(c.setting, c.to, model));
    if (auto e = bus.write(id, c.setting, c.to, model))
      return failure(FailureKind::setup_write, concat(name, ": writing ", what, " to ", where(id, bps), ": ", *e));
    if (c.setting == Setting::id) id = static_cast<std::uint8_t>(c.to);
    if (c.setting == Setting::baud_rate) {
      bps = bus.baud_bps(c.to, model);
      if (auto e = bus.use_baud(bps)) return failure(FailureKind::bad_input, *e);
    }
    auto back = bus.read_servo(id);
    if (!back)
      return failure(FailureKind::setup_write, concat(name, ": after writing ", what, " it does not answer at ", where(id, bps), " (",
                                             back.error(), "); run setup again to find it"));
    const auto got = back->get(c.setting);
    if (got != c.to)
      return failure(FailureKind::setup_write, concat(name, ": wrote ", what, " but it reads back ",
                                             got ? bus.describe_value(c.setting, *got, model) : std::string("nothing")));
    person.say(concat("  ", name, ": ", setting_name(c.setting), " ", bus.describe_value(c.setting, c.from, model), " -> ",
                      bus.describe_value(c.setting, c.to, model), ", read back"));
  }
  return std::nullopt;
}

std::optional<SetupFailure> verify_chain(SetupBus& bus, const robot::RobotDescription& robot, const SetupPlan& plan,
                                         SetupOperator& person) {
  const int bps = robot.bus.baud_rate;
  if (auto e = bus.use_baud(bps)) return failure(FailureKind::bad_input, *e);
  for (const JointPlan& j : plan.joints) {
    const robot::ServoConfig& want = robot.joints[j.joint].servo;
    const std::string name = joint_label(robot, j.joint);
    const auto id = static_cast<std::uint8_t>(want.id);
    const auto found = bus.discover(std::span(&id, 1));
    if (!found) return failure(FailureKind::bad_input, found.error());
    const std::vector<PingHit>& hits = *found;
    if (hits.empty()) return failure(FailureKind::servo_silent, concat(name, " does not answer at ", where(id, bps)));
    if (hits[0].outcome == PingOutcome::garbled)
      return failure(FailureKind::preflight_refused, concat("more than one servo answers as ", where(id, bps), ": ", name,
                                            " must be the only one with its ID"));
    auto s = bus.read_servo(id);
    if (!s) return failure(FailureKind::setup_write, concat(name, ": ", s.error()));
    if (s->model != want.model)
      return failure(FailureKind::preflight_refused, concat(name, ": the servo at ", where(id, bps), " is not an ", want.model->name));
    const std::vector<Change> left = changes_to(*s, j.targets);
    if (!left.empty())
      return failure(FailureKind::setup_write, concat(name, ": ", setting_name(left[0].setting), " reads ",
                                             bus.describe_value(left[0].setting, left[0].from, *want.model), ", not ",
                                             bus.describe_value(left[0].setting, left[0].to, *want.model)));
    person.say(concat("  ", name, ": answers at ", where(id, bps), " and holds every setting"));
  }
  return std::nullopt;
}

std::optional<SetupFailure> apply_in_place(SetupBus& bus, const robot::RobotDescription& robot, const ScanResult& scan,
                                           const SetupPlan& plan, SetupOperator& person) {
  for (std::size_t k : plan.order) {
    const JointPlan& j = plan.joints[k];
    if (auto f = configure_servo(bus, robot, j.joint, scan.servos[*j.servo], j.targets, person)) return f;
  }
  person.say("checking the chain:");
  return verify_chain(bus, robot, plan, person);
}

std::optional<SetupFailure> apply_one_at_a_time(SetupBus& bus, const robot::RobotDescription& robot, const SetupPlan& plan,
                                                const ScanScope& scope, SetupOperator& person) {
  std::vector<const JointPlan*> to_do;
  for (const JointPlan& j : plan.joints)
    if (!j.ready()) to_do.push_back(&j);
  if (to_do.empty())
    return failure(FailureKind::preflight_refused, concat("servos that are not in the description collide (", plan.one_at_a_time_reasons.front(),
                                          "): take them off the bus"));
  std::vector<std::size_t> done;
  for (const JointPlan* j : to_do) {
    const std::size_t k = j->joint;
    const robot::ServoConfig& want = robot.joints[k].servo;
    for (;;) {
      person.connecting(k);
      if (!person.wait_for(concat("Connect ONLY ", servo_to_connect(robot, k), "; every other servo off the bus.")))
        return failure(FailureKind::interrupted, concat("stopped before ", robot::kJointNames[k], " was set up; run setup again to go on"));
      person.say("scanning...");
      auto scan = scan_bus(bus, scope);
      if (!scan) return scan.error();
      if (!scan->garbled.empty() || scan->servos.size() + scan->unreadable.size() > 1) {
        person.say(concat("more than one servo answers: only ", robot::kJointNames[k], "'s servo may be on the bus"));
        continue;
      }
      if (scan->servos.empty()) {
        person.say(concat("no servo answers: is ", robot::kJointNames[k], "'s servo connected and powered?"));
        continue;
      }
      const FoundServo& s = scan->servos[0];
      if (!s.model) return refuse_to_change(bus, s, "the servo");
      if (s.model != want.model) {
        person.say(concat("that is an ", s.model->name, "; ", robot::kJointNames[k], " needs an ", want.model->name));
        continue;
      }
      const auto earlier = std::find_if(done.begin(), done.end(), [&](std::size_t d) {
        return robot.joints[d].servo.id == s.id && same_rate(s.baud_bps, robot.bus.baud_rate) && robot.joints[d].servo.model == s.model;
      });
      if (earlier != done.end() && static_cast<int>(s.id) != want.id) {
        person.say(concat("that servo is already set up as ", joint_label(robot, *earlier), ": connect ",
                          robot::kJointNames[k], "'s instead"));
        continue;
      }
      if (!changes_to(s, j->targets).empty())
        if (auto refusal = refuse_to_change(bus, s, joint_label(robot, k))) return refusal;
      if (auto f = configure_servo(bus, robot, k, s, j->targets, person)) return f;
      person.say(concat(joint_label(robot, k), ": set up"));
      done.push_back(k);
      break;
    }
  }
  person.connecting(std::nullopt);
  if (!person.wait_for("Connect every servo of the arm again."))
    return failure(FailureKind::interrupted, "stopped before the whole chain was checked; run setup again to check it");
  person.say("checking the chain:");
  return verify_chain(bus, robot, plan, person);
}

}  // namespace scara::executor
