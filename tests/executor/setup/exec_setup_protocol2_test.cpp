// `scara-exec setup` on Protocol 2.0 servos (samples/robot/scara-x.yaml: XL430-W250, XM430-W350)
// against the simulator over a real pty, and the 2.0 simulator behaviour it needs: factory
// servos, servos sharing an ID, the broadcast PING answered in ID order.
#include <gtest/gtest.h>

#include <array>
#include <fstream>

#include "exec_setup_kit.hpp"
#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/run/preflight.hpp"
#include "executor/dynamixel/protocol2.hpp"
#include "executor/setup/protocol2_setup_bus.hpp"
#include "executor/setup/setup_plan.hpp"
#include "formats/jprog.hpp"
#include "base/exit_codes.hpp"

namespace scara::executor {
namespace {

using namespace testing;

const std::string kRobotX = kArmV2.path;

// The X-series arm's servos with fault options (e.g. "factory=2").
std::vector<SimServoSpec> arm_x(std::initializer_list<const char*> faults) {
  return with_faults(sim_servos_for(sample_robot(kArmV2.path)), faults);
}

// Two rates (both protocols scanned at each) keep a run to about 5 s.
std::vector<std::string> setup_x_args(const PtySimulator& sim, std::initializer_list<std::string> extra,
                                      const std::string& rates = "57600,1000000", const std::string& robot = kRobotX) {
  std::vector<std::string> args{SCARA_EXEC_PATH, "setup", "--robot", robot, "--port", sim.device_path(),
                                "--baud-rates", rates, "--turnaround-us", std::to_string(kTestTurnaroundUs)};
  args.insert(args.end(), extra);
  return args;
}

// Nothing moved: no goal, no torque, no profile written.
void expect_nothing_moved(const PtySimulator& sim) {
  const std::vector<LoggedInstruction> log = sim.instructions();
  EXPECT_TRUE(goals_written(log).empty());
  EXPECT_FALSE(wrote_address(log, reg2::kTorqueEnable));
  EXPECT_FALSE(wrote_address(log, reg2::kGoalPosition));
  EXPECT_FALSE(wrote_address(log, reg2::kProfileVelocity));
}

// The chain passes scara-exec's pre-flight (reads only) with the arm's program, the golden
// compiled for scara-x.yaml.
void expect_preflight_passes(const PtySimulator& sim) {
  const robot::RobotDescription robot = sample_robot(kArmV2.path);
  auto program = formats::load_jprog(SCARA_SAMPLES_DIR "/golden/part-with-hole-x.jprog");
  ASSERT_TRUE(program) << program.error().describe();
  auto port = SerialPort::open(sim.device_path(), robot.bus.baud_rate);
  ASSERT_TRUE(port);
  Bus bus(*port, {robot.bus.baud_rate, 0, kTestTurnaroundUs}, robot::Protocol::v2);
  auto report = check_servos(bus, robot, program->body);
  EXPECT_TRUE(report) << (report ? "" : report.error().message);
}

// A register of servo k of a 2.0 chain, as the servo holds it.
std::int64_t reg_of(PtySimulator& sim, std::size_t k, std::uint16_t address, std::uint16_t size) {
  return sim.with_chain([&](Protocol2SimChain& chain) {
    std::vector<std::uint8_t> bytes;
    chain.servos()[k].read(address, size, bytes);
    std::uint32_t raw = 0;
    for (int i = size - 1; i >= 0; --i) raw = (raw << 8) | bytes[static_cast<std::size_t>(i)];
    return size == 4 ? static_cast<std::int64_t>(static_cast<std::int32_t>(raw)) : static_cast<std::int64_t>(raw);
  });
}

// ---- the plan ----

TEST(SetupPlan2, TheMaxPositionLimitGoesFirstWhenTheNewMinIsAboveTheOldMax) {
  FoundServo s;
  s.model = robot::find_servo_model("XM430-W350");
  s.settings = {{Setting::min_position_limit, 0}, {Setting::max_position_limit, 100}, {Setting::operating_mode, 4}};
  const std::vector<Change> c = changes_to(s, {{Setting::operating_mode, 3}, {Setting::min_position_limit, 341},
                                               {Setting::max_position_limit, 3755}});
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].setting, Setting::operating_mode);
  EXPECT_EQ(c[1].setting, Setting::max_position_limit) << "Min 341 above the old Max 100: Max first";
  EXPECT_EQ(c[2].setting, Setting::min_position_limit);
}

