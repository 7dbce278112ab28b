// Faults while streaming and refusals in pre-flight, each against the simulator over a real
// pty: the right exit code, a reason naming the servo and the sample, the arm held, no goal
// outside the joint limits, and no torque or goal at all when pre-flight refuses.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "exec_checks.hpp"
#include "exec_fixture.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "base/exit_codes.hpp"

namespace scara::executor {
namespace {

using namespace testing;

struct StreamFault {
  const char* name;
  const char* fault;
  int exit_code;
  const char* servo;      //!< expected in the reason
  const char* words;      //!< expected in the reason
  bool pen_lifted;
  int exit_code_v2 = 0;          //!< Protocol 2.0, when it differs
  const char* words_v2 = nullptr;
};

// Each fault on both arms: Protocol 1.0 (AX-12A, MX-28) and 2.0 (X series, one SYNC_READ a cycle).
class ExecFault : public ::testing::TestWithParam<std::tuple<StreamFault, Arm>> {};

TEST_P(ExecFault, StopsHoldsAndNamesTheServoAndSample) {
  const StreamFault& f = std::get<0>(GetParam());
  const robot::RobotDescription robot = sample_robot(std::get<1>(GetParam()).path);
  const bool v2 = robot.bus.protocol == robot::Protocol::v2;
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {f.fault}));
  EXPECT_EQ(exit_code(run.outcome), v2 && f.exit_code_v2 ? f.exit_code_v2 : f.exit_code) << run.outcome.reason;
  const std::string& reason = run.outcome.reason;
  EXPECT_NE(reason.find(f.servo), std::string::npos) << reason;
  EXPECT_NE(reason.find(v2 && f.words_v2 ? f.words_v2 : f.words), std::string::npos) << reason;
  EXPECT_NE(reason.find(" at sample "), std::string::npos) << reason;
  EXPECT_NE(reason.find("arm held"), std::string::npos) << reason;
  EXPECT_EQ(reason.find('\n'), std::string::npos) << "one line";
  EXPECT_EQ(reason.find("pen lifted") != std::string::npos, f.pen_lifted) << reason;
  EXPECT_LT(run.outcome.samples_streamed, program.body.samples.size());
  EXPECT_GT(run.outcome.samples_streamed, 10u) << "the fault is scheduled 0.4 s in";
  expect_safe_writes(robot, run.log);
}

INSTANTIATE_TEST_SUITE_P(
    Faults, ExecFault,
    ::testing::Combine(::testing::Values(
        StreamFault{"silent", "silent=3:0.4", kExitServoSilent, "servo 3 (theta3)", "stopped answering", true},
        StreamFault{"corrupt", "corrupt=2:1:0.4", kExitCorruptReplies, "servo 2 (theta2)", "corrupt replies", true},
        StreamFault{"overload", "overload=4:0.4", kExitServoError, "servo 4 (theta4)", "overload", true},
        StreamFault{"overheat", "overheat=2:0.4", kExitServoError, "servo 2 (theta2)", "overheating", true},
        StreamFault{"stuck", "stuck=3:0.4", kExitFollowingError, "servo 3 (theta3)", "following error", true},
        StreamFault{"d1_overload", "overload=1:0.4", kExitServoError, "servo 1 (d1)", "pen not lifted", false},
        // Our READs reach the servo damaged: statuses with the Checksum Error bit, counted with
        // the corrupt replies (a wire fault, not a servo fault), so the stop is theirs, not exit 13.
        // Protocol 2.0 reads are one broadcast SYNC_READ: a damaged broadcast gets no status at all.
        StreamFault{"garbled", "garble=2:0.4:1000", kExitCorruptReplies, "servo 2 (theta2)", "corrupt replies", true,
                    kExitServoSilent, "stopped answering"},
        // A servo that rejects READ: its statuses (Instruction Error bit) carry no data, and the
        // bus takes only a status of the requested length, so they count as corrupt replies too.
        StreamFault{"rejects", "reject=3:0.4", kExitCorruptReplies, "servo 3 (theta3)", "corrupt replies", true}),
                       ::testing::Values(kArmV1, kArmV2)),
    [](const auto& info) { return std::string(std::get<0>(info.param).name) + "_" + std::get<1>(info.param).name; });

