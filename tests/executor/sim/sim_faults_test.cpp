// The simulator's fault options as text: every value outside what the register or the servo can
// hold is refused with a message naming it, never clamped into range.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "exec_fixture.hpp"
#include "executor/sim/sim_faults.hpp"

namespace scara::executor {
namespace {

class SimFaultRefused : public ::testing::TestWithParam<const char*> {};

TEST_P(SimFaultRefused, NamesTheOptionAndChangesNothing) {
  std::vector<SimServoSpec> servos = sim_servos_for(testing::sample_robot());
  const std::vector<SimServoSpec> before = servos;
  const auto error = apply_sim_fault(servos, GetParam());
  ASSERT_TRUE(error.has_value()) << GetParam();
  EXPECT_NE(error->find(GetParam()), std::string::npos) << *error;
  for (std::size_t k = 0; k < servos.size(); ++k) {
    EXPECT_EQ(servos[k].return_delay, before[k].return_delay);
    EXPECT_EQ(servos[k].voltage_dv, before[k].voltage_dv);
    EXPECT_EQ(servos[k].temperature_c, before[k].temperature_c);
    EXPECT_EQ(servos[k].initial_position_tick, before[k].initial_position_tick);
    EXPECT_EQ(servos[k].model_number, before[k].model_number);
  }
}

INSTANTIATE_TEST_SUITE_P(OutOfRange, SimFaultRefused,
                         ::testing::Values("delay=2:300", "delay=2:-1", "delay=2:2.5", "voltage=2:-50", "voltage=2:256",
                                           "temperature=2:-300", "model=2:-1", "model=2:70000", "position=2:99999",
                                           "position=4:1024", "position=1:40000", "silent=2:-1", "overload=3:-0.5",
                                           "limits=2:0:5000", "stall=1:0.5:0", "stall=1:-1:50", "backlog=1:0.5:0",
                                           "backlog=1:-1:50"));

TEST(SimFault, ValuesInsideTheRangesAreTaken) {
  std::vector<SimServoSpec> servos = sim_servos_for(testing::sample_robot());
  for (const char* ok : {"delay=2:254", "voltage=2:0", "temperature=2:255", "model=2:65535", "position=4:1023",
                         "position=1:-28672", "silent=2:0", "stall=1:0.5:80"})
    EXPECT_FALSE(apply_sim_fault(servos, ok).has_value()) << ok;
  EXPECT_EQ(servos[1].return_delay, 254);
  EXPECT_EQ(servos[3].initial_position_tick, 1023);
  EXPECT_EQ(servos[0].initial_position_tick, -28672);
}

// The help lists every kind the parser takes: each kind in it, with its form's fields as 1, is
// known (it may refuse the values, never the kind), and an unknown kind's message names them all.
TEST(SimFault, TheHelpListsEveryKindThereIs) {
  const std::string help = sim_fault_help();
  std::istringstream lines(help);
  std::vector<std::string> kinds;
  for (std::string line; std::getline(lines, line);) {
    const std::size_t eq = line.find('=');
    ASSERT_NE(eq, std::string::npos) << line;
    const std::string kind = line.substr(line.find_first_not_of(' '), eq - line.find_first_not_of(' '));
    const std::string form = line.substr(eq + 1, line.find(' ', eq) - eq - 1);
    std::string option = kind + "=1";
    for (char c : form.substr(0, form.find('[')))
      if (c == ':') option += ":1";
    std::vector<SimServoSpec> servos = sim_servos_for(testing::sample_robot());
    const auto error = apply_sim_fault(servos, option);
    EXPECT_TRUE(!error || error->find("unknown fault kind") == std::string::npos) << option << ": " << *error;
    kinds.push_back(kind);
  }
  EXPECT_GE(kinds.size(), 27u);
  std::vector<SimServoSpec> servos = sim_servos_for(testing::sample_robot());
  const auto unknown = apply_sim_fault(servos, "wobble=1");
  ASSERT_TRUE(unknown.has_value());
  for (const std::string& kind : kinds) EXPECT_NE(unknown->find(kind), std::string::npos) << kind;
}

}  // namespace
}  // namespace scara::executor