TEST(SetupPlan2, TargetsAreTheModeLimitsAndTheFactoryDriveMode) {
  const robot::RobotDescription robot = sample_robot(kArmV2.path);
  auto sim = start_sim(arm_x({}));
  auto port = SerialPort::open(sim->device_path(), 1000000);  // targets() sends nothing; a bus needs a port
  ASSERT_TRUE(port);
  Protocol2SetupBus bus(*port, 0);
  auto d1 = bus.targets(robot.joints[0], 1000000);
  ASSERT_TRUE(d1) << d1.error();
  FoundServo want;
  want.settings = *d1;
  EXPECT_EQ(want.get(Setting::operating_mode), 4) << "Extended Position for the multi-turn d1";
  EXPECT_FALSE(want.get(Setting::min_position_limit)) << "Extended Position does not use the limits";
  EXPECT_EQ(want.get(Setting::baud_rate), 3);
  EXPECT_EQ(want.get(Setting::homing_offset), 0);
  EXPECT_EQ(want.get(Setting::drive_mode), 0);
  auto theta4 = bus.targets(robot.joints[3], 1000000);
  ASSERT_TRUE(theta4);
  FoundServo t4;
  t4.settings = *theta4;
  EXPECT_EQ(t4.get(Setting::operating_mode), 3);
  EXPECT_EQ(t4.get(Setting::min_position_limit), 398) << "-145 deg from 2048, 4096 a turn, rounded outward";
  EXPECT_EQ(t4.get(Setting::max_position_limit), 3698);
  EXPECT_FALSE(bus.targets(robot.joints[1], 1500000)) << "1.5 Mbps is no X-series rate";
}

// ---- the simulator ----

TEST(SetupSim2, TheBroadcastPingIsAnsweredInIdOrderAndSharedIdsCollide) {
  std::vector<SimServoSpec> servos = sim_servos_for(sample_robot(kArmV2.path));
  servos[0].id = 5;  // chain order 5, 2, 3, 4
  servos[3].id = 3;  // theta4 shares theta3's ID
  auto sim = start_sim(servos);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  ASSERT_TRUE(port->write_all(protocol2::encode_ping(protocol2::kBroadcastId)));
  protocol2::PacketFramer framer(protocol2::PacketFramer::Mode::consume);
  std::vector<std::pair<int, bool>> statuses;  // ID, CRC good
  std::array<std::uint8_t, 256> buffer{};
  const auto until = MonotonicClock::now() + 200ms;
  while (auto n = port->read_some(buffer, until)) {
    if (*n == 0) break;
    framer.feed(std::span(buffer.data(), *n));
    while (auto f = framer.next()) statuses.emplace_back(f->packet.id, f->crc_ok);
  }
  const std::vector<std::pair<int, bool>> expected{{2, true}, {3, false}, {5, true}};
  EXPECT_EQ(statuses, expected) << "in ID order; ID 3's two statuses overlap into one damaged packet";
}

TEST(SetupSim2, AFactoryServoIsId1At57600InPositionModeWithTheFullRange) {
  auto sim = start_sim(arm_x({"factory=1"}));  // d1: multi-turn in the description
  EXPECT_EQ(reg_of(*sim, 0, reg2::kId, 1), 1);
  EXPECT_EQ(reg_of(*sim, 0, reg2::kBaudRate, 1), 1) << "57 600 bps";
  EXPECT_EQ(reg_of(*sim, 0, reg2::kOperatingMode, 1), reg2::kPositionMode) << "not the description's Extended Position";
  EXPECT_EQ(reg_of(*sim, 0, reg2::kMinPositionLimit, 4), 0);
  EXPECT_EQ(reg_of(*sim, 0, reg2::kMaxPositionLimit, 4), 4095);
  EXPECT_EQ(reg_of(*sim, 0, reg2::kReturnDelayTime, 1), 250);
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  Bus slow(*port, {57600, 500, 20000}, robot::Protocol::v2);
  auto ping = slow.ping(1);
  ASSERT_TRUE(ping) << "it answers as ID 1 at 57 600 bps, beside the configured ID 2-4 at 1 Mbps";
  EXPECT_EQ(make_word(ping->data[0], ping->data[1]), robot::model_number::kXl430W250);
}

