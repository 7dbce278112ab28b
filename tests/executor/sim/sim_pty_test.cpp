// The simulator over a real pty as a host meets it: the Baud Rate and ID registers decide at
// which rate and under which ID the servo answers, a damaged instruction gets the Checksum
// Error bit, and a too-large length byte is given up after the firmware's receive timeout.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "executor/dynamixel/bus.hpp"
#include "executor/dynamixel/control_table.hpp"
#include "executor/sim/pty_sim.hpp"
#include "executor/dynamixel/serial_port.hpp"

namespace scara::executor {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<PtySimulator> start_mx(int bus_bps) {
  SimServoSpec s;
  s.id = 1;
  s.model = robot::find_servo_model("MX-28");
  s.initial_position_tick = 2048;
  PtySimOptions o;
  o.baud_rate = bus_bps;
  auto sim = PtySimulator::start({s}, o);
  if (!sim) throw std::runtime_error(sim.error());
  return std::move(*sim);
}

// Every status packet that arrives within the window.
std::vector<Packet> statuses_within(SerialPort& port, std::chrono::milliseconds window) {
  PacketParser parser;
  std::array<std::uint8_t, 256> buffer{};
  const auto until = MonotonicClock::now() + window;
  while (MonotonicClock::now() < until) {
    const auto n = port.read_some(buffer, until);
    if (!n || *n == 0) break;
    parser.feed(std::span(buffer.data(), *n));
  }
  std::vector<Packet> packets;
  while (auto p = parser.next()) packets.push_back(*p);
  return packets;
}

TEST(SimPty, TheBaudRateRegisterReadsTheRateTheServoTalksAt) {
  for (int bps : {1000000, 57600}) {
    auto sim = start_mx(bps);
    auto port = SerialPort::open(sim->device_path(), bps);
    ASSERT_TRUE(port);
    Bus bus(*port, {bps, 500, 20000});
    auto r = bus.read(1, reg::kBaudRate, 1);
    ASSERT_TRUE(r) << bps;
    EXPECT_EQ(r->data[0], baud_register_for(bps));
    EXPECT_EQ(r->data[0], bps == 1000000 ? 1 : 34);
  }
}

TEST(SimPty, ANewBaudRateIsHeardOnlyAtTheNewRate) {
  auto sim = start_mx(1000000);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  Bus bus(*port, {1000000, 500, 20000});
  const std::uint8_t to_500k = 3;
  ASSERT_TRUE(bus.write(1, reg::kBaudRate, std::span(&to_500k, 1)));
  auto old_rate = bus.ping(1);
  ASSERT_FALSE(old_rate);
  EXPECT_EQ(old_rate.error().kind, BusFailure::Kind::timeout);
  ASSERT_FALSE(configure_raw_8n1(port->fd(), 500000));
  Bus slower(*port, {500000, 500, 20000});
  EXPECT_TRUE(slower.ping(1));
}

TEST(SimPty, AWrittenIdAnswersUnderTheNewId) {
  auto sim = start_mx(1000000);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  Bus bus(*port, {1000000, 500, 20000});
  const std::uint8_t new_id = 7;
  ASSERT_TRUE(bus.write(1, reg::kId, std::span(&new_id, 1))) << "the status comes under the old ID";
  EXPECT_FALSE(bus.ping(1));
  auto r = bus.read(7, reg::kId, 1);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->data[0], 7);
}

TEST(SimPty, ADamagedInstructionIsAnsweredWithTheChecksumBit) {
  auto sim = start_mx(1000000);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  std::vector<std::uint8_t> read = encode_read(1, reg::kPresentPosition, 2);
  read.back() ^= 0x01;
  ASSERT_TRUE(port->write_all(read));
  const std::vector<Packet> got = statuses_within(*port, 100ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 1);
  EXPECT_EQ(got[0].code, kErrorChecksum);
  EXPECT_TRUE(got[0].parameters.empty());
  EXPECT_TRUE(sim->instructions().empty()) << "nothing was executed";
}

TEST(SimPty, ATooLargeLengthByteIsGivenUpAfterTheReceiveTimeout) {
  auto sim = start_mx(1000000);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  // LEN 200 with six bytes sent, then a PING at once: the PING is taken for the packet's body.
  ASSERT_TRUE(port->write_all(std::vector<std::uint8_t>{0xFF, 0xFF, 0x01, 0xC8, 0x03, 0x18}));
  ASSERT_TRUE(port->write_all(encode_ping(1)));
  EXPECT_TRUE(statuses_within(*port, 50ms).empty());
  std::this_thread::sleep_for(std::chrono::duration<double>(InstructionReceiver::kReceiveTimeoutS) + 30ms);
  // The partial packet is dropped: the next PING is answered at once, and the swallowed one never.
  ASSERT_TRUE(port->write_all(encode_ping(1)));
  const std::vector<Packet> got = statuses_within(*port, 400ms);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].code, 0);
  Bus bus(*port, {1000000, 500, 20000});
  const auto start = MonotonicClock::now();
  EXPECT_TRUE(bus.ping(1));
  EXPECT_LT(MonotonicClock::now() - start, 50ms);
}

}  // namespace
}  // namespace scara::executor
