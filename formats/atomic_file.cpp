#include "formats/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "base/number_text.hpp"

namespace scara::formats {

namespace {

// The temporary files being written, for the stop signals' handler: a slot is free (0), being
// filled or emptied (1), or names a temporary file (2). More writes at once than slots go unlisted.
constexpr std::size_t kTemporarySlots = 64;
struct TemporarySlot {
  std::atomic<int> state{0};
  std::array<char, PATH_MAX> path{};
};
std::array<TemporarySlot, kTemporarySlots> g_temporaries;
static_assert(std::atomic<int>::is_always_lock_free);

void remove_temporaries_and_end(int signal_number) {
  for (TemporarySlot& slot : g_temporaries)
    if (slot.state.load() == 2) ::unlink(slot.path.data());
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);  // delivered, with its default action, when this handler returns
}

// Lists a temporary file while it exists; stop signals are blocked from its creation to its listing.
class ListedTemporary {
 public:
  //! mkstemp of name (its XXXXXX replaced), listed; fd() < 0 when mkstemp failed.
  explicit ListedTemporary(std::vector<char>& name) {
    sigset_t stops, previous;
    sigemptyset(&stops);
    for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&stops, s);
    pthread_sigmask(SIG_BLOCK, &stops, &previous);
    fd_ = ::mkstemp(name.data());
    if (fd_ >= 0 && name.size() <= PATH_MAX) {
      for (TemporarySlot& slot : g_temporaries) {
        int expected = 0;
        if (!slot.state.compare_exchange_strong(expected, 1)) continue;
        std::copy(name.begin(), name.end(), slot.path.begin());
        slot.state = 2;
        slot_ = &slot;
        break;
      }
    }
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  }
  ListedTemporary(const ListedTemporary&) = delete;
  ListedTemporary& operator=(const ListedTemporary&) = delete;
  //! Unlisted once renamed or removed.
  ~ListedTemporary() {
    if (!slot_) return;
    slot_->state = 1;
    slot_->path[0] = '\0';
    slot_->state = 0;
  }
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
  TemporarySlot* slot_ = nullptr;
};

std::optional<std::string> write_all(int fd, std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const auto n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::string(std::strerror(errno));
    if (n == 0) return std::string("nothing written");
    written += static_cast<std::size_t>(n);
  }
  return std::nullopt;
}

//! Character devices and FIFOs are streams, not files: written through, never replaced.
std::optional<std::string> write_through(const std::string& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return concat(path, ": cannot open: ", std::strerror(errno));
  auto error = write_all(fd, bytes);
  if (::close(fd) != 0 && !error) error = std::string(std::strerror(errno));
  if (error) return concat(path, ": cannot write: ", *error);
  return std::nullopt;
}

//! Gives the temporary the replaced file's owner (where allowed) and mode.
void copy_owner(int fd, const struct stat& old) {
  if (::fchown(fd, old.st_uid, old.st_gid) != 0) (void)!::fchown(fd, static_cast<uid_t>(-1), old.st_gid);
}

std::optional<std::string> replace_regular(const std::string& path, const struct stat* old, std::string_view bytes) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) return concat(path, ": not a file name");
  const auto folder = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  std::string pattern = (folder / concat(".", target.filename().string(), ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const ListedTemporary listed(name);
  const int fd = listed.fd();
  if (fd < 0) return concat(path, ": cannot create a temporary file in ", folder.string(), ": ", std::strerror(errno));
  const std::string temp(name.data());
  const auto give_up = [&](std::string_view what, std::string_view why) {
    const std::string reason = concat(path, ": ", what, ": ", why);
    ::close(fd);
    ::unlink(temp.c_str());
    return reason;
  };
  if (auto error = write_all(fd, bytes)) return give_up("cannot write", *error);
  mode_t mode = 0;
  if (old) {
    copy_owner(fd, *old);
    mode = old->st_mode & 07777;
  } else {
    // mkstemp creates 0600; a new file gets the usual permissions (umask applies).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(fd, mode) != 0) return give_up("cannot set permissions", std::strerror(errno));
  if (::fsync(fd) != 0) return give_up("cannot flush", std::strerror(errno));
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
  const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    (void)::fsync(dir);  // the rename itself on disk; a folder that cannot be synced is not an error
    ::close(dir);
  }
  return std::nullopt;
}

}  // namespace

