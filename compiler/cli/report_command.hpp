#pragma once
// The command line of `scara-prog report`: loads the inputs, says clearly what is wrong with
// one, writes the page atomically.
#include <boost/program_options/variables_map.hpp>
#include <iosfwd>
#include <optional>
#include <string>

namespace scara::compiler::cli {

struct ReportRequest {
  std::string program;  //!< JPROG path
  std::optional<std::string> robot, against, log, verify;
  std::string output;  //!< HTML path
};

//! Exit codes (base/exit_codes.hpp): 0 ok, 2 usage (no -o, --log without --robot), 3 an input unreadable
//! or malformed, 6 the robot (fingerprint) or the run log (goal ticks) is not the program's, 7 the
//! output could not be written.
int run_report(const ReportRequest& request, std::ostream& err);

//! The same from scara-prog's parsed command line: program, -o, --robot, --against, --log, --verify.
int run_report(const boost::program_options::variables_map& options, std::ostream& err);

}  // namespace scara::compiler::cli
