// scara-verify --log on scara-sim runs: a small square streamed by scara-exec --sim, once
// clean and once with a servo that gets stuck while drawing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "compiler/planning/plan.hpp"
#include "compiler/verify/path_error.hpp"
#include "compiler/verify/run_log_path.hpp"
#include "compiler/verify/scara_verify.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "robot/kinematics.hpp"

namespace scara::testing {
namespace {

namespace fs = std::filesystem;
using compiler::verify::Measurement;

const std::string kRobot = SCARA_SAMPLES_DIR "/robot/scara.yaml";

struct Setup {
  fs::path dir;
  std::string program_path;
  robot::RobotDescription robot;
  formats::Program program;
};

// A 16 mm square drawn at 20 mm/s, written as a JPROG for scara-exec.
const Setup& setup() {
  static const Setup s = [] {
    Setup x;
    x.dir = fs::temp_directory_path() / ("scara-verify-log-" + std::to_string(::getpid()));
    fs::create_directories(x.dir);
    x.robot = *robot::load_robot_description(kRobot);
    geometry::ShapeMm square{{{{57, 157}, {73, 157}, {73, 173}, {57, 173}}}, {}};
    auto plan = compiler::plan_program(x.robot, {square}, compiler::PlanOptions{});
    EXPECT_TRUE(plan);
    auto& h = x.program.header;
    h.generator = "verify_log_test";
    h.photo_sha256 = std::string(64, '0');
    h.robot_name = x.robot.name;
    h.robot_fingerprint = x.robot.fingerprint;
    h.calibration_model = "homography";
    h.calibration_fingerprint = std::string(64, '0');
    h.summary = plan->summary;
    x.program.body = plan->program;
    x.program_path = (x.dir / "square.jprog").string();
    formats::write_file_atomically(x.program_path, *formats::write_jprog(x.program));
    return x;
  }();
  return s;
}

// A loaded machine delays the pty: a longer turnaround and more tries keep the simulated bus
// from looking silent (the cycle still fits the 10 ms period).
int exec_sim(const std::string& log, const std::string& fault) {
  const std::string command = std::string(SCARA_EXEC_EXE) + " " + setup().program_path + " --robot " + kRobot +
                              " --sim --approach-fraction 1 --turnaround-us 8000 --failed-reads 10 --log " + log + (fault.empty() ? "" : " --sim-fault " + fault) + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Measurement measure_log(const std::string& log) {
  const auto text = formats::read_file(log);
  EXPECT_TRUE(text);
  auto path = compiler::verify::logged_path(*text, log, setup().robot, setup().program.body);
  EXPECT_TRUE(path) << (path ? "" : path.error().message);
  auto m = compiler::verify::measure(compiler::verify::intended_path(setup().robot, setup().program.body), path->paths);
  EXPECT_TRUE(m);
  return *m;
}

// The clean run's log, streamed once for every test that reads it (the tests run in one process).
const std::string& clean_log() {
  static const std::string log = [] {
    const std::string path = (setup().dir / "clean.csv").string();
    EXPECT_EQ(exec_sim(path, ""), kExitOk);
    return path;
  }();
  return log;
}

TEST(VerifyLog, CleanRunFollowsThePath) {
  const std::string& log = clean_log();
  ASSERT_TRUE(fs::exists(log));
  const Measurement m = measure_log(log);
  std::printf("clean sim run: %d points, rms %.4f mm, max %.4f mm, covered %.4f\n", m.total.points, m.total.rms_mm,
              m.total.max_mm, m.total.covered_fraction);
  EXPECT_GT(m.total.points, 100);
  EXPECT_LE(m.total.max_mm, 0.5);
  EXPECT_DOUBLE_EQ(m.total.covered_fraction, 1.0);
}

TEST(VerifyLog, StuckServoShowsWhereItStuck) {
  const std::string log = (setup().dir / "stuck.csv").string();
  // theta2 (servo 2) stops moving 7 s after the simulator starts: pre-flight and the approach take
  // about 4.5 s, so about 2.5 s into the program's 4 s of drawing. Its following error stays under
  // the joint's limit here, so scara-exec may well finish the run: only the log shows the fault.
  const int code = exec_sim(log, "stuck=2:7");
  ASSERT_TRUE(code == kExitOk || code == kExitFollowingError) << code;
  const auto text = *formats::read_file(log);
  // Where it stuck, from the log: the last reading of theta2 that still moved.
  std::size_t stuck_sample = 0;
  long previous = -1;
  std::size_t pos = text.find('\n') + 1;
  while (pos < text.size()) {
    const std::string line = text.substr(pos, text.find('\n', pos) - pos);
    pos = text.find('\n', pos) + 1;
    std::vector<std::string> f;
    std::size_t a = 0;
    for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) f.push_back(line.substr(a, b - a));
    if (f[0] != "program" || f[9].empty()) continue;
    const long tick = std::stol(f[9]);
    if (tick != previous) stuck_sample = std::stoul(f[1]);
    previous = tick;
  }
  const auto& samples = setup().program.body.samples;
  ASSERT_TRUE(samples[stuck_sample].pen_down) << "the fault should hit while drawing; move its time";
  const auto pose = robot::forward_kinematics(setup().robot.links, samples[stuck_sample].q);
  const Measurement m = measure_log(log);
  // The intended point nearest to where the arm was when theta2 stuck.
  std::size_t at = 0;
  for (std::size_t i = 0; i < m.points.size(); ++i)
    if (std::hypot(m.points[i].p_mm.x_mm - pose.x_mm, m.points[i].p_mm.y_mm - pose.y_mm) <
        std::hypot(m.points[at].p_mm.x_mm - pose.x_mm, m.points[at].p_mm.y_mm - pose.y_mm))
      at = i;
  std::size_t first_bad = m.points.size();
  for (std::size_t i = 0; i < m.points.size() && first_bad == m.points.size(); ++i)
    if (m.points[i].error_mm > 0.5) first_bad = i;
  std::printf("stuck at s = %.1f mm; error first over 0.5 mm at s = %.1f mm; max %.2f mm, covered %.3f\n", m.points[at].s_mm,
              first_bad < m.points.size() ? m.points[first_bad].s_mm : -1.0, m.total.max_mm, m.total.covered_fraction);
  ASSERT_LT(first_bad, m.points.size());
  for (std::size_t i = 0; i + 2 < at; ++i) EXPECT_LE(m.points[i].error_mm, 0.5) << "at s = " << m.points[i].s_mm;
  EXPECT_GE(m.points[first_bad].s_mm, m.points[at].s_mm - 1.0);
  EXPECT_LE(m.points[first_bad].s_mm, m.points[at].s_mm + 5.0);
  EXPECT_LT(m.total.covered_fraction, 0.9);
}

TEST(VerifyLog, LogOfAnotherProgramIsRefused) {
  const std::string& log = clean_log();
  ASSERT_TRUE(fs::exists(log));
  auto other = setup().program.body;
  other.samples[other.samples.size() / 2].goal_tick[1] += 1;
  const auto path = compiler::verify::logged_path(*formats::read_file(log), log, setup().robot, other);
  ASSERT_FALSE(path);
  EXPECT_EQ(path.error().kind, compiler::verify::LogFailure::Kind::kOtherProgram);
  EXPECT_NE(path.error().message.find("another program"), std::string::npos) << path.error().message;
}

int verify_cli(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "scara-verify");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, error;
  const int code = compiler::verify::run_scara_verify(static_cast<int>(argv.size()), argv.data(), out, error);
  if (err) *err = error.str();
  return code;
}

TEST(VerifyLog, CommandLine) {
  const std::string& log = clean_log();
  ASSERT_TRUE(fs::exists(log));
  const std::string json = (setup().dir / "log-summary.json").string();
  EXPECT_EQ(verify_cli({setup().program_path, "--robot", kRobot, "--log", log, "--summary", json}), kExitOk);
  EXPECT_NE(formats::read_file(json)->find("\"source\": \"log\""), std::string::npos);
  std::string err;
  EXPECT_EQ(verify_cli({SCARA_SAMPLES_DIR "/golden/part-with-hole.jprog", "--robot", kRobot, "--log", log}, &err), kExitValidation);
  EXPECT_NE(err.find("another program"), std::string::npos) << err;
  const std::string garbage = (setup().dir / "garbage.csv").string();
  formats::write_file_atomically(garbage, "not,a,log\n");
  EXPECT_EQ(verify_cli({setup().program_path, "--robot", kRobot, "--log", garbage}, &err), kExitBadInput);
  EXPECT_NE(err.find("not a scara-exec log"), std::string::npos) << err;
}

// The temporary folder goes when the tests end.
class CleanUp : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(fs::temp_directory_path() / ("scara-verify-log-" + std::to_string(::getpid()))); }
};
const auto* const kCleanUp = ::testing::AddGlobalTestEnvironment(new CleanUp);

}  // namespace
}  // namespace scara::testing
