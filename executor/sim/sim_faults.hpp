#pragma once
// Fault options of the simulator as text, shared by scara-sim and `scara-exec --sim`:
//   absent=ID  drop=ID:RATE[:FROM_S]  corrupt=ID:RATE[:FROM_S]  silent=ID:T_S  overload=ID:T_S
//   overheat=ID:T_S  stuck=ID:T_S  babble=ID:FROM_S:UNTIL_S (garbage jams the bus: no reply gets through)
//   stall=ID:FROM_S:MS (the servos answer, but the host side holds every reply for MS ms, then delivers them in order)
//   backlog=ID:FROM_S:MS (the host's writes are held for MS ms, then reach the servos at once: goals arrive late)
//   garble=ID:FROM_S:COUNT (from then on, COUNT instructions to the servo arrive with a bad checksum: it answers with the Checksum Error bit)
//   reject=ID:FROM_S (from then on it answers every instruction with the Instruction Error bit)
//   write-error=ID:BITS (answers every WRITE with these status error bits and executes none)
//   Protocol 2.0 servos: limits=ID:MIN:MAX are the Min/Max Position Limit, offset=ID:TICKS the
//   Homing Offset; opmode=ID:N (Operating Mode), drive=ID:BITS (Drive Mode), vlimit=ID:N (Velocity Limit)
//   baud=ID:RAW (Baud Rate register; default: the bus's rate)
//   voltage=ID:DV (0.1 V)  temperature=ID:C  model=ID:NUMBER  limits=ID:CW:CCW
//   offset=ID:TICKS (Multi Turn Offset, MX)  divider=ID:N (Resolution Divider, MX)
//   position=ID:TICK (where the servo starts), delay=ID:RAW (Return Delay Time register)
#include <optional>
#include <string>
#include <vector>

#include "executor/sim/sim_servo.hpp"

namespace scara::executor {

//! Applies one fault option to the servo it names; the problem as text when it is malformed.
std::optional<std::string> apply_sim_fault(std::vector<SimServoSpec>& servos, const std::string& option);

}  // namespace scara::executor
