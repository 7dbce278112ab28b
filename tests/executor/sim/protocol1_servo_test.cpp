// The simulated servo chain without a pty: control tables, status return level, motion,
// multi-turn, error bits and faults, all driven by explicit times.
#include "executor/sim/protocol1_servo.hpp"

#include <gtest/gtest.h>

#include "executor/dynamixel/control_table.hpp"

namespace scara::executor {
namespace {

using Bytes = std::vector<std::uint8_t>;

SimServoSpec spec(std::uint8_t id, const char* model, std::int32_t at, bool multi_turn = false) {
  SimServoSpec s;
  s.id = id;
  s.model = robot::find_servo_model(model);
  s.initial_position_tick = at;
  s.multi_turn = multi_turn;
  return s;
}

Packet instruction(std::uint8_t id, Instruction code, Bytes params) {
  return {id, static_cast<std::uint8_t>(code), std::move(params)};
}

// The one status packet a call returns, parsed.
Packet reply(const std::vector<SimReply>& replies) {
  EXPECT_EQ(replies.size(), 1u);
  PacketParser parser;
  parser.feed(replies.at(0).bytes);
  auto p = parser.next();
  EXPECT_TRUE(p);
  return *p;
}

TEST(ServoSim, AnswersPingAndReadsTheControlTable) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512), spec(2, "MX-28", 2048)});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::ping, {}), 0)).code, 0);
  const Packet model = reply(chain.execute(instruction(2, Instruction::read, {reg::kModelNumber, 2}), 0));
  EXPECT_EQ(make_word(model.parameters[0], model.parameters[1]), 29);
  const Packet limits = reply(chain.execute(instruction(1, Instruction::read, {reg::kCwAngleLimit, 4}), 0));
  EXPECT_EQ(limits.parameters, (Bytes{0, 0, 0xFF, 0x03}));
  EXPECT_TRUE(chain.execute(instruction(9, Instruction::ping, {}), 0).empty()) << "no servo 9";
}

TEST(ServoSim, ReadOnlyAndUnknownAddressesRefuseWrites) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512)});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kPresentPosition, 0, 0}), 0)).code, kErrorRange);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kModelNumber, 1}), 0)).code, kErrorRange);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kMultiTurnOffset, 0, 0}), 0)).code, kErrorRange)
      << "AX-12A has no Multi Turn Offset";
  // EEPROM locked: the write is refused until power-off.
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kLock, 1}), 0)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kReturnDelayTime, 0}), 0)).code, kErrorRange);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::ping, {0x00}), 0)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, static_cast<Instruction>(0x7F), {}), 0)).code,
            kErrorInstruction);
}

TEST(ServoSim, StatusReturnLevelDecidesWhoAnswers) {
  Protocol1SimChain chain({spec(1, "MX-28", 2048)});
  chain.execute(instruction(1, Instruction::write, {reg::kStatusReturnLevel, 1}), 0);
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::write, {reg::kLed, 1}), 0).empty());
  EXPECT_EQ(chain.execute(instruction(1, Instruction::read, {reg::kLed, 1}), 0).size(), 1u);
  chain.execute(instruction(1, Instruction::write, {reg::kStatusReturnLevel, 0}), 0);
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::read, {reg::kLed, 1}), 0).empty());
  EXPECT_EQ(chain.execute(instruction(1, Instruction::ping, {}), 0).size(), 1u) << "PING is always answered";
}

TEST(ServoSim, MovesAtMovingSpeedCappedAtNoLoadSpeed) {
  Protocol1SimChain chain({spec(1, "MX-28", 1000)});
  chain.execute(instruction(1, Instruction::write, {reg::kTorqueEnable, 1}), 0);
  // 100 units = 11.4 rpm = 778.24 ticks/s on an MX-28.
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, low_byte(3000), high_byte(3000), 100, 0}), 0);
  chain.servo(1)->advance(0.5);
  EXPECT_NEAR(chain.servo(1)->position_tick(), 1000 + 0.5 * 11.4 / 60 * 4096, 1e-6);
  // 1023 units would be 117 rpm; the servo stops at its 55 rpm no-load speed.
  chain.execute(instruction(1, Instruction::write, {reg::kMovingSpeed, 0xFF, 0x03}), 0.5);
  const double before = chain.servo(1)->position_tick();
  chain.servo(1)->advance(0.6);
  EXPECT_NEAR(chain.servo(1)->position_tick() - before, 0.1 * 55.0 / 60 * 4096, 1e-6);
  chain.servo(1)->advance(5.0);
  EXPECT_DOUBLE_EQ(chain.servo(1)->position_tick(), 3000);
}