TEST(ExecFault, ABabblingBusStopsWithinTheTimeouts) {
  // Garbage without pause from 0.4 s to 3 s: every read must still end at its deadline (a read
  // loop that returned to reading on each byte would spin until the garbage stops).
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  const auto start = std::chrono::steady_clock::now();
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"babble=2:0.4:3"}));
  const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(exit_code(run.outcome), kExitCorruptReplies) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("corrupt replies in a row at sample "), std::string::npos) << run.outcome.reason;
  EXPECT_LT(elapsed_s, 2.5) << "the stop came after the garbage ended, not at the timeouts";
  expect_safe_writes(robot, run.log);
}

TEST(ExecFaultTolerance, AFewGarbledReadsAreRiddenThroughNotAServoFault) {
  // Servo 2's next READs after 0.4 s reach it damaged and get the Checksum Error bit: fewer in a
  // row than the corrupt-reply limit.
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"garble=2:0.4:3"}));
  EXPECT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size());
  int reads_after = 0;
  for (const LoggedInstruction& e : run.log)
    reads_after += e.packet.id == 2 && e.packet.code == static_cast<std::uint8_t>(Instruction::read) && e.t_s >= 0.4;
  EXPECT_GT(reads_after, 3) << "the three damaged READs were followed by good ones";
}

class ExecFaultToleranceOnArm : public ::testing::TestWithParam<Arm> {};

TEST_P(ExecFaultToleranceOnArm, ADamagedPingInPreflightIsTriedAgain) {
  const robot::RobotDescription robot = sample_robot(GetParam().path);
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"garble=3:0:1"}));
  EXPECT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size());
}

TEST_P(ExecFaultToleranceOnArm, IsolatedDropsAndCorruptionsDoNotStopTheProgram) {
  const robot::RobotDescription robot = sample_robot(GetParam().path);
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program,
                                with_faults(servos_at(robot, program.body.samples.front()), {"drop=2:0.05:0.1", "corrupt=3:0.05:0.1"}));
  EXPECT_EQ(exit_code(run.outcome), kExitOk) << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, program.body.samples.size());
}

INSTANTIATE_TEST_SUITE_P(Arms, ExecFaultToleranceOnArm, ::testing::Values(kArmV1, kArmV2),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ExecFaultApproach, AFaultDuringTheApproachNamesTheApproachStep) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  robot::ProgramSample start = program.body.samples.front();
  start.goal_tick[1] = 2048;  // theta2 at 0 deg: a 20 deg travel before the program
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, start), {"overload=3:0.1"}));
  EXPECT_EQ(exit_code(run.outcome), kExitServoError);
  EXPECT_NE(run.outcome.reason.find("servo 3 (theta3) reports overload at approach step "), std::string::npos)
      << run.outcome.reason;
  EXPECT_EQ(run.outcome.samples_streamed, 0u);
  expect_safe_writes(robot, run.log);
}

struct PreflightCase {
  const char* name;
  const char* fault;
  const char* words;
  Arm arm = kArmV1;
};

class ExecPreflight : public ::testing::TestWithParam<PreflightCase> {};

TEST_P(ExecPreflight, RefusesWithoutTorqueOrGoal) {
  const PreflightCase& c = GetParam();
  const robot::RobotDescription robot = sample_robot(c.arm.path);
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {c.fault}));
  EXPECT_EQ(exit_code(run.outcome), kExitPreflight) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find(c.words), std::string::npos) << run.outcome.reason;
  EXPECT_FALSE(wrote_address(run.log, motion_registers(robot.bus.protocol).torque_enable));
  EXPECT_TRUE(goals_written(run.log).empty());
  for (const LoggedInstruction& e : run.log) {
    const auto code = static_cast<Instruction>(e.packet.code);
    EXPECT_TRUE(code == Instruction::ping || code == Instruction::read) << format_instruction(e);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Refusals, ExecPreflight,
    ::testing::Values(PreflightCase{"absent", "absent=3", "servo 3 (theta3) does not answer PING"},
                      PreflightCase{"wrong_model", "model=2:12", "is AX-12A (model number 12), the description says MX-28 (model number 29)"},
                      PreflightCase{"d1_not_multi_turn", "limits=1:0:4095", "servo 1 (d1) is not in multi-turn mode"},
                      PreflightCase{"theta2_multi_turn", "limits=2:4095:4095", "is in multi-turn mode"},
                      PreflightCase{"wheel_mode", "limits=4:0:0", "servo 4 (theta4) is in wheel mode"},
                      PreflightCase{"narrow_limits", "limits=2:2100:2200", "is outside its CW/CCW angle limits"},
                      PreflightCase{"low_voltage", "voltage=2:50", "supply is 5.0 V, outside its limits 6.0..16.0 V"},
                      PreflightCase{"hot", "temperature=3:85", "servo 3 (theta3) is at 85 C"},
                      PreflightCase{"d1_divider", "divider=1:4", "servo 1 (d1) has Resolution Divider (address 22) = 4, needs 1"},
                      PreflightCase{"theta2_offset", "offset=2:-100", "servo 2 (theta2) has Multi Turn Offset (address 20) = -100, needs 0"},
                      PreflightCase{"silent_replies", "corrupt=4:1", "servo 4 (theta4)"},
                      PreflightCase{"garbled", "garble=3:0:100", "servo 3 (theta3) received our PING damaged 3 times (Checksum Error bit)"},
                      PreflightCase{"rejects", "reject=2:0", "servo 2 (theta2) rejects PING as an undefined instruction (Instruction Error bit)"}),
    [](const auto& info) { return std::string(info.param.name); });

