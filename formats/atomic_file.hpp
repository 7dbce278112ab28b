#pragma once
// Writing an output so that it never destroys anything. A regular file (or a new one) is written
// atomically: the bytes go to a temporary file in the target's folder, are flushed to disk, get the
// existing file's mode (and owner where allowed), and the temporary is renamed over the target. A
// character device or FIFO (/dev/null, /dev/stdout, a pipe) is written through, never replaced. A
// symbolic link is followed, so the link itself stays. Anything else (a folder, a block device, a
// socket, a file we may not write or that grants no one write permission, even when run as root)
// is refused.
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace scara::formats {

//! How a tool's SIGINT, SIGTERM and SIGHUP are taken by guard_outputs.
enum class StopSignals {
  remove_temporaries,  //!< the atomic writer's temporary files are removed, then the signal ends the process
  tool_handles_them,   //!< left to the tool (scara-exec's controlled stop, scara-sim's)
};

//! Every tool's first call. SIGXFSZ is ignored, so a write past `ulimit -f` fails (EFBIG) and is
//! reported like a full disk instead of killing the process; with remove_temporaries, a stop
//! signal during write_file_atomically leaves no temporary file behind.
void guard_outputs(StopSignals stops = StopSignals::remove_temporaries);

//! Writes bytes to path as described above. Returns the reason on failure (the target is then
//! unchanged and no temporary file is left behind).
std::optional<std::string> write_file_atomically(const std::string& path, std::string_view bytes);

//! Reads a whole file, or nothing when it cannot be opened or read (a folder cannot). With a
//! limit, reading stops after limit + 1 bytes, so a caller sees a file (or /dev/zero) is too large.
std::optional<std::string> read_file(const std::string& path, std::size_t limit = std::string::npos);

//! Why path cannot be read as an input file ("no such file", "is a folder", ...), or nothing.
std::optional<std::string> unreadable_reason(const std::string& path);

//! True when a and b name the same file: the same device and inode when both exist, else the same
//! absolute path once '.', '..' and symbolic links of the existing part are resolved.
bool same_file(const std::string& a, const std::string& b);

//! The reason when an output would overwrite an input or another output ("-", the standard
//! output, is skipped; so are character devices such as /dev/null, which are written through).
std::optional<std::string> output_collision(const std::vector<std::string>& inputs,
                                            const std::vector<std::string>& outputs);

//! Flushes a stream the tool has written its output to; the reason when a write failed (a full
//! disk, a closed pipe, /dev/full).
std::optional<std::string> flush_output(std::ostream& out, std::string_view what = "the standard output");

}  // namespace scara::formats
