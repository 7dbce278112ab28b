// `scara-exec setup` scenarios that both protocols share, each run on its sample arm against the
// simulator over a real pty: listing a factory chain, applying in place, one servo at a time at
// the terminal, the refusals, and the other protocol's servos left alone. What one protocol
// alone has is in exec_setup_test.cpp (1.0) and exec_setup_protocol2_test.cpp (2.0).
#include <gtest/gtest.h>

#include <fstream>

#include "exec_setup_kit.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "base/exit_codes.hpp"
#include "base/number_text.hpp"

namespace scara::executor {
namespace {

using namespace testing;

//! A register a set-up chain holds: servo (chain order), address, size, value.
struct Held {
  std::size_t servo;
  std::uint16_t address;
  std::uint16_t size;
  std::int64_t value;
};

//! One protocol's sample arm and what setup says about it.
struct SetupArm {
  const char* name;  //!< the tests' suffix
  Arm arm;
  robot::Protocol protocol;
  const char* protocol_text;
  const Arm* other;  //!< the other protocol's arm
  //! Lines of the listing of an all-factory chain.
  std::vector<std::string> factory_listing;
  //! In place: the servos as from the factory, the lines printed (in this order), the registers held after.
  std::vector<const char*> in_place_factory;
  std::vector<std::string> in_place_lines;
  std::vector<Held> in_place_held;
  //! One at a time, every servo as from the factory: wrong servos connected first at a joint's
  //! prompt (OneAtATimePerson), and the lines printed, in this order.
  std::map<std::size_t, std::vector<std::vector<std::size_t>>> wrong_first;
  std::vector<std::string> one_at_a_time_lines;
  //! A found servo's line when this arm is on a bus with the other protocol's description.
  std::string found_line;
  //! Registers set to 1 on theta3 (torque, and the 1.0 lock), each with the refusal it gets.
  std::vector<std::pair<std::uint16_t, std::string>> refused_when_set;
  std::string bus_rate_refusal;  //!< on a bus of 1 500 000 bps

