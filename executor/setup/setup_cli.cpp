// `scara-exec setup`: lists the servos on the bus, plans the changes to the description and,
// with --apply, makes them (setup_plan.hpp, setup_apply.hpp).
#include "executor/setup/setup_cli.hpp"

#include <boost/program_options.hpp>
#include <unistd.h>

#include <iostream>
#include <string>

#include "executor/setup/setup_apply.hpp"
#include "executor/setup/setup_bus.hpp"
#include "executor/setup/protocol2_setup_bus.hpp"
#include "executor/setup/setup_plan.hpp"
#include "base/number_text.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"

namespace po = boost::program_options;

namespace scara::executor {

using scara::concat;

namespace {

const char* kSetupUsage =
    "usage: scara-exec setup --robot R.yaml (--port DEV | --sim [--factory]) [--apply [--yes]]\n"
    "                        [--baud-rates BPS,BPS...] [--turnaround-us N]\n"
    "                        [--ping-wait-us N] [--broadcast-slot-us N]\n"
    "Scans the bus at every standard rate for IDs 0-252 in both protocols (1.0: a PING per ID; 2.0: one\n"
    "broadcast PING), lists the servos found, and shows what must change for the chain to match R.yaml\n"
    "(ID, baud rate, return delay, mode and limits: angle limits in 1.0, Operating Mode and position\n"
    "limits in 2.0, status return level). Servos of the protocol R.yaml does not use are listed, never\n"
    "written. Writes nothing unless --apply; then it asks first (unless --yes) and reads every write\n"
    "back. Torque stays off and no goal is written.\n"
    "  --apply             make the changes (servos whose IDs collide are set up one at a time: it says\n"
    "                      which servo to connect and waits for Enter)\n"
    "  --yes               do not ask before applying (one-at-a-time set-up still needs a terminal)\n"
    "  --sim               try it on the servo simulator (in-process, on a pty) instead of a port: at each\n"
    "                      'Connect ONLY ...' prompt the simulator connects that servo alone, then waits\n"
    "                      for Enter like the real bus\n"
    "  --factory           with --sim: every simulated servo as it left the factory (ID 1, factory rate)\n"
    "  --baud-rates LIST   scan only these rates, e.g. 57600,1000000 (default: all standard rates)\n"
    "  --turnaround-us N   USB/OS latency allowed per reply (default 3000)\n"
    "  --ping-wait-us N    1.0 scan: how long each PING waits beyond the wire time (default: the longest\n"
    "                      return delay, 508, plus the turnaround); a reply that comes later makes that\n"
    "                      rate's scan run again, waiting 20 ms and four turnarounds per ID\n"
    "  --broadcast-slot-us N  2.0 scan: the broadcast PING's wait per possible ID beyond the wire time\n"
    "                      (default 3000, DynamixelSDK's); a status after the window is missed\n"
    "                      (both shorter: a quicker scan for servos known to answer at once)\n"
    "Exit codes: 0 done (or nothing to change), 2 usage (also: asked to apply without a terminal and\n"
    "without --yes), 3 bad description or port, 10 a servo that cannot be set up (unknown model, torque\n"
    "on, EEPROM locked, colliding servos not in the description), 11 no servo found or a needed servo\n"
    "absent, 15 stopped at a prompt, 17 a write refused or not read back as written.\n";

class TerminalOperator final : public SetupOperator {
 public:
  explicit TerminalOperator(std::ostream& out, SimulatedChain* sim = nullptr) : out_(out), sim_(sim) {}
  void say(const std::string& line) override { out_ << line << "\n" << std::flush; }
  void connecting(std::optional<std::size_t> only_joint) override {
    if (sim_) sim_->connect(only_joint);
  }
  bool wait_for(const std::string& instruction) override {
    out_ << instruction << " Press Enter when done (q to stop): " << std::flush;
    std::string answer;
    if (!std::getline(std::cin, answer)) return false;
    return answer != "q" && answer != "Q";
  }

