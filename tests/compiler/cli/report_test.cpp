// scara-prog report in-process: decimation, the CSV inputs, the command's exit codes, the page's
// structure and size. The browser test (report_browser_test.cpp) renders pages in Chromium.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>

#include "compiler/cli/plot_decimate.hpp"
#include "compiler/cli/program_signals.hpp"
#include "compiler/cli/report_inputs.hpp"
#include "compiler/cli/scara_prog.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "report_test_programs.hpp"
#include "base/exit_codes.hpp"
#include "test_programs.hpp"

namespace scara::compiler::cli {
namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

TEST(ReportDecimate, KeepsEveryPeakAndTroughPerColumn) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x, y;
  for (int i = 0; i < 100000; ++i) x.push_back(i * 0.01), y.push_back(noise(random));
  y[54321] = 40;   // a one-sample spike
  y[77777] = -35;  // and a dip
  const auto keep = min_max_per_column(x, y, 0, x.back(), 500);
  EXPECT_LE(keep.size(), 1000u);
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  EXPECT_NE(std::find(keep.begin(), keep.end(), 54321u), keep.end());
  EXPECT_NE(std::find(keep.begin(), keep.end(), 77777u), keep.end());
  // Every column's extremes survive: the kept envelope equals the true one column by column.
  for (int c = 0; c < 500; ++c) {
    double lo = 1e9, hi = -1e9, klo = 1e9, khi = -1e9;
    for (int i = 0; i < 100000; ++i)
      if (std::min(499, static_cast<int>(x[i] / x.back() * 500)) == c) lo = std::min(lo, y[i]), hi = std::max(hi, y[i]);
    for (auto i : keep)
      if (std::min(499, static_cast<int>(x[i] / x.back() * 500)) == c)
        klo = std::min(klo, y[i]), khi = std::max(khi, y[i]);
    ASSERT_EQ(lo, klo) << "column " << c;
    ASSERT_EQ(hi, khi) << "column " << c;
  }
}

TEST(ReportDecimate, ShortSeriesAreKeptWhole) {
  const std::vector<double> x = {0, 1, 2}, y = {5, -1, 3};
  EXPECT_EQ(min_max_per_column(x, y, 0, 2, 100), (std::vector<std::size_t>{0, 1, 2}));
}

TEST(ReportDecimate, SimplifiedPolylineStaysWithinTheToleranceBothWays) {
  std::vector<formats::SvgPoint> circle;
  for (int i = 0; i <= 20000; ++i) circle.push_back({300 + 200 * std::cos(i * 1e-3), 300 + 200 * std::sin(i * 1e-3)});
  const auto keep = simplify_polyline(circle, 0.25);
  EXPECT_LT(keep.size(), 2000u);
  EXPECT_EQ(keep.front(), 0u);
  EXPECT_EQ(keep.back(), circle.size() - 1);
  // Every dropped point is within the tolerance of the drawn segment that replaces it...
  double worst = 0;
  for (std::size_t k = 0; k + 1 < keep.size(); ++k) {
    const auto a = circle[keep[k]], b = circle[keep[k + 1]];
    for (std::size_t i = keep[k]; i <= keep[k + 1]; ++i) {
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double u =
          std::clamp(((circle[i].x - a.x) * dx + (circle[i].y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      worst = std::max(worst, std::hypot(circle[i].x - a.x - u * dx, circle[i].y - a.y - u * dy));
    }
  }
  EXPECT_LE(worst, 0.25);
  // ...and the drawn line stays on the circle (kept points are original points).
  for (auto i : keep) EXPECT_NEAR(std::hypot(circle[i].x - 300, circle[i].y - 300), 200, 1e-9);
}

// The report's quantization error is the compiler's: over the drawn samples of every golden
// program its max and rms are the summary's. Budget: the summary is rounded to 6 decimals
// (5e-7 mm) and the file's joints to 7 decimals of a degree, which moves the tool point by at
// most 3 * 0.5e-7 deg * 270 mm of reach = 7e-7 mm.
constexpr double kSummaryTolerance_mm = 5e-7 + 7e-7;
TEST(ReportSignals, QuantizationErrorAgreesWithTheGoldenSummaries) {
  const auto robot = test::reference_robot();
  for (const char* name :
       {"part-with-hole", "several-objects", "pca_test1-real-photo", "part-with-hole-stop-corners"}) {
    const auto program = *formats::load_jprog(std::string(SCARA_SAMPLES_DIR) + "/golden/" + name + ".jprog");
    const auto signals = program_signals(program.body, &robot);
    double worst = 0, sum2 = 0;
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < program.body.samples.size(); ++i) {
      if (!program.body.samples[i].pen_down) continue;
      worst = std::max(worst, signals.quantization_error_mm[i]);
      sum2 += signals.quantization_error_mm[i] * signals.quantization_error_mm[i];
      ++drawn;
    }
    EXPECT_NEAR(worst, program.header.summary.quantization_error_max_mm, kSummaryTolerance_mm) << name;
    EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(drawn)), program.header.summary.quantization_error_rms_mm,
                kSummaryTolerance_mm)
        << name;
  }
}

