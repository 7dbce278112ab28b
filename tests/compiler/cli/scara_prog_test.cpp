#include "compiler/cli/scara_prog.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "formats/program_csv.hpp"
#include "base/exit_codes.hpp"
#include "test_programs.hpp"
#include "robot/units.hpp"

namespace scara::compiler::cli {
namespace {

constexpr double kDeg = robot::kRadPerDeg;

class ScaraProgTest : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("scara-prog-" + std::to_string(::getpid()));
  std::string robot_yaml = std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml";
  robot::RobotDescription robot = test::reference_robot();
  std::string out_text, err_text;

  void SetUp() override {
    std::filesystem::create_directories(dir);
    save("a.jprog", test::smooth_program(robot, {5, 10 * kDeg, 40 * kDeg, -20 * kDeg}, {12, -25 * kDeg, 70 * kDeg, 15 * kDeg}, 3.0));
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  void save(const std::string& name, const formats::Program& p) {
    ASSERT_FALSE(formats::write_file_atomically(path(name), *formats::write_jprog(p)).has_value());
  }
  int run(std::vector<std::string> args) {
    args.insert(args.begin(), "scara-prog");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_scara_prog(static_cast<int>(argv.size()), argv.data(), out, err);
    out_text = out.str();
    err_text = err.str();
    return code;
  }
};

TEST_F(ScaraProgTest, InfoShowsTheSummary) {
  EXPECT_EQ(run({"info", path("a.jprog")}), kExitOk) << err_text;
  EXPECT_NE(out_text.find("robot: reference-scara"), std::string::npos);
  EXPECT_NE(out_text.find("duration: 3.000 s"), std::string::npos);
  EXPECT_NE(out_text.find("option speed_fraction: 0.5"), std::string::npos);
}

TEST_F(ScaraProgTest, CheckPassesAValidProgram) {
  EXPECT_EQ(run({"check", path("a.jprog"), "--robot", robot_yaml}), kExitOk) << err_text;
  EXPECT_NE(out_text.find(": ok"), std::string::npos);
}

TEST_F(ScaraProgTest, CheckNeedsTheRobot) { EXPECT_EQ(run({"check", path("a.jprog")}), kExitUsage); }

TEST_F(ScaraProgTest, CheckRefusesAnotherRobotsProgram) {
  auto p = *formats::load_jprog(path("a.jprog"));
  p.header.robot_fingerprint = std::string(64, 'a');
  save("other.jprog", p);
  EXPECT_EQ(run({"check", path("other.jprog"), "--robot", robot_yaml}), kExitValidation);
  EXPECT_NE(err_text.find("fingerprint"), std::string::npos);
}

TEST_F(ScaraProgTest, CheckFindsALimitViolation) {
  auto p = *formats::load_jprog(path("a.jprog"));
  p.body.samples[150].q.theta2_rad += 5 * kDeg;  // a spike: velocity far over the limit
  save("spike.jprog", p);
  EXPECT_EQ(run({"check", path("spike.jprog"), "--robot", robot_yaml}), kExitValidation);
  EXPECT_NE(err_text.find("sample 1"), std::string::npos) << err_text;
}

TEST_F(ScaraProgTest, CheckFindsAnEditedFile) {
  auto text = *formats::read_file(path("a.jprog"));
  text[text.find("\n1.000000 0 ") + 12] = '9';
  ASSERT_FALSE(formats::write_file_atomically(path("edited.jprog"), text).has_value());
  EXPECT_EQ(run({"check", path("edited.jprog"), "--robot", robot_yaml}), kExitValidation);
  EXPECT_NE(err_text.find("SHA-256"), std::string::npos) << err_text;
  EXPECT_EQ(run({"info", path("missing.jprog")}), kExitBadInput);
}

TEST_F(ScaraProgTest, CsvHasTheDocumentedHeader) {
  EXPECT_EQ(run({"csv", path("a.jprog")}), kExitOk);
  EXPECT_EQ(out_text.substr(0, out_text.find('\n')),
            "t_s,pen,d1_mm,theta2_deg,theta3_deg,theta4_deg,goal1,goal2,goal3,goal4,speed1,speed2,speed3,speed4");
  EXPECT_EQ(static_cast<std::size_t>(std::count(out_text.begin(), out_text.end(), '\n')), 304u);
  const std::string stdout_csv = out_text;
  EXPECT_EQ(run({"csv", path("a.jprog"), "-o", path("a.csv")}), kExitOk);
  EXPECT_TRUE(formats::read_file(path("a.csv")) == stdout_csv);
}

TEST_F(ScaraProgTest, PlotWritesAnSvgWithLimits) {
  EXPECT_EQ(run({"plot", path("a.jprog"), "-o", path("a.svg"), "--robot", robot_yaml}), kExitOk) << err_text;
  const auto svg = formats::read_file(path("a.svg"));
  ASSERT_TRUE(svg.has_value());
  EXPECT_NE(svg->find("theta3 velocity (deg/s)"), std::string::npos);
  EXPECT_NE(svg->find("stroke-dasharray"), std::string::npos);  // limit lines
  EXPECT_EQ(run({"plot", path("a.jprog")}), kExitUsage);
}

TEST_F(ScaraProgTest, DiffExitCodes) {
  EXPECT_EQ(run({"diff", path("a.jprog"), path("a.jprog")}), 0) << out_text;
  save("b.jprog", test::smooth_program(robot, {5, 10 * kDeg, 40 * kDeg, -20 * kDeg}, {12, -24 * kDeg, 70 * kDeg, 15 * kDeg}, 3.0));
  EXPECT_EQ(run({"diff", path("a.jprog"), path("b.jprog"), "--robot", robot_yaml}), 1);
  EXPECT_NE(out_text.find("max tool deviation"), std::string::npos);
  EXPECT_EQ(run({"diff", path("a.jprog"), path("b.jprog"), "--tol", "10", "--tol-deg", "1.1"}), 0) << out_text;
  EXPECT_EQ(run({"diff", path("a.jprog"), path("missing.jprog")}), 2);
  EXPECT_EQ(run({"diff", path("a.jprog")}), 2);
}

// Every input of plot and report (--robot, --against, --log, --verify), through a symbolic link, a
// hard link or /proc/self/fd, is refused as the output with 2 before any work, and left as it was.
TEST_F(ScaraProgTest, AnOutputThatIsAnyInputIsRefusedAndTheInputKept) {
  const std::string victim = path("victim.svg");
  ASSERT_FALSE(formats::write_file_atomically(victim, *formats::read_file(robot_yaml)).has_value());
  std::filesystem::create_symlink(victim, path("link.svg"));
  std::filesystem::create_hard_link(victim, path("hard.svg"));
  const int fd = ::open(victim.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  const std::string via_fd = "/proc/self/fd/" + std::to_string(fd);
  const std::vector<std::vector<std::string>> cases{
      {"plot", path("a.jprog"), "-o", victim, "--robot", victim},
      {"plot", path("a.jprog"), "-o", path("link.svg"), "--robot", victim},
      {"plot", path("a.jprog"), "-o", path("hard.svg"), "--robot", victim},
      {"report", path("a.jprog"), "-o", victim, "--against", path("hard.svg")},
      {"report", path("a.jprog"), "-o", victim, "--robot", via_fd},
      {"report", path("a.jprog"), "-o", path("link.svg"), "--log", victim},
      {"report", path("a.jprog"), "-o", victim, "--verify", path("link.svg")},
  };
  for (const auto& args : cases) {
    EXPECT_EQ(run(args), kExitUsage) << args[0] << " " << args[3] << " " << args[4] << ": " << err_text;
    EXPECT_NE(err_text.find("the output is also the input"), std::string::npos) << err_text;
    EXPECT_EQ(formats::read_file(victim), formats::read_file(robot_yaml));
  }
  ::close(fd);
}

TEST_F(ScaraProgTest, AnEmptyArgumentIsAUsageError) {
  EXPECT_EQ(run({"csv", path("a.jprog"), "-o", ""}), kExitUsage);
  EXPECT_NE(err_text.find("-o has an empty value"), std::string::npos) << err_text;
  EXPECT_EQ(run({"report", path("a.jprog"), "-o", path("r.html"), "--log="}), kExitUsage);
  EXPECT_NE(err_text.find("--log= has an empty value"), std::string::npos) << err_text;
  EXPECT_FALSE(std::filesystem::exists(path("r.html")));
}

TEST_F(ScaraProgTest, UnknownCommandIsAUsageError) {
  EXPECT_EQ(run({"frobnicate", path("a.jprog")}), kExitUsage);
  EXPECT_EQ(run({}), kExitUsage);
}

}  // namespace
}  // namespace scara::compiler::cli
