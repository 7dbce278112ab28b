#pragma once
// The servo chain served on a pseudo-terminal (openpty), as scara-sim and `scara-exec --sim`
// run it, in the protocol its servos' models speak. A pty moves bytes instantly, so the server models the bus itself: an instruction
// occupies the wire for 10 bits per byte at the configured baud, the servo waits its Return
// Delay Time, and its reply is written when its last byte would have arrived.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <type_traits>
#include <variant>
#include <vector>

#include "executor/dynamixel/protocol1.hpp"
#include "executor/sim/protocol1_servo.hpp"
#include "executor/sim/protocol2_servo.hpp"
#include "base/expected.hpp"

namespace scara::executor {

//! One instruction as the simulated bus received it.
struct LoggedInstruction {
  double t_s = 0;  //!< since the simulator started, CLOCK_MONOTONIC: when it was read from the pty
  Packet packet;   //!< code = the instruction; Protocol 2.0 parameters as sent (16-bit addresses)
  robot::Protocol protocol = robot::Protocol::v1;
  //! When the servos act on it: after the bus is free and its last byte is on the wire. A fault
  //! that starts at a time (silent=ID:FROM_S) is judged at this time, not at t_s.
  double acted_t_s = 0;
};

//! One goal position a servo was told, decoded from WRITE or SYNC_WRITE.
struct LoggedGoal {
  double t_s = 0;
  std::uint8_t id = 0;
  std::int32_t goal_tick = 0;  //!< signed for multi-turn servos
};
//! Every goal written, in arrival order.
std::vector<LoggedGoal> goals_written(const std::vector<LoggedInstruction>& log);
//! Whether any instruction wrote address (a WRITE or SYNC_WRITE covering it; the address is
//! the protocol's: reg:: for 1.0 logs, reg2:: for 2.0 ones).
bool wrote_address(const std::vector<LoggedInstruction>& log, std::uint16_t address);
//! "0.012345 id=254 SYNC_WRITE 1E 04 01 ..."
std::string format_instruction(const LoggedInstruction& entry);

struct PtySimOptions {
  int baud_rate = 1000000;
  bool model_wire_time = true;   //!< delay replies by wire time and return delay
  std::uint64_t seed = 1;        //!< for dropped and corrupted replies
  std::string log_path;          //!< text log of every instruction, empty for none
  int realtime_priority = 0;     //!< SCHED_FIFO priority of the serving thread, 0 for none
};

class PtySimulator {
 public:
  //! Opens a pty and starts serving on a thread.
  static Expected<std::unique_ptr<PtySimulator>, std::string> start(std::vector<SimServoSpec> servos,
                                                                    const PtySimOptions& options);
  ~PtySimulator();
  PtySimulator(const PtySimulator&) = delete;
  PtySimulator& operator=(const PtySimulator&) = delete;

  //! The device to open, e.g. /dev/pts/7.
  const std::string& device_path() const { return device_path_; }
  void stop();
  //! A copy of the instruction log so far.
  std::vector<LoggedInstruction> instructions() const;
  //! Runs f on the chain under the server's lock (to inspect servo state): f takes the chain of
  //! the servos' protocol, a Protocol1SimChain or a Protocol2SimChain.
  template <class F>
  auto with_chain(F&& f) {
    std::lock_guard lock(chain_mutex_);
    if constexpr (std::is_invocable_v<F&, Protocol1SimChain&>) return f(std::get<Protocol1SimChain>(chain_));
    else return f(std::get<Protocol2SimChain>(chain_));
  }
  //! Every servo's shaft position at t_s, in ticks, in chain order (either protocol).
  std::vector<double> position_ticks(double t_s);
  //! Plugs the servos at these chain indices into the bus and every other one out (either protocol).
  void connect_only(std::span<const std::size_t> servos);
  //! Seconds since start on the simulator's clock.
  double now_s() const;
  //! Why the serving thread ended early (out of memory): its servos then fall silent.
  std::optional<std::string> failure() const;

 private:
  PtySimulator(std::vector<SimServoSpec> servos, const PtySimOptions& options);
  void serve();
  //! The serving loop for a chain and the framing its servos use.
  template <class Chain, class Receiver>
  void serve_chain(Chain& chain, Receiver receiver);

  PtySimOptions options_;
  std::variant<Protocol1SimChain, Protocol2SimChain> chain_;  //!< in the servos' protocol
  int master_fd_ = -1;
  int slave_fd_ = -1;
  std::string device_path_;
  std::FILE* log_file_ = nullptr;
  std::atomic<bool> stop_{false};
  std::atomic<const char*> failure_{nullptr};  //!< a fixed text: nothing to allocate when memory has run out
  std::thread thread_;
  mutable std::mutex log_mutex_;
  std::mutex chain_mutex_;
  std::vector<LoggedInstruction> log_;
  std::int64_t start_ns_ = 0;
};

}  // namespace scara::executor