TEST(ServoSim, TorqueOffDoesNotMove) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512)});
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, 0, 3, 0, 0}), 0);
  chain.servo(1)->advance(2.0);
  EXPECT_DOUBLE_EQ(chain.servo(1)->position_tick(), 512);
}

TEST(ServoSim, MultiTurnTakesSignedGoalsJointModeRaisesAngleLimit) {
  Protocol1SimChain chain({spec(1, "MX-28", 0, true), spec(2, "AX-12A", 512)});
  for (std::uint8_t id : {1, 2}) chain.execute(instruction(id, Instruction::write, {reg::kTorqueEnable, 1}), 0);
  const auto minus = static_cast<std::uint16_t>(static_cast<std::int16_t>(-5000));
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, low_byte(minus), high_byte(minus), 0, 0}), 0);
  chain.servo(1)->advance(10.0);
  EXPECT_DOUBLE_EQ(chain.servo(1)->position_tick(), -5000);
  const Packet present = reply(chain.execute(instruction(1, Instruction::read, {reg::kPresentPosition, 2}), 10.0));
  EXPECT_EQ(static_cast<std::int16_t>(make_word(present.parameters[0], present.parameters[1])), -5000);
  // AX-12A with CW/CCW limits 200..800: a goal of 900 is refused with the angle-limit bit.
  chain.execute(instruction(2, Instruction::write, {reg::kCwAngleLimit, 200, 0, low_byte(800), high_byte(800)}), 0);
  const Packet refused = reply(chain.execute(instruction(2, Instruction::write, {reg::kGoalPosition, low_byte(900), high_byte(900)}), 0));
  EXPECT_EQ(refused.code, kErrorAngleLimit);
  chain.servo(2)->advance(5.0);
  EXPECT_DOUBLE_EQ(chain.servo(2)->position_tick(), 512);
  const Packet over = reply(chain.execute(instruction(2, Instruction::write, {reg::kGoalPosition, 0, 4}), 0));
  EXPECT_EQ(over.code, kErrorRange | kErrorAngleLimit) << "1024 is past an AX-12A's range; the refused 900 still latches";
}

TEST(ServoSim, MultiTurnDividerAndOffsetScaleGoalAndPresentAlike) {
  SimServoSpec s = spec(1, "MX-28", 0, true);
  s.resolution_divider = 4;
  s.multi_turn_offset = 10;
  Protocol1SimChain chain({s});
  chain.execute(instruction(1, Instruction::write, {reg::kTorqueEnable, 1}), 0);
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, low_byte(1010), high_byte(1010), 0, 0}), 0);
  chain.servo(1)->advance(10.0);
  EXPECT_DOUBLE_EQ(chain.servo(1)->position_tick(), 4000) << "the shaft moves 4x as far";
  const Packet present = reply(chain.execute(instruction(1, Instruction::read, {reg::kPresentPosition, 2}), 10.0));
  EXPECT_EQ(make_word(present.parameters[0], present.parameters[1]), 1010) << "and reports the goal it was given";
  const Packet scaling = reply(chain.execute(instruction(1, Instruction::read, {reg::kMultiTurnOffset, 3}), 10.0));
  EXPECT_EQ(scaling.parameters, (Bytes{10, 0, 4}));
}

TEST(ServoSim, SyncWriteReachesEveryListedServoWithoutReply) {
  Protocol1SimChain chain({spec(1, "MX-28", 0), spec(2, "MX-28", 0)});
  const Packet sync{kBroadcastId, static_cast<std::uint8_t>(Instruction::sync_write),
                    {reg::kGoalPosition, 4, 1, 0x00, 0x02, 0x64, 0x00, 2, 0x00, 0x03, 0x64, 0x00}};
  EXPECT_TRUE(chain.execute(sync, 0).empty());
  const Packet g1 = reply(chain.execute(instruction(1, Instruction::read, {reg::kGoalPosition, 2}), 0));
  const Packet g2 = reply(chain.execute(instruction(2, Instruction::read, {reg::kGoalPosition, 2}), 0));
  EXPECT_EQ(make_word(g1.parameters[0], g1.parameters[1]), 0x200);
  EXPECT_EQ(make_word(g2.parameters[0], g2.parameters[1]), 0x300);
}