// A servo whose Torque Enable WRITE is answered with an error bit: refused with the servo and
// the bit named, and no goal streamed (only the present pose written before torque).
TEST(ExecTorque, AnErrorBitInTheTorqueEnableStatusRefuses) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"write-error=3:8"}));
  EXPECT_EQ(exit_code(run.outcome), kExitServoError) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("enabling torque: servo 3 (theta3) reports range"), std::string::npos) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("torque is on for the servos before it"), std::string::npos) << run.outcome.reason;
  std::size_t torque_writes_to_4 = 0;
  for (const LoggedInstruction& e : run.log)
    if (e.packet.id == 4 && e.packet.code == static_cast<std::uint8_t>(Instruction::write)) ++torque_writes_to_4;
  EXPECT_EQ(torque_writes_to_4, 0u) << "servo 4 comes after the refusal";
  const auto present = program.body.samples.front().goal_tick;
  for (const LoggedGoal& g : goals_written(run.log)) EXPECT_EQ(g.goal_tick, present[g.id - 1u]) << "only the present pose";
}

// The Checksum Error bit on the Torque Enable status is our WRITE damaged on the wire: tried again.
TEST(ExecTorque, AChecksumErrorBitInTheTorqueEnableStatusIsTriedAgain) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"write-error=2:16"}));
  EXPECT_EQ(exit_code(run.outcome), kExitServoError) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("servo 2 (theta2) reports checksum"), std::string::npos) << run.outcome.reason;
  std::size_t torque_writes = 0;
  for (const LoggedInstruction& e : run.log)
    if (e.packet.id == 2 && e.packet.code == static_cast<std::uint8_t>(Instruction::write)) ++torque_writes;
  EXPECT_EQ(torque_writes, 3u) << "three tries";
}

// The same refusals on an X-series arm (Protocol 2.0), in its registers' terms.
INSTANTIATE_TEST_SUITE_P(
    RefusalsProtocol2, ExecPreflight,
    ::testing::Values(
        PreflightCase{"absent", "absent=3", "servo 3 (theta3) does not answer PING", kArmV2},
        PreflightCase{"wrong_model", "model=2:1060", "is XL430-W250 (model number 1060), the description says XM430-W350 (model number 1020)", kArmV2},
        PreflightCase{"d1_not_extended", "opmode=1:3",
                      "servo 1 (d1) has Operating Mode (address 11) 3 (Position Control), the description says multi-turn", kArmV2},
        PreflightCase{"theta2_extended", "opmode=2:4", "the description says joint mode: needs 3", kArmV2},
        PreflightCase{"narrow_limits", "limits=2:2100:2200", "is outside its position limits 2100..2200", kArmV2},
        PreflightCase{"low_voltage", "voltage=2:50", "supply is 5.0 V, outside its limits 9.5..16.0 V", kArmV2},
        PreflightCase{"hot", "temperature=3:85", "servo 3 (theta3) is at 85 C", kArmV2},
        PreflightCase{"homing_offset", "offset=2:-100", "servo 2 (theta2) has Homing Offset (address 20) = -100, needs 0", kArmV2},
        PreflightCase{"reverse", "drive=3:1", "with the reverse bit", kArmV2},
        PreflightCase{"time_based", "drive=4:4", "servo 4 (theta4) has Drive Mode (address 10) 4 with the time-based profile bit", kArmV2},
        PreflightCase{"slow_velocity_limit", "vlimit=3:10", "servo 3 (theta3) has Velocity Limit (address 44) 10, below sample", kArmV2},
        PreflightCase{"overloaded", "overload=2:0", "servo 2 (theta2) has Hardware Error Status (address 70) overload", kArmV2},
        PreflightCase{"silent_replies", "corrupt=4:1", "servo 4 (theta4)", kArmV2},
        PreflightCase{"garbled", "garble=3:0:100", "servo 3 (theta3) received our PING damaged 3 times (CRC error)", kArmV2},
        PreflightCase{"rejects", "reject=2:0", "rejects PING as an undefined instruction (instruction error): not a Protocol 2.0 servo", kArmV2}),
    [](const auto& info) { return std::string(info.param.name); });

