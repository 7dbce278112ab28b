// The scara-exec and scara-sim binaries as a user runs them: JPROG files, exit codes,
// messages, --dry-run, --log, SIGINT, and scara-exec talking to a separate scara-sim process.
#include <gtest/gtest.h>

#include "exec_fixture.hpp"
#include "exec_process.hpp"
#include "formats/jprog.hpp"
#include "base/exit_codes.hpp"

namespace scara::executor {
namespace {

using namespace testing;

const std::string& kRobot = kRobotPath;

// The sample program starts at pose A (d1 = 10 mm); the simulated d1 starts there too (tick
// 8192) and the revolute servos at their zero ticks, so each run has a short real approach.
std::vector<std::string> exec_sim(const std::string& program) {
  return {SCARA_EXEC_PATH, program, "--robot", kRobot, "--sim", "--sim-fault", "position=1:8192",
          "--approach-fraction", "1", "--turnaround-us", "5000", "--failed-reads", "5"};
}

TEST(ExecCli, StreamsAJprogOnTheInProcessSimulatorAndLogsEveryCycle) {
  const std::string program = write_program("ok.jprog");
  const std::string csv = temp("ok.csv");
  std::vector<std::string> args = exec_sim(program);
  args.insert(args.end(), {"--log", csv});
  const Result r = run(args);
  ASSERT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("lateness over"), std::string::npos) << r.out;
  const std::string n = std::to_string(sample_program(sample_robot()).body.samples.size());
  EXPECT_NE(r.out.find("sample " + n + "/" + n), std::string::npos) << "plain progress lines off a terminal: " << r.out;
  // No silence before the program: a line as pre-flight starts, one when it passed, the approach's steps.
  const auto preflight = r.out.find("pre-flight: reading the 4 servos");
  const auto passed = r.out.find("pre-flight passed; approach: ");
  const auto approach = r.out.find("approach step ");
  const auto program_line = r.out.find("\nsample ");
  ASSERT_NE(preflight, std::string::npos) << r.out;
  ASSERT_NE(passed, std::string::npos) << r.out;
  ASSERT_NE(approach, std::string::npos) << r.out;
  EXPECT_LT(preflight, passed);
  EXPECT_LT(passed, approach);
  EXPECT_LT(approach, program_line);
  const std::string log = slurp(csv);
  EXPECT_NE(log.find("\nprogram," + std::to_string(std::stoi(n) - 1) + ","), std::string::npos);
  EXPECT_NE(log.find("\napproach,0,"), std::string::npos);
}

TEST(ExecCli, PreflightRefusalHasItsExitCodeAndMessage) {
  std::vector<std::string> args = exec_sim(write_program("absent.jprog"));
  args.insert(args.end(), {"--sim-fault", "absent=3"});
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, kExitPreflight);
  EXPECT_NE(r.err.find("servo 3 (theta3) does not answer PING"), std::string::npos) << r.err;
}

