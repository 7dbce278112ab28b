// scara-exec and scara-sim as functions, in-process: the exit code and the text on each stream;
// and the one table from a failure's kind to its exit code.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "base/exit_codes.hpp"
#include "exec_process.hpp"
#include "executor/run/failure.hpp"
#include "executor/cli/scara_exec.hpp"
#include "executor/sim/scara_sim.hpp"

namespace scara::executor {
namespace {

using testing::kRobotPath;
using testing::write_program;

struct Ran {
  int exit_code = 0;
  std::string out;
  std::string err;
};

template <class Run>
Ran call(Run&& tool, const std::vector<std::string>& args) {
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = tool(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

TEST(RunScaraExec, ADryRunWritesItsReportToOutAndNothingToErr) {
  const Ran r = call(run_scara_exec, {"scara-exec", write_program("fn-dry.jprog"), "--robot", kRobotPath, "--dry-run"});
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("check: fingerprint matches"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST(RunScaraExec, AProgramFailureGetsItsExitCodeAndItsReasonOnErr) {
  const Ran r = call(run_scara_exec, {"scara-exec", write_program("fn-past.jprog"), "--robot", kRobotPath, "--dry-run",
                                     "--from-sample", "999999"});
  EXPECT_EQ(r.exit_code, kExitValidation);
  EXPECT_NE(r.err.find("scara-exec: --from-sample 999999 is past the last sample"), std::string::npos) << r.err;
}

TEST(RunScaraExec, AUsageErrorIsTwoWithTheUsageOnErr) {
  const Ran r = call(run_scara_exec, {"scara-exec", "--robot", kRobotPath});
  EXPECT_EQ(r.exit_code, kExitUsage);
  EXPECT_NE(r.err.find("scara-exec: need PART.jprog, --robot and exactly one of --port or --sim"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(RunScaraSim, HelpGoesToOutAndAMissingRobotIsAUsageError) {
  const Ran help = call(run_scara_sim, {"scara-sim", "--help"});
  EXPECT_EQ(help.exit_code, kExitOk);
  EXPECT_EQ(help.out.rfind("usage: scara-sim --robot R.yaml", 0), 0u) << help.out;
  const Ran bare = call(run_scara_sim, {"scara-sim"});
  EXPECT_EQ(bare.exit_code, kExitUsage);
  EXPECT_NE(bare.err.find("scara-sim: --robot is required"), std::string::npos) << bare.err;
}

TEST(FailureExitCode, EveryKindHasItsDocumentedCode) {
  const std::vector<std::pair<FailureKind, int>> table{
      {FailureKind::bad_input, kExitBadInput},           {FailureKind::program_invalid, kExitValidation},
      {FailureKind::log_unwritable, kExitOutput},        {FailureKind::preflight_refused, kExitPreflight},
      {FailureKind::servo_silent, kExitServoSilent},     {FailureKind::io, kExitServoSilent},
      {FailureKind::corrupt_replies, kExitCorruptReplies}, {FailureKind::servo_error, kExitServoError},
      {FailureKind::following_error, kExitFollowingError}, {FailureKind::interrupted, kExitInterrupted},
      {FailureKind::stalled, kExitStalled},              {FailureKind::setup_write, kExitSetupWrite},
  };
  for (const auto& [kind, code] : table) EXPECT_EQ(exit_code(kind), code) << static_cast<int>(kind);
  EXPECT_EQ(exit_code(std::optional<FailureKind>()), kExitOk);
}

}  // namespace
}  // namespace scara::executor
