// The termios2 serial port on a real pty: raw 8N1 at standard and custom rates, exclusive
// open, deadline-bounded reads, the FTDI latency-timer check, and the simulator's wire time.
#include "executor/dynamixel/serial_port.hpp"

#include <asm/termbits.h>
#include <gtest/gtest.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "executor/dynamixel/bus.hpp"
#include "executor/sim/pty_sim.hpp"

namespace scara::executor {
namespace {

std::unique_ptr<PtySimulator> start_sim(int baud, bool wire_time = true) {
  SimServoSpec s;
  s.id = 1;
  s.model = robot::find_servo_model("MX-28");
  s.initial_position_tick = 2048;
  PtySimOptions o;
  o.baud_rate = baud;
  o.model_wire_time = wire_time;
  auto sim = PtySimulator::start({s}, o);
  if (!sim) throw std::runtime_error(sim.error());
  return std::move(*sim);
}

TEST(SerialPort, OpensRaw8N1AtACustomRate) {
  auto sim = start_sim(1000000);
  for (int baud : {57600, 1000000, 250000, 123456}) {
    auto port = SerialPort::open(sim->device_path(), baud);
    ASSERT_TRUE(port) << port.error().describe();
    struct termios2 tio {};
    ASSERT_EQ(ioctl(port->fd(), TCGETS2, &tio), 0);
    EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
    EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB), 0u);
    EXPECT_EQ(tio.c_lflag & (ICANON | ECHO | ISIG), 0u);
    EXPECT_EQ(tio.c_ospeed, static_cast<speed_t>(baud));
  }
}

TEST(SerialPort, OpensExclusively) {
  auto sim = start_sim(1000000);
  auto first = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(first);
  int excl = 0;
  ASSERT_EQ(ioctl(first->fd(), TIOCGEXCL, &excl), 0);
  EXPECT_EQ(excl, 1);
  // Root (CAP_SYS_ADMIN) may open an exclusive tty anyway; the lock refuses it too.
  auto second = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().describe().find("in use by another process"), std::string::npos) << second.error().describe();
}

TEST(SerialPort, TheLockIsReleasedWithThePort) {
  auto sim = start_sim(1000000);
  {
    auto first = SerialPort::open(sim->device_path(), 1000000);
    ASSERT_TRUE(first);
  }
  auto again = SerialPort::open(sim->device_path(), 1000000);
  EXPECT_TRUE(again) << again.error().describe();
}

TEST(SerialPort, MissingDeviceIsAClearError) {
  auto port = SerialPort::open("/dev/does-not-exist-scara", 1000000);
  ASSERT_FALSE(port);
  EXPECT_NE(port.error().describe().find("/dev/does-not-exist-scara: cannot open"), std::string::npos);
}

TEST(SerialPort, ReadTimesOutAtTheDeadline) {
  auto sim = start_sim(1000000);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  std::array<std::uint8_t, 16> buffer{};
  const auto start = MonotonicClock::now();
  EXPECT_EQ(port->read_some(buffer, start + std::chrono::milliseconds(20)), std::optional<std::size_t>(0));
  EXPECT_GE(MonotonicClock::now() - start, std::chrono::milliseconds(20));
}

TEST(SerialPort, LatencyTimerAboveOneMillisecondWarnsWithTheFix) {
  const std::filesystem::path root = std::filesystem::path(::testing::TempDir()) / "usb-serial";
  std::filesystem::create_directories(root / "ttyUSB0");
  std::ofstream(root / "ttyUSB0" / "latency_timer") << "16\n";
  auto timer = read_latency_timer("/dev/ttyUSB0", root.string());
  ASSERT_TRUE(timer);
  EXPECT_EQ(timer->milliseconds, 16);
  auto warning = latency_timer_warning(*timer);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("16 ms"), std::string::npos);
  EXPECT_NE(warning->find("echo 1 | sudo tee " + (root / "ttyUSB0" / "latency_timer").string()), std::string::npos);
  std::ofstream(root / "ttyUSB0" / "latency_timer") << "1\n";
  EXPECT_FALSE(latency_timer_warning(*read_latency_timer("/dev/ttyUSB0", root.string())));
  EXPECT_FALSE(read_latency_timer("/dev/pts/3", root.string())) << "a pty has no latency timer";
}

TEST(SerialPort, SimulatorRepliesNoSoonerThanTheWireAllows) {
  // At 57600 bps a READ of 2 bytes is 8 bytes out and 8 back: 2.78 ms on the wire, plus the
  // servo's return delay of 250 x 2 us. The pty itself is instant, so this is the model.
  auto sim = start_sim(57600);
  sim->with_chain([](Protocol1SimChain& c) { return c.execute({1, 3, {5, 250}}, 0).size(); });
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  Bus bus(*port, {57600, 500, 20000});
  const auto start = MonotonicClock::now();
  auto r = bus.read(1, 36, 2);
  const auto took = std::chrono::duration<double, std::micro>(MonotonicClock::now() - start).count();
  ASSERT_TRUE(r);
  EXPECT_EQ(make_word(r->data[0], r->data[1]), 2048);
  EXPECT_GE(took, wire_time_us(16, 57600) + 500);
  EXPECT_EQ(bus.traffic().bytes_out, 8u);
  EXPECT_EQ(bus.traffic().bytes_in, 8u);
}

TEST(SerialPort, SimulatorIgnoresAPortAtAnotherBaudRate) {
  auto sim = start_sim(1000000);
  auto port = SerialPort::open(sim->device_path(), 57600);
  ASSERT_TRUE(port);
  EXPECT_EQ(terminal_baud_rate(port->fd()), 57600);
  Bus bus(*port, {57600, 0, 5000});
  auto r = bus.ping(1);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, BusFailure::Kind::timeout);
  EXPECT_TRUE(sim->instructions().empty());
}

TEST(SerialPort, SimulatorLogsEveryInstructionWithItsTime) {
  auto sim = start_sim(1000000);
  auto port = SerialPort::open(sim->device_path(), 1000000);
  ASSERT_TRUE(port);
  Bus bus(*port, {1000000, 0, 20000});
  ASSERT_TRUE(bus.ping(1));
  const std::vector<SyncWriteEntry> entries{{1, {0x00, 0x02, 0x64, 0x00}}};
  ASSERT_TRUE(bus.sync_write(30, 4, entries));
  ASSERT_TRUE(bus.read(1, 30, 2));
  const auto log = sim->instructions();
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].packet.code, static_cast<std::uint8_t>(Instruction::ping));
  EXPECT_EQ(log[1].packet.id, kBroadcastId);
  EXPECT_LE(log[0].t_s, log[1].t_s);
  EXPECT_LE(log[1].t_s, log[2].t_s);
  EXPECT_EQ(format_instruction(log[1]).substr(format_instruction(log[1]).find(' ') + 1),
            "id=254 SYNC_WRITE 1E 04 01 00 02 64 00");
  const auto goals = goals_written(log);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].goal_tick, 0x200);
}

}  // namespace
}  // namespace scara::executor