TEST(ReportInputs, ParsesTheExecutorsLog) {
  const std::string text = std::string(kRunLogHeader) +
                           "\napproach,0,0.000,53.8,0,2048,2048,512,0,,,,0.0000,44\n"
                           "program,1,0.010,-0.0,5,2049,2047,512,,2050,,,0.1758,44\n";
  const auto rows = parse_run_log(text, "run.csv");
  ASSERT_TRUE(rows) << rows.error().describe();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[1].phase, "program");
  EXPECT_EQ((*rows)[1].goal_tick[0], 5);
  EXPECT_FALSE((*rows)[1].present_tick[0].has_value());
  EXPECT_EQ((*rows)[1].present_tick[1], 2050);
  EXPECT_DOUBLE_EQ(*(*rows)[1].following_error, 0.1758);
  EXPECT_DOUBLE_EQ((*rows)[1].lateness_us, 0.0);
}

TEST(ReportInputs, NamesTheBadLine) {
  const std::string header(kRunLogHeader);
  const auto short_row = parse_run_log(header + "\nprogram,1,0.010,5.0,5,2049\n", "run.csv");
  ASSERT_FALSE(short_row);
  EXPECT_EQ(short_row.error().describe(), "run.csv:2: expected 14 fields, found 6");
  EXPECT_FALSE(parse_run_log("phase,sample\n", "run.csv"));
  EXPECT_FALSE(parse_run_log(header + "\nrunning,1,0.010,5.0,5,2049,2047,512,,,,,,44\n", "run.csv"));
  const auto verify =
      parse_verify_csv(std::string(kVerifyHeader) + "\n0,1.5,10.0,20.0,0.05\n1,0.0,x,20.0,0.05\n", "e.csv");
  ASSERT_FALSE(verify);
  EXPECT_EQ(verify.error().line, 3);
  EXPECT_FALSE(parse_verify_csv(std::string(kVerifyHeader) + "\n0,1.5,10.0,20.0,-0.05\n", "e.csv"));
  const auto ok = parse_verify_csv(std::string(kVerifyHeader) + "\n2,1.5,10,-20.25,0.05\n", "e.csv");
  ASSERT_TRUE(ok) << ok.error().describe();
  EXPECT_EQ((*ok)[0].ring, 2);
  EXPECT_DOUBLE_EQ((*ok)[0].y_mm, -20.25);
}

class ReportCommand : public ::testing::Test {
 protected:
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("scara-report-" + std::to_string(::getpid()));
  std::string robot_yaml = std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml";
  std::string golden = std::string(SCARA_SAMPLES_DIR) + "/golden/part-with-hole.jprog";
  std::string err_text;

  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  int run(std::vector<std::string> args) {
    args.insert(args.begin(), {"scara-prog", "report"});
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_scara_prog(static_cast<int>(argv.size()), argv.data(), out, err);
    err_text = err.str();
    return code;
  }
  std::string read(const std::string& name) { return formats::read_file(path(name)).value_or(""); }
};

