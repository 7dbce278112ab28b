// scara-exec's command line: the run of a program, or `setup`.
#include "executor/cli/scara_exec.hpp"

#include <boost/program_options.hpp>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <memory>
#include <optional>
#include <csignal>
#include <cstdio>
#include <ostream>
#include <vector>

#include "executor/run/executor.hpp"
#include "executor/run/preflight.hpp"
#include "executor/sim/pty_sim.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "executor/setup/setup_cli.hpp"
#include "executor/sim/sim_faults.hpp"
#include "formats/atomic_file.hpp"
#include "base/out_of_memory.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"

namespace po = boost::program_options;
using namespace scara;

namespace {

// The first SIGINT/SIGTERM/SIGHUP stops streaming (hold, lift the pen); a second one stops the
// lift. SIGHUP is a dropped ssh session: it must not kill the process with the pen down.
std::atomic<bool> g_stop{false};
std::atomic<bool> g_abort_lift{false};
static_assert(std::atomic<bool>::is_always_lock_free);
void on_signal(int) {
  if (g_stop.exchange(true)) g_abort_lift = true;
}

const char* kUsage =
    "usage: scara-exec PART.jprog --robot R.yaml (--port DEV | --sim) [options]\n"
    "       scara-exec setup --robot R.yaml --port DEV [--apply [--yes]]   (see scara-exec setup --help)\n"
    "  --baud BPS            bus rate (default: the robot description's)\n"
    "  --log FILE.csv        one row per cycle, flushed as it goes\n"
    "  --from-sample N       resume an aborted program at rest sample N (approached pen up)\n"
    "  --dry-run             checks, schedule and bus budget; no bus\n"
    "  --approach-fraction F fraction of the joint limits for approach and lift, 0.01..1 (default 0.25)\n"
    "  --turnaround-us N     USB/OS latency allowed per reply (default 3000)\n"
    "  --failed-reads N      consecutive unanswered or corrupt reads of a servo that stop (default 3)\n"
    "  --max-stall-ms N      longest host stall or whole-bus silence ridden through (default 250)\n"
    "  --realtime-priority P SCHED_FIFO priority of the streaming thread (default 50, 0: none)\n"
    "  --sim                 run against the servo simulator in-process (on a pty)\n"
    "  --sim-fault KIND=ID[:VALUE]  inject a simulator fault (see scara-sim --help)\n"
    "Exit codes: 0 done, 3 bad input, 6 program invalid or not for this robot, 10 pre-flight refused,\n"
    "11 servo silent, 12 corrupt replies, 13 servo error bit, 14 following error,\n"
    "15 interrupted (SIGINT, SIGTERM or SIGHUP: controlled stop), 16 the host or the serial link stalled\n"
    "longer than --max-stall-ms.\n";

// A sample number in plain decimal digits (boost reads "-1" as a huge unsigned number).
std::optional<std::size_t> parse_sample_index(const std::string& text) {
  std::size_t n = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty() || text[0] == '+') return std::nullopt;
  return n;
}

int jprog_exit_code(const formats::JprogError& e) {
  return e.kind == formats::JprogError::Kind::integrity ? kExitValidation : kExitBadInput;
}

// `setup --sim`: the description's servos on the in-process simulator, rewired at each prompt.
class SetupSimulator final : public executor::SimulatedChain {
 public:
  explicit SetupSimulator(std::unique_ptr<executor::PtySimulator> sim) : sim_(std::move(sim)) {}
  std::string device() const override { return sim_->device_path(); }
  void connect(std::optional<std::size_t> only_joint) override {
    std::vector<std::size_t> servos;
    for (std::size_t k = 0; k < robot::kJointCount; ++k)
      if (!only_joint || *only_joint == k) servos.push_back(k);
    sim_->connect_only(servos);
  }

 private:
  std::unique_ptr<executor::PtySimulator> sim_;
};

