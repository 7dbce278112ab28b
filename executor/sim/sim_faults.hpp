#pragma once
// Fault options of the simulator as text, shared by scara-sim and `scara-exec --sim`: each
// KIND=ID[:VALUE...], the kinds and what each does in one table (sim_faults.cpp).
#include <optional>
#include <string>
#include <vector>

#include "executor/sim/sim_servo.hpp"

namespace scara::executor {

//! Applies one fault option to the servo it names; the problem as text when it is malformed.
std::optional<std::string> apply_sim_fault(std::vector<SimServoSpec>& servos, const std::string& option);

//! Every fault kind's form and what it does, a line each (for --help).
std::string sim_fault_help();

}  // namespace scara::executor
