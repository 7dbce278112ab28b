#pragma once
// `scara-exec setup --apply`, writing side: the planned changes written one setting at a time,
// each read back; in place, or with one servo on the bus at a time when IDs collide or servos
// cannot be told apart. Only settings are written: never Torque Enable, never a goal.
#include <optional>
#include <string>

#include "executor/setup/setup_plan.hpp"

namespace scara::executor {

//! The person at the terminal.
class SetupOperator {
 public:
  virtual ~SetupOperator() = default;
  //! A line of progress.
  virtual void say(const std::string& line) = 0;
  //! Shows what to do and waits until they confirm it is done; false: they stopped.
  virtual bool wait_for(const std::string& instruction) = 0;
  //! Called before wait_for when the person is asked to connect only joint k's servo, or every
  //! servo (nullopt): a simulated chain (`setup --sim`) is rewired here, as the person would.
  virtual void connecting(std::optional<std::size_t> only_joint) { (void)only_joint; }
};

//! Writes each change of one servo (found at its rate and ID) and reads it back. The exit code
//! for a refused write or a wrong read-back is FailureKind::setup_write.
std::optional<SetupFailure> configure_servo(SetupBus& bus, const robot::RobotDescription& robot, std::size_t joint,
                                            const FoundServo& servo, const std::vector<SettingValue>& targets,
                                            SetupOperator& person);

//! Every joint's servo at the description's rate and ID, answering alone and holding its targets.
std::optional<SetupFailure> verify_chain(SetupBus& bus, const robot::RobotDescription& robot, const SetupPlan& plan,
                                         SetupOperator& person);

//! The plan's changes in its collision-free order, then verify_chain.
std::optional<SetupFailure> apply_in_place(SetupBus& bus, const robot::RobotDescription& robot, const ScanResult& scan,
                                           const SetupPlan& plan, SetupOperator& person);

//! Every joint that is not ready, each alone on the bus: the person connects only that servo,
//! the bus is scanned (scope), the one servo found is configured; then all are connected again
//! and verify_chain runs. A person who stops gets FailureKind::interrupted.
std::optional<SetupFailure> apply_one_at_a_time(SetupBus& bus, const robot::RobotDescription& robot, const SetupPlan& plan,
                                                const ScanScope& scope, SetupOperator& person);

}  // namespace scara::executor
