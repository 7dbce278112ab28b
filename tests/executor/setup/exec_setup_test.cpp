// `scara-exec setup` on the Protocol 1.0 arm (samples/robot/scara.yaml: AX-12A, MX-28) against
// the simulator over a real pty, where 1.0 alone has it, and the simulator behaviour setup
// needs: factory-default servos (ID 1 at the model's factory rate), colliding IDs (damaged
// replies), servos plugged in and out, replies timed at the rate the line is set to. The
// scenarios both protocols share: exec_setup_cli_test.cpp.
#include <gtest/gtest.h>

#include "exec_setup_kit.hpp"
#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/setup/setup_bus.hpp"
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

TEST(SetupCli, AServoNotInTheDescriptionIsListedAndLeftAlone) {
  std::vector<SimServoSpec> servos = sim_servos_for(sample_robot());
  SimServoSpec spare = servos[3];
  spare.id = 9;
  servos.push_back(spare);
  auto sim = start_sim(servos);
  // At the scan's default waits (508 us and the turnaround per PING, 3 ms per ID of the broadcast).
  std::vector<std::string> args = setup_args(kRobotPath, *sim, {"--apply", "--yes"}, "1000000");
  for (const char* option : {"--ping-wait-us", "--broadcast-slot-us"}) {
    const auto wait = std::find(args.begin(), args.end(), option);
    ASSERT_NE(wait, args.end());
    args.erase(wait, wait + 2);
  }
  const Result r = run_setup(args);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("not in the description: the AX-12A answering as ID 9 at 1000000 bps (left as it is)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("done: the chain matches the description"), std::string::npos) << r.out;
  for (const LoggedInstruction& e : sim->instructions())
    EXPECT_FALSE(e.packet.id == 9 && e.packet.code == static_cast<std::uint8_t>(Instruction::write)) << format_instruction(e);
}

TEST(SetupCli, StoppingAtAPromptExitsInterrupted) {
  auto sim = start_sim(arm({"factory=1", "factory=2", "factory=3", "factory=4"}));
  const Result r = run_on_terminal(
      setup_args(kRobotPath, *sim, {"--apply"}), [](const std::string& text) -> std::string { return text.find("[y/N]") == std::string::npos ? "y" : "q"; }, 2);
  EXPECT_EQ(r.exit_code, kExitInterrupted) << r.err << r.out;
  EXPECT_NE(r.err.find("stopped before d1 was set up"), std::string::npos) << r.err;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli, DecliningAtThePromptWritesNothing) {
  auto sim = start_sim(arm({"factory=1", "factory=4"}));
  const Result r = run_on_terminal(setup_args(kRobotPath, *sim, {"--apply"}), [](const std::string&) -> std::string { return "n"; }, 1);
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("Write these changes to the servos? [y/N] nothing written"), std::string::npos) << r.out;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

// A scan wait shorter than a servo's Return Delay Time: its reply comes after its PING's timeout,
// while the next ID's PING is answered, and the rate is scanned again patiently to find it.
TEST(SetupScan, AReplyAfterAShortWaitMakesThePassRunAgainAndFindsTheServo) {
  // theta2 answers after 508 us, the others at once.
  auto sim = start_sim(arm({"delay=1:0", "delay=2:254", "delay=3:0", "delay=4:0"}));
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  Protocol1SetupBus bus(*port, kTestTurnaroundUs, 300);
  ASSERT_FALSE(bus.use_baud(1000000));
  const std::vector<std::uint8_t> ids{0, 1, 2, 3, 4, 5};
  const auto found = bus.discover(ids);
  ASSERT_TRUE(found) << found.error();
  std::vector<int> answered;
  for (const PingHit& h : *found)
    if (h.outcome == PingOutcome::answered) answered.push_back(h.id);
  EXPECT_EQ(answered, (std::vector<int>{1, 2, 3, 4}));
  const std::vector<LoggedInstruction> log = sim->instructions();
  const auto pings_of_2 = std::count_if(log.begin(), log.end(), [](const LoggedInstruction& e) {
    return e.packet.code == static_cast<std::uint8_t>(Instruction::ping) && e.packet.id == 2;
  });
  EXPECT_EQ(pings_of_2, 2) << "once at the short wait, once patiently";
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
                                      "--baud-rates", "57600,1000000", "--turnaround-us", std::to_string(kTestTurnaroundUs),
                                      "--ping-wait-us", std::to_string(kTestPingWaitUs),
                                      "--broadcast-slot-us", std::to_string(kTestBroadcastSlotUs)};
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
