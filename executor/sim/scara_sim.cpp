// scara-sim's command line.
#include "executor/sim/scara_sim.hpp"

#include <boost/program_options.hpp>

#include <csignal>
#include <ostream>
#include <thread>

#include "executor/sim/pty_sim.hpp"
#include "executor/dynamixel/serial_port.hpp"
#include "executor/sim/sim_faults.hpp"
#include "formats/atomic_file.hpp"
#include "base/out_of_memory.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"

namespace po = boost::program_options;
using namespace scara;

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::string usage() {
  return "usage: scara-sim --robot R.yaml [--log FILE] [--baud BPS] [--seed N] [--fault KIND=ID[:VALUE]]...\n"
         "Serves the robot's servos (IDs, models, modes from R.yaml, at their zero ticks) on a new\n"
         "pseudo-terminal, prints its device path on the first line, and runs until SIGINT or SIGTERM.\n"
         "--log FILE writes every instruction received, with its time in seconds since start.\n"
         "Faults (--fault, repeatable; FROM_S, T_S in seconds since start):\n" +
         executor::sim_fault_help();
}

}  // namespace

int scara::executor::run_scara_sim(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  std::string robot_path;
  executor::PtySimOptions options;
  std::vector<std::string> faults;
  int baud = 0;
  po::options_description desc("options");
  desc.add_options()("help,h", "usage")("robot", po::value(&robot_path), "robot description YAML")(
      "log", po::value(&options.log_path), "instruction log file")("baud", po::value(&baud), "bus baud rate (default: the robot's)")(
      "seed", po::value(&options.seed), "seed for dropped and corrupted replies")(
      "fault", po::value(&faults)->composing(), "fault to inject");
  po::variables_map vm;
  if (auto problem = unusable_argument(argc, argv)) {
    err << "scara-sim: " << *problem << "\n";
    return kExitUsage;
  }
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    err << "scara-sim: " << e.what() << "\n" << usage();
    return kExitUsage;
  }
  if (vm.count("help")) {
    out << usage();
    return kExitOk;
  }
  if (robot_path.empty()) {
    err << "scara-sim: --robot is required\n" << usage();
    return kExitUsage;
  }
  if (auto collision = formats::output_collision({robot_path}, {options.log_path})) {
    err << "scara-sim: --log " << *collision << "\n";
    return kExitUsage;
  }
  auto robot = robot::load_robot_description(robot_path);
  if (!robot) {
    err << "scara-sim: " << robot.error().describe() << "\n";
    return kExitBadInput;
  }
  std::vector<executor::SimServoSpec> servos = executor::sim_servos_for(*robot);
  for (const std::string& f : faults)
    if (auto e = executor::apply_sim_fault(servos, f)) {
      err << "scara-sim: " << *e << "\n";
      return kExitUsage;
    }
  if (vm.count("baud") && (baud < 1 || baud > executor::kMaxBaudRate)) {
    err << "scara-sim: --baud must be within 1.." << executor::kMaxBaudRate << " bps\n";
    return kExitUsage;
  }
  options.baud_rate = baud > 0 ? baud : robot->bus.baud_rate;
  auto sim = executor::PtySimulator::start(servos, options);
  if (!sim) {
    err << "scara-sim: " << sim.error() << "\n";
    return kExitOutput;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  out << (*sim)->device_path() << "\n" << std::flush;
  while (!g_stop && !(*sim)->failure()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  (*sim)->stop();
  if (const auto failed = (*sim)->failure()) {
    err << "scara-sim: " << *failed << "\n";
    return failed->starts_with("out of memory") ? kExitBadInput : kExitInternal;
  }
  err << "scara-sim: " << (*sim)->instructions().size() << " instructions received\n" << std::flush;
  return kExitOk;
}
