#pragma once
// A Linux serial port for the Dynamixel bus: raw 8N1, any baud rate through termios2/BOTHER,
// exclusive open (an advisory flock, which also stops root, and TIOCEXCL), reads bounded by
// CLOCK_MONOTONIC deadlines.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "base/expected.hpp"

namespace scara::executor {

using MonotonicClock = std::chrono::steady_clock;  // CLOCK_MONOTONIC on Linux

//! The fastest rate a Dynamixel bus runs at (MX and X series: 4.5 Mbps).
inline constexpr int kMaxBaudRate = 4500000;

struct SerialError {
  std::string device;
  std::string message;  //!< what failed and errno's text
  std::string describe() const { return device + ": " + message; }
};

class SerialPort {
 public:
  //! Opens the device raw 8N1 at baud_rate bps (custom rates allowed) and claims it exclusively:
  //! refused while another open of it holds the lock, whoever runs it.
  static Expected<SerialPort, SerialError> open(const std::string& device, int baud_rate);

  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  ~SerialPort();

  //! Writes every byte; false on an I/O error, or when the port takes no byte for
  //! kWriteStallLimit (a device that is gone). last_error() says which.
  bool write_all(std::span<const std::uint8_t> bytes);
  //! Reads what is available, waiting until the deadline for at least one byte; 0 on timeout,
  //! nothing on an I/O error or a hang-up (EIO when the adapter is unplugged, the far end of a
  //! pty closed); last_error() says which.
  std::optional<std::size_t> read_some(std::span<std::uint8_t> buffer, MonotonicClock::time_point deadline);
  //! What the last failed write_all or read_some met, e.g. "read: Input/output error".
  const std::string& last_error() const { return last_error_; }

  static constexpr std::chrono::milliseconds kWriteStallLimit{500};

  const std::string& device() const { return device_; }
  int fd() const { return fd_; }

 private:
  SerialPort(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  int fd_ = -1;
  std::string device_;
  std::string last_error_;
};

//! Puts an open terminal into raw 8N1 at baud_rate with termios2 (BOTHER for any rate).
//! Returns errno's text on failure.
std::optional<std::string> configure_raw_8n1(int fd, int baud_rate);

//! The output baud rate a terminal is set to (termios2), if it can be read.
std::optional<int> terminal_baud_rate(int fd);

//! The FTDI latency timer of a tty, in ms, if the device has one.
struct LatencyTimer {
  std::string sysfs_path;  //!< /sys/bus/usb-serial/devices/<tty>/latency_timer
  int milliseconds = 0;
};
//! Reads the latency timer of a device such as /dev/ttyUSB0 (sysfs_root for tests).
std::optional<LatencyTimer> read_latency_timer(const std::string& device,
                                               const std::string& sysfs_root = "/sys/bus/usb-serial/devices");
//! A one-line warning with the fix when the timer is above 1 ms, or nothing.
std::optional<std::string> latency_timer_warning(const LatencyTimer& timer);

}  // namespace scara::executor
