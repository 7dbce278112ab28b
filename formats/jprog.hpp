#pragma once
// JPROG version 1: a sampled program as reviewable, diffable text (specified in formats/JPROG.md).
// The writer is deterministic (C locale, fixed decimals, '\n'); the reader is strict and says
// on which line and why it refused a file, including a checksum or sample-count mismatch.
#include <optional>
#include <string>
#include <string_view>

#include "formats/program.hpp"
#include "base/expected.hpp"

namespace scara::formats {

inline constexpr int kJprogVersion = 1;

//! Why a program could not be written or read.
struct JprogError {
  enum class Kind {
    malformed,  //!< unreadable file or text that is not JPROG v1
    integrity,  //!< well-formed, but truncated or edited: the sample count or SHA-256 disagrees
  };
  std::string source;  //!< file name, or "<string>"
  int line = 0;        //!< 1-based line of the problem; 0 when it is not tied to a line
  std::string message;
  Kind kind = Kind::malformed;

  //! "part.jprog:12: expected 14 fields, found 13"
  std::string describe() const;
};

//! Why `text` cannot be the value of the header line `key text`: a control character, an edge
//! space, invalid UTF-8, or a line over the reader's 4096 bytes; nothing when it can.
std::optional<std::string> header_text_problem(std::string_view key, std::string_view text);

//! The program as JPROG text. Fails (line 0) when the program cannot be represented exactly:
//! segments that do not cover the samples in order, non-finite values, text fields with line
//! breaks or malformed keys.
Expected<std::string, JprogError> write_jprog(const Program& program);

//! Parses JPROG text strictly: every line, key order, field count, number syntax, the sample
//! count and the SHA-256 of the last line. Angles come back in radians.
Expected<Program, JprogError> read_jprog(std::string_view text, const std::string& source = "<string>");

//! Reads and parses a file (read_jprog with the path as source).
Expected<Program, JprogError> load_jprog(const std::string& path);

}  // namespace scara::formats