void guard_outputs(StopSignals stops) {
  ::signal(SIGXFSZ, SIG_IGN);
  if (stops == StopSignals::tool_handles_them) return;
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_end;
  sigemptyset(&action.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, s);
  for (int s : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction previous {};
    // A signal ignored by the parent (nohup, a background job's SIGINT) stays ignored.
    if (::sigaction(s, nullptr, &previous) == 0 && previous.sa_handler == SIG_IGN) continue;
    ::sigaction(s, &action, nullptr);
  }
}

std::optional<std::string> write_file_atomically(const std::string& path, std::string_view bytes) {
  if (path.empty()) return std::string("an empty output file name");
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) return concat(path, ": ", std::strerror(errno));
    struct stat link{};
    if (::lstat(path.c_str(), &link) == 0) return concat(path, ": a symbolic link to nothing; not replaced");
    return replace_regular(path, nullptr, bytes);
  }
  if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return write_through(path, bytes);
  if (S_ISDIR(st.st_mode)) return concat(path, ": is a folder");
  if (!S_ISREG(st.st_mode)) return concat(path, ": not a regular file, a character device or a FIFO; not replaced");
  // No write bit for anyone marks a file kept, even from root, whom access() lets write anything.
  if ((st.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0) return concat(path, ": is read-only (no write permission); not replaced");
  if (::access(path.c_str(), W_OK) != 0) return concat(path, ": is read-only (", std::strerror(errno), "); not replaced");
  // A symbolic link is followed: the file it names is replaced, the link stays.
  char resolved[PATH_MAX];
  struct stat link{};
  if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode)) {
    if (::realpath(path.c_str(), resolved) == nullptr) return concat(path, ": cannot resolve the link: ", std::strerror(errno));
    return replace_regular(resolved, &st, bytes);
  }
  return replace_regular(path, &st, bytes);
}

std::optional<std::string> read_file(const std::string& path, std::size_t limit) {
  if (unreadable_reason(path)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  // Appended chunk by chunk: out of memory throws std::bad_alloc (a stream's << would swallow it
  // and hand back a truncated file as if whole).
  const std::size_t most = limit == std::string::npos ? limit : limit + 1;
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (text.size() < most && in) {
    in.read(chunk.data(), static_cast<std::streamsize>(std::min(chunk.size(), most - text.size())));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) return std::nullopt;
  return text;
}

std::optional<std::string> unreadable_reason(const std::string& path) {
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) return std::string(std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return std::string("is a folder, not a file");
  if (::access(path.c_str(), R_OK) != 0) return std::string(std::strerror(errno));
  return std::nullopt;
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa{}, sb{};
  const bool a_exists = ::stat(a.c_str(), &sa) == 0;
  const bool b_exists = ::stat(b.c_str(), &sb) == 0;
  if (a_exists && b_exists) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  if (a_exists != b_exists) return false;
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(std::filesystem::absolute(a, ea), ea);
  const auto cb = std::filesystem::weakly_canonical(std::filesystem::absolute(b, eb), eb);
  return !ea && !eb && ca == cb;
}

std::optional<std::string> output_collision(const std::vector<std::string>& inputs,
                                            const std::vector<std::string>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const std::string& out = outputs[i];
    struct stat st{};
    if (out.empty() || out == "-" || (::stat(out.c_str(), &st) == 0 && S_ISCHR(st.st_mode))) continue;
    for (const auto& in : inputs)
      if (!in.empty() && in != "-" && same_file(in, out))
        return concat(out, ": the output is also the input ", in, "; refusing to overwrite it");
    for (std::size_t j = 0; j < i; ++j)
      if (same_file(outputs[j], out)) return concat(out, ": named for two outputs (also ", outputs[j], ")");
  }
  return std::nullopt;
}

std::optional<std::string> flush_output(std::ostream& out, std::string_view what) {
  out.flush();
  if (out) return std::nullopt;
  return concat("cannot write ", what, " (disk full, or the reader went away)");
}

}  // namespace scara::formats
