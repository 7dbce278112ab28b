// scara-verify's command line: outputs, exit codes and its clear failures (run in-process).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "compiler/calibration/calibration.hpp"
#include "after_photo.hpp"
#include "compiler/verify/scara_verify.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"

namespace scara::testing {
namespace {

namespace fs = std::filesystem;

const std::string kRobot = SCARA_SAMPLES_DIR "/robot/scara.yaml";
const std::string kProgram = SCARA_SAMPLES_DIR "/golden/part-with-hole.jprog";

struct Files {
  fs::path dir;
  std::string photo, calib, camera;
};

// One faithful after-photo with its calibration and camera files, written once.
const Files& files() {
  static const Files f = [] {
    Files x;
    x.dir = fs::temp_directory_path() / ("scara-verify-cli-" + std::to_string(::getpid()));
    fs::create_directories(x.dir);
    const auto robot = *robot::load_robot_description(kRobot);
    const auto program = *formats::load_jprog(kProgram);
    const AfterPhoto photo = render_after_photo(drawn_path(robot, program.body, {}), 0.8);
    x.photo = (x.dir / "after.png").string();
    x.calib = (x.dir / "calib.yaml").string();
    x.camera = (x.dir / "camera.yaml").string();
    cv::imwrite(x.photo, photo.image);
    formats::write_file_atomically(x.calib, compiler::calibration_yaml(photo.calibration));
    formats::write_file_atomically(x.camera, compiler::camera_yaml(photo.camera));
    return x;
  }();
  return f;
}

struct Result {
  int code = 0;
  std::string out, err;
};

Result run(std::vector<std::string> args) {
  args.insert(args.begin(), "scara-verify");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = compiler::verify::run_scara_verify(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

std::vector<std::string> photo_args() {
  return {kProgram, "--robot", kRobot, "--calib", files().calib, "--camera", files().camera, "--photo", files().photo};
}

TEST(ScaraVerify, MeasuresAndWritesTheThreeOutputs) {
  const fs::path csv = files().dir / "err.csv", json = files().dir / "summary.json", svg = files().dir / "err.svg";
  auto args = photo_args();
  args.insert(args.end(), {"--csv", csv.string(), "--summary", json.string(), "--plot", svg.string()});
  const Result r = run(args);
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find("measured"), std::string::npos);
  const auto csv_text = formats::read_file(csv.string());
  ASSERT_TRUE(csv_text);
  EXPECT_EQ(csv_text->substr(0, csv_text->find('\n')), "ring,s_mm,x_mm,y_mm,error_mm");
  const auto summary = formats::read_file(json.string());
  ASSERT_TRUE(summary);
  for (const char* key : {"\"points\"", "\"rms_mm\"", "\"p95_mm\"", "\"max_mm\"", "\"covered_fraction\"", "\"covered_wide_fraction\"", "\"ink_rms_mm\"", "\"stray_mm\"", "\"rings\""})
    EXPECT_NE(summary->find(key), std::string::npos) << key;
  const auto plot = formats::read_file(svg.string());
  ASSERT_TRUE(plot);
  EXPECT_NE(plot->find("<svg"), std::string::npos);
  EXPECT_NE(plot->find("data:image/png;base64"), std::string::npos);
  // Deterministic: the same inputs give the same bytes.
  ASSERT_EQ(run(args).code, kExitOk);
  EXPECT_EQ(*formats::read_file(csv.string()), *csv_text);
  EXPECT_EQ(*formats::read_file(json.string()), *summary);
  EXPECT_EQ(*formats::read_file(svg.string()), *plot);
}

TEST(ScaraVerify, MaxErrorOverTheLimitHasItsOwnExitCode) {
  auto args = photo_args();
  args.insert(args.end(), {"--max-error-mm", "0.01"});
  const Result over = run(args);
  EXPECT_EQ(over.code, kExitOverTolerance);
  EXPECT_NE(over.err.find("over --max-error-mm"), std::string::npos);
  args.back() = "1";
  EXPECT_EQ(run(args).code, kExitOk);
}

TEST(ScaraVerify, CameraOfAnotherImageSizeIsRefused) {
  auto camera = compiler::load_camera(files().camera);
  camera->image_width_px = 640;
  camera->image_height_px = 480;
  camera->cx_px = 320;  // a valid model, only for another image size
  camera->cy_px = 240;
  const std::string path = (files().dir / "camera-640.yaml").string();
  formats::write_file_atomically(path, compiler::camera_yaml(*camera));
  auto args = photo_args();
  args[6] = path;
  const Result r = run(args);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("calibrated at 640x480"), std::string::npos) << r.err;
}

TEST(ScaraVerify, ABadCalibrationOrCameraFileIsNamedOnce) {
  const std::string bad = (files().dir / "bad.yaml").string();
  formats::write_file_atomically(bad, "format: x\n");
  for (const std::size_t slot : {std::size_t{4}, std::size_t{6}}) {
    auto args = photo_args();
    args[slot] = bad;
    const Result r = run(args);
    EXPECT_EQ(r.code, kExitBadInput);
    const auto first = r.err.find(bad);
    ASSERT_NE(first, std::string::npos) << r.err;
    EXPECT_EQ(r.err.find(bad, first + 1), std::string::npos) << r.err;
  }
}

TEST(ScaraVerify, CalibrationThatPutsThePathOutsideThePhotoIsRefused) {
  auto calib = *compiler::load_calibration(files().calib);
  for (int i = 0; i < 6; ++i) calib.px_to_mm[static_cast<std::size_t>(i)] *= 0.5;  // made for an image twice the size
  const std::string path = (files().dir / "calib-half.yaml").string();
  formats::write_file_atomically(path, compiler::calibration_yaml(calib));
  auto args = photo_args();
  args[4] = path;
  const Result r = run(args);
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("another image size"), std::string::npos) << r.err;
}

TEST(ScaraVerify, BlankPhotoHasNoStroke) {
  const std::string blank = (files().dir / "blank.png").string();
  cv::imwrite(blank, cv::Mat(720, 1280, CV_8U, cv::Scalar(200)));
  auto args = photo_args();
  args[8] = blank;
  const Result r = run(args);
  EXPECT_EQ(r.code, kExitNothingFound);
  EXPECT_NE(r.err.find("no stroke"), std::string::npos) << r.err;
}

TEST(ScaraVerify, StrokesAwayFromThePathDoNotOverlap) {
  const auto robot = *robot::load_robot_description(kRobot);
  const auto program = *formats::load_jprog(kProgram);
  const AfterPhoto photo = render_after_photo(drawn_path(robot, program.body, {.dx_mm = 8, .dy_mm = 6}), 0.8);
  const std::string path = (files().dir / "elsewhere.png").string();
  cv::imwrite(path, photo.image);
  auto args = photo_args();
  args[8] = path;
  const Result r = run(args);
  EXPECT_EQ(r.code, kExitNothingFound);
  EXPECT_NE(r.err.find("do not overlap"), std::string::npos) << r.err;
}

TEST(ScaraVerify, UsageAndOtherRobot) {
  EXPECT_EQ(run({kProgram, "--robot", kRobot}).code, kExitUsage);
  EXPECT_EQ(run({kProgram, "--robot", kRobot, "--photo", files().photo}).code, kExitUsage);  // no --calib
  EXPECT_EQ(run({kProgram, "--robot", kRobot, "--photo", files().photo, "--log", "x.csv", "--calib", files().calib}).code, kExitUsage);
  auto text = *formats::read_file(kRobot);
  text.replace(text.find("name:"), 5, "name: other #");
  const std::string other = (files().dir / "other-robot.yaml").string();
  formats::write_file_atomically(other, text);
  auto args = photo_args();
  args[2] = other;
  const Result r = run(args);
  EXPECT_EQ(r.code, kExitValidation) << r.err;
}

// The temporary folder goes when the tests end.
class CleanUp : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(fs::temp_directory_path() / ("scara-verify-cli-" + std::to_string(::getpid()))); }
};
const auto* const kCleanUp = ::testing::AddGlobalTestEnvironment(new CleanUp);

}  // namespace
}  // namespace scara::testing