  robot::RobotDescription robot() const { return sample_robot(arm.path); }
  std::vector<SimServoSpec> servos(const std::vector<const char*>& faults = {}) const {
    std::vector<SimServoSpec> s = sim_servos_for(robot());
    for (const char* f : faults)
      if (auto e = apply_sim_fault(s, f)) throw std::runtime_error(*e);
    return s;
  }
  std::vector<std::string> args(const PtySimulator& sim, const std::vector<std::string>& extra,
                                const std::string& rates = "57600,1000000") const {
    return setup_args(arm.path, sim, extra, rates);
  }
};

void PrintTo(const SetupArm& a, std::ostream* os) { *os << a.name; }

// Every servo of the chain at the description's ID and 1 Mbps, Return Delay Time 0, every
// instruction answered, torque off; plus the arm's own registers.
std::vector<Held> set_up_chain(std::uint16_t id, std::uint16_t baud, std::uint16_t delay, std::uint16_t level,
                               std::uint16_t torque, std::int64_t baud_1m, std::vector<Held> more) {
  for (std::size_t k = 0; k < 4; ++k) {
    more.push_back({k, id, 1, static_cast<std::int64_t>(k + 1)});
    more.push_back({k, baud, 1, baud_1m});
    more.push_back({k, delay, 1, 0});
    more.push_back({k, level, 1, 2});
    more.push_back({k, torque, 1, 0});
  }
  return more;
}

const SetupArm kProtocol1{
    "protocol1",
    kArmV1,
    robot::Protocol::v1,
    "Protocol 1.0",
    &kArmV2,
    {"found: ID 1 at 1000000 bps: AX-12A, firmware 24, joint mode (CW 0, CCW 1023), Return Delay Time 250 (500 us), "
     "Status Return Level 2 (every instruction), torque off",
     "found: ID 1 at 57600 bps: damaged replies only", "one servo at a time: more than one servo answers as ID 1 at 57600 bps"},
    // d1's MX and theta4's AX as from the factory (ID 1 at 57 600 bps, ID 1 at 1 Mbps): told
    // apart by their rates and models, so no servo has to be unplugged; the AX leaves ID 1 at
    // 1 Mbps before d1 arrives there.
    {"factory=1", "factory=4"},
    {"theta4 (AX-12A, ID 4): ID 1 -> 4, read back", "d1 (MX-28, ID 1): CW Angle Limit 0 -> 4095, read back",
     "d1 (MX-28, ID 1): Baud Rate 34 (57143 bps) -> 1 (1000000 bps), read back"},
    set_up_chain(reg::kId, reg::kBaudRate, reg::kReturnDelayTime, reg::kStatusReturnLevel, reg::kTorqueEnable, 1,
                 {{0, reg::kCwAngleLimit, 2, 4095},  // multi-turn
                  {3, reg::kCwAngleLimit, 2, 17},    // theta4's -145 deg, rounded outward
                  {3, reg::kCcwAngleLimit, 2, 1007}}),
    // The three MX-28 all answer as ID 1 at 57 600 bps: d1's prompt first gets two servos, then
    // the AX (the wrong model), then d1's alone.
    {{0, {{0, 1}, {3}}}},
    {"more than one servo answers: only d1's servo may be on the bus", "that is an AX-12A; d1 needs an MX-28",
     "Connect ONLY theta2's servo (MX-28; it becomes ID 2 at 1000000 bps); every other servo off the bus.",
     "theta3 (MX-28, ID 3): set up"},
    "found: ID 4 at 1000000 bps: AX-12A, firmware 24, joint mode",
    {{reg::kTorqueEnable, "theta3 (MX-28, ID 3), answering as ID 3 at 1000000 bps, has torque on"},
     {reg::kLock, "theta3 (MX-28, ID 3), answering as ID 3 at 1000000 bps, has its EEPROM locked"}},
    "d1 (MX-28, ID 1): bus.baud_rate 1500000 bps is not a rate an MX-28 can be set to",
};

const SetupArm kProtocol2{
    "protocol2",
    kArmV2,
    robot::Protocol::v2,
    "Protocol 2.0",
    &kArmV1,
    {"scan (Protocol 2.0, one broadcast PING per rate", "scan (Protocol 1.0, one PING per ID",
     "found: ID 1 at 57600 bps: damaged replies only", "one servo at a time: more than one servo answers as ID 1 at 57600 bps"},
    // d1 as from the factory (ID 1 at 57 600 bps, Position mode): the only servo at that rate.
    {"factory=1"},
    {"found: ID 1 at 57600 bps: XL430-W250, firmware 46, Position mode (Operating Mode 3, position limits 0..4095)",
     "d1 (XL430-W250, ID 1): Operating Mode 3 (Position) -> 4 (Extended Position), read back",
     "d1 (XL430-W250, ID 1): Baud Rate 1 (57600 bps) -> 3 (1000000 bps), read back",
     "theta2 (XM430-W350, ID 2): Min Position Limit 0 -> 341, read back"},
    set_up_chain(reg2::kId, reg2::kBaudRate, reg2::kReturnDelayTime, reg2::kStatusReturnLevel, reg2::kTorqueEnable, 3,
                 {{0, reg2::kHomingOffset, 4, 0}, {1, reg2::kHomingOffset, 4, 0}, {2, reg2::kHomingOffset, 4, 0},
                  {3, reg2::kHomingOffset, 4, 0}, {0, reg2::kDriveMode, 1, 0}, {1, reg2::kDriveMode, 1, 0},
                  {2, reg2::kDriveMode, 1, 0}, {3, reg2::kDriveMode, 1, 0},
                  {0, reg2::kOperatingMode, 1, reg2::kExtendedPositionMode}, {1, reg2::kOperatingMode, 1, reg2::kPositionMode},
                  {2, reg2::kOperatingMode, 1, reg2::kPositionMode}, {3, reg2::kOperatingMode, 1, reg2::kPositionMode},
                  {3, reg2::kMinPositionLimit, 4, 398},  // theta4's -145 deg, rounded outward
                  {3, reg2::kMaxPositionLimit, 4, 3698}}),
    // Every one answers as ID 1 at 57 600 bps: theta2's prompt first gets the XL430 of theta4
    // (the wrong model), then theta2's alone.
    {{1, {{3}}}},
    {"Connect ONLY d1's servo (XL430-W250; it becomes ID 1 at 1000000 bps); every other servo off the bus.",
     "that is an XL430-W250; theta2 needs an XM430-W350", "theta4 (XL430-W250, ID 4): set up"},
    "found: ID 2 at 1000000 bps: XM430-W350, firmware 46, Position mode",
    {{reg2::kTorqueEnable, "theta3 (XM430-W350, ID 3), answering as ID 3 at 1000000 bps, has torque on"}},
    "d1 (XL430-W250, ID 1): bus.baud_rate 1500000 bps is not a rate an XL430-W250 can be set to",
};

// Each of lines in text, in that order.
void expect_in_order(const std::string& text, const std::vector<std::string>& lines) {
  std::size_t from = 0;
  for (const std::string& line : lines) {
    const std::size_t at = text.find(line, from);
    EXPECT_NE(at, std::string::npos) << "missing, or before the line above it: " << line << "\n" << text;
    if (at != std::string::npos) from = at + line.size();
  }
}

class SetupCli : public ::testing::TestWithParam<SetupArm> {};

TEST_P(SetupCli, ListsAFactoryChainAndWritesNothing) {
  const SetupArm& a = GetParam();
  auto sim = start_sim(a.servos({"factory=1", "factory=2", "factory=3", "factory=4"}));
  const Result r = run_setup(a.args(*sim, {}));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  for (const std::string& line : a.factory_listing) EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  EXPECT_NE(r.out.find("nothing written"), std::string::npos);
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST_P(SetupCli, AppliesInPlaceReadsEveryWriteBackAndASecondRunChangesNothing) {
  const SetupArm& a = GetParam();
  auto sim = start_sim(a.servos(a.in_place_factory));
  const Result r = run_setup(a.args(*sim, {"--apply", "--yes"}));
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  std::vector<std::string> lines = a.in_place_lines;
  lines.push_back("done: the chain matches the description");
  expect_in_order(r.out, lines);
  for (const Held& h : a.in_place_held)
    EXPECT_EQ(reg_of(*sim, a.protocol, h.servo, h.address, h.size), h.value) << "servo " << h.servo << ", address " << h.address;
  expect_nothing_moved(*sim, a.protocol);
  expect_preflight_passes(*sim, a.arm.path);

  expect_second_run_changes_nothing(*sim, a.args(*sim, {"--apply", "--yes"}));
}

TEST_P(SetupCli, FactoryServosWithOneIdAreSetUpOneAtATimeAtTheTerminal) {
  const SetupArm& a = GetParam();
  auto sim = start_sim(a.servos({"factory=1", "factory=2", "factory=3", "factory=4"}));
  const Result r = run_on_terminal(a.args(*sim, {"--apply"}), OneAtATimePerson(*sim, a.wrong_first), 8);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err << r.out;
  std::vector<std::string> lines = a.one_at_a_time_lines;
  lines.push_back("done: the chain matches the description");
  expect_in_order(r.out, lines);
  expect_nothing_moved(*sim, a.protocol);
  expect_preflight_passes(*sim, a.arm.path);

  expect_second_run_changes_nothing(*sim, a.args(*sim, {"--apply", "--yes"}));
}

TEST_P(SetupCli, ServosOfTheOtherProtocolAreListedAndLeftAlone) {
  // This arm's servos, the other protocol's description.
  const SetupArm& a = GetParam();
  const std::string wanted = a.protocol == robot::Protocol::v1 ? "Protocol 2.0" : "Protocol 1.0";
  auto sim = start_sim(a.servos());
  const Result r = run_setup(setup_args(a.other->path, *sim, {"--apply", "--yes"}, "1000000"));
  EXPECT_EQ(r.exit_code, kExitServoSilent) << r.err << r.out;
  EXPECT_NE(r.out.find(a.found_line), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(concat("the ", a.protocol_text, " servos above are not the description's protocol (", wanted,
                              "): listed and left alone")),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find(concat("(", a.protocol_text, " servos answered, but the description's models speak ", wanted, ")")),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(wrote_anything(sim->instructions()));
}

TEST_P(SetupCli, ATorqueOnOrALockedEepromIsRefusedBeforeAnyWrite) {
  const SetupArm& a = GetParam();
  for (const auto& [address, refusal] : a.refused_when_set) {
    auto sim = start_sim(a.servos());
    poke(*sim, a.protocol, 2, address, 1);
    const Result r = run_setup(a.args(*sim, {"--apply", "--yes"}, "1000000"));
    EXPECT_EQ(r.exit_code, kExitPreflight) << r.err;
    EXPECT_NE(r.err.find(refusal), std::string::npos) << r.err;
    EXPECT_FALSE(wrote_anything(sim->instructions()));
  }
}

TEST_P(SetupCli, ABusRateNoServoCanBeSetToIsRefused) {
  const SetupArm& a = GetParam();
  const std::string robot_path = temp("fast.yaml");
  std::ofstream(robot_path) << slurp(a.arm.path) << "bus: {baud_rate: 1500000}\n";
  auto sim = start_sim(a.servos());
  const Result r = run_setup(setup_args(robot_path, *sim, {}, "1000000"));
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find(a.bus_rate_refusal), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Arm, SetupCli, ::testing::Values(kProtocol1, kProtocol2),
                         [](const ::testing::TestParamInfo<SetupArm>& info) { return std::string(info.param.name); });

// ---- refusals, with their exit codes ----

struct Refusal {
  const SetupArm* arm;
  std::string name;
  std::vector<const char*> faults;
  std::vector<std::string> extra;
  int exit_code;
  std::string message;
  std::string rates = "1000000";
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.arm->name << "_" << r.name; }

class SetupRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(SetupRefuses, WithItsExitCodeAndMessageAndWritesNothingItShouldNot) {
  const Refusal& p = GetParam();
  auto sim = start_sim(p.arm->servos(p.faults));
  const Result r = run_setup(p.arm->args(*sim, p.extra, p.rates));
  EXPECT_EQ(r.exit_code, p.exit_code) << r.err << r.out;
  EXPECT_NE(r.err.find(p.message), std::string::npos) << r.err;
  if (p.exit_code != kExitSetupWrite) {
    EXPECT_FALSE(wrote_anything(sim->instructions()));
  }
  expect_nothing_moved(*sim, p.arm->protocol);
}

// The command line's refusals do not depend on the protocol: they run on the 1.0 arm.
INSTANTIATE_TEST_SUITE_P(
    Arm, SetupRefuses,
    ::testing::Values(
        Refusal{&kProtocol1, "NoServo", {"absent=1", "absent=2", "absent=3", "absent=4"}, {}, kExitServoSilent,
                "no servo answered at any of the 1 rates"},
        Refusal{&kProtocol1, "AbsentServo", {"absent=3"}, {}, kExitServoSilent, "no MX-28 servo on the bus for theta3 (MX-28, ID 3)"},
        Refusal{&kProtocol2, "AbsentServo", {"absent=3"}, {}, kExitServoSilent,
                "no XM430-W350 servo on the bus for theta3 (XM430-W350, ID 3)"},
        Refusal{&kProtocol1, "UnknownModel", {"model=2:30"}, {}, kExitPreflight,
                "answering as ID 2 at 1000000 bps, is model number 30, not a model scara-exec drives"},
        Refusal{&kProtocol2, "UnknownModel", {"model=2:1030"}, {}, kExitPreflight,
                "answering as ID 2 at 1000000 bps, is model number 1030, not a model scara-exec drives (Protocol 2.0)"},
        Refusal{&kProtocol1, "LostEepromWrite", {"eeprom_lost=2"}, {"--apply", "--yes"}, kExitSetupWrite,
                "theta2 (MX-28, ID 2): wrote Return Delay Time = 0 (0 us) but it reads back 250 (500 us)"},
        Refusal{&kProtocol2, "LostEepromWrite", {"eeprom_lost=2"}, {"--apply", "--yes"}, kExitSetupWrite,
                "theta2 (XM430-W350, ID 2): wrote Return Delay Time = 0 (0 us) but it reads back 250 (500 us)"},
        Refusal{&kProtocol2, "RefusedWrite", {"write-error=3:6"}, {"--apply", "--yes"}, kExitSetupWrite,
                "theta3 (XM430-W350, ID 3): writing Return Delay Time = 0 (0 us) to ID 3 at 1000000 bps: the servo refused it "
                "(data limit error)"},
        Refusal{&kProtocol1, "CollisionsWithoutTerminal", {"factory=2", "factory=3"}, {"--apply", "--yes"}, kExitUsage,
                "the servos must be set up one at a time (more than one servo answers as ID 1 at 57600 bps)", "57600,1000000"},
        Refusal{&kProtocol1, "AskWithoutTerminal", {}, {"--apply"}, kExitUsage, "refusing to ask on a standard input that is not a terminal"},
        Refusal{&kProtocol1, "YesWithoutApply", {}, {"--yes"}, kExitUsage, "--yes only goes with --apply"},
        Refusal{&kProtocol1, "BadRates", {}, {}, kExitUsage, "--baud-rates must be rates in bps", "57600,fast"},
        Refusal{&kProtocol1, "BadPingWait", {}, {"--ping-wait-us", "2000000"}, kExitUsage, "--ping-wait-us must be within 0..1000000"},
        Refusal{&kProtocol1, "BadBroadcastSlot", {}, {"--broadcast-slot-us", "1000001"}, kExitUsage, "--broadcast-slot-us must be within 0..1000000"}),
    [](const ::testing::TestParamInfo<Refusal>& info) { return std::string(info.param.arm->name) + "_" + info.param.name; });

}  // namespace
}  // namespace scara::executor