Packet bulk_read(std::initializer_list<std::uint8_t> ids) {
  Packet p{kBroadcastId, static_cast<std::uint8_t>(Instruction::bulk_read), {0x00}};
  for (std::uint8_t id : ids) p.parameters.insert(p.parameters.end(), {2, id, reg::kPresentPosition});
  return p;
}

std::vector<std::uint8_t> ids_of(const std::vector<SimReply>& replies) {
  std::vector<std::uint8_t> ids;
  for (const SimReply& r : replies) ids.push_back(r.id);
  return ids;
}

TEST(ServoSim, BulkReadAnswersMxServosInListOrder) {
  Protocol1SimChain chain({spec(1, "MX-28", 100), spec(3, "MX-28", 300)});
  EXPECT_EQ(ids_of(chain.execute(bulk_read({3, 1}), 0)), (Bytes{3, 1}));
}

TEST(ServoSim, BulkReadCountsAnIdListedTwiceOnce) {
  Protocol1SimChain chain({spec(1, "MX-28", 100), spec(3, "MX-28", 300)});
  EXPECT_EQ(ids_of(chain.execute(bulk_read({1, 3, 1}), 0)), (Bytes{1, 3}));
  EXPECT_EQ(ids_of(chain.execute(bulk_read({1, 1, 3}), 0)), (Bytes{1, 3}));
}

TEST(ServoSim, BulkReadStallsAfterAServoThatCannotAnswer) {
  // An MX answers after the status of the ID listed before it; an AX-12A never answers
  // BULK_READ, so the MX after it waits for ever.
  SimServoSpec silent = spec(4, "MX-28", 0);
  silent.faults.absent = true;
  Protocol1SimChain chain({spec(1, "MX-28", 100), spec(2, "AX-12A", 200), spec(3, "MX-28", 300), silent});
  EXPECT_EQ(ids_of(chain.execute(bulk_read({3, 2, 1}), 0)), (Bytes{3}));
  EXPECT_EQ(ids_of(chain.execute(bulk_read({2, 1, 3}), 0)), (Bytes{}));
  EXPECT_EQ(ids_of(chain.execute(bulk_read({1, 4, 3}), 0)), (Bytes{1})) << "a silent MX stalls the chain too";
  EXPECT_EQ(ids_of(chain.execute(bulk_read({1, 9, 3}), 0)), (Bytes{1})) << "and an ID nobody has";
}

TEST(ServoSim, ABadChecksumIsAnsweredWithTheChecksumBitByTheServoItNames) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512), spec(2, "MX-28", 2048)});
  const std::vector<SimReply> replies = chain.answer_bad_checksum(instruction(2, Instruction::read, {reg::kPresentPosition, 2}), 0);
  const Packet status = reply(replies);
  EXPECT_EQ(status.id, 2);
  EXPECT_EQ(status.code, kErrorChecksum);
  EXPECT_TRUE(status.parameters.empty()) << "the instruction is not executed";
  EXPECT_TRUE(chain.answer_bad_checksum(instruction(kBroadcastId, Instruction::write, {reg::kLed, 1}), 0).empty());
  EXPECT_TRUE(chain.answer_bad_checksum(instruction(9, Instruction::ping, {}), 0).empty()) << "no servo 9";
  chain.execute(instruction(1, Instruction::write, {reg::kStatusReturnLevel, 1}), 0);
  EXPECT_TRUE(chain.answer_bad_checksum(instruction(1, Instruction::write, {reg::kLed, 1}), 0).empty())
      << "status return level 1 answers no WRITE, not even a damaged one";
  EXPECT_EQ(reply(chain.answer_bad_checksum(instruction(1, Instruction::ping, {}), 0)).code, kErrorChecksum);
  const Packet led = reply(chain.execute(instruction(2, Instruction::read, {reg::kLed, 1}), 0));
  EXPECT_EQ(led.parameters, (Bytes{0}));
}

