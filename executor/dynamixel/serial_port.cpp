#include "executor/dynamixel/serial_port.hpp"

#include <asm/termbits.h>  // termios2, BOTHER (glibc's <termios.h> has no custom rates)
#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

namespace scara::executor {

std::optional<std::string> configure_raw_8n1(int fd, int baud_rate) {
  struct termios2 tio {};
  if (ioctl(fd, TCGETS2, &tio) != 0) return std::string("TCGETS2: ") + std::strerror(errno);
  tio.c_iflag &= ~static_cast<tcflag_t>(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL | IXON | IXOFF | IXANY);
  tio.c_oflag &= ~static_cast<tcflag_t>(OPOST);
  tio.c_lflag &= ~static_cast<tcflag_t>(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS | CBAUD | (CBAUD << IBSHIFT));
  tio.c_cflag |= CS8 | CREAD | CLOCAL | BOTHER | (BOTHER << IBSHIFT);
  tio.c_ispeed = static_cast<speed_t>(baud_rate);
  tio.c_ospeed = static_cast<speed_t>(baud_rate);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (ioctl(fd, TCSETS2, &tio) != 0) return std::string("TCSETS2: ") + std::strerror(errno);
  return std::nullopt;
}

std::optional<int> terminal_baud_rate(int fd) {
  struct termios2 tio {};
  if (ioctl(fd, TCGETS2, &tio) != 0) return std::nullopt;
  return static_cast<int>(tio.c_ospeed);
}

Expected<SerialPort, SerialError> SerialPort::open(const std::string& device, int baud_rate) {
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Unexpected(SerialError{device, std::string("cannot open: ") + std::strerror(errno)});
  // TIOCEXCL keeps other users off, but not root: the advisory lock is what a second scara-exec
  // (any user) meets. Both are taken before a byte goes out.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd);
    return Unexpected(SerialError{device, e == EWOULDBLOCK ? std::string("in use by another process (it holds the port's lock); "
                                                                         "one program at a time on a bus")
                                                           : std::string("cannot lock (flock): ") + std::strerror(e)});
  }
  if (ioctl(fd, TIOCEXCL) != 0) {
    const int e = errno;
    ::close(fd);
    return Unexpected(SerialError{device, std::string("cannot claim exclusively (TIOCEXCL): ") + std::strerror(e)});
  }
  if (auto failure = configure_raw_8n1(fd, baud_rate)) {
    ::close(fd);
    return Unexpected(SerialError{device, "cannot set raw 8N1 at " + std::to_string(baud_rate) + " bps: " + *failure});
  }
  ioctl(fd, TCFLSH, TCIOFLUSH);
  return SerialPort(fd, device);
}

SerialPort::SerialPort(SerialPort&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), device_(std::move(other.device_)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    device_ = std::move(other.device_);
  }
  return *this;
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) {
    ioctl(fd_, TIOCNXCL);
    ::close(fd_);
  }
}

bool SerialPort::write_all(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  auto give_up_at = MonotonicClock::now() + kWriteStallLimit;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      give_up_at = MonotonicClock::now() + kWriteStallLimit;
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      if (MonotonicClock::now() >= give_up_at) {
        last_error_ = "write: the port took no byte for " + std::to_string(kWriteStallLimit.count()) + " ms";
        return false;
      }
      pollfd p{fd_, POLLOUT, 0};
      ::poll(&p, 1, 10);
    } else {
      last_error_ = std::string("write: ") + (n < 0 ? std::strerror(errno) : "no byte written");
      return false;
    }
  }
  return true;
}

std::optional<std::size_t> SerialPort::read_some(std::span<std::uint8_t> buffer, MonotonicClock::time_point deadline) {
  bool hung_up = false;  // poll said POLLHUP with POLLIN: a read of 0 bytes then is the hang-up, not "no data yet"
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n < 0 && errno != EAGAIN && errno != EINTR) {
      last_error_ = std::string("read: ") + std::strerror(errno);
      return std::nullopt;
    }
    if (n == 0 && hung_up) {
      last_error_ = "read: the port hung up (device gone)";
      return std::nullopt;
    }
    const auto now = MonotonicClock::now();
    if (now >= deadline) return std::size_t{0};
    const auto wait = std::chrono::duration_cast<std::chrono::microseconds>(deadline - now);
    const timespec ts{static_cast<time_t>(wait.count() / 1000000), static_cast<long>(wait.count() % 1000000) * 1000};
    pollfd p{fd_, POLLIN, 0};
    // A hung-up tty reads 0 bytes at once, forever: without this it would pass for a silent servo.
    if (::ppoll(&p, 1, &ts, nullptr) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL))) {
      if (p.revents & POLLIN) {
        hung_up = true;  // what is still buffered comes first
        continue;
      }
      last_error_ = "read: the port hung up (device gone)";
      return std::nullopt;
    }
  }
}

std::optional<LatencyTimer> read_latency_timer(const std::string& device, const std::string& sysfs_root) {
  const std::size_t slash = device.find_last_of('/');
  const std::string tty = slash == std::string::npos ? device : device.substr(slash + 1);
  LatencyTimer timer{sysfs_root + "/" + tty + "/latency_timer", 0};
  std::ifstream in(timer.sysfs_path);
  if (!(in >> timer.milliseconds)) return std::nullopt;
  return timer;
}

std::optional<std::string> latency_timer_warning(const LatencyTimer& timer) {
  if (timer.milliseconds <= 1) return std::nullopt;
  return "warning: FTDI latency timer is " + std::to_string(timer.milliseconds) +
         " ms (every reply waits that long); fix: echo 1 | sudo tee " + timer.sysfs_path;
}

}  // namespace scara::executor