 private:
  std::ostream& out_;
  SimulatedChain* sim_;  // --sim: rewired at each prompt before the person confirms
};

bool ask_yes(std::ostream& out, const std::string& question) {
  out << question << " [y/N] " << std::flush;
  std::string answer;
  return std::getline(std::cin, answer) && (answer == "y" || answer == "Y" || answer == "yes");
}

std::optional<std::vector<int>> parse_rates(const std::string& text) {
  std::vector<int> rates;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const auto v = scara::parse_int(std::string_view(text).substr(start, comma - start), 1200, kMaxBaudRate);
    if (!v) return std::nullopt;
    rates.push_back(static_cast<int>(*v));
    start = comma + 1;
  }
  return rates;
}

int report(std::ostream& err, const SetupFailure& f) {
  err << "scara-exec setup: " << f.message << "\n";
  return exit_code(f.kind);
}

}  // namespace

int run_setup_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                      const SimulatedChainStarter& start_sim) {
  std::string robot_path, port_path, rates_text;
  int turnaround_us = 3000;
  std::optional<int> ping_wait_us, broadcast_slot_us;
  po::options_description desc("setup options");
  desc.add_options()("help,h", "usage")("robot", po::value(&robot_path), "robot description")(
      "port", po::value(&port_path), "serial device")("apply", "write")("yes", "do not ask")(
      "baud-rates", po::value(&rates_text), "rates")("turnaround-us", po::value(&turnaround_us), "us")(
      "ping-wait-us", po::value<int>(), "us")("broadcast-slot-us", po::value<int>(), "us")(
      "sim", "simulator")("factory", "factory servos");
  po::variables_map vm;
  if (auto problem = unusable_argument(argc, argv)) {
    err << "scara-exec setup: " << *problem << "\n";
    return kExitUsage;
  }
  try {
    po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    err << "scara-exec setup: " << e.what() << "\n" << kSetupUsage;
    return kExitUsage;
  }
  if (vm.count("help")) {
    out << kSetupUsage;
    return kExitOk;
  }
  const bool sim = vm.count("sim") > 0;
  if (robot_path.empty() || sim == !port_path.empty()) {
    err << "scara-exec setup: need --robot and exactly one of --port or --sim\n" << kSetupUsage;
    return kExitUsage;
  }
  if (vm.count("factory") && !sim) {
    err << "scara-exec setup: --factory needs --sim (it is how the simulated servos start)\n";
    return kExitUsage;
  }
  if (sim && !start_sim) {
    err << "scara-exec setup: --sim: no simulator in this build\n";
    return kExitUsage;
  }
  const bool apply = vm.count("apply") > 0;
  const bool yes = vm.count("yes") > 0;
  if (yes && !apply) {
    err << "scara-exec setup: --yes only goes with --apply\n";
    return kExitUsage;
  }
  if (turnaround_us < 0 || turnaround_us > 1000000) {
    err << "scara-exec setup: --turnaround-us must be within 0..1000000\n";
    return kExitUsage;
  }
  for (auto [name, wait] : {std::pair{"ping-wait-us", &ping_wait_us}, std::pair{"broadcast-slot-us", &broadcast_slot_us}}) {
    if (!vm.count(name)) continue;
    *wait = vm[name].as<int>();
    if (**wait < 0 || **wait > 1000000) {
      err << "scara-exec setup: --" << name << " must be within 0..1000000\n";
      return kExitUsage;
    }
  }
  const auto rates = rates_text.empty() ? std::nullopt : parse_rates(rates_text);
  if (!rates_text.empty() && !rates) {
    err << "scara-exec setup: --baud-rates must be rates in bps (1200.." << kMaxBaudRate
              << ") separated by commas, e.g. 57600,1000000\n";
    return kExitUsage;
  }
  const bool terminal = isatty(STDIN_FILENO) != 0;
  if (apply && !yes && !terminal) {
    err << "scara-exec setup: refusing to ask on a standard input that is not a terminal; "
                 "run it at a terminal, or pass --yes to apply without asking\n";
    return kExitUsage;
  }
  auto robot = robot::load_robot_description(robot_path);
  if (!robot) {
    err << "scara-exec setup: " << robot.error().describe() << "\n";
    return kExitBadInput;
  }
  std::unique_ptr<SimulatedChain> chain;
  if (sim) {
    auto started = start_sim(*robot, vm.count("factory") > 0);
    if (!started) {
      err << "scara-exec setup: simulator: " << started.error() << "\n";
      return kExitBadInput;  // like a port that cannot be opened
    }
    chain = std::move(*started);
    port_path = chain->device();
    err << "scara-exec setup: simulator on " << port_path << (vm.count("factory") ? ", every servo as from the factory" : "")
        << "; at each prompt it connects what is asked\n";
  }
  auto port = SerialPort::open(port_path, robot->bus.baud_rate);
  if (!port) {
    err << "scara-exec setup: " << port.error().describe() << "\n";
    return kExitBadInput;
  }
  // The description's protocol is set up; the other one's servos are looked for too, listed and
  // left alone (a bus may hold both; the description cannot).
  Protocol1SetupBus bus1(*port, turnaround_us, ping_wait_us);
  Protocol2SetupBus bus2(*port, turnaround_us, broadcast_slot_us);
  const bool v2 = robot->bus.protocol == robot::Protocol::v2;
  SetupBus& bus = v2 ? static_cast<SetupBus&>(bus2) : bus1;
  SetupBus& other_bus = v2 ? static_cast<SetupBus&>(bus1) : bus2;
  ScanScope scope{rates.value_or(bus.baud_rates()), scan_ids(*robot)};
  const ScanScope other_scope{rates.value_or(other_bus.baud_rates()), scan_ids(*robot)};

  auto scan = scan_bus(bus, scope);
  if (!scan) return report(err, scan.error());
  out << format_scan(bus, *scan);
  auto other = scan_bus(other_bus, other_scope);
  if (!other) return report(err, other.error());
  out << format_scan(other_bus, *other);
  const std::size_t others = other->servos.size() + other->garbled.size() + other->unreadable.size();
  if (others > 0)
    out << "the " << other_bus.protocol() << " servos above are not the description's protocol (" << bus.protocol()
              << "): listed and left alone\n";
  auto plan = plan_setup(bus, *robot, *scan);
  if (!plan) {
    SetupFailure failure = plan.error();
    if (failure.kind == FailureKind::servo_silent && others > 0)
      failure.message += concat(" (", other_bus.protocol(), " servos answered, but the description's models speak ",
                                bus.protocol(), ")");
    return report(err, failure);
  }
  out << format_plan(bus, *robot, *scan, *plan) << std::flush;
  if (plan->nothing_to_do()) return kExitOk;
  const bool alone = !plan->one_at_a_time_reasons.empty();
  if (!apply) {
    out << "nothing written; run again with --apply to make these changes"
              << (alone ? " (servos are then set up one at a time)" : "") << "\n";
    return kExitOk;
  }
  if (alone && !terminal) {
    err << "scara-exec setup: the servos must be set up one at a time (" << plan->one_at_a_time_reasons.front()
              << "), which needs a person at a terminal: run it at a terminal\n";
    return kExitUsage;
  }
  if (!yes && !ask_yes(out, alone ? "Set up the servos one at a time as listed?" : "Write these changes to the servos?")) {
    out << "nothing written\n";
    return kExitOk;
  }
  TerminalOperator person(out, chain.get());
  const auto failed = alone ? apply_one_at_a_time(bus, *robot, *plan, scope, person)
                            : apply_in_place(bus, *robot, *scan, *plan, person);
  if (failed) return report(err, *failed);
  out << "done: the chain matches the description (torque off, nothing moved)\n";
  return kExitOk;
}

}  // namespace scara::executor