TEST(ServoSim, GarbledAndRejectingFaultsAnswerWithTheirBits) {
  SimServoSpec garbled = spec(1, "MX-28", 2048);
  garbled.faults.garbled_from_s = 1.0;
  garbled.faults.garbled_count = 1;
  SimServoSpec rejecting = spec(2, "MX-28", 2048);
  rejecting.faults.rejects_from_s = 1.0;
  Protocol1SimChain chain({garbled, rejecting});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kLed, 1}), 0.5)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kLed, 0}), 1.5)).code, kErrorChecksum);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kLed, 1}), 1.6)).parameters, (Bytes{1}))
      << "the garbled WRITE was not executed; the next instruction arrives intact";
  const Packet rejected = reply(chain.execute(instruction(2, Instruction::read, {reg::kLed, 1}), 1.0));
  EXPECT_EQ(rejected.code, kErrorInstruction);
  EXPECT_TRUE(rejected.parameters.empty());
}

std::uint16_t read_word(Protocol1SimChain& chain, std::uint8_t id, std::uint8_t address, double t_s) {
  const Packet p = reply(chain.execute(instruction(id, Instruction::read, {address, 2}), t_s));
  return p.parameters.size() == 2 ? make_word(p.parameters[0], p.parameters[1]) : 0xFFFF;
}

TEST(ServoSim, PresentSpeedAndLoadFollowTheMotionWithTheDirectionBit) {
  SimServoSpec s = spec(1, "MX-28", 1000);
  s.faults.stuck_at_s = 10.0;
  Protocol1SimChain chain({s});
  chain.execute(instruction(1, Instruction::write, {reg::kTorqueEnable, 1}), 0);
  EXPECT_EQ(read_word(chain, 1, reg::kPresentSpeed, 0), 0);
  EXPECT_EQ(read_word(chain, 1, reg::kPresentLoad, 0), 0) << "holding still, unloaded";
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, low_byte(3000), high_byte(3000), 100, 0}), 0);
  EXPECT_EQ(read_word(chain, 1, reg::kPresentSpeed, 0.1), 100) << "CCW (toward higher ticks): bit 10 clear";
  EXPECT_EQ(read_word(chain, 1, reg::kPresentLoad, 0.1), 102) << "free motion: about 10 % of full torque";
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, low_byte(200), high_byte(200), 0xFF, 0x03}), 0.1);
  // Moving Speed 1023 is capped at the no-load speed: 55 rpm / 0.114 rpm per unit = 482 units.
  EXPECT_EQ(read_word(chain, 1, reg::kPresentSpeed, 0.2), 0x400 | 482) << "CW: bit 10 set";
  EXPECT_EQ(read_word(chain, 1, reg::kPresentLoad, 0.2), 0x400 | 102);
  EXPECT_EQ(read_word(chain, 1, reg::kPresentSpeed, 5.0), 0) << "arrived";
  EXPECT_EQ(read_word(chain, 1, reg::kPresentLoad, 5.0), 0);
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, low_byte(4000), high_byte(4000)}), 10.0);
  EXPECT_EQ(read_word(chain, 1, reg::kPresentSpeed, 10.5), 0) << "blocked";
  EXPECT_EQ(read_word(chain, 1, reg::kPresentLoad, 10.5), 1023) << "pushing CCW at its torque limit";
}

TEST(ServoSim, WritingTheIdChangesWhoAnswers) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512)});
  const Packet written = reply(chain.execute(instruction(1, Instruction::write, {reg::kId, 5}), 0));
  EXPECT_EQ(written.id, 1) << "the status goes out under the ID the WRITE was addressed to";
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::ping, {}), 0).empty());
  EXPECT_EQ(reply(chain.execute(instruction(5, Instruction::ping, {}), 0)).id, 5);
}

TEST(ServoSim, WritingTheBaudRateChangesTheRateItHears) {
  SimServoSpec s = spec(1, "MX-28", 2048);
  s.baud_register = 1;
  Protocol1SimChain chain({s});
  EXPECT_EQ(chain.execute(instruction(1, Instruction::ping, {}), 0, 1000000).size(), 1u);
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::ping, {}), 0, 57600).empty()) << "noise at another rate";
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kBaudRate, 3}), 0, 1000000)).code, 0);
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::ping, {}), 0, 1000000).empty()) << "no longer at the old rate";
  EXPECT_EQ(chain.execute(instruction(1, Instruction::ping, {}), 0, 500000).size(), 1u);
  EXPECT_EQ(chain.servo(1)->baud_rate_bps(), 500000);
  chain.execute(instruction(1, Instruction::write, {reg::kBaudRate, 252}), 0, 500000);
  EXPECT_EQ(chain.servo(1)->baud_rate_bps(), 3000000) << "MX: 252 is 3 Mbps";
}

