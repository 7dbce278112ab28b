// scara-cc --outline centerline on the line-art sample: what it refuses and what it writes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <sstream>

#include "compiler/cli/scara_cc.hpp"
#include "formats/atomic_file.hpp"
#include "base/exit_codes.hpp"

namespace scara::testing {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = 0;
  std::string err;
};

Result compile(const std::string& output, std::vector<std::string> extra) {
  std::vector<std::string> args = {"scara-cc", SCARA_SAMPLES_DIR "/photos/line-art.jpg", "-o", output, "--robot",
                                   SCARA_SAMPLES_DIR "/robot/scara.yaml", "--calib", SCARA_SAMPLES_DIR "/calib/reference-camera.yaml",
                                   "--outline", "centerline"};
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = compiler::cli::run_scara_cc(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, err.str()};
}

const fs::path& dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("scara-centerline-cli-" + std::to_string(::getpid()));
    fs::create_directories(p);
    return p;
  }();
  return d;
}

TEST(CenterlineCli, ToolpathHasOpenPathsEndingAwayFromTheirStart) {
  const std::string csv = (dir() / "line-art.toolpath.csv").string();
  const Result r = compile(csv, {"--emit", "toolpath"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.err.find("6 open and 1 closed strokes"), std::string::npos) << r.err;
  // Per ring: its first and last draw rows; 6 rings end away from where they start, 1 returns.
  std::istringstream in(*formats::read_file(csv));
  std::string line;
  std::getline(in, line);
  std::map<int, std::pair<std::string, std::string>> ends;  // order -> (first x,y, last x,y)
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    if (f[2] != "draw") continue;
    auto& e = ends[std::stoi(f[0])];
    if (e.first.empty()) e.first = f[4] + "," + f[5];
    e.second = f[4] + "," + f[5];
  }
  ASSERT_EQ(ends.size(), 7u);
  int open = 0;
  for (const auto& [order, e] : ends) open += e.first != e.second;
  EXPECT_EQ(open, 6);
}

TEST(CenterlineCli, RefusesContoursAndToolRadius) {
  const Result contours = compile((dir() / "c.csv").string(), {"--emit", "contours"});
  EXPECT_EQ(contours.code, kExitUsage);
  EXPECT_NE(contours.err.find("use --emit toolpath"), std::string::npos) << contours.err;
  const Result radius = compile((dir() / "r.jprog").string(), {"--tool-radius", "0.5"});
  EXPECT_EQ(radius.code, kExitBadInput);
  EXPECT_NE(radius.err.find("needs closed outlines"), std::string::npos) << radius.err;
  EXPECT_FALSE(fs::exists(dir() / "c.csv"));
  EXPECT_FALSE(fs::exists(dir() / "r.jprog"));
}

class CleanUp : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(dir()); }
};
const auto* const kCleanUp = ::testing::AddGlobalTestEnvironment(new CleanUp);

}  // namespace
}  // namespace scara::testing