// Protocol 2.0: a data range error on the Torque Enable WRITE refuses, naming the servo and the error.
TEST(ExecTorque, AnErrorInTheProtocol2TorqueEnableStatusRefuses) {
  const robot::RobotDescription robot = sample_robot(kArmV2.path);
  const formats::Program program = sample_program(robot);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"write-error=2:4"}));
  EXPECT_EQ(exit_code(run.outcome), kExitServoError) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("enabling torque: servo 2 (theta2) reports data range error"), std::string::npos)
      << run.outcome.reason;
}

TEST(ExecPreflightProgram, AReturnDelayTooLongForThePeriodIsRefused) {
  // At 5.7 ms a cycle fits with no return delay (0.44 ms on the wire + the tests' 5 ms turnaround)
  // but not with 254 x 2 us.
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot, 0.6, 0.0057);
  const SimRun run = run_on_sim(robot, program, with_faults(servos_at(robot, program.body.samples.front()), {"delay=2:254"}));
  EXPECT_EQ(exit_code(run.outcome), kExitPreflight) << run.outcome.reason;
  EXPECT_NE(run.outcome.reason.find("return delay of 508 us"), std::string::npos) << run.outcome.reason;
  EXPECT_FALSE(wrote_address(run.log, reg::kTorqueEnable));
}

TEST(ExecPreflightProgram, WrongRobotFingerprintTouchesNoServo) {
  const robot::RobotDescription robot = sample_robot();
  formats::Program program = sample_program(robot);
  program.header.robot_fingerprint = std::string(64, 'a');
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()));
  EXPECT_EQ(exit_code(run.outcome), kExitValidation);
  EXPECT_NE(run.outcome.reason.find("fingerprint"), std::string::npos) << run.outcome.reason;
  EXPECT_TRUE(run.log.empty());
}

TEST(ExecPreflightProgram, ProgramOutsideTheLimitsTouchesNoServo) {
  const robot::RobotDescription robot = sample_robot();
  formats::Program program = sample_program(robot);
  program.body.samples[40].goal_tick[1] += 300;  // a goal that does not quantize its planned value
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()));
  EXPECT_EQ(exit_code(run.outcome), kExitValidation);
  EXPECT_NE(run.outcome.reason.find("sample 40"), std::string::npos) << run.outcome.reason;
  EXPECT_TRUE(run.log.empty());
}

TEST(ExecPreflightProgram, ResumePastTheEndIsRefused) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  ExecuteOptions options;
  options.from_sample = program.body.samples.size();
  const SimRun run = run_on_sim(robot, program, servos_at(robot, program.body.samples.front()), options);
  EXPECT_EQ(exit_code(run.outcome), kExitValidation);
  EXPECT_TRUE(run.log.empty());
}

TEST(ExecPreflightProgram, PresentPoseOutsideTheLimitsHasNoApproach) {
  const robot::RobotDescription robot = sample_robot();
  const formats::Program program = sample_program(robot);
  robot::ProgramSample start = program.body.samples.front();
  start.goal_tick[1] = 4000;  // theta2 beyond +150 deg
  const SimRun run = run_on_sim(robot, program, servos_at(robot, start));
  EXPECT_EQ(exit_code(run.outcome), kExitPreflight);
  EXPECT_NE(run.outcome.reason.find("no safe approach"), std::string::npos) << run.outcome.reason;
  EXPECT_FALSE(wrote_address(run.log, reg::kTorqueEnable));
  EXPECT_TRUE(goals_written(run.log).empty());
}

}  // namespace
}  // namespace scara::executor