TEST(ExecCli, DryRunPrintsScheduleBudgetAndChecks) {
  const Result r = run({SCARA_EXEC_PATH, write_program("dry.jprog"), "--robot", kRobot, "--dry-run"});
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  const std::size_t n = sample_program(sample_robot()).body.samples.size();
  EXPECT_NE(r.out.find("program: " + std::to_string(n) + " samples at 10.0 ms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bus per cycle at 1000000 bps (Protocol 1.0): SYNC_WRITE 28 bytes 280 us"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("check: fingerprint matches"), std::string::npos) << r.out;
  // The schedule starts with the approach, bounded from the farthest pose within the limits; at
  // the full limits it is shorter.
  const auto bound_s = [](const std::string& out) {
    const std::string key = ": at most ";
    const auto at = out.find(key, out.find("approach: before sample 0, pen up"));
    return at == std::string::npos ? -1.0 : std::stod(out.substr(at + key.size()));
  };
  EXPECT_LT(r.out.find("approach: before sample 0, pen up"), r.out.find("program: ")) << r.out;
  const Result fast = run({SCARA_EXEC_PATH, write_program("dry-fast.jprog"), "--robot", kRobot, "--dry-run", "--approach-fraction", "1"});
  EXPECT_GT(bound_s(r.out), 0) << r.out;
  EXPECT_GT(bound_s(fast.out), 0) << fast.out;
  EXPECT_LT(bound_s(fast.out), bound_s(r.out));
}

TEST(ExecCli, EditedJprogFailsItsChecksum) {
  const std::string path = write_program("edited.jprog");
  std::string text = slurp(path);
  const std::size_t segment = text.find("\nsegment");
  ASSERT_NE(segment, std::string::npos);
  const std::size_t at = text.find('\n', segment + 1) + 1;  // the first sample line
  const std::size_t digit = text.find_first_of("123456789", text.find(' ', at + 12));
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  std::ofstream(path) << text;
  const Result r = run({SCARA_EXEC_PATH, path, "--robot", kRobot, "--dry-run"});
  EXPECT_EQ(r.exit_code, kExitValidation) << r.err;
  EXPECT_NE(r.err.find("SHA-256"), std::string::npos) << r.err;
}

TEST(ExecCli, ProgramForAnotherRobotIsRefused) {
  const std::string program = write_program("other.jprog");
  std::string yaml = slurp(kRobot);
  const std::size_t at = yaml.find("l4_mm: 30");
  ASSERT_NE(at, std::string::npos);
  yaml.replace(at, 9, "l4_mm: 31");
  const std::string other = temp("other.yaml");
  std::ofstream(other) << yaml;
  const Result r = run({SCARA_EXEC_PATH, program, "--robot", other, "--sim"});
  EXPECT_EQ(r.exit_code, kExitValidation);
  EXPECT_NE(r.err.find("fingerprint"), std::string::npos) << r.err;
}

class ExecCliSignal : public ::testing::TestWithParam<int> {};

// SIGHUP (a dropped ssh session) stops like Ctrl-C instead of killing the process mid-stream.
TEST_P(ExecCliSignal, StopsWithItsExitCode) {
  const std::string out = temp("int.out"), err = temp("int.err");
  const pid_t pid = spawn(exec_sim(write_program("int.jprog")), out, err);
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(900));  // pre-flight, approach, into the program
  kill(pid, GetParam());
  const Result r = wait_for(pid, out, err);
  EXPECT_EQ(r.exit_code, kExitInterrupted) << r.err;
  EXPECT_NE(r.err.find("stopped by signal at sample"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("arm held"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Signals, ExecCliSignal, ::testing::Values(SIGINT, SIGHUP),
                         [](const auto& info) { return std::string(info.param == SIGINT ? "sigint" : "sighup"); });

TEST(ExecCli, AWrongBaudRateMeansNoServoAnswers) {
  const std::string out = temp("sim.out"), err = temp("sim.err");
  const auto [sim, device] = start_scara_sim({}, out, err);
  ASSERT_GT(sim, 0);
  const Result r = run({SCARA_EXEC_PATH, write_program("baud.jprog"), "--robot", kRobot, "--port", device, "--baud", "500000"});
  kill(sim, SIGTERM);
  wait_for(sim, out, err);
  EXPECT_EQ(r.exit_code, kExitPreflight) << r.err;
  EXPECT_NE(r.err.find("servo 1 (d1) does not answer PING"), std::string::npos) << r.err;
}

TEST(ExecCli, ADeadStdoutReaderDoesNotKillTheStream) {
  // stdout is a pipe whose reader is gone (a killed `| tee`): every progress write fails with
  // EPIPE; without SIGPIPE ignored the first one would kill the process mid-stream.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  ::close(fds[0]);
  const std::string err = temp("pipe.err");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::vector<std::string> args = exec_sim(write_program("pipe.jprog"));
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << ": " << slurp(err);
  // The program ran to its end; the summary it could not print is a failed write.
  EXPECT_EQ(WEXITSTATUS(status), kExitOutput) << slurp(err);
  EXPECT_NE(slurp(err).find("the summary could not be written to stdout (the run itself finished)"), std::string::npos)
      << slurp(err);
}

TEST(ExecCli, ALogThatCannotBeWrittenIsAFailedWrite) {
  std::vector<std::string> args = exec_sim(write_program("full.jprog"));
  args.insert(args.end(), {"--log", "/dev/full"});
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, kExitOutput) << r.err;
  EXPECT_NE(r.err.find("the log /dev/full could not be written from row 0: No space left on device"), std::string::npos)
      << r.err;
}

class ExecCliBadOption : public ::testing::TestWithParam<std::vector<std::string>> {};

// Checked before the bus: exit 2 and a message naming the option.
TEST_P(ExecCliBadOption, IsAUsageError) {
  std::vector<std::string> args{SCARA_EXEC_PATH, write_program("opt.jprog"), "--robot", kRobot};
  const std::vector<std::string>& extra = GetParam();
  args.insert(args.end(), extra.begin(), extra.end());
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
  EXPECT_NE(r.err.find(extra[0]), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Values, ExecCliBadOption,
    ::testing::Values(std::vector<std::string>{"--baud", "0", "--sim"}, std::vector<std::string>{"--baud", "-9600", "--sim"},
                      std::vector<std::string>{"--baud", "99000000", "--sim"},
                      std::vector<std::string>{"--from-sample", "-1", "--sim"},
                      std::vector<std::string>{"--from-sample", "1e3", "--sim"},
                      std::vector<std::string>{"--sim-fault", "silent=2:1", "--port", "/dev/null"},
                      std::vector<std::string>{"--max-stall-ms", "0", "--sim"},
                      std::vector<std::string>{"--sim-fault", "delay=2:300", "--sim"},
                      std::vector<std::string>{"--from-sample", "", "--sim"}, std::vector<std::string>{"--log", "", "--sim"},
                      std::vector<std::string>{"--log", "-", "--sim"},
                      std::vector<std::string>{"--approach-fraction", "1e-6", "--sim"},
                      std::vector<std::string>{"--approach-fraction", "0.009", "--sim"}));

// Under an address-space limit, wherever memory or a thread runs out (the main thread, the
// simulator's): exit 3 with a message, never a crash (SIGABRT) or 70.
TEST(ExecCli, OutOfMemoryIsBadInputWithAMessage) {
  for (const char* kib : {"20000", "25000", "30000", "40000"}) {
    std::string command = std::string("ulimit -v ") + kib + "; exec";
    for (const std::string& a : exec_sim(write_program("memory.jprog"))) command += " '" + a + "'";
    const Result r = run({"/bin/sh", "-c", command});
    EXPECT_TRUE(r.exit_code == kExitOk || r.exit_code == kExitBadInput) << kib << " KiB: exit " << r.exit_code << ": " << r.err;
    if (r.exit_code == kExitBadInput) {
      EXPECT_NE(r.err.find("out of memory"), std::string::npos) << kib << " KiB: " << r.err;
    }
  }
}

TEST(ExecCli, SetupRefusesAnEmptyValue) {
  const Result r = run({SCARA_EXEC_PATH, "setup", "--robot", kRobot, "--port", "/dev/null", "--baud-rates", ""});
  EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
  EXPECT_NE(r.err.find("--baud-rates has an empty value"), std::string::npos) << r.err;
}

// The program or the robot named as the log: refused with 2 before any work, the file kept.
TEST(ExecCli, ALogThatIsAnInputIsRefusedAndTheInputKept) {
  const std::string program = write_program("victim.jprog");
  const std::string text = slurp(program);
  const std::string link = temp("victim-link.csv");
  std::remove(link.c_str());
  ASSERT_EQ(::symlink(program.c_str(), link.c_str()), 0);
  for (const std::string& log : {program, link}) {
    std::vector<std::string> args = exec_sim(program);
    args.insert(args.end(), {"--log", log});
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
    EXPECT_NE(r.err.find("the output is also the input"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(program), text);
  }
  const std::string robot = temp("victim.yaml");
  std::ofstream(robot) << slurp(kRobot);
  const Result s = run({SCARA_SIM_PATH, "--robot", robot, "--log", robot});
  EXPECT_EQ(s.exit_code, kExitUsage) << s.err;
  EXPECT_EQ(slurp(robot), slurp(kRobot));
}

// A program made for another robot is refused before the simulator starts (no pty, no "simulator on").
TEST(ExecCli, AProgramForAnotherRobotIsRefusedBeforeTheSimulatorStarts) {
  std::vector<std::string> args = exec_sim(write_program("other-robot.jprog"));
  args[3] = SCARA_SAMPLES_DIR "/robot/scara-x.yaml";  // --robot
  const Result r = run(args);
  EXPECT_EQ(r.exit_code, kExitValidation) << r.err;
  EXPECT_NE(r.err.find("the program was made for robot"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("simulator on"), std::string::npos) << r.err;
}

// Nothing ran: an existing log keeps its rows, and no new log is left behind.
TEST(ExecCli, APreflightRefusalLeavesTheLogAsItWas) {
  const std::string existing = temp("kept.csv"), fresh = temp("fresh.csv");
  std::ofstream(existing) << "an earlier run's rows\n";
  std::remove(fresh.c_str());
  for (const std::string& log : {existing, fresh}) {
    std::vector<std::string> args = exec_sim(write_program("refused.jprog"));
    args.insert(args.end(), {"--sim-fault", "absent=3", "--log", log});
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, kExitPreflight) << r.err;
  }
  EXPECT_EQ(slurp(existing), "an earlier run's rows\n");
  EXPECT_FALSE(std::ifstream(fresh).good()) << fresh << " was created";
}

// Under `ulimit -f` the log's writes fail (SIGXFSZ ignored): the run goes on, like a full disk,
// and ends with 7 naming the row where the log stopped, instead of dying with the pen down.
TEST(ExecCli, ALogPastTheFileSizeLimitIsAFailedWriteNotADeath) {
  std::string command = "ulimit -f 8; exec";
  std::vector<std::string> args = exec_sim(write_program("ulimit.jprog"));
  args.insert(args.end(), {"--log", temp("ulimit.csv")});
  for (const std::string& a : args) command += " '" + a + "'";
  const Result r = run({"/bin/sh", "-c", command});
  EXPECT_EQ(r.exit_code, kExitOutput) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(the run itself finished)"), std::string::npos) << r.err;
}

// Without a file descriptor left for the simulator's pty: the bus cannot be opened (3), not a bug.
TEST(ExecCli, NoFileDescriptorForTheSimulatorIsBadInputNotABug) {
  // fd 3 closed first: one inherited from the test runner would leave the loader none below 4.
  std::string command = "exec 3>&-; ulimit -n 4; exec";
  for (const std::string& a : exec_sim(write_program("fds.jprog"))) command += " '" + a + "'";
  const Result r = run({"/bin/sh", "-c", command});
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.err;
  EXPECT_NE(r.err.find("openpty failed"), std::string::npos) << r.err;
}

// One executor per bus, even as root (whom TIOCEXCL does not stop): the second is refused before
// it writes a byte, and the first runs to its end.
TEST(ExecCli, ASecondExecutorOnTheSameBusIsRefused) {
  const std::string out = temp("sim.out"), err = temp("sim.err");
  const auto [sim, device] = start_scara_sim({"--fault", "position=1:8192"}, out, err);
  ASSERT_GT(sim, 0);
  const std::vector<std::string> args{SCARA_EXEC_PATH, write_program("first.jprog"), "--robot", kRobot, "--port", device,
                                      "--approach-fraction", "1", "--turnaround-us", "5000", "--failed-reads", "5"};
  const std::string first_out = temp("first.out"), first_err = temp("first.err");
  const pid_t first = spawn(args, first_out, first_err);
  ASSERT_GT(first, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const Result second = run(args);
  const Result r = wait_for(first, first_out, first_err);
  kill(sim, SIGTERM);
  wait_for(sim, out, err);
  EXPECT_EQ(second.exit_code, kExitBadInput) << second.err;
  EXPECT_NE(second.err.find(device + ": in use by another process"), std::string::npos) << second.err;
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
}

// Boost.Program_options loops forever formatting an error for an argument holding %name%.
TEST(ExecCli, AnArgumentWithAPlaceholderIsRefusedNotHung) {
  for (const char* tool : {SCARA_EXEC_PATH, SCARA_SIM_PATH}) {
    const Result r = run({tool, "--%canonical_option%"});
    EXPECT_EQ(r.exit_code, kExitUsage) << tool << ": " << r.err;
    EXPECT_NE(r.err.find("%name%"), std::string::npos) << r.err;
  }
}

TEST(ExecCli, ScaraSimRefusesABaudRateOfZero) {
  const Result r = run({SCARA_SIM_PATH, "--robot", kRobot, "--baud", "0"});
  EXPECT_EQ(r.exit_code, kExitUsage) << r.err;
  EXPECT_NE(r.err.find("--baud"), std::string::npos) << r.err;
}

class ExecCliPortDies : public ::testing::TestWithParam<int> {};

// scara-sim killed (at several moments, so that both the write and the read path meet it): its
// pty's master closes and every read and write of the port fails; that is an I/O error, never a
// servo that stopped answering.
TEST_P(ExecCliPortDies, IsReportedAsAnIoErrorNotAsHeld) {
  const std::string out = temp("sim.out"), err = temp("sim.err");
  const auto [sim, device] = start_scara_sim({"--fault", "position=1:8192"}, out, err);
  ASSERT_GT(sim, 0);
  const std::string exec_out = temp("exec.out"), exec_err = temp("exec.err");
  const pid_t exec = spawn({SCARA_EXEC_PATH, write_program("dies.jprog"), "--robot", kRobot, "--port", device,
                            "--approach-fraction", "1", "--turnaround-us", "5000", "--failed-reads", "5"},
                           exec_out, exec_err);
  ASSERT_GT(exec, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(GetParam()));
  kill(sim, SIGKILL);
  wait_for(sim, out, err);
  const Result r = wait_for(exec, exec_out, exec_err);
  EXPECT_EQ(r.exit_code, kExitServoSilent) << r.err;
  EXPECT_NE(r.err.find("serial port I/O error ("), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("stopped answering"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hold NOT sent"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("arm held"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("d1 servo is the faulty one"), std::string::npos) << "the port failed, not d1: " << r.err;
}

INSTANTIATE_TEST_SUITE_P(KilledAt, ExecCliPortDies, ::testing::Values(700, 900, 1100, 1300),
                         [](const auto& info) { return std::to_string(info.param) + "ms"; });

TEST(ExecCli, ABaudRateTooSlowForThePeriodIsRefusedBeforeTheBus) {
  const Result r = run({SCARA_EXEC_PATH, write_program("slow.jprog"), "--robot", kRobot, "--dry-run", "--baud", "57600"});
  EXPECT_EQ(r.exit_code, kExitValidation);
  EXPECT_NE(r.err.find("at 57600 bps, more than the period of 10000 us"), std::string::npos) << r.err;
}

TEST(ExecCli, ScaraExecDrivesASeparateScaraSimProcess) {
  const std::string sim_out = temp("sim.out"), sim_err = temp("sim.err"), sim_log = temp("sim.log");
  const pid_t sim = spawn({SCARA_SIM_PATH, "--robot", kRobot, "--log", sim_log, "--fault", "position=1:8192"}, sim_out, sim_err);
  ASSERT_GT(sim, 0);
  std::string device;
  for (int i = 0; i < 100 && device.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::string text = slurp(sim_out);
    if (text.find('\n') != std::string::npos) device = text.substr(0, text.find('\n'));
  }
  ASSERT_EQ(device.rfind("/dev/pts/", 0), 0u) << device;
  const Result r = run({SCARA_EXEC_PATH, write_program("sep.jprog"), "--robot", kRobot, "--port", device,
                        "--approach-fraction", "1", "--turnaround-us", "5000", "--failed-reads", "5"});
  kill(sim, SIGTERM);
  const Result s = wait_for(sim, sim_out, sim_err);
  EXPECT_EQ(r.exit_code, kExitOk) << r.err;
  EXPECT_EQ(s.exit_code, 0);
  const std::string log = slurp(sim_log);
  EXPECT_NE(log.find(" id=1 PING"), std::string::npos);
  EXPECT_NE(log.find(" id=254 SYNC_WRITE 1E 04 01 "), std::string::npos);
}

}  // namespace
}  // namespace scara::executor
