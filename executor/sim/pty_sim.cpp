#include "executor/sim/pty_sim.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "executor/dynamixel/control_table.hpp"
#include "executor/run/realtime.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "base/number_text.hpp"
#include "base/out_of_memory.hpp"

namespace scara::executor {

namespace {

// The sim log's time stamp: seconds since the start, to the microsecond.
std::string log_time(double t_s) { return scara::format_fixed(t_s, 6); }

// A Protocol 2.0 parameter word.
std::uint16_t word_at(const std::vector<std::uint8_t>& p, std::size_t at) { return make_word(p[at], p[at + 1]); }

// Calls f(id, address, data) for every write an instruction makes, in either protocol.
template <class F>
void for_each_write(const LoggedInstruction& e, F&& f) {
  const std::vector<std::uint8_t>& p = e.packet.parameters;
  const auto code = static_cast<Instruction>(e.packet.code);
  const bool v2 = e.protocol == robot::Protocol::v2;
  const std::size_t address_bytes = v2 ? 2 : 1;
  if ((code == Instruction::write || code == Instruction::reg_write) && p.size() > address_bytes) {
    f(e.packet.id, v2 ? word_at(p, 0) : p[0], std::span(p).subspan(address_bytes));
  } else if (code == Instruction::sync_write && e.packet.id == kBroadcastId && p.size() >= 2 * address_bytes) {
    const std::uint16_t address = v2 ? word_at(p, 0) : p[0];
    const std::size_t length = v2 ? word_at(p, 2) : p[1];
    for (std::size_t at = 2 * address_bytes; at + 1 + length <= p.size(); at += 1 + length)
      f(p[at], address, std::span(p).subspan(at + 1, length));
  }
}

}  // namespace

std::vector<LoggedGoal> goals_written(const std::vector<LoggedInstruction>& log) {
  std::vector<LoggedGoal> goals;
  for (const LoggedInstruction& e : log) {
    if (static_cast<Instruction>(e.packet.code) == Instruction::reg_write) continue;  // not a goal until ACTION
    const bool v2 = e.protocol == robot::Protocol::v2;
    const std::size_t goal_address = v2 ? reg2::kGoalPosition : reg::kGoalPosition;
    const std::size_t goal_bytes = v2 ? 4 : 2;
    for_each_write(e, [&](std::uint8_t id, std::uint16_t address, std::span<const std::uint8_t> data) {
      if (address > goal_address || address + data.size() < goal_address + goal_bytes) return;
      const std::size_t at = goal_address - address;
      const std::int32_t goal = v2 ? int32_le(data, at) : static_cast<std::int16_t>(make_word(data[at], data[at + 1]));
      goals.push_back({e.t_s, id, goal});
    });
  }
  return goals;
}

bool wrote_address(const std::vector<LoggedInstruction>& log, std::uint16_t address) {
  bool wrote = false;
  for (const LoggedInstruction& e : log)
    for_each_write(e, [&](std::uint8_t, std::uint16_t start, std::span<const std::uint8_t> data) {
      if (start <= address && address < start + data.size()) wrote = true;
    });
  return wrote;
}

std::string format_instruction(const LoggedInstruction& entry) {
  constexpr std::string_view kHexDigits = "0123456789ABCDEF";
  std::string line = scara::concat(log_time(entry.t_s), " id=", std::to_string(entry.packet.id), " ",
                                     entry.protocol == robot::Protocol::v2 ? protocol2::instruction_name(entry.packet.code)
                                                                           : instruction_name(entry.packet.code));
  for (std::uint8_t b : entry.packet.parameters) {
    line += ' ';
    line += kHexDigits[b >> 4];
    line += kHexDigits[b & 0xF];
  }
  return line;
}

namespace {

std::variant<Protocol1SimChain, Protocol2SimChain> chain_of(std::vector<SimServoSpec> servos, std::uint64_t seed) {
  if (!servos.empty() && servos.front().model->protocol == robot::Protocol::v2)
    return std::variant<Protocol1SimChain, Protocol2SimChain>(std::in_place_type<Protocol2SimChain>, std::move(servos), seed);
  return std::variant<Protocol1SimChain, Protocol2SimChain>(std::in_place_type<Protocol1SimChain>, std::move(servos), seed);
}

}  // namespace

PtySimulator::PtySimulator(std::vector<SimServoSpec> servos, const PtySimOptions& options)
    : options_(options), chain_(chain_of(std::move(servos), options.seed)) {}

void PtySimulator::connect_only(std::span<const std::size_t> servos) {
  std::lock_guard lock(chain_mutex_);
  const auto plug = [&](auto& chain) {
    for (std::size_t k = 0; k < chain.size(); ++k)
      chain[k].set_connected(std::find(servos.begin(), servos.end(), k) != servos.end());
  };
  std::visit([&](auto& chain) { plug(chain.servos()); }, chain_);
}

std::vector<double> PtySimulator::position_ticks(double t_s) {
  std::lock_guard lock(chain_mutex_);
  std::vector<double> ticks;
  const auto collect = [&](auto& servos) {
    for (auto& s : servos) {
      s.advance(t_s);
      ticks.push_back(s.position_tick());
    }
  };
  std::visit([&](auto& chain) { collect(chain.servos()); }, chain_);
  return ticks;
}

Expected<std::unique_ptr<PtySimulator>, std::string> PtySimulator::start(std::vector<SimServoSpec> servos,
                                                                         const PtySimOptions& options) {
  // The chain talks at the bus's rate unless a servo is set otherwise: its Baud Rate register says so.
  for (SimServoSpec& s : servos)
    if (!s.baud_register && !s.factory_default) s.baud_register = baud_register_for(options.baud_rate, *s.model);
  std::unique_ptr<PtySimulator> sim(new PtySimulator(std::move(servos), options));
  termios raw{};
  cfmakeraw(&raw);
  char name[128] = {};
  if (openpty(&sim->master_fd_, &sim->slave_fd_, name, &raw, nullptr) != 0)
    return Unexpected(std::string("openpty failed: ") + std::strerror(errno));
  fcntl(sim->master_fd_, F_SETFD, FD_CLOEXEC);
  fcntl(sim->slave_fd_, F_SETFD, FD_CLOEXEC);
  sim->device_path_ = name;
  if (!options.log_path.empty()) {
    sim->log_file_ = std::fopen(options.log_path.c_str(), "w");
    if (!sim->log_file_) return Unexpected("cannot write " + options.log_path + ": " + std::strerror(errno));
  }
  sim->start_ns_ = monotonic_ns();
  sim->thread_ = std::thread([s = sim.get()] { s->serve(); });
  return sim;
}

PtySimulator::~PtySimulator() {
  stop();
  if (master_fd_ >= 0) ::close(master_fd_);
  if (slave_fd_ >= 0) ::close(slave_fd_);
  if (log_file_) std::fclose(log_file_);
}

void PtySimulator::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

double PtySimulator::now_s() const { return static_cast<double>(monotonic_ns() - start_ns_) * 1e-9; }

std::vector<LoggedInstruction> PtySimulator::instructions() const {
  std::lock_guard lock(log_mutex_);
  return log_;
}

namespace {

bool frame_ok(const InstructionReceiver::Frame& f) { return f.checksum_ok; }
bool frame_ok(const protocol2::PacketFramer::Frame& f) { return f.crc_ok; }
std::size_t packet_wire_size(const Packet& p) { return p.wire_size(); }
std::size_t packet_wire_size(const protocol2::Packet& p) { return protocol2::encode_packet(p).size(); }
LoggedInstruction logged(double t_s, const Packet& p) { return {t_s, p, robot::Protocol::v1}; }
LoggedInstruction logged(double t_s, const protocol2::Packet& p) {
  return {t_s, Packet{p.id, p.instruction, p.parameters}, robot::Protocol::v2};
}
std::vector<SimReply> answer(Protocol1SimChain& chain, const InstructionReceiver::Frame& f, double t_s, int bps) {
  return f.checksum_ok ? chain.execute(f.packet, t_s, bps) : chain.answer_bad_checksum(f.packet, t_s, bps);
}
std::vector<SimReply> answer(Protocol2SimChain& chain, const protocol2::PacketFramer::Frame& f, double t_s, int bps) {
  return f.crc_ok ? chain.execute(f.packet, t_s, bps) : chain.answer_bad_crc(f.packet, t_s, bps);
}

}  // namespace

void PtySimulator::serve() {
  try {
    std::visit(
        [&](auto& chain) {
          if constexpr (std::is_same_v<std::decay_t<decltype(chain)>, Protocol1SimChain>) serve_chain(chain, InstructionReceiver{});
          else serve_chain(chain, protocol2::PacketFramer(protocol2::PacketFramer::Mode::consume));
        },
        chain_);
  } catch (const std::exception& e) {
    bool out_of_memory = true;  // when even the classification cannot allocate
    try {
      out_of_memory = scara::out_of_memory(e).has_value();
    } catch (const std::exception&) {
    }
    failure_ = out_of_memory ? "out of memory: the simulator's thread could not go on" : "internal error in the simulator's thread";
  }
}

std::optional<std::string> PtySimulator::failure() const {
  const char* failure = failure_.load();
  if (!failure) return std::nullopt;
  return std::string(failure);
}

template <class Chain, class Receiver>
void PtySimulator::serve_chain(Chain& chain, Receiver receiver) {
  const RealtimeScope realtime(options_.realtime_priority);
  std::int64_t bus_free_ns = 0;
  std::array<std::uint8_t, 512> buffer{};
  // Bytes take the time of the rate the host's side of the line is set to (the servos that
  // hear them talk at about that rate).
  const auto wire_ns = [&](std::size_t bytes, int line_bps) -> std::int64_t {
    return options_.model_wire_time ? std::llround(wire_time_us(bytes, line_bps) * 1000.0) : 0;
  };
  std::vector<std::array<double, 2>> babble_windows;
  std::vector<std::array<double, 2>> stall_windows, backlog_windows;
  {
    std::lock_guard lock(chain_mutex_);
    for (const auto& s : chain.servos()) {
      if (s.spec().faults.babble_s) babble_windows.push_back(*s.spec().faults.babble_s);
      if (s.spec().faults.stall_s) stall_windows.push_back(*s.spec().faults.stall_s);
      if (s.spec().faults.backlog_s) backlog_windows.push_back(*s.spec().faults.backlog_s);
    }
  }
  // In a stall the servos answer on time but the host's side holds the replies (its tty worker
  // or USB stack not running); they are delivered in order when it ends.
  const auto in_window = [&](const std::vector<std::array<double, 2>>& windows) {
    const double t_s = now_s();
    for (const auto& w : windows)
      if (t_s >= w[0] && t_s < w[1]) return true;
    return false;
  };
  const auto stalled_now = [&] { return in_window(stall_windows); };
  // In a backlog the host's writes wait in its USB stack (here: in the pty, unread), then reach
  // the servos at once, each goal late by up to the whole window.
  const auto backlogged_now = [&] { return in_window(backlog_windows); };
  std::vector<std::uint8_t> held;
  const auto write_out = [&](std::span<const std::uint8_t> bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t w = ::write(master_fd_, bytes.data() + done, bytes.size() - done);
      if (w <= 0) break;
      done += static_cast<std::size_t>(w);
    }
  };
  const std::array<std::uint8_t, 4096> garbage = [] {
    std::array<std::uint8_t, 4096> g{};
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = static_cast<std::uint8_t>(0x11 * (i % 15));  // never 0xFF
    return g;
  }();
  const auto babbling_now = [&] {
    const double t_s = now_s();
    for (const auto& w : babble_windows)
      if (t_s >= w[0] && t_s < w[1]) return true;
    return false;
  };
  while (!stop_) {
    if (backlogged_now()) {
      ::usleep(200);
      continue;
    }
    if (!held.empty() && !stalled_now()) {
      write_out(held);
      held.clear();
    }
    const bool babbling = babbling_now();
    pollfd p{master_fd_, static_cast<short>(POLLIN | (babbling ? POLLOUT : 0)), 0};
    if (::poll(&p, 1, babbling || !held.empty() ? 1 : 20) <= 0) continue;
    if (babbling && (p.revents & POLLOUT)) {
      // Non-blocking: with nobody reading the port a blocking write would never return (nor stop()).
      const int flags = fcntl(master_fd_, F_GETFL);
      fcntl(master_fd_, F_SETFL, flags | O_NONBLOCK);
      const ssize_t w = ::write(master_fd_, garbage.data(), garbage.size());
      fcntl(master_fd_, F_SETFL, flags);
      if (w < 0 && !(p.revents & POLLIN)) continue;
    }
    if (!(p.revents & POLLIN)) continue;
    const ssize_t n = ::read(master_fd_, buffer.data(), buffer.size());
    if (n <= 0) continue;
    receiver.feed(std::span(buffer.data(), static_cast<std::size_t>(n)), now_s());
    while (auto frame = receiver.next()) {
      const auto* packet = &frame->packet;
      const std::int64_t received_ns = monotonic_ns();
      // A servo at another baud rate sees noise, not packets.
      const int line_bps = terminal_baud_rate(slave_fd_).value_or(options_.baud_rate);
      bool heard = false;
      {
        std::lock_guard lock(chain_mutex_);
        heard = chain.anyone_hears(line_bps);
      }
      if (!heard || !frame_ok(*frame)) {
        if (log_file_) {
          const double t_s = static_cast<double>(received_ns - start_ns_) * 1e-9;
          const std::string line =
              heard ? scara::concat(log_time(t_s), " bad checksum: ", format_instruction(logged(t_s, *packet)), "\n")
                    : scara::concat(log_time(t_s), " ignored: the port is at ", std::to_string(line_bps), " bps, no servo is\n");
          std::fputs(line.c_str(), log_file_);
          std::fflush(log_file_);
        }
        if (!heard) continue;
      }
      std::int64_t t_ns = std::max(received_ns, bus_free_ns) + wire_ns(packet_wire_size(*packet), line_bps);
      if (frame_ok(*frame)) {
        LoggedInstruction entry = logged(static_cast<double>(received_ns - start_ns_) * 1e-9, *packet);
        entry.acted_t_s = static_cast<double>(t_ns - start_ns_) * 1e-9;
        if (log_file_) {
          std::fputs((format_instruction(entry) + "\n").c_str(), log_file_);
          std::fflush(log_file_);
        }
        std::lock_guard lock(log_mutex_);
        log_.push_back(entry);
      }
      std::vector<SimReply> replies;
      {
        std::lock_guard lock(chain_mutex_);
        const double t_s = static_cast<double>(t_ns - start_ns_) * 1e-9;
        replies = answer(chain, *frame, t_s, line_bps);
      }
      for (std::size_t i = 0; i < replies.size(); ++i) {
        const int delay_us = options_.model_wire_time ? replies[i].return_delay_us : 0;
        t_ns += static_cast<std::int64_t>(delay_us) * 1000 + wire_ns(replies[i].bytes.size(), line_bps);
        sleep_until_ns(t_ns);
        if (babbling_now()) continue;  // the garbage jams the bus: no reply gets through
        if (stalled_now() || !held.empty()) held.insert(held.end(), replies[i].bytes.begin(), replies[i].bytes.end());
        else write_out(replies[i].bytes);
      }
      bus_free_ns = t_ns;
    }
  }
}

}  // namespace scara::executor
