#include "compiler/cli/scara_calib_options.hpp"

#include <boost/program_options/parsers.hpp>

#include <ostream>

#include "base/exit_codes.hpp"

namespace po = boost::program_options;

namespace scara::compiler {

int calib_failure(std::ostream& err, int code, std::string_view message) {
  err << "scara-calib: " << message << "\n";
  return code;
}

std::optional<int> parse_calib_command_line(std::ostream& out, std::ostream& err, int argc, const char* const* argv, const po::options_description& options,
                                            po::variables_map& vm, std::string_view help_tail) {
  try {
    po::store(po::command_line_parser(argc, argv).options(options).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    return calib_failure(err, kExitUsage, e.what());
  }
  if (vm.count("help")) {
    out << options << help_tail;
    return kExitOk;
  }
  return std::nullopt;
}

}  // namespace scara::compiler