TEST(ServoSim, FactoryResetRestoresIdBaudAndLimits) {
  SimServoSpec s = spec(3, "MX-28", 0, true);
  s.baud_register = 1;
  s.return_delay = 0;
  Protocol1SimChain chain({s});
  EXPECT_EQ(reply(chain.execute(instruction(3, Instruction::factory_reset, {}), 0, 1000000)).id, 3);
  EXPECT_TRUE(chain.execute(instruction(3, Instruction::ping, {}), 0, 57600).empty());
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::ping, {}), 0, 1000000).empty()) << "talks at 57 142 bps now";
  const Packet eeprom = reply(chain.execute(instruction(1, Instruction::read, {reg::kId, 7}), 0, 57600));
  EXPECT_EQ(eeprom.parameters, (Bytes{1, 34, 250, 0, 0, 0xFF, 0x0F})) << "ID 1, baud 34, delay 250, limits 0..4095";
}

TEST(ServoSim, TheMxBaudRegisterReadsTheRateItTalksAt) {
  Protocol1SimChain factory({spec(1, "MX-28", 2048)});
  EXPECT_EQ(factory.servo(1)->baud_rate_bps(), 57143);
  EXPECT_TRUE(factory.servo(1)->hears(57600)) << "0.8 % off: within a UART's tolerance";
  EXPECT_FALSE(factory.servo(1)->hears(1000000));
}

TEST(ServoSim, RegWriteHoldsRegisteredUntilAction) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512)});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::reg_write, {reg::kLed, 1}), 0)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kRegistered, 1}), 0)).parameters, (Bytes{1}));
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kLed, 1}), 0)).parameters, (Bytes{0}));
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::action, {}), 0)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kRegistered, 1}), 0)).parameters, (Bytes{0}));
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kLed, 1}), 0)).parameters, (Bytes{1}));
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::action, {}), 0)).code, kErrorInstruction) << "nothing registered";
}

TEST(ServoSim, PunchExistsOnBothModelsWithItsFactoryValue) {
  Protocol1SimChain chain({spec(1, "AX-12A", 512), spec(2, "MX-28", 2048)});
  EXPECT_EQ(read_word(chain, 1, reg::kPunch, 0), 32);
  EXPECT_EQ(read_word(chain, 2, reg::kPunch, 0), 0);
  EXPECT_EQ(reply(chain.execute(instruction(2, Instruction::write, {reg::kPunch, 64, 0}), 0)).code, 0);
  EXPECT_EQ(read_word(chain, 2, reg::kPunch, 0), 64);
}

TEST(ServoSim, LockHoldsUntilAPowerCycle) {
  Protocol1SimChain chain({spec(1, "MX-28", 2048)});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kReturnDelayTime, 10}), 0)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kLock, 1}), 0)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kLock, 0}), 0)).code, kErrorRange);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kLock, 1}), 0)).parameters, (Bytes{1}));
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kReturnDelayTime, 0}), 0)).code, kErrorRange);
  chain.servo(1)->power_cycle();
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kLock, 1}), 0)).parameters, (Bytes{0}));
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kReturnDelayTime, 1}), 0)).parameters, (Bytes{10}))
      << "EEPROM kept across the power cycle";
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::write, {reg::kReturnDelayTime, 0}), 0)).code, 0);
}