TEST_F(ReportCommand, WritesTheSameBytesTwice) {
  ASSERT_EQ(run({golden, "--robot", robot_yaml, "-o", path("a.html")}), kExitOk) << err_text;
  ASSERT_EQ(run({golden, "--robot", robot_yaml, "-o", path("b.html")}), kExitOk) << err_text;
  const auto page = read("a.html");
  EXPECT_EQ(page, read("b.html"));
  for (const char* id : {"provenance", "toolpath", "joints", "tool-speed", "timeline", "quantization"})
    EXPECT_NE(page.find(std::string("<section id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_EQ(page.find("<section id=\"against\""), std::string::npos);
  EXPECT_EQ(page.find("http"), page.find("http://www.w3.org/2000/svg"));  // no link out but the SVG namespace
  EXPECT_EQ(occurrences(page, "<svg "), 16u);  // toolpath, 12 joint charts, tool speed, timeline, quantization
}

TEST_F(ReportCommand, WithoutTheRobotSaysWhatIsMissing) {
  ASSERT_FALSE(formats::write_file_atomically(path("e.csv"),
                                              std::string(kVerifyHeader) + "\n0,0.0,1.0,2.0,0.01\n0,1.0,2.0,2.0,0.02\n")
                   .has_value());
  ASSERT_EQ(run({golden, "--verify", path("e.csv"), "-o", path("a.html")}), kExitOk) << err_text;
  const auto page = read("a.html");
  EXPECT_EQ(occurrences(page, "give --robot R.yaml"), 3u);  // toolpath, tool speed, quantization
  EXPECT_EQ(occurrences(page, "class=\"limit\""), 0u);
  EXPECT_NE(page.find("data-chart=\"verify-map\" data-series=\"1\""), std::string::npos);  // no planned drawing
}

TEST_F(ReportCommand, RefusesBadInputsWithTheirExitCodes) {
  EXPECT_EQ(run({golden, "--robot", robot_yaml}), kExitUsage);
  EXPECT_NE(err_text.find("-o REPORT.html"), std::string::npos);
  EXPECT_EQ(run({golden, "--log", path("run.csv"), "-o", path("a.html")}), kExitUsage);
  EXPECT_EQ(run({path("missing.jprog"), "-o", path("a.html")}), kExitBadInput);
  ASSERT_FALSE(formats::write_file_atomically(path("run.csv"), "phase\n").has_value());
  EXPECT_EQ(run({golden, "--robot", robot_yaml, "--log", path("run.csv"), "-o", path("a.html")}), kExitBadInput);
  EXPECT_NE(err_text.find("run.csv:1: expected the header"), std::string::npos) << err_text;
  auto other = *formats::load_jprog(golden);
  other.header.robot_fingerprint = std::string(64, 'a');
  ASSERT_FALSE(formats::write_file_atomically(path("other.jprog"), *formats::write_jprog(other)).has_value());
  EXPECT_EQ(run({path("other.jprog"), "--robot", robot_yaml, "-o", path("a.html")}), kExitValidation);
  // A log whose goals are not this program's.
  ASSERT_FALSE(formats::write_file_atomically(path("run.csv"),
                                              std::string(kRunLogHeader) + "\nprogram,0,0.000,5.0,1,2,3,4,,,,,,44\n")
                   .has_value());
  EXPECT_EQ(run({golden, "--robot", robot_yaml, "--log", path("run.csv"), "-o", path("a.html")}), kExitValidation);
  EXPECT_NE(err_text.find("run.csv:2: sample 0: goal ticks 1 2 3 4 are not the program's"), std::string::npos)
      << err_text;
  EXPECT_EQ(run({golden, "-o", path("no-such-dir/a.html")}), kExitOutput);
  EXPECT_FALSE(std::filesystem::exists(path("a.html")));  // no partial output from any refusal
}

TEST_F(ReportCommand, AnHourLongProgramStaysUnderFiveMegabytes) {
  const auto robot = test::reference_robot();
  const auto program = test::long_wandering_program(robot, 360000);
  ASSERT_FALSE(formats::write_file_atomically(path("long.jprog"), *formats::write_jprog(program)).has_value());
  ASSERT_EQ(run({path("long.jprog"), "--robot", robot_yaml, "--against", golden, "-o", path("long.html")}), kExitOk)
      << err_text;
  const auto size = std::filesystem::file_size(path("long.html"));
  EXPECT_LT(size, 5u * 1000 * 1000) << size << " bytes";
  // Decimated to at most two points per pixel column (860) in each of the 12 joint charts.
  const auto page = read("long.html");
  std::size_t charts = 0;
  for (auto at = page.find("data-chart=\"joint-"); at != std::string::npos;
       at = page.find("data-chart=\"joint-", at + 1)) {
    ++charts;
    const auto points = page.find("<polyline points=\"", at) + 18;
    const auto end = page.find('"', points);
    ASSERT_LT(end, page.find("</svg>", at));
    EXPECT_LE(static_cast<std::size_t>(std::count(page.begin() + points, page.begin() + end, ' ')) + 1, 2u * 860);
    EXPECT_GT(std::count(page.begin() + points, page.begin() + end, ' '), 860);
  }
  EXPECT_EQ(charts, 12u);
}

}  // namespace
}  // namespace scara::compiler::cli
