// scara-calib run in-process through run_scara_calib: what goes to out and err, and the exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "base/exit_codes.hpp"
#include "compiler/calibration/calibration.hpp"
#include "compiler/cli/scara_calib.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

struct CalibRun {
  int code = -1;
  std::string out, err;
};

CalibRun calib(std::vector<std::string> args) {
  args.insert(args.begin(), "scara-calib");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  CalibRun r;
  r.code = cli::run_scara_calib(static_cast<int>(argv.size()), argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

TEST(RunScaraCalib, HelpGoesToOut) {
  const CalibRun r = calib({"--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("scara-calib --points PAIRS.csv"), std::string::npos);
  EXPECT_NE(r.out.find("Exit codes: 0 ok"), std::string::npos);
  EXPECT_EQ(r.err, "");
}

TEST(RunScaraCalib, UsageErrorsGoToErrWithExit2) {
  const CalibRun none = calib({});
  EXPECT_EQ(none.code, kExitUsage);
  EXPECT_EQ(none.out, "");
  EXPECT_NE(none.err.find("scara-calib: give exactly one of --points"), std::string::npos) << none.err;
  const CalibRun marks = calib({"marks", "-o", "marks.jprog"});
  EXPECT_EQ(marks.code, kExitUsage);
  EXPECT_EQ(marks.err, "scara-calib: marks: --robot R.yaml is required\n");
}

TEST(RunScaraCalib, PointsFitPrintsItsReportAndWritesTheCalibration) {
  const auto path = std::filesystem::temp_directory_path() / "run_scara_calib_test.yaml";
  std::filesystem::remove(path);
  const CalibRun r = calib({"--points", kSamples + "/calib/paper-points.csv", "--model", "paper", "-o", path.string()});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("rms"), std::string::npos) << r.out;
  const auto written = load_calibration(path.string());
  ASSERT_TRUE(written) << written.error();
  EXPECT_EQ(written->model, PlaneModel::kPaper);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace scara::compiler
