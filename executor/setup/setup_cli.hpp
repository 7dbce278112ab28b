#pragma once
// `scara-exec setup`: the command line of the chain set-up (executor/README.md). Its questions
// are answered on standard input.
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>

#include "base/expected.hpp"
#include "robot/description.hpp"

namespace scara::executor {

//! The simulated chain of `setup --sim`: its pty, and servos connected as a person would at the
//! prompts (the simulator lives above this folder; scara-exec's command line starts it).
class SimulatedChain {
 public:
  virtual ~SimulatedChain() = default;
  virtual std::string device() const = 0;
  //! Only joint k's servo on the bus, or every servo (nullopt).
  virtual void connect(std::optional<std::size_t> only_joint) = 0;
};

//! Starts a simulated chain of the description's servos; with `factory` each as it left the
//! factory (ID 1 at the factory rate). Fails saying why.
using SimulatedChainStarter =
    std::function<Expected<std::unique_ptr<SimulatedChain>, std::string>(const robot::RobotDescription&, bool factory)>;

//! argv[0] is "setup"; returns the exit code. `--sim` needs start_sim.
int run_setup_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
                      const SimulatedChainStarter& start_sim = {});

}  // namespace scara::executor