TEST(SetupSim2, TheDiscoveryFindsEveryServoAtARateAndTellsACollisionFromNoise) {
  // theta2 and theta3 both factory (ID 1 at 57 600 bps); theta4 configured at 57 600 bps.
  auto sim = start_sim(arm_x({"factory=2", "factory=3", "baud=4:1"}));
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  Protocol2SetupBus bus(*port, kTestTurnaroundUs);
  ASSERT_FALSE(bus.use_baud(57600));
  const std::vector<std::uint8_t> ids = scan_ids(sample_robot(kArmV2.path));
  const auto found = bus.discover(ids);
  ASSERT_TRUE(found) << found.error();
  const std::vector<PingHit>& hits = *found;
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_EQ(hits[0].id, 1);
  EXPECT_EQ(hits[0].outcome, PingOutcome::garbled) << "two servos answer as ID 1";
  EXPECT_EQ(hits[1].id, 4);
  EXPECT_EQ(hits[1].outcome, PingOutcome::answered);
  const std::vector<LoggedInstruction> log = sim->instructions();
  const auto pings = std::count_if(log.begin(), log.end(), [](const LoggedInstruction& e) {
    return e.packet.code == static_cast<std::uint8_t>(protocol2::Instruction::ping) && e.packet.id == protocol2::kBroadcastId;
  });
  EXPECT_EQ(pings, 1) << "one broadcast PING for every ID";
}

// ---- scara-exec setup ----

