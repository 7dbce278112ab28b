#include "compiler/cli/report_command.hpp"

#include <ostream>

#include "compiler/cli/report_page.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/sha256.hpp"

namespace scara::compiler::cli {

namespace {

struct Failure {
  int code;
};

//! The file's bytes, or a message and exit 3.
std::string read_input(const std::string& path, std::ostream& err) {
  auto bytes = formats::read_file(path);
  if (!bytes) {
    err << "scara-prog report: cannot read " << path << "\n";
    throw Failure{kExitBadInput};
  }
  return std::move(*bytes);
}

formats::Program parse_program(const std::string& path, const std::string& bytes, std::ostream& err) {
  auto program = formats::read_jprog(bytes, path);
  if (!program) {
    err << "scara-prog report: " << program.error().describe() << "\n";
    throw Failure{kExitBadInput};
  }
  return std::move(*program);
}

template <class Rows, class Parse>
Rows parse_csv(const std::string& path, const std::string& bytes, Parse parse, std::ostream& err) {
  auto rows = parse(bytes, path);
  if (!rows) {
    err << "scara-prog report: " << rows.error().describe() << "\n";
    throw Failure{kExitBadInput};
  }
  return std::move(*rows);
}

}  // namespace

int run_report(const boost::program_options::variables_map& vm, std::ostream& err) {
  if (!vm.count("output")) {
    err << "scara-prog report: -o REPORT.html is required\n";
    return kExitUsage;
  }
  const auto optional = [&vm](const char* key) {
    return vm.count(key) ? std::optional<std::string>(vm[key].as<std::string>()) : std::nullopt;
  };
  return run_report({vm["program"].as<std::string>(), optional("robot"), optional("against"), optional("log"),
                     optional("verify"), vm["output"].as<std::string>()},
                    err);
}

int run_report(const ReportRequest& request, std::ostream& err) {
  if (request.log && !request.robot) {
    err << "scara-prog report: --log needs --robot R.yaml (the log holds servo ticks)\n";
    return kExitUsage;
  }
  try {
    ReportInputs in;
    const auto file = [&](const std::string& path, const std::string& bytes) {
      return ReportFile{path, sha256_hex(bytes)};
    };
    const auto program_bytes = read_input(request.program, err);
    const auto program = parse_program(request.program, program_bytes, err);
    in.program = &program;
    in.sources.program = file(request.program, program_bytes);

    std::optional<robot::RobotDescription> robot;
    if (request.robot) {
      const auto bytes = read_input(*request.robot, err);
      auto loaded = robot::parse_robot_description(bytes, *request.robot);
      if (!loaded) {
        err << "scara-prog report: " << loaded.error().describe() << "\n";
        return kExitBadInput;
      }
      robot = std::move(*loaded);
      if (program.header.robot_fingerprint != robot->fingerprint) {
        err << "scara-prog report: " << request.program << ": made for robot '" << program.header.robot_name
            << "' (fingerprint " << program.header.robot_fingerprint << "), not for '" << robot->name
            << "' (fingerprint " << robot->fingerprint << ")\n";
        return kExitValidation;
      }
      in.robot = &*robot;
      in.sources.robot = file(*request.robot, bytes);
    }
    std::optional<formats::Program> against;
    if (request.against) {
      const auto bytes = read_input(*request.against, err);
      against = parse_program(*request.against, bytes, err);
      in.against = &*against;
      in.sources.against = file(*request.against, bytes);
    }
    std::optional<std::vector<RunLogRow>> log;
    if (request.log) {
      const auto bytes = read_input(*request.log, err);
      log = parse_csv<std::vector<RunLogRow>>(*request.log, bytes, parse_run_log, err);
      if (const auto mismatch = check_log_against_program(*log, program.body, *request.log)) {
        err << "scara-prog report: " << mismatch->describe() << "\n";
        return kExitValidation;
      }
      in.log = &*log;
      in.sources.log = file(*request.log, bytes);
    }
    std::optional<std::vector<VerifyRow>> verify;
    if (request.verify) {
      const auto bytes = read_input(*request.verify, err);
      verify = parse_csv<std::vector<VerifyRow>>(*request.verify, bytes, parse_verify_csv, err);
      in.verify = &*verify;
      in.sources.verify = file(*request.verify, bytes);
    }
    if (auto error = formats::write_file_atomically(request.output, review_report_html(in))) {
      err << "scara-prog report: " << *error << "\n";
      return kExitOutput;
    }
    return kExitOk;
  } catch (const Failure& f) {
    return f.code;
  }
}

}  // namespace scara::compiler::cli
