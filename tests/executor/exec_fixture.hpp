#pragma once
// Shared by the pty tests: the sample robot, a short valid program, and one run of the
// executor against the simulator over a real pseudo-terminal.
#include <atomic>
#include <numbers>
#include <vector>

#include "executor/run/executor.hpp"
#include "executor/run/joint_move.hpp"
#include "executor/sim/pty_sim.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "executor/sim/protocol1_servo.hpp"
#include "executor/sim/sim_faults.hpp"
#include "formats/program.hpp"
#include "robot/description_yaml.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::executor::testing {

//! The sample arms the pty tests run on: AX-12A and MX-28 (Protocol 1.0), X series (2.0).
struct Arm {
  const char* name;
  const char* path;
};
inline constexpr Arm kArmV1{"protocol1", SCARA_SAMPLES_DIR "/robot/scara.yaml"};
inline constexpr Arm kArmV2{"protocol2", SCARA_SAMPLES_DIR "/robot/scara-x.yaml"};

inline robot::RobotDescription sample_robot(const char* path = kArmV1.path) {
  auto r = robot::load_robot_description(path);
  if (!r) throw std::runtime_error(r.error().describe());
  return *r;
}

inline constexpr double kDeg = std::numbers::pi / 180.0;

//! Pose A → B → A in joint space: d1 10 → 9 → 10 mm, the revolute joints over 25 degrees, at
//! `fraction` of the limits; about 1.6 s at 10 ms at 0.6; valid under check_program. (A stall of
//! the shared test machine leaves a servo behind by the distance of the missed periods, so the
//! tests do not run at full speed.)
inline formats::Program sample_program(const robot::RobotDescription& robot, double fraction = 0.6,
                                       double period_s = 0.01) {
  const robot::JointVector a{10.0, 20 * kDeg, 30 * kDeg, -10 * kDeg};
  const robot::JointVector b{9.0, 45 * kDeg, 55 * kDeg, -35 * kDeg};
  formats::Program p;
  p.header.generator = "executor tests";
  p.header.robot_name = robot.name;
  p.header.robot_fingerprint = robot.fingerprint;
  p.header.photo_sha256 = std::string(64, '0');  // no photo: a hand-made joint-space program
  p.header.calibration_model = "none";
  p.header.calibration_fingerprint = std::string(64, '0');
  p.body.period_s = period_s;
  for (const auto& leg : {plan_joint_move(robot, a, b, fraction, period_s), plan_joint_move(robot, b, a, fraction, period_s)}) {
    for (robot::ProgramSample s : leg) {
      s.t_s = static_cast<double>(p.body.samples.size()) * period_s;
      p.body.samples.push_back(s);
    }
  }
  p.body.segments.push_back({robot::SegmentKind::travel, -1, 0, p.body.samples.size()});
  return p;
}

//! Simulated servos resting at a sample's goal ticks.
inline std::vector<SimServoSpec> servos_at(const robot::RobotDescription& robot, const robot::ProgramSample& s) {
  std::vector<SimServoSpec> servos = sim_servos_for(robot);
  for (std::size_t k = 0; k < servos.size(); ++k) servos[k].initial_position_tick = s.goal_tick[k];
  return servos;
}

inline constexpr int kTestRealtimePriority = 20;
//! Reply allowance on the shared test machine (the CLI's default is 3000 µs for real FTDI).
inline constexpr int kTestTurnaroundUs = 5000;
//! Consecutive failed reads before a stop (the CLI's default is 3): a pty's bytes are moved by
//! a kernel worker at normal priority, which a loaded test machine can delay past a timeout.
inline constexpr int kTestFailedReadsLimit = 5;

struct SimRun {
  ExecuteOutcome outcome;
  std::vector<LoggedInstruction> log;
  std::vector<double> final_position_tick;  //!< per servo, in chain order
};

//! Starts the simulator, opens its pty like a serial port, runs the program, stops.
//! `during` runs on its own thread while the program streams (e.g. to send SIGINT).
//! With test_allowances the turnaround and failed-read limits are the shared test machine's
//! (above); without, the options are used as given (e.g. the CLI's defaults). sim_priority is
//! the simulator thread's SCHED_FIFO priority (0: normal, as a separate scara-sim process).
template <class During>
SimRun run_on_sim(const robot::RobotDescription& robot, const formats::Program& program,
                  std::vector<SimServoSpec> servos, ExecuteOptions options, During during, bool test_allowances = true,
                  int sim_priority = kTestRealtimePriority + 1) {
  PtySimOptions sim_options;
  sim_options.baud_rate = robot.bus.baud_rate;
  // The machine running the tests is shared: real-time scheduling where permitted keeps the
  // simulator's replies inside the executor's timeouts; elsewhere the limits below still hold.
  sim_options.realtime_priority = sim_priority;
  if (options.realtime_priority == 0) options.realtime_priority = kTestRealtimePriority;
  if (test_allowances) {
    options.turnaround_us = kTestTurnaroundUs;
    options.silent_reads_limit = kTestFailedReadsLimit;
    options.corrupt_reads_limit = kTestFailedReadsLimit;
  }
  auto sim = PtySimulator::start(std::move(servos), sim_options);
  if (!sim) throw std::runtime_error(sim.error());
  auto port = SerialPort::open((*sim)->device_path(), robot.bus.baud_rate);
  if (!port) throw std::runtime_error(port.error().describe());
  SimRun run;
  std::thread side([&] { during(**sim); });
  run.outcome = execute_program(*port, robot, program, options);
  side.join();
  (*sim)->stop();
  run.log = (*sim)->instructions();
  const double end_s = (*sim)->now_s();
  run.final_position_tick = (*sim)->position_ticks(end_s);
  return run;
}

inline SimRun run_on_sim(const robot::RobotDescription& robot, const formats::Program& program,
                         std::vector<SimServoSpec> servos, ExecuteOptions options = {}) {
  return run_on_sim(robot, program, std::move(servos), options, [](PtySimulator&) {});
}

//! Applies fault options or throws.
inline std::vector<SimServoSpec> with_faults(std::vector<SimServoSpec> servos, std::initializer_list<const char*> faults) {
  for (const char* f : faults)
    if (auto e = apply_sim_fault(servos, f)) throw std::runtime_error(*e);
  return servos;
}

}  // namespace scara::executor::testing
