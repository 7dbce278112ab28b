#pragma once
// Writing an output file so that it is either complete or untouched: the bytes go to a temporary
// file in the target's folder, are flushed to disk, and the temporary is renamed over the target.
#include <optional>
#include <string>
#include <string_view>

namespace scara::formats {

//! Writes bytes to path atomically. Returns the reason on failure (the target is then unchanged
//! and no temporary file is left behind).
std::optional<std::string> write_file_atomically(const std::string& path, std::string_view bytes);

//! Reads a whole file, or nothing when it cannot be opened or read.
std::optional<std::string> read_file(const std::string& path);

}  // namespace scara::formats
