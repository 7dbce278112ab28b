#pragma once
// Boost.Program_options builds its error messages by replacing placeholders such as
// %canonical_option% in a loop that never ends when the replacement holds the placeholder
// again: `--%canonical_option%` or a config line `%invalid_line%` hangs any tool. Every CLI
// refuses such text before handing it to Program_options, and an empty argument too.
#include <optional>
#include <string>
#include <string_view>

namespace scara {

//! Whether text holds a placeholder: '%', one or more of [a-z_], '%'.
inline bool has_option_placeholder(std::string_view text) {
  for (std::size_t start = text.find('%'); start != std::string_view::npos; start = text.find('%', start + 1)) {
    std::size_t end = start + 1;
    while (end < text.size() && ((text[end] >= 'a' && text[end] <= 'z') || text[end] == '_')) ++end;
    if (end > start + 1 && end < text.size() && text[end] == '%') return true;
  }
  return false;
}

//! The first argument that holds a placeholder, quoted for a message; nothing when none does.
inline std::optional<std::string> placeholder_argument(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i)
    if (has_option_placeholder(argv[i]))
      return "argument " + std::to_string(i) + " holds a %name% sequence, which the option parser cannot report on";
  return std::nullopt;
}

//! The first empty argument (`--log ""`, `--log=`), named for a message: no option's value and no
//! file name may be empty, so none is taken as "not given"; nothing when none is.
inline std::optional<std::string> empty_argument(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg.empty() && i > 1 && std::string_view(argv[i - 1]).starts_with("-"))
      return "argument " + std::to_string(i) + ": " + std::string(argv[i - 1]) + " has an empty value";
    if (arg.empty()) return "argument " + std::to_string(i) + " is empty";
    if (arg.starts_with("--") && arg.ends_with("=")) return "argument " + std::to_string(i) + ": " + std::string(arg) + " has an empty value";
  }
  return std::nullopt;
}

//! What every CLI checks before its option parser sees the arguments: a placeholder, or an empty one.
inline std::optional<std::string> unusable_argument(int argc, const char* const* argv) {
  if (auto problem = placeholder_argument(argc, argv)) return problem;
  return empty_argument(argc, argv);
}

}  // namespace scara
