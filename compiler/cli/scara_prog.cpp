#include "compiler/cli/scara_prog.hpp"

#include <boost/program_options.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "compiler/cli/program_diff.hpp"
#include "compiler/cli/program_info.hpp"
#include "compiler/cli/program_plot.hpp"
#include "compiler/cli/report_command.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "base/number_text.hpp"
#include "formats/program_csv.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"
#include "robot/program_check.hpp"

namespace scara::compiler::cli {

namespace po = boost::program_options;
using scara::concat;

namespace {

constexpr const char* kUsage =
    "usage: scara-prog COMMAND [ARGS]\n"
    "  info P.jprog                      header and summary\n"
    "  check P.jprog --robot R.yaml      checksum, sample count, robot fingerprint, every limit\n"
    "  diff A.jprog B.jprog [--robot R.yaml] [--tol MM] [--tol-deg DEG] [--tol-s S]\n"
    "                                    semantic diff; exit 0 equal, 1 different, 2 error\n"
    "  csv P.jprog [-o FILE.csv]         samples as CSV (stdout without -o)\n"
    "  plot P.jprog -o FILE.svg [--robot R.yaml]\n"
    "                                    joint positions and velocities against the limits\n"
    "  report P.jprog -o REPORT.html [--robot R.yaml] [--against OLD.jprog] [--log RUN.csv] [--verify ERR.csv]\n"
    "                                    one self-contained HTML page for review\n"
    "exit codes: 0 ok, 2 usage, 3 unreadable or malformed input, 6 validation failed, 7 output failed\n";

struct Failure {
  int code;
};

//! An unreadable or malformed file is bad input (3); a truncated or edited one fails
//! `integrity_code` (check: validation).
formats::Program load_program(const std::string& path, std::ostream& err, int integrity_code = kExitBadInput) {
  auto program = formats::load_jprog(path);
  if (!program) {
    err << "scara-prog: " << program.error().describe() << "\n";
    throw Failure{program.error().kind == formats::JprogError::Kind::integrity ? integrity_code : kExitBadInput};
  }
  return std::move(*program);
}

//! The limits drawn or compared are those of `robot`: say so when the program was made for another.
void warn_if_other_robot(const std::string& path, const formats::Program& program, const robot::RobotDescription& robot,
                         std::ostream& err) {
  if (program.header.robot_fingerprint == robot.fingerprint) return;
  err << "scara-prog: warning: " << path << " was made for robot '" << program.header.robot_name << "' (fingerprint "
      << program.header.robot_fingerprint.substr(0, 12) << "...), not for --robot '" << robot.name << "' ("
      << robot.fingerprint.substr(0, 12) << "...)\n";
}

robot::RobotDescription load_robot(const std::string& path, std::ostream& err, int code) {
  auto robot = robot::load_robot_description(path);
  if (!robot) {
    err << "scara-prog: " << robot.error().describe() << "\n";
    throw Failure{code};
  }
  return std::move(*robot);
}

//! Every file the command reads: an output naming any of them is refused before any work.
std::vector<std::string> input_paths(const po::variables_map& vm) {
  std::vector<std::string> inputs;
  for (const char* option : {"program", "other", "robot", "against", "log", "verify"})
    if (vm.count(option)) inputs.push_back(vm[option].as<std::string>());
  return inputs;
}

void write_output(const std::string& path, const std::string& text, std::ostream& out, std::ostream& err) {
  if (path.empty() || path == "-") {
    out << text;
    return;
  }
  if (auto error = formats::write_file_atomically(path, text)) {
    err << "scara-prog: " << *error << "\n";
    throw Failure{kExitOutput};
  }
}

int check(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  const auto path = vm["program"].as<std::string>();
  const auto program = load_program(path, err, kExitValidation);
  const auto robot = load_robot(vm["robot"].as<std::string>(), err, kExitBadInput);
  if (program.header.robot_fingerprint != robot.fingerprint) {
    err << "scara-prog: " << path << ": made for robot '" << program.header.robot_name << "' (fingerprint "
        << program.header.robot_fingerprint << "), not for '" << robot.name << "' (fingerprint "
        << robot.fingerprint << ")\n";
    return kExitValidation;
  }
  if (const auto violation = robot::check_program(robot, program.body)) {
    err << "scara-prog: " << path << ": " << violation->describe() << "\n";
    return kExitValidation;
  }
  out << path << ": ok (" << program.body.samples.size() << " samples, checksum, robot " << robot.name
      << " and every limit)\n";
  return kExitOk;
}

int diff(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  try {
    const auto a = load_program(vm["program"].as<std::string>(), err);
    const auto b = load_program(vm["other"].as<std::string>(), err);
    std::optional<robot::RobotDescription> robot;
    if (vm.count("robot")) {
      robot = load_robot(vm["robot"].as<std::string>(), err, kExitUsage);
      warn_if_other_robot(vm["program"].as<std::string>(), a, *robot, err);
      warn_if_other_robot(vm["other"].as<std::string>(), b, *robot, err);
    }
    const DiffTolerance tol{vm["tol"].as<double>(), vm["tol-deg"].as<double>(), vm["tol-s"].as<double>()};
    if (!(tol.mm >= 0 && tol.deg >= 0 && tol.s >= 0)) {
      err << "scara-prog: tolerances must be >= 0\n";
      return 2;
    }
    const auto d = diff_programs(a, b, robot ? &*robot : nullptr);
    out << diff_text(d, tol);
    return equal_within(d, tol) ? kExitOk : kExitDifferent;
  } catch (const Failure&) {
    return 2;  // diff's documented error status
  }
}

}  // namespace

int run_scara_prog(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    (argc < 2 ? err : out) << kUsage;
    return argc < 2 ? kExitUsage : kExitOk;
  }
  if (auto problem = unusable_argument(argc, argv)) {
    err << "scara-prog: " << *problem << "\n";
    return std::string(argv[1]) == "diff" ? 2 : kExitUsage;
  }
  const std::string command = argv[1];
  po::options_description options("options");
  options.add_options()
      ("help,h", "this help")
      ("program", po::value<std::string>(), "program file (JPROG)")
      ("other", po::value<std::string>(), "second program (diff)")
      ("robot", po::value<std::string>(), "robot description YAML (check: required; plot, diff: optional)")
      ("output,o", po::value<std::string>(), "output file (csv: default stdout; plot: required)")
      ("tol", po::value<double>()->default_value(0.0), "diff: tolerance for tool position and d1, mm")
      ("tol-deg", po::value<double>()->default_value(0.0), "diff: tolerance for revolute joints, deg")
      ("tol-s", po::value<double>()->default_value(0.0), "diff: tolerance for durations, s")
      ("against", po::value<std::string>(), "report: the old program to compare with")
      ("log", po::value<std::string>(), "report: scara-exec --log CSV of a run")
      ("verify", po::value<std::string>(), "report: scara-verify error CSV");
  po::positional_options_description positional;
  positional.add("program", 1).add("other", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc - 1, argv + 1).options(options).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    err << "scara-prog " << command << ": " << e.what() << "\n" << kUsage;
    return command == "diff" ? 2 : kExitUsage;
  }
  if (vm.count("help")) {
    out << kUsage << options;
    return kExitOk;
  }
  const bool two = command == "diff";
  if (!vm.count("program") || (two != (vm.count("other") > 0))) {
    err << "scara-prog " << command << ": expected " << (two ? "two program files" : "one program file") << "\n"
        << kUsage;
    return two ? 2 : kExitUsage;
  }
  if (vm.count("output")) {
    const auto output = vm["output"].as<std::string>();
    std::string problem;
    if (output.empty()) problem = "-o: an empty file name";
    else if (command == "plot" && (output.size() < 4 || output.compare(output.size() - 4, 4, ".svg") != 0))
      problem = concat("-o ", output, ": the plot is SVG, the name must end in .svg");
    else if (auto collision = formats::output_collision(input_paths(vm), {output}))
      problem = *collision;
    if (!problem.empty()) {
      err << "scara-prog " << command << ": " << problem << "\n";
      return kExitUsage;
    }
  }
  try {
    if (command == "info") {
      out << program_info_text(load_program(vm["program"].as<std::string>(), err));
      return kExitOk;
    }
    if (command == "check") {
      if (!vm.count("robot")) {
        err << "scara-prog check: --robot R.yaml is required (the program is checked against that arm)\n";
        return kExitUsage;
      }
      return check(vm, out, err);
    }
    if (command == "diff") return diff(vm, out, err);
    if (command == "csv") {
      const auto program = load_program(vm["program"].as<std::string>(), err);
      write_output(vm.count("output") ? vm["output"].as<std::string>() : "", formats::program_csv(program.body), out, err);
      return kExitOk;
    }
    if (command == "plot") {
      if (!vm.count("output")) {
        err << "scara-prog plot: -o FILE.svg is required\n";
        return kExitUsage;
      }
      const auto path = vm["program"].as<std::string>();
      const auto program = load_program(path, err);
      std::optional<robot::RobotDescription> robot;
      if (vm.count("robot")) {
        robot = load_robot(vm["robot"].as<std::string>(), err, kExitBadInput);
        warn_if_other_robot(path, program, *robot, err);
      }
      const auto slash = path.find_last_of('/');
      const auto title = slash == std::string::npos ? path : path.substr(slash + 1);
      write_output(vm["output"].as<std::string>(), program_plot_svg(program.body, robot ? &*robot : nullptr, title),
                   out, err);
      return kExitOk;
    }
    if (command == "report") return run_report(vm, err);
  } catch (const Failure& f) {
    return f.code;
  }
  err << "scara-prog: unknown command '" << command << "'\n" << kUsage;
  return kExitUsage;
}

}  // namespace scara::compiler::cli
