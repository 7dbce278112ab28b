// The simulated Protocol 2.0 chain without a pty: PING, the control table, modes and motion at
// Profile Velocity, the error numbers, the Alert bit and Shutdown, SYNC_READ order, faults.
#include "executor/sim/protocol2_servo.hpp"

#include <gtest/gtest.h>

namespace scara::executor {
namespace {

using Bytes = std::vector<std::uint8_t>;
using protocol2::ErrorNumber;
using Instruction2 = protocol2::Instruction;

SimServoSpec spec(std::uint8_t id, const char* model, std::int32_t at, bool multi_turn = false) {
  SimServoSpec s;
  s.id = id;
  s.model = robot::find_servo_model(model);
  s.initial_position_tick = at;
  s.multi_turn = multi_turn;
  return s;
}

protocol2::Packet instruction(std::uint8_t id, Instruction2 code, Bytes params) {
  return {id, static_cast<std::uint8_t>(code), 0, std::move(params)};
}

Bytes word_bytes(std::uint16_t v) { return {static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(v >> 8)}; }
Bytes read_params(std::uint16_t address, std::uint16_t length) {
  Bytes p = word_bytes(address);
  for (std::uint8_t b : word_bytes(length)) p.push_back(b);
  return p;
}
Bytes write_params(std::uint16_t address, std::int32_t value, int size) {
  Bytes p = word_bytes(address);
  for (int i = 0; i < size; ++i) p.push_back(static_cast<std::uint8_t>(static_cast<std::uint32_t>(value) >> (8 * i)));
  return p;
}
std::int32_t int32_of(const Bytes& d) {
  return static_cast<std::int32_t>(d[0] | (d[1] << 8) | (d[2] << 16) | (static_cast<std::uint32_t>(d[3]) << 24));
}

std::vector<protocol2::Packet> statuses(const std::vector<SimReply>& replies) {
  protocol2::PacketFramer framer;
  for (const SimReply& r : replies) framer.feed(r.bytes);
  std::vector<protocol2::Packet> out;
  while (auto f = framer.next()) out.push_back(f->packet);
  return out;
}
protocol2::Packet reply(const std::vector<SimReply>& replies) {
  const auto s = statuses(replies);
  EXPECT_EQ(s.size(), 1u);
  return s.at(0);
}

TEST(ServoSim, PingGivesModelAndFirmwareAndReadsUseTheTable) {
  Protocol2SimChain chain({spec(1, "XL430-W250", 0, true), spec(2, "XM430-W350", 2048)});
  const protocol2::Packet ping = reply(chain.execute(instruction(2, Instruction2::ping, {}), 0));
  EXPECT_TRUE(ping.is_status());
  EXPECT_EQ(ping.parameters, (Bytes{0xFC, 0x03, 46})) << "model 1020";
  const protocol2::Packet mode = reply(chain.execute(instruction(1, Instruction2::read, read_params(reg2::kOperatingMode, 1)), 0));
  EXPECT_EQ(mode.parameters, Bytes{reg2::kExtendedPositionMode});
  const protocol2::Packet limit = reply(chain.execute(instruction(2, Instruction2::read, read_params(reg2::kVelocityLimit, 4)), 0));
  EXPECT_EQ(int32_of(limit.parameters), 350);
}

TEST(ServoSim, MovesAtProfileVelocityInExtendedPositionMode) {
  Protocol2SimChain chain({spec(1, "XL430-W250", 0, true)});
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction2::write, write_params(reg2::kTorqueEnable, 1, 1)), 0)).error, 0);
  // Profile Velocity 131 (30 rpm) and Goal Position -8192 (two turns back) in one write.
  Bytes p = write_params(reg2::kProfileVelocity, 131, 4);
  const Bytes goal = write_params(reg2::kGoalPosition, -8192, 4);
  p.insert(p.end(), goal.begin() + 2, goal.end());
  EXPECT_EQ(reply(chain.execute(instruction(1, Instruction2::write, p), 0)).error, 0);
  chain.execute(instruction(1, Instruction2::ping, {}), 1.0);
  // 131 x 0.229 rpm = 30.0 rpm: half a turn a second.
  EXPECT_NEAR(chain.servo(1)->position_tick(), -131 * 0.229 / 60.0 * 4096, 1.0);
  const protocol2::Packet present = reply(chain.execute(instruction(1, Instruction2::read, read_params(reg2::kPresentPosition, 4)), 1.0));
  EXPECT_LT(int32_of(present.parameters), -2000) << "signed in Extended Position mode";
}

