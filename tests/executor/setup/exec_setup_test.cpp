// `scara-exec setup` against the simulator over a real pty, and the simulator behaviour it
// needs: factory-default servos (ID 1 at the model's factory rate), colliding IDs (damaged
// replies), servos plugged in and out, replies timed at the rate the line is set to.
#include <gtest/gtest.h>

#include "exec_setup_kit.hpp"
#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/preflight.hpp"
#include "executor/setup/setup_plan.hpp"
#include "base/exit_codes.hpp"

namespace scara::executor {
namespace {

using namespace testing;
using namespace std::chrono_literals;

SimServoSpec mx(std::uint8_t id) {
  SimServoSpec s;
  s.id = id;
  s.model = robot::find_servo_model("MX-28");
  s.initial_position_tick = 2048;
  return s;
}

// The sample arm's servos with fault options (e.g. "factory=2").
std::vector<SimServoSpec> arm(std::initializer_list<const char*> faults) {
  return with_faults(sim_servos_for(sample_robot()), faults);
}

// Two rates keep a scan to about 2.5 s; every servo the tests make is at one of them.
std::vector<std::string> setup_args(const PtySimulator& sim, std::initializer_list<std::string> extra,
                                    const std::string& rates = "57600,1000000") {
  std::vector<std::string> args{SCARA_EXEC_PATH, "setup", "--robot", kRobotPath, "--port", sim.device_path(),
                                "--baud-rates", rates, "--turnaround-us", std::to_string(kTestTurnaroundUs)};
  args.insert(args.end(), extra);
  return args;
}

// Nothing moved: no goal, no torque, no speed ever written.
void expect_nothing_moved(const PtySimulator& sim) {
  const std::vector<LoggedInstruction> log = sim.instructions();
  EXPECT_TRUE(goals_written(log).empty());
  EXPECT_FALSE(wrote_address(log, reg::kTorqueEnable));
  EXPECT_FALSE(wrote_address(log, reg::kMovingSpeed));
}

// The chain passes scara-exec's pre-flight (reads only) with the sample program.
void expect_preflight_passes(const PtySimulator& sim) {
  const robot::RobotDescription robot = sample_robot();
  auto port = SerialPort::open(sim.device_path(), robot.bus.baud_rate);
  ASSERT_TRUE(port);
  Bus bus(*port, {robot.bus.baud_rate, 0, kTestTurnaroundUs});
  auto report = check_servos(bus, robot, sample_program(robot).body);
  EXPECT_TRUE(report) << (report ? "" : report.error().message);
}

// ---- the plan's write order ----

TEST(SetupPlan, TheIdGoesFirstTheRateLastAndCwNeverAboveCcw) {
  FoundServo wheel;
  wheel.model = robot::find_servo_model("MX-28");
  wheel.settings = {{Setting::id, 1}, {Setting::baud_rate, 34}, {Setting::return_delay, 250},
                    {Setting::cw_angle_limit, 0}, {Setting::ccw_angle_limit, 0}};
  const std::vector<Change> c = changes_to(wheel, {{Setting::baud_rate, 1}, {Setting::return_delay, 0},
                                                   {Setting::cw_angle_limit, 341}, {Setting::ccw_angle_limit, 3755},
                                                   {Setting::id, 2}});
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[0].setting, Setting::id);
  EXPECT_EQ(c[1].setting, Setting::return_delay);
  EXPECT_EQ(c[2].setting, Setting::ccw_angle_limit) << "CW 341 above the old CCW 0: CCW first";
  EXPECT_EQ(c[3].setting, Setting::cw_angle_limit);
  EXPECT_EQ(c[4].setting, Setting::baud_rate);
  const std::vector<Change> joint = changes_to(wheel, {{Setting::cw_angle_limit, 0}, {Setting::ccw_angle_limit, 4095}});
  ASSERT_EQ(joint.size(), 1u) << "only what differs";
  EXPECT_EQ(joint[0].from, 0);
  EXPECT_EQ(joint[0].to, 4095);
}

// ---- the simulator ----

TEST(SetupSim, ServosSharingAnIdGiveDamagedRepliesAndAllExecuteAWrite) {
  auto sim = start_sim({mx(1), mx(1)});
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  Bus bus(*port, {1000000, 500, 20000});
  auto ping = bus.ping(1);
  ASSERT_FALSE(ping);
  EXPECT_EQ(ping.error().kind, BusFailure::Kind::corrupt);
  const std::uint8_t delay = 7;
  bus.write(1, reg::kReturnDelayTime, std::span(&delay, 1));
  sim->with_chain([](Protocol1SimChain& chain) {
    for (Protocol1SimServo& s : chain.servos()) EXPECT_EQ(s.return_delay_us(), 14);
    chain.servos()[1].set_connected(false);
    return 0;
  });
  // A new Bus: the old one still waits for a clean status to the WRITE (order matching).
  Bus alone(*port, {1000000, 500, 20000});
  EXPECT_TRUE(alone.ping(1)) << "alone on the bus, the other one answers cleanly";
}

TEST(SetupSim, AFactoryServoIsId1AtItsModelsFactoryRate) {
  SimServoSpec ax = mx(4);
  ax.model = robot::find_servo_model("AX-12A");
  ax.initial_position_tick = 512;
  ax.factory_default = true;
  SimServoSpec m = mx(2);
  m.factory_default = true;
  m.multi_turn = true;
  auto sim = start_sim({m, ax});
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  Bus slow(*port, {57600, 500, 20000});
  auto limits = slow.read(1, reg::kCwAngleLimit, 4);
  ASSERT_TRUE(limits) << "the MX answers as ID 1 at 57 600 bps";
  EXPECT_EQ(make_word(limits->data[2], limits->data[3]), 4095) << "factory joint mode 0..4095, not the spec's multi-turn";
  EXPECT_EQ(make_word(limits->data[0], limits->data[1]), 0);
  EXPECT_FALSE(slow.ping(4));
  ASSERT_FALSE(configure_raw_8n1(port->fd(), 1000000));
  Bus fast(*port, {1000000, 500, 20000});
  auto model = fast.read(1, reg::kModelNumber, 2);
  ASSERT_TRUE(model) << "the AX answers as ID 1 at 1 Mbps";
  EXPECT_EQ(make_word(model->data[0], model->data[1]), 12);
}

TEST(SetupSim, RepliesTakeTheWireTimeOfTheLinesRate) {
  auto sim = start_sim({mx(1)});
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  Bus fast(*port, {1000000, 500, 20000});
  const std::uint8_t to_9600 = 207;
  ASSERT_TRUE(fast.write(1, reg::kBaudRate, std::span(&to_9600, 1)));
  ASSERT_FALSE(configure_raw_8n1(port->fd(), 9600));
  Bus slow(*port, {9600, 500, 20000});
  const auto start = MonotonicClock::now();
  ASSERT_TRUE(slow.ping(1));
  // PING and its reply are 12 bytes: 12.5 ms at 9600 bps (at the configured 1 Mbps: 0.12 ms).
  EXPECT_GE(MonotonicClock::now() - start, 12.5ms);
}

// ---- scara-exec setup ----

TEST(SetupCli, ListsAFactoryChainAndWritesNothing) {
  auto sim = start_sim(arm({"factory=1", "factory=2", "factory=3", "factory=4"}));
  const Result r = run_setup(setup_args(*sim, {}));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("found: ID 1 at 1000000 bps: AX-12A, firmware 24, joint mode (CW 0, CCW 1023), Return Delay Time 250 (500 us), "
                       "Status Return Level 2 (every instruction), torque off"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("found: ID 1 at 57600 bps: damaged replies only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("one servo at a time: more than one servo answers as ID 1 at 57600 bps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing written"), std::string::npos);
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli, AServoNotInTheDescriptionIsListedAndLeftAlone) {
  std::vector<SimServoSpec> servos = sim_servos_for(sample_robot());
  SimServoSpec spare = servos[3];
  spare.id = 9;
  servos.push_back(spare);
  auto sim = start_sim(servos);
  const Result r = run_setup(setup_args(*sim, {"--apply", "--yes"}, "1000000"));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("not in the description: the AX-12A answering as ID 9 at 1000000 bps (left as it is)"), std::string::npos)
      << r.out;
  for (const LoggedInstruction& e : sim->instructions())
    EXPECT_FALSE(e.packet.id == 9 && e.packet.code == static_cast<std::uint8_t>(Instruction::write)) << format_instruction(e);
}

TEST(SetupCli, AppliesInPlaceReadsEveryWriteBackAndASecondRunChangesNothing) {
  // d1's MX and theta4's AX as from the factory (ID 1 at 57 600 bps, ID 1 at 1 Mbps): told apart
  // by their rates and models, so no servo has to be unplugged.
  auto sim = start_sim(arm({"factory=1", "factory=4"}));
  const Result r = run_setup(setup_args(*sim, {"--apply", "--yes"}));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("theta4 (AX-12A, ID 4): ID 1 -> 4, read back"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("d1 (MX-28, ID 1): Baud Rate 34 (57143 bps) -> 1 (1000000 bps), read back"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("d1 (MX-28, ID 1): CW Angle Limit 0 -> 4095, read back"), std::string::npos) << "multi-turn: " << r.out;
  EXPECT_LT(r.out.find("theta4 (AX-12A, ID 4): ID 1 -> 4"), r.out.find("d1 (MX-28, ID 1): Baud Rate"))
      << "the AX leaves ID 1 at 1 Mbps before d1 arrives there";
  EXPECT_NE(r.out.find("done: the chain matches the description"), std::string::npos) << r.out;
  sim->with_chain([](Protocol1SimChain& chain) {
    for (Protocol1SimServo& s : chain.servos()) {
      EXPECT_EQ(s.id(), s.spec().id);
      EXPECT_EQ(s.baud_rate_bps(), 1000000);
      EXPECT_EQ(s.return_delay_us(), 0);
      EXPECT_EQ(s.status_return_level(), 2);
      EXPECT_FALSE(s.torque_enabled());
    }
    std::vector<std::uint8_t> limits;
    chain.servos()[3].read(reg::kCwAngleLimit, 4, limits);
    EXPECT_EQ(make_word(limits[0], limits[1]), 17) << "theta4's -145 deg, rounded outward";
    EXPECT_EQ(make_word(limits[2], limits[3]), 1007);
    return 0;
  });
  expect_nothing_moved(*sim);
  expect_preflight_passes(*sim);

  expect_second_run_changes_nothing(*sim, setup_args(*sim, {"--apply", "--yes"}));
}

TEST(SetupCli, FactoryServosWithOneIdAreSetUpOneAtATimeAtTheTerminal) {
  // All four as from the factory: the three MX-28 all answer as ID 1 at 57 600 bps.
  auto sim = start_sim(arm({"factory=1", "factory=2", "factory=3", "factory=4"}));
  // d1's prompt first gets two servos, then the AX (the wrong model), then d1's alone.
  const Result r = run_on_terminal(setup_args(*sim, {"--apply"}), OneAtATimePerson(*sim, {{0, {{0, 1}, {3}}}}), 8);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("more than one servo answers: only d1's servo may be on the bus"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("that is an AX-12A; d1 needs an MX-28"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Connect ONLY theta2's servo (MX-28; it becomes ID 2 at 1000000 bps); every other servo off the bus."),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("theta3 (MX-28, ID 3): set up"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("done: the chain matches the description"), std::string::npos) << r.out;
  expect_nothing_moved(*sim);
  expect_preflight_passes(*sim);

  expect_second_run_changes_nothing(*sim, setup_args(*sim, {"--apply", "--yes"}));
}

TEST(SetupCli, StoppingAtAPromptExitsInterrupted) {
  auto sim = start_sim(arm({"factory=1", "factory=2", "factory=3", "factory=4"}));
  const Result r = run_on_terminal(
      setup_args(*sim, {"--apply"}), [](const std::string& text) -> std::string { return text.find("[y/N]") == std::string::npos ? "y" : "q"; }, 2);
  EXPECT_EQ(r.exit_code, kExitInterrupted) << r.err << r.out;
  EXPECT_NE(r.err.find("stopped before d1 was set up"), std::string::npos) << r.err;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli, DecliningAtThePromptWritesNothing) {
  auto sim = start_sim(arm({"factory=1", "factory=4"}));
  const Result r = run_on_terminal(setup_args(*sim, {"--apply"}), [](const std::string&) -> std::string { return "n"; }, 1);
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("Write these changes to the servos? [y/N] nothing written"), std::string::npos) << r.out;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli, ABusRateNoServoCanBeSetToIsRefused) {
  const std::string robot_path = temp("fast.yaml");
  std::ofstream(robot_path) << slurp(kRobotPath) << "bus: {baud_rate: 1500000}\n";
  auto sim = start_sim(sim_servos_for(sample_robot()));
  std::vector<std::string> args = setup_args(*sim, {}, "1000000");
  args[3] = robot_path;
  const Result r = run_setup(args);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("d1 (MX-28, ID 1): bus.baud_rate 1500000 bps is not a rate an MX-28 can be set to"), std::string::npos)
      << r.err;
}

struct Refusal {
  std::string name;
  std::vector<const char*> faults;
  std::vector<std::string> extra;
  int exit_code;
  std::string message;
  std::string rates = "1000000";
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }

class SetupRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(SetupRefuses, WithItsExitCodeAndMessageAndWritesNothingItShouldNot) {
  const Refusal& p = GetParam();
  std::vector<SimServoSpec> servos = sim_servos_for(sample_robot());
  for (const char* f : p.faults) ASSERT_FALSE(apply_sim_fault(servos, f)) << f;
  auto sim = start_sim(servos);
  std::vector<std::string> args = setup_args(*sim, {}, p.rates);
  args.insert(args.end(), p.extra.begin(), p.extra.end());
  const Result r = run_setup(args);
  EXPECT_EQ(r.exit_code, p.exit_code) << r.err << r.out;
  EXPECT_NE(r.err.find(p.message), std::string::npos) << r.err;
  if (p.exit_code != kExitSetupWrite) {
    EXPECT_FALSE(wrote_anything(sim->instructions()));
  }
  expect_nothing_moved(*sim);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SetupRefuses,
    ::testing::Values(
        Refusal{"NoServo", {"absent=1", "absent=2", "absent=3", "absent=4"}, {}, kExitServoSilent, "no servo answered at any of the 1 rates"},
        Refusal{"AbsentServo", {"absent=3"}, {}, kExitServoSilent, "no MX-28 servo on the bus for theta3 (MX-28, ID 3)"},
        Refusal{"UnknownModel", {"model=2:30"}, {}, kExitPreflight, "answering as ID 2 at 1000000 bps, is model number 30, not a model scara-exec drives"},
        Refusal{"LostEepromWrite", {"eeprom_lost=2"}, {"--apply", "--yes"}, kExitSetupWrite,
                "theta2 (MX-28, ID 2): wrote Return Delay Time = 0 (0 us) but it reads back 250 (500 us)"},
        Refusal{"AskWithoutTerminal", {}, {"--apply"}, kExitUsage, "refusing to ask on a standard input that is not a terminal"},
        Refusal{"YesWithoutApply", {}, {"--yes"}, kExitUsage, "--yes only goes with --apply"},
        Refusal{"BadRates", {}, {}, kExitUsage, "--baud-rates must be rates in bps", "57600,fast"},
        Refusal{"CollisionsWithoutTerminal", {"factory=2", "factory=3"}, {"--apply", "--yes"}, kExitUsage,
                "the servos must be set up one at a time (more than one servo answers as ID 1 at 57600 bps)", "57600,1000000"}),
    [](const ::testing::TestParamInfo<Refusal>& info) { return info.param.name; });

TEST(SetupCli, ATorqueOnOrALockedEepromIsRefusedBeforeAnyWrite) {
  for (const std::uint8_t address : {reg::kTorqueEnable, reg::kLock}) {
    auto sim = start_sim(sim_servos_for(sample_robot()));
    sim->with_chain([&](Protocol1SimChain& chain) {
      const std::uint8_t one = 1;
      return chain.servos()[2].write(address, std::span(&one, 1));
    });
    const Result r = run_setup(setup_args(*sim, {"--apply", "--yes"}, "1000000"));
    EXPECT_EQ(r.exit_code, kExitPreflight) << r.err;
    EXPECT_NE(r.err.find(address == reg::kLock ? "theta3 (MX-28, ID 3), answering as ID 3 at 1000000 bps, has its EEPROM locked"
                                               : "theta3 (MX-28, ID 3), answering as ID 3 at 1000000 bps, has torque on"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(wrote_anything(sim->instructions()));
  }
}

}  // namespace
}  // namespace scara::executor

namespace scara::executor {
namespace {

using namespace testing;

// `setup --sim --factory`: a new user tries the one-at-a-time set-up without servos. The simulator
// connects the servo each prompt names, so a person who only presses Enter sets up the whole
// chain; a second run on that chain would find nothing to change, which the final check shows.
TEST(SetupSimCli, AFactoryChainIsSetUpOnTheSimulatorWithEnterAtEachPrompt) {
  const std::vector<std::string> args{SCARA_EXEC_PATH, "setup", "--robot", kRobotPath, "--sim", "--factory", "--apply",
                                      "--baud-rates", "57600,1000000", "--turnaround-us", std::to_string(kTestTurnaroundUs)};
  int connects = 0;
  const Result r = run_on_terminal(
      args,
      [&](const std::string& text) -> std::string {
        const std::string last = text.substr(text.rfind('\n') + 1);
        // The answer is not echoed, so a prompt ends the line of the one before: "Connect" first.
        if (last.find("Connect ") != std::string::npos) {
          ++connects;
          return "";  // Enter: the simulator has already connected what was asked
        }
        if (last.find("Set up the servos one at a time") != std::string::npos) return "y";
        ADD_FAILURE() << "unexpected prompt: " << last;
        return "q";
      },
      8);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.err.find("simulator on "), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("Connect ONLY theta2's servo"), std::string::npos) << r.out;
  EXPECT_EQ(connects, 5) << "four servos alone, then every servo again: " << r.out;
  EXPECT_NE(r.out.find("done: the chain matches the description"), std::string::npos) << r.out;
}

TEST(SetupSimCli, FactoryNeedsSimAndSimExcludesAPort) {
  const Result no_sim = run_setup({SCARA_EXEC_PATH, "setup", "--robot", kRobotPath, "--port", "/dev/null", "--factory"});
  EXPECT_EQ(no_sim.exit_code, kExitUsage);
  EXPECT_NE(no_sim.err.find("--factory needs --sim"), std::string::npos) << no_sim.err;
  const Result both = run_setup({SCARA_EXEC_PATH, "setup", "--robot", kRobotPath, "--port", "/dev/null", "--sim"});
  EXPECT_EQ(both.exit_code, kExitUsage);
  EXPECT_NE(both.err.find("exactly one of --port or --sim"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace scara::executor
