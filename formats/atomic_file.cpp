#include "formats/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "formats/number_text.hpp"

namespace scara::formats {

std::optional<std::string> write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) return concat(path, ": not a file name");
  const auto folder = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  std::string pattern = (folder / concat(".", target.filename().string(), ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return concat(path, ": cannot create a temporary file in ", folder.string(), ": ", std::strerror(errno));
  const std::string temp(name.data());
  const auto give_up = [&](std::string_view what) {
    const std::string reason = concat(path, ": ", what, ": ", std::strerror(errno));
    ::close(fd);
    ::unlink(temp.c_str());
    return reason;
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const auto n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return give_up("cannot write");
    written += static_cast<std::size_t>(n);
  }
  // mkstemp creates 0600; give the file the usual permissions (umask applies).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  if (::fchmod(fd, 0666 & ~mask) != 0) return give_up("cannot set permissions");
  if (::fsync(fd) != 0) return give_up("cannot flush");
  if (::close(fd) != 0) {
    const std::string reason = concat(path, ": cannot close: ", std::strerror(errno));
    ::unlink(temp.c_str());
    return reason;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = concat(path, ": cannot rename the temporary file: ", std::strerror(errno));
    ::unlink(temp.c_str());
    return reason;
  }
  return std::nullopt;
}

std::optional<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return buffer.str();
}

}  // namespace scara::formats