Expected<std::unique_ptr<executor::SimulatedChain>, std::string> start_setup_simulator(const robot::RobotDescription& robot,
                                                                                     bool factory) {
  std::vector<executor::SimServoSpec> servos = executor::sim_servos_for(robot);
  for (executor::SimServoSpec& s : servos) s.factory_default = factory;
  executor::PtySimOptions options;
  options.baud_rate = robot.bus.baud_rate;
  auto started = executor::PtySimulator::start(servos, options);
  if (!started) return Unexpected(started.error());
  return std::unique_ptr<executor::SimulatedChain>(std::make_unique<SetupSimulator>(std::move(*started)));
}

}  // namespace

int scara::executor::run_scara_exec(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (argc > 1 && std::string_view(argv[1]) == "setup")
    return executor::run_setup_command(argc - 1, argv + 1, out, err, start_setup_simulator);
  std::string program_path, robot_path, port_path;
  long long baud = 0;
  std::string from_sample_text;
  double max_stall_ms = 250;
  executor::ExecuteOptions options;
  std::vector<std::string> sim_faults;
  po::options_description desc("options");
  desc.add_options()("help,h", "usage")("program", po::value(&program_path), "JPROG file")(
      "robot", po::value(&robot_path), "robot description")("port", po::value(&port_path), "serial device")(
      "baud", po::value(&baud), "bps")("log", po::value(&options.log_path), "CSV log")(
      "from-sample", po::value(&from_sample_text), "resume sample")("dry-run", "no bus")(
      "approach-fraction", po::value(&options.approach_fraction), "fraction")(
      "turnaround-us", po::value(&options.turnaround_us), "us")("sim", "simulator")(
      "failed-reads", po::value(&options.silent_reads_limit), "reads")(
      "max-stall-ms", po::value(&max_stall_ms), "ms")(
      "realtime-priority", po::value(&options.realtime_priority)->default_value(50), "SCHED_FIFO")(
      "sim-fault", po::value(&sim_faults)->composing(), "fault");
  po::positional_options_description positional;
  positional.add("program", 1);
  po::variables_map vm;
  if (auto problem = unusable_argument(argc, argv)) {
    err << "scara-exec: " << *problem << "\n";
    return kExitUsage;
  }
  try {
    po::store(po::command_line_parser(argc, argv).options(desc).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    err << "scara-exec: " << e.what() << "\n" << kUsage;
    return kExitUsage;
  }
  if (vm.count("help")) {
    out << kUsage;
    return kExitOk;
  }
  const bool dry = vm.count("dry-run") > 0;
  const bool sim = vm.count("sim") > 0;
  if (program_path.empty() || robot_path.empty() || (!dry && sim == !port_path.empty())) {
    err << "scara-exec: need PART.jprog, --robot and exactly one of --port or --sim\n" << kUsage;
    return kExitUsage;
  }
  if (!sim && !sim_faults.empty()) {
    err << "scara-exec: --sim-fault needs --sim (a real bus has no simulated faults)\n";
    return kExitUsage;
  }
  if (vm.count("baud") && (baud < 1 || baud > executor::kMaxBaudRate)) {
    err << "scara-exec: --baud must be within 1.." << executor::kMaxBaudRate << " bps\n";
    return kExitUsage;
  }
  if (vm.count("from-sample")) {
    const auto n = parse_sample_index(from_sample_text);
    if (!n) {
      err << "scara-exec: --from-sample must be a sample number (0, 1, 2, ...), not '" << from_sample_text << "'\n";
      return kExitUsage;
    }
    options.from_sample = *n;
  }
  options.corrupt_reads_limit = options.silent_reads_limit;
  if (options.silent_reads_limit < 1 || options.turnaround_us < 0) {
    err << "scara-exec: --failed-reads must be at least 1 and --turnaround-us not negative\n";
    return kExitUsage;
  }
  if (!(max_stall_ms >= 1 && max_stall_ms <= 10000)) {
    err << "scara-exec: --max-stall-ms must be within [1, 10000]\n";
    return kExitUsage;
  }
  options.max_stall_s = max_stall_ms * 1e-3;
  if (!(options.approach_fraction >= executor::kMinApproachFraction && options.approach_fraction <= 1)) {
    err << "scara-exec: --approach-fraction must be within [" << executor::kMinApproachFraction << ", 1]\n";
    return kExitUsage;
  }
  if (options.log_path == "-") {
    err << "scara-exec: --log -: the log is a file (standard output carries the progress); name one\n";
    return kExitUsage;
  }
  if (auto collision = formats::output_collision({program_path, robot_path, port_path}, {options.log_path})) {
    err << "scara-exec: --log " << *collision << "\n";
    return kExitUsage;
  }
  auto robot = robot::load_robot_description(robot_path);
  if (!robot) {
    err << "scara-exec: " << robot.error().describe() << "\n";
    return kExitBadInput;
  }
  if (baud > 0) robot->bus.baud_rate = static_cast<int>(baud);
  auto program = formats::load_jprog(program_path);
  if (!program) {
    err << "scara-exec: " << program.error().describe() << "\n";
    return jprog_exit_code(program.error());
  }

  if (dry) {
    std::string report;
    const executor::ExecuteOutcome outcome = executor::dry_run(*robot, *program, options, robot->bus.baud_rate, report);
    out << report;
    if (outcome.failure) err << "scara-exec: " << outcome.reason << "\n";
    return exit_code(outcome);
  }

  // A program for another robot, or past its limits, is refused before a simulator or a bus starts.
  if (auto failure = executor::check_program_for_robot(
          *robot, *program, options.from_sample, executor::ReplyTiming{robot->bus.baud_rate, 0, options.turnaround_us})) {
    err << "scara-exec: " << failure->message << "\n";
    return exit_code(failure->kind);
  }

  std::unique_ptr<executor::PtySimulator> simulator;
  if (sim) {
    std::vector<executor::SimServoSpec> servos = executor::sim_servos_for(*robot);
    for (const std::string& f : sim_faults)
      if (auto e = executor::apply_sim_fault(servos, f)) {
        err << "scara-exec: --sim-fault: " << *e << "\n";
        return kExitUsage;
      }
    executor::PtySimOptions sim_options;
    sim_options.baud_rate = robot->bus.baud_rate;
    sim_options.realtime_priority = options.realtime_priority > 0 ? options.realtime_priority + 1 : 0;
    auto started = executor::PtySimulator::start(servos, sim_options);
    if (!started) {
      err << "scara-exec: simulator: " << started.error() << "\n";
      return kExitBadInput;  // like a port that cannot be opened (e.g. no file descriptor left)
    }
    simulator = std::move(*started);
    port_path = simulator->device_path();
    err << "scara-exec: simulator on " << port_path << "\n";
  } else if (auto timer = executor::read_latency_timer(port_path)) {
    if (auto warning = executor::latency_timer_warning(*timer)) err << "scara-exec: " << *warning << "\n";
  }

  auto port = executor::SerialPort::open(port_path, robot->bus.baud_rate);
  if (!port) {
    err << "scara-exec: " << port.error().describe() << "\n";
    return kExitBadInput;
  }
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGHUP, &action, nullptr);
  // A dead reader of stdout (`| tee` killed) must not kill the stream: writes then fail with
  // EPIPE and the progress display falls silent.
  std::signal(SIGPIPE, SIG_IGN);
  options.stop_requested = &g_stop;
  options.abort_lift = &g_abort_lift;
  options.progress = stdout;
  options.progress_is_terminal = isatty(STDOUT_FILENO) != 0;

  if (options.realtime_priority > 0 && mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    err << "scara-exec: note: memory not locked (mlockall failed); page faults may delay cycles\n";
  const executor::ExecuteOutcome outcome = executor::execute_program(*port, *robot, *program, options);
  if (const auto failed = simulator ? simulator->failure() : std::nullopt) {
    err << "scara-exec: " << outcome.reason << "\nscara-exec: the simulator stopped: " << *failed << "\n";
    return failed->starts_with("out of memory") ? kExitBadInput : kExitInternal;
  }
  if (!outcome.note.empty()) err << "scara-exec: note: " << outcome.note << "\n";
  out << outcome.summary;
  out.flush();
  if (outcome.failure) err << "scara-exec: " << outcome.reason << "\n";
  if (!out && !outcome.failure) {
    err << "scara-exec: the summary could not be written to stdout (the run itself finished)\n";
    return kExitOutput;
  }
  return exit_code(outcome);
}
