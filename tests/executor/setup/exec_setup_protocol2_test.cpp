// `scara-exec setup` on the Protocol 2.0 arm (samples/robot/scara-x.yaml: XL430-W250, XM430-W350)
// against the simulator over a real pty, where 2.0 alone has it, and the 2.0 simulator behaviour
// setup needs: factory servos, servos sharing an ID, the broadcast PING answered in ID order. The
// scenarios both protocols share: exec_setup_cli_test.cpp.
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

// ---- the plan ----

TEST(SetupPlan, TheMaxPositionLimitGoesFirstWhenTheNewMinIsAboveTheOldMax) {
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

TEST(SetupPlan, TargetsAreTheModeLimitsAndTheFactoryDriveMode) {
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

TEST(SetupScan, TheBroadcastWindowIsASlotPerPossibleIdTheSdksByDefault) {
  EXPECT_DOUBLE_EQ(Protocol2SetupBus::broadcast_window_us(1000000), Protocol2SetupBus::broadcast_window_us(1000000, 3000));
  EXPECT_NEAR(Protocol2SetupBus::broadcast_window_us(1000000, 3000) - Protocol2SetupBus::broadcast_window_us(1000000, 1000),
              253 * 2000.0, 1e-6);
  EXPECT_NEAR(Protocol2SetupBus::broadcast_window_us(1000000), 253 * (140 + 3000) + 16000, 1e-6) << "14 bytes at 1 Mbps: 140 us";
}

TEST(SetupSim, TheBroadcastPingIsAnsweredInIdOrderAndSharedIdsCollide) {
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

TEST(SetupSim, AFactoryServoIsId1At57600InPositionModeWithTheFullRange) {
  auto sim = start_sim(arm_x({"factory=1"}));  // d1: multi-turn in the description
  EXPECT_EQ(reg_of(*sim, robot::Protocol::v2, 0, reg2::kId, 1), 1);
  EXPECT_EQ(reg_of(*sim, robot::Protocol::v2, 0, reg2::kBaudRate, 1), 1) << "57 600 bps";
  EXPECT_EQ(reg_of(*sim, robot::Protocol::v2, 0, reg2::kOperatingMode, 1), reg2::kPositionMode) << "not the description's Extended Position";
  EXPECT_EQ(reg_of(*sim, robot::Protocol::v2, 0, reg2::kMinPositionLimit, 4), 0);
  EXPECT_EQ(reg_of(*sim, robot::Protocol::v2, 0, reg2::kMaxPositionLimit, 4), 4095);
  EXPECT_EQ(reg_of(*sim, robot::Protocol::v2, 0, reg2::kReturnDelayTime, 1), 250);
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  Bus slow(*port, {57600, 500, 20000}, robot::Protocol::v2);
  auto ping = slow.ping(1);
  ASSERT_TRUE(ping) << "it answers as ID 1 at 57 600 bps, beside the configured ID 2-4 at 1 Mbps";
  EXPECT_EQ(make_word(ping->data[0], ping->data[1]), robot::model_number::kXl430W250);
}

TEST(SetupSim, TheDiscoveryFindsEveryServoAtARateAndTellsACollisionFromNoise) {
  // theta2 and theta3 both factory (ID 1 at 57 600 bps); theta4 configured at 57 600 bps.
  auto sim = start_sim(arm_x({"factory=2", "factory=3", "baud=4:1"}));
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  Protocol2SetupBus bus(*port, kTestTurnaroundUs, kTestBroadcastSlotUs);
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

TEST(SetupCli, ALatchedHardwareErrorIsListed) {
  auto sim = start_sim(arm_x({"overload=2:0"}));
  const Result r = run_setup(setup_args(kRobotX, *sim, {}, "1000000"));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  EXPECT_NE(r.out.find("found: ID 2 at 1000000 bps: XM430-W350, firmware 46, Position mode (Operating Mode 3, position limits "
                       "0..4095), Return Delay Time 250 (500 us), Status Return Level 2 (every instruction), Drive Mode 0 (normal, "
                       "velocity-based profile), Homing Offset 0, torque off, hardware error overload (pre-flight refuses it"),
            std::string::npos)
      << r.out;
}

TEST(SetupCli, APortThatFailsDuringTheScanIsAnErrorNotAnEmptyBus) {
  auto sim = start_sim(arm_x({}));
  const std::string out = temp("setup_out.txt"), err = temp("setup_err.txt");
  // At 9600 bps the broadcast PING's window is over 4 s: the simulator's pty closes within it.
  const pid_t pid = spawn(setup_args(kRobotX, *sim, {}, "9600"), out, err, kNullStdin);
  std::this_thread::sleep_for(1s);
  sim.reset();
  const Result r = wait_for(pid, out, err);
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err << r.out;
  EXPECT_NE(r.err.find("serial port I/O error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at 9600 bps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace scara::executor