TEST(ServoSim, OutOfRangeWritesRaiseTheRangeBitAndChangeNothing) {
  Protocol1SimChain chain({spec(1, "MX-28", 2048), spec(2, "AX-12A", 512, false)});
  const auto write = [&](std::uint8_t id, Bytes params) {
    return reply(chain.execute(instruction(id, Instruction::write, std::move(params)), 0)).code;
  };
  EXPECT_EQ(write(1, {reg::kMovingSpeed, low_byte(2000), high_byte(2000)}), kErrorRange);
  EXPECT_EQ(read_word(chain, 1, reg::kMovingSpeed, 0), 0);
  EXPECT_EQ(write(1, {reg::kTorqueEnable, 5}), kErrorRange);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::read, {reg::kTorqueEnable, 1}), 0)).parameters, (Bytes{0}));
  EXPECT_EQ(write(1, {reg::kGoalPosition, 0, 1, low_byte(2000), high_byte(2000)}), kErrorRange);
  EXPECT_EQ(read_word(chain, 1, reg::kGoalPosition, 0), 2048) << "the goal in the same write is refused too";
  EXPECT_EQ(write(1, {reg::kStatusReturnLevel, 3}), kErrorRange);
  EXPECT_EQ(write(1, {reg::kResolutionDivider, 0}), kErrorRange);
  EXPECT_EQ(write(2, {reg::kPunch, 10, 0}), kErrorRange) << "AX-12A Punch is 32..1023";
  EXPECT_EQ(write(2, {reg::kCwAngleLimit, 0, 0, 0, 0}), 0);
  EXPECT_EQ(write(2, {reg::kMovingSpeed, low_byte(2000), high_byte(2000)}), 0) << "wheel mode: 1024..2047 turn CW";
}

TEST(ServoSim, ScheduledOverloadShutsDownAndReportsTheBit) {
  SimServoSpec s = spec(1, "MX-28", 0);
  s.faults.overload_at_s = 1.0;
  Protocol1SimChain chain({s});
  chain.execute(instruction(1, Instruction::write, {reg::kTorqueEnable, 1}), 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::ping, {}), 0.5)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::ping, {}), 1.0)).code, kErrorOverload);
  const Packet torque = reply(chain.execute(instruction(1, Instruction::read, {reg::kTorqueLimit, 2}), 1.1));
  EXPECT_EQ(make_word(torque.parameters[0], torque.parameters[1]), 0) << "Shutdown mask 36 includes overload";
  chain.execute(instruction(1, Instruction::write, {reg::kGoalPosition, 0, 8}), 1.1);
  chain.servo(1)->advance(3.0);
  EXPECT_DOUBLE_EQ(chain.servo(1)->position_tick(), 0);
}

TEST(ServoSim, LowVoltageAndOverheatingShowInEveryStatus) {
  SimServoSpec low = spec(1, "AX-12A", 512);
  low.voltage_dv = 55;
  SimServoSpec hot = spec(2, "AX-12A", 512);
  hot.faults.overheat_at_s = 0.2;
  Protocol1SimChain chain({low, hot});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction::ping, {}), 0)).code, kErrorInputVoltage);
  EXPECT_EQ(reply(chain.execute(instruction(2, Instruction::ping, {}), 0.1)).code, 0);
  EXPECT_EQ(reply(chain.execute(instruction(2, Instruction::ping, {}), 0.3)).code, kErrorOverheating);
  const Packet t = reply(chain.execute(instruction(2, Instruction::read, {reg::kPresentTemperature, 1}), 0.3));
  EXPECT_GT(t.parameters[0], 70);
}

TEST(ServoSim, AbsentSilentDroppedAndCorruptedReplies) {
  SimServoSpec absent = spec(1, "MX-28", 0);
  absent.faults.absent = true;
  SimServoSpec silent = spec(2, "MX-28", 0);
  silent.faults.silent_after_s = 1.0;
  SimServoSpec lossy = spec(3, "MX-28", 0);
  lossy.faults.drop_rate = 0.5;
  SimServoSpec noisy = spec(4, "MX-28", 0);
  noisy.faults.corrupt_rate = 1.0;
  Protocol1SimChain chain({absent, silent, lossy, noisy}, 7);
  EXPECT_TRUE(chain.execute(instruction(1, Instruction::ping, {}), 0).empty());
  EXPECT_EQ(chain.execute(instruction(2, Instruction::ping, {}), 0.9).size(), 1u);
  EXPECT_TRUE(chain.execute(instruction(2, Instruction::ping, {}), 1.0).empty());
  int answered = 0;
  for (int i = 0; i < 400; ++i) answered += static_cast<int>(chain.execute(instruction(3, Instruction::ping, {}), 0).size());
  EXPECT_GT(answered, 140);
  EXPECT_LT(answered, 260);
  PacketParser parser;
  for (int i = 0; i < 20; ++i) parser.feed(chain.execute(instruction(4, Instruction::ping, {}), 0).at(0).bytes);
  int valid = 0;
  while (parser.next()) ++valid;
  EXPECT_LT(valid, 20) << "a damaged byte breaks the checksum (or the header)";
}

}  // namespace
}  // namespace scara::executor
