#pragma once
// What scara-calib's modes share on the command line: parsing with help and errors, and the
// one-line failure on stderr.
#include <boost/program_options/options_description.hpp>
#include <boost/program_options/variables_map.hpp>

#include <optional>
#include <ostream>
#include <string_view>

namespace scara::compiler {

//! Prints "scara-calib: MESSAGE" to err; returns `code`.
int calib_failure(std::ostream& err, int code, std::string_view message);

//! Parses argv with `options` into vm. The exit code when the command ends here: usage (2)
//! after printing the parser's error to err, ok (0) after printing `options` then `help_tail` to
//! out for --help; nothing when it goes on.
std::optional<int> parse_calib_command_line(std::ostream& out, std::ostream& err, int argc, const char* const* argv, const boost::program_options::options_description& options,
                                            boost::program_options::variables_map& vm, std::string_view help_tail);

}  // namespace scara::compiler