TEST(ServoSim, ErrorNumbersForBadWrites) {
  Protocol2SimChain chain({spec(2, "XM430-W350", 2048)});
  const auto write = [&](Bytes p) { return reply(chain.execute(instruction(2, Instruction2::write, std::move(p)), 0)).error; };
  EXPECT_EQ(write(write_params(reg2::kGoalPosition, 5000, 4)), static_cast<std::uint8_t>(ErrorNumber::data_range)) << "Position mode: 0..4095";
  EXPECT_EQ(write(write_params(reg2::kMaxPositionLimit, 3000, 4)), 0);
  EXPECT_EQ(write(write_params(reg2::kGoalPosition, 3500, 4)), static_cast<std::uint8_t>(ErrorNumber::data_limit)) << "beyond Max Position Limit";
  EXPECT_EQ(write(write_params(reg2::kGoalPosition, 100, 2)), static_cast<std::uint8_t>(ErrorNumber::data_length)) << "half an item";
  EXPECT_EQ(write(write_params(reg2::kPresentPosition, 1, 4)), static_cast<std::uint8_t>(ErrorNumber::access)) << "read-only";
  EXPECT_EQ(write(write_params(reg2::kTorqueEnable, 1, 1)), 0);
  EXPECT_EQ(write(write_params(reg2::kOperatingMode, 4, 1)), static_cast<std::uint8_t>(ErrorNumber::access)) << "EEPROM with torque on";
  const protocol2::Packet unknown = reply(chain.execute({2, 0x77, 0, {}}, 0));
  EXPECT_EQ(unknown.error, static_cast<std::uint8_t>(ErrorNumber::instruction));
}

TEST(ServoSim, OverloadRaisesTheAlertAndShutsDownUntilReboot) {
  SimServoSpec s = spec(3, "XM430-W350", 2048);
  s.faults.overload_at_s = 0.5;
  Protocol2SimChain chain({s});
  chain.execute(instruction(3, Instruction2::write, write_params(reg2::kTorqueEnable, 1, 1)), 0);
  const protocol2::Packet after = reply(chain.execute(instruction(3, Instruction2::read, read_params(reg2::kHardwareErrorStatus, 1)), 0.6));
  EXPECT_EQ(after.error, protocol2::kAlertBit);
  EXPECT_EQ(after.parameters, Bytes{reg2::kHardwareOverload});
  EXPECT_FALSE(chain.servo(3)->torque_enabled()) << "Shutdown 52 includes overload";
  EXPECT_EQ(reply(chain.execute(instruction(3, Instruction2::write, write_params(reg2::kTorqueEnable, 1, 1)), 0.7)).error,
            protocol2::kAlertBit | static_cast<std::uint8_t>(ErrorNumber::result_fail));
}

TEST(ServoSim, SyncReadAnswersInListedOrderAndASilentServoHoldsBackTheRest) {
  SimServoSpec silent = spec(2, "XM430-W350", 2048);
  silent.faults.silent_after_s = 1.0;
  Protocol2SimChain chain({spec(1, "XL430-W250", 100, true), silent, spec(3, "XM430-W350", 3000)});
  Bytes p = read_params(reg2::kPresentPosition, 4);
  for (std::uint8_t id : {3, 1, 2}) p.push_back(id);
  const auto before = statuses(chain.execute(instruction(protocol2::kBroadcastId, Instruction2::sync_read, p), 0.5));
  ASSERT_EQ(before.size(), 3u);
  EXPECT_EQ(before[0].id, 3);
  EXPECT_EQ(int32_of(before[0].parameters), 3000);
  EXPECT_EQ(before[1].id, 1);
  Bytes q = read_params(reg2::kPresentPosition, 4);
  for (std::uint8_t id : {1, 2, 3}) q.push_back(id);
  const auto after = statuses(chain.execute(instruction(protocol2::kBroadcastId, Instruction2::sync_read, q), 1.5));
  ASSERT_EQ(after.size(), 1u) << "3 waits for 2's status, which never comes";
  EXPECT_EQ(after[0].id, 1);
}

TEST(ServoSim, ABadCrcIsAnsweredWithTheCrcError) {
  Protocol2SimChain chain({spec(4, "XL430-W250", 2048)});
  const protocol2::Packet r = reply(chain.answer_bad_crc(instruction(4, Instruction2::read, read_params(132, 4)), 0));
  EXPECT_EQ(r.error, static_cast<std::uint8_t>(ErrorNumber::crc));
  EXPECT_TRUE(r.parameters.empty());
  EXPECT_TRUE(chain.answer_bad_crc(instruction(protocol2::kBroadcastId, Instruction2::sync_read, read_params(132, 4)), 0).empty());
}

}  // namespace
}  // namespace scara::executor