TEST(SetupCli2, ListsAFactoryXChainAndWritesNothing) {
  auto sim = start_sim(arm_x({"factory=1", "factory=2", "factory=3", "factory=4"}));
  const Result r = run_setup(setup_x_args(*sim, {}));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("scan (Protocol 2.0, one broadcast PING per rate"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scan (Protocol 1.0, one PING per ID"), std::string::npos) << "both protocols: " << r.out;
  EXPECT_NE(r.out.find("found: ID 1 at 57600 bps: damaged replies only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("one servo at a time: more than one servo answers as ID 1 at 57600 bps"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("nothing written"), std::string::npos);
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli2, AppliesInPlaceReadsEveryWriteBackAndASecondRunChangesNothing) {
  // d1 as from the factory (ID 1 at 57 600 bps, Position mode): the only servo at that rate.
  auto sim = start_sim(arm_x({"factory=1"}));
  const Result r = run_setup(setup_x_args(*sim, {"--apply", "--yes"}));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("found: ID 1 at 57600 bps: XL430-W250, firmware 46, Position mode (Operating Mode 3, position limits 0..4095)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("d1 (XL430-W250, ID 1): Operating Mode 3 (Position) -> 4 (Extended Position), read back"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("d1 (XL430-W250, ID 1): Baud Rate 1 (57600 bps) -> 3 (1000000 bps), read back"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("theta2 (XM430-W350, ID 2): Min Position Limit 0 -> 341, read back"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("done: the chain matches the description"), std::string::npos) << r.out;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(reg_of(*sim, k, reg2::kId, 1), static_cast<std::int64_t>(k + 1));
    EXPECT_EQ(reg_of(*sim, k, reg2::kBaudRate, 1), 3);
    EXPECT_EQ(reg_of(*sim, k, reg2::kReturnDelayTime, 1), 0);
    EXPECT_EQ(reg_of(*sim, k, reg2::kHomingOffset, 4), 0);
    EXPECT_EQ(reg_of(*sim, k, reg2::kDriveMode, 1), 0);
    EXPECT_EQ(reg_of(*sim, k, reg2::kStatusReturnLevel, 1), 2);
    EXPECT_EQ(reg_of(*sim, k, reg2::kTorqueEnable, 1), 0);
    EXPECT_EQ(reg_of(*sim, k, reg2::kOperatingMode, 1), k == 0 ? reg2::kExtendedPositionMode : reg2::kPositionMode);
  }
  EXPECT_EQ(reg_of(*sim, 3, reg2::kMinPositionLimit, 4), 398) << "theta4's -145 deg, rounded outward";
  EXPECT_EQ(reg_of(*sim, 3, reg2::kMaxPositionLimit, 4), 3698);
  expect_nothing_moved(*sim);
  expect_preflight_passes(*sim);

  expect_second_run_changes_nothing(*sim, setup_x_args(*sim, {"--apply", "--yes"}));
}

TEST(SetupCli2, AFactoryXChainIsSetUpOneAtATimeAtTheTerminal) {
  // All four as from the factory: every one answers as ID 1 at 57 600 bps.
  auto sim = start_sim(arm_x({"factory=1", "factory=2", "factory=3", "factory=4"}));
  // theta2's prompt first gets the XL430 of theta4 (the wrong model), then theta2's alone.
  const Result r = run_on_terminal(setup_x_args(*sim, {"--apply"}), OneAtATimePerson(*sim, {{1, {{3}}}}), 8);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("Connect ONLY d1's servo (XL430-W250; it becomes ID 1 at 1000000 bps); every other servo off the bus."),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("that is an XL430-W250; theta2 needs an XM430-W350"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("theta4 (XL430-W250, ID 4): set up"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("done: the chain matches the description"), std::string::npos) << r.out;
  expect_nothing_moved(*sim);
  expect_preflight_passes(*sim);

  expect_second_run_changes_nothing(*sim, setup_x_args(*sim, {"--apply", "--yes"}));
}

TEST(SetupCli2, ServosOfTheOtherProtocolAreListedAndLeftAlone) {
  // A Protocol 1.0 description on a bus of X-series servos.
  auto sim = start_sim(arm_x({}));
  const Result r = run_setup(setup_x_args(*sim, {"--apply", "--yes"}, "1000000", kRobotPath));
  EXPECT_EQ(r.exit_code, kExitServoSilent) << r.err << r.out;
  EXPECT_NE(r.out.find("found: ID 2 at 1000000 bps: XM430-W350, firmware 46, Position mode"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the Protocol 2.0 servos above are not the description's protocol (Protocol 1.0): listed and left alone"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("(Protocol 2.0 servos answered, but the description's models speak Protocol 1.0)"), std::string::npos) << r.err;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli2, ProtocolOneServosOnAnXSeriesDescriptionAreListedAndLeftAlone) {
  auto sim = start_sim(sim_servos_for(sample_robot()));  // the AX-12A/MX-28 arm
  const Result r = run_setup(setup_x_args(*sim, {"--apply", "--yes"}, "1000000"));
  EXPECT_EQ(r.exit_code, kExitServoSilent) << r.err << r.out;
  EXPECT_NE(r.out.find("found: ID 4 at 1000000 bps: AX-12A, firmware 24, joint mode"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the Protocol 1.0 servos above are not the description's protocol (Protocol 2.0): listed and left alone"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("(Protocol 1.0 servos answered, but the description's models speak Protocol 2.0)"), std::string::npos) << r.err;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli2, ALatchedHardwareErrorIsListed) {
  auto sim = start_sim(arm_x({"overload=2:0"}));
  const Result r = run_setup(setup_x_args(*sim, {}, "1000000"));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("found: ID 2 at 1000000 bps: XM430-W350, firmware 46, Position mode (Operating Mode 3, position limits "
                       "0..4095), Return Delay Time 250 (500 us), Status Return Level 2 (every instruction), Drive Mode 0 (normal, "
                       "velocity-based profile), Homing Offset 0, torque off, hardware error overload (pre-flight refuses it"),
            std::string::npos)
      << r.out;
}

TEST(SetupCli2, APortThatFailsDuringTheScanIsAnErrorNotAnEmptyBus) {
  auto sim = start_sim(arm_x({}));
  const std::string out = temp("setup_out.txt"), err = temp("setup_err.txt");
  // At 9600 bps the broadcast PING's window is 4.5 s: the simulator's pty closes within it.
  const pid_t pid = spawn(setup_x_args(*sim, {}, "9600"), out, err, kNullStdin);
  std::this_thread::sleep_for(1s);
  sim.reset();
  const Result r = wait_for(pid, out, err);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err << r.out;
  EXPECT_NE(r.err.find("serial port I/O error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at 9600 bps"), std::string::npos) << r.err;
}

struct Refusal2 {
  std::string name;
  std::vector<const char*> faults;
  std::vector<std::string> extra;
  int exit_code;
  std::string message;
};

void PrintTo(const Refusal2& r, std::ostream* os) { *os << r.name; }

class SetupRefuses2 : public ::testing::TestWithParam<Refusal2> {};

TEST_P(SetupRefuses2, WithItsExitCodeAndMessage) {
  const Refusal2& p = GetParam();
  std::vector<SimServoSpec> servos = sim_servos_for(sample_robot(kArmV2.path));
  for (const char* f : p.faults) ASSERT_FALSE(apply_sim_fault(servos, f)) << f;
  auto sim = start_sim(servos);
  std::vector<std::string> args = setup_x_args(*sim, {}, "1000000");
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
    Cases, SetupRefuses2,
    ::testing::Values(
        Refusal2{"AbsentServo", {"absent=3"}, {}, kExitServoSilent, "no XM430-W350 servo on the bus for theta3 (XM430-W350, ID 3)"},
        Refusal2{"UnknownModel", {"model=2:1030"}, {}, kExitPreflight,
                 "answering as ID 2 at 1000000 bps, is model number 1030, not a model scara-exec drives (Protocol 2.0)"},
        Refusal2{"LostEepromWrite", {"eeprom_lost=2"}, {"--apply", "--yes"}, kExitSetupWrite,
                 "theta2 (XM430-W350, ID 2): wrote Return Delay Time = 0 (0 us) but it reads back 250 (500 us)"},
        Refusal2{"RefusedWrite", {"write-error=3:6"}, {"--apply", "--yes"}, kExitSetupWrite,
                 "theta3 (XM430-W350, ID 3): writing Return Delay Time = 0 (0 us) to ID 3 at 1000000 bps: the servo refused it "
                 "(data limit error)"}),
    [](const ::testing::TestParamInfo<Refusal2>& info) { return info.param.name; });

TEST(SetupCli2, TorqueOnIsRefusedBeforeAnyWrite) {
  auto sim = start_sim(sim_servos_for(sample_robot(kArmV2.path)));
  sim->with_chain([](Protocol2SimChain& chain) {
    const std::uint8_t one = 1;
    return chain.servos()[2].write(reg2::kTorqueEnable, std::span(&one, 1));
  });
  const Result r = run_setup(setup_x_args(*sim, {"--apply", "--yes"}, "1000000"));
  EXPECT_EQ(r.exit_code, kExitPreflight) << r.err;
  EXPECT_NE(r.err.find("theta3 (XM430-W350, ID 3), answering as ID 3 at 1000000 bps, has torque on"), std::string::npos) << r.err;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST(SetupCli2, ABusRateNoXSeriesServoCanBeSetToIsRefused) {
  const std::string robot_path = temp("fast-x.yaml");
  std::ofstream(robot_path) << slurp(kRobotX) << "bus: {baud_rate: 1500000}\n";
  auto sim = start_sim(sim_servos_for(sample_robot(kArmV2.path)));
  const Result r = run_setup(setup_x_args(*sim, {}, "1000000", robot_path));
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("d1 (XL430-W250, ID 1): bus.baud_rate 1500000 bps is not a rate an XL430-W250 can be set to"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace scara::executor
