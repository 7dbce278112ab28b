#pragma once
// What scara-calib's modes share on the command line: parsing with help and errors, and the
// one-line failure on stderr.
#include <boost/program_options/options_description.hpp>
#include <boost/program_options/variables_map.hpp>

#include <optional>
#include <string_view>

namespace scara::compiler {

//! Prints "scara-calib: MESSAGE" to stderr; returns `code`.
int calib_failure(int code, std::string_view message);

//! Parses argv with `options` into vm. The exit code when the command ends here: usage (2)
//! after printing the parser's error, ok (0) after printing `options` then `help_tail` for
//! --help; nothing when it goes on.
std::optional<int> parse_calib_command_line(int argc, char** argv, const boost::program_options::options_description& options,
                                            boost::program_options::variables_map& vm, std::string_view help_tail);

}  // namespace scara::compiler
