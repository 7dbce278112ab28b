// scara-cc end to end, in-process: synthetic photos drawn with OpenCV, an affine calibration
// fitted from exact point pairs, the reference robot.
#include "compiler/cli/scara_cc.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "compiler/calibration/calibration.hpp"
#include "compiler/planning/plan.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "robot/program_check.hpp"

namespace scara::compiler::cli {
namespace {

namespace fs = std::filesystem;

class ScaraCcTest : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("scara-cc-" + std::to_string(::getpid()));
  std::string robot_yaml = std::string(SCARA_SAMPLES_DIR) + "/robot/scara.yaml";
  std::string out_text, err_text;

  void SetUp() override {
    fs::create_directories(dir);
    // 0.25 mm per px; the image centre (640, 360) lands at (170, 0) mm, well inside the reach.
    std::vector<PointPair> pairs = {{{0, 0}, {80, 160}}, {{1280, 0}, {80, -160}}, {{0, 720}, {260, 160}},
                                    {{1280, 720}, {260, -160}}};
    const auto report = fit(pairs, PlaneModel::kAffine);
    ASSERT_TRUE(report.has_value());
    ASSERT_FALSE(formats::write_file_atomically(path("calib.yaml"), calibration_yaml(report->calibration)));
    photo("washer.png", true, false);
    photo("parts.png", true, true);
    photo("blank.png", false, false);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }

  void photo(const std::string& name, bool washer, bool more) {
    cv::Mat img(720, 1280, CV_8UC3, cv::Scalar(235, 235, 235));
    if (washer) {
      cv::rectangle(img, {500, 250}, {780, 470}, cv::Scalar(20, 20, 20), cv::FILLED);
      cv::circle(img, {640, 360}, 50, cv::Scalar(235, 235, 235), cv::FILLED);
    }
    if (more) cv::circle(img, {300, 200}, 60, cv::Scalar(15, 15, 15), cv::FILLED);
    cv::GaussianBlur(img, img, {5, 5}, 1.2);
    ASSERT_TRUE(cv::imwrite(path(name), img));
  }

  int run(std::vector<std::string> args, bool with_robot_and_calib = true) {
    args.insert(args.begin(), "scara-cc");
    if (with_robot_and_calib) args.insert(args.end(), {"--robot", robot_yaml, "--calib", path("calib.yaml")});
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run_scara_cc(static_cast<int>(argv.size()), argv.data(), out, err);
    out_text = out.str();
    err_text = err.str();
    return code;
  }
  std::size_t entries() const { return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {})); }
};

TEST_F(ScaraCcTest, CompilesAPhotoIntoAValidProgram) {
  ASSERT_EQ(run({path("washer.png"), "-o", path("washer.jprog")}), kExitOk) << err_text;
  const auto program = formats::load_jprog(path("washer.jprog"));
  ASSERT_TRUE(program.has_value()) << program.error().describe();
  const auto robot = robot::load_robot_description(robot_yaml);
  EXPECT_EQ(program->header.robot_fingerprint, robot->fingerprint);
  EXPECT_FALSE(robot::check_program(*robot, program->body).has_value());
  int rings = 0;
  for (const auto& seg : program->body.segments) rings += seg.kind == robot::SegmentKind::draw;
  EXPECT_EQ(rings, 2);  // the outer ring and the hole
  EXPECT_EQ(program->header.calibration_model, "affine");
  EXPECT_EQ(program->header.options.front().first, "camera_fingerprint");
}

// The tone curve: --tone over the camera file's, sRGB without either; printed in the header.
// Each stage note says whether to act: what the stage did is "note, nothing to do"; a part at
// the image border is "check the preview".
TEST_F(ScaraCcTest, NotesSayWhetherToAct) {
  cv::Mat img(720, 1280, CV_8UC3, cv::Scalar(235, 235, 235));
  cv::rectangle(img, {500, 250}, {780, 470}, cv::Scalar(20, 20, 20), cv::FILLED);
  cv::rectangle(img, {0, 100}, {120, 200}, cv::Scalar(20, 20, 20), cv::FILLED);  // cut by the border
  cv::GaussianBlur(img, img, {5, 5}, 1.2);
  ASSERT_TRUE(cv::imwrite(path("border.png"), img));
  ASSERT_EQ(run({path("border.png"), "-o", path("border.jprog")}), kExitOk) << err_text;
  const auto line_with = [&](const std::string& what) {
    const std::size_t at = err_text.find(what);
    if (at == std::string::npos) return std::string();
    const std::size_t begin = err_text.rfind('\n', at) + 1;  // npos + 1 is 0: the first line
    return err_text.substr(begin, err_text.find('\n', at) - begin);
  };
  EXPECT_NE(line_with("touches the image border: skipped").find(": check the preview: object "), std::string::npos) << err_text;
  // The kept rectangle's corners: rebuilt sharp, or kept as arcs.
  const std::string corners = line_with("corners rebuilt").empty() ? line_with("fillets kept as the arc") : line_with("corners rebuilt");
  EXPECT_NE(corners.find(": note, nothing to do: "), std::string::npos) << err_text;
}

TEST_F(ScaraCcTest, ToneIsInTheHeaderAndABadOneIsAUsageError) {
  const auto tone_of = [&](const std::string& file) {
    const auto program = formats::load_jprog(path(file));
    for (const auto& [key, value] : program->header.options)
      if (key == "tone") return value;
    return std::string("(none)");
  };
  ASSERT_EQ(run({path("washer.png"), "-o", path("srgb.jprog")}), kExitOk) << err_text;
  EXPECT_EQ(tone_of("srgb.jprog"), "srgb");
  CameraModel camera;
  camera.image_width_px = 1280;
  camera.image_height_px = 720;
  camera.fx_px = camera.fy_px = 1000;
  camera.cx_px = 640;
  camera.cy_px = 360;
  camera.tone = {ToneCurve::Kind::kGamma, 1.8};
  ASSERT_FALSE(formats::write_file_atomically(path("camera.yaml"), camera_yaml(camera)));
  ASSERT_EQ(run({path("washer.png"), "-o", path("camera.jprog"), "--camera", path("camera.yaml")}), kExitOk) << err_text;
  EXPECT_EQ(tone_of("camera.jprog"), "gamma 1.8");
  ASSERT_EQ(run({path("washer.png"), "-o", path("linear.jprog"), "--camera", path("camera.yaml"), "--tone", "linear"}), kExitOk)
      << err_text;
  EXPECT_EQ(tone_of("linear.jprog"), "linear");
  EXPECT_EQ(run({path("washer.png"), "-o", path("bad.jprog"), "--tone", "gamma 9"}), kExitUsage);
  EXPECT_NE(err_text.find("--tone"), std::string::npos) << err_text;
  EXPECT_FALSE(fs::exists(path("bad.jprog")));
}

TEST_F(ScaraCcTest, SameInputsGiveTheSameBytesAloneAndInABatch) {
  ASSERT_EQ(run({path("parts.png"), "-o", path("a.jprog")}), kExitOk) << err_text;
  ASSERT_EQ(run({path("parts.png"), "-o", path("b.jprog")}), kExitOk) << err_text;
  fs::create_directories(dir / "batch");
  ASSERT_EQ(run({path("washer.png"), path("parts.png"), "-O", path("batch"), "--jobs", "2"}), kExitOk) << err_text;
  const auto a = formats::read_file(path("a.jprog"));
  EXPECT_TRUE(a == formats::read_file(path("b.jprog")));
  EXPECT_TRUE(a == formats::read_file(path("batch/parts.jprog")));
  ASSERT_EQ(run({path("washer.png"), "-o", path("washer.jprog")}), kExitOk);
  EXPECT_TRUE(formats::read_file(path("washer.jprog")) == formats::read_file(path("batch/washer.jprog")));
}

TEST_F(ScaraCcTest, RobotAndCalibrationAreRequired) {
  EXPECT_EQ(run({path("washer.png"), "-o", path("x.jprog"), "--calib", path("calib.yaml")}, false), kExitUsage);
  EXPECT_NE(err_text.find("--robot"), std::string::npos);
  EXPECT_EQ(run({path("washer.png"), "-o", path("x.jprog"), "--robot", robot_yaml}, false), kExitUsage);
  EXPECT_NE(err_text.find("--calib"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("x.jprog")));
}

TEST_F(ScaraCcTest, ABadCalibrationOrCameraFileIsNamedOnce) {
  ASSERT_FALSE(formats::write_file_atomically(path("bad.yaml"), "format: x\n"));
  const auto times_named = [&](const std::string& name) {
    std::size_t n = 0;
    for (auto at = err_text.find(name); at != std::string::npos; at = err_text.find(name, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(run({path("washer.png"), "-o", path("x.jprog"), "--robot", robot_yaml, "--calib", path("bad.yaml")}, false),
            kExitBadInput);
  EXPECT_EQ(times_named(path("bad.yaml")), 1u) << err_text;
  EXPECT_EQ(run({path("washer.png"), "-o", path("x.jprog"), "--camera", path("bad.yaml")}), kExitBadInput);
  EXPECT_EQ(times_named(path("bad.yaml")), 1u) << err_text;
  EXPECT_EQ(run({path("washer.png"), "-o", path("x.jprog"), "--robot", robot_yaml, "--calib", path("none.yaml")}, false),
            kExitBadInput);
  EXPECT_EQ(times_named(path("none.yaml")), 1u) << err_text;
}

TEST_F(ScaraCcTest, AFailedCompileLeavesTheOldOutputAndNoTemporary) {
  ASSERT_FALSE(formats::write_file_atomically(path("keep.jprog"), "old\n"));
  const auto before = entries();
  EXPECT_EQ(run({path("blank.png"), "-o", path("keep.jprog")}), kExitNothingFound) << err_text;
  EXPECT_EQ(formats::read_file(path("keep.jprog")), "old\n");
  EXPECT_EQ(entries(), before);
  EXPECT_EQ(run({path("no-such.png"), "-o", path("keep.jprog")}), kExitBadInput);
  EXPECT_EQ(formats::read_file(path("keep.jprog")), "old\n");
}

TEST_F(ScaraCcTest, UnreachablePlacementIsNamed) {
  EXPECT_EQ(run({path("washer.png"), "-o", path("far.jprog"), "--place", "400,0"}), kExitUnreachable) << err_text;
  EXPECT_FALSE(fs::exists(path("far.jprog")));
  EXPECT_NE(err_text.find("ring"), std::string::npos) << err_text;
}

TEST_F(ScaraCcTest, EmitStopsAfterAStage) {
  ASSERT_EQ(run({path("washer.png"), "-o", "-", "--emit", "contours"}), kExitOk) << err_text;
  EXPECT_EQ(out_text.substr(0, out_text.find('\n')), "ring,role,x_mm,y_mm");
  ASSERT_EQ(run({path("washer.png"), "-o", "-", "--emit", "toolpath"}), kExitOk) << err_text;
  EXPECT_EQ(out_text.substr(0, out_text.find('\n')), "order,ring,kind,point,x_mm,y_mm,z_mm,phi_deg,elbow");
  EXPECT_EQ(run({path("washer.png"), "-o", "-", "--emit", "gcode"}), kExitUsage);
}

TEST_F(ScaraCcTest, ConfigFileGivesTheSameOptionsWithRelativePaths) {
  fs::create_directories(dir / "shop");
  fs::copy_file(path("calib.yaml"), dir / "shop" / "calib.yaml");
  std::ofstream(dir / "shop" / "scara-cc.cfg") << "robot = " << robot_yaml << "\ncalib = calib.yaml\nfeed = 15\n";
  ASSERT_EQ(run({path("washer.png"), "-o", path("cfg.jprog"), "--config", path("shop/scara-cc.cfg")}, false), kExitOk)
      << err_text;
  const auto cfg = formats::load_jprog(path("cfg.jprog"));
  ASSERT_TRUE(cfg.has_value());
  const auto& options = cfg->header.options;
  EXPECT_NE(std::find(options.begin(), options.end(), std::pair<std::string, std::string>{"plan.feed", "15.000"}),
            options.end());
  // The command line wins over the file.
  ASSERT_EQ(run({path("washer.png"), "-o", path("cli.jprog"), "--config", path("shop/scara-cc.cfg"), "--feed", "12"}, false),
            kExitOk);
  const auto cli = formats::load_jprog(path("cli.jprog"));
  EXPECT_NE(std::find(cli->header.options.begin(), cli->header.options.end(),
                      std::pair<std::string, std::string>{"plan.feed", "12.000"}),
            cli->header.options.end());
}

TEST_F(ScaraCcTest, BatchReportsFailuresAndCompilesTheRest) {
  fs::create_directories(dir / "out");
  EXPECT_EQ(run({path("blank.png"), path("washer.png"), "-O", path("out")}), kExitNothingFound);
  EXPECT_TRUE(fs::exists(dir / "out" / "washer.jprog"));
  EXPECT_FALSE(fs::exists(dir / "out" / "blank.jprog"));
  EXPECT_NE(err_text.find("1 of 2 photos compiled, 1 failed"), std::string::npos) << err_text;
}

// The attribute `name="..."` of the first element starting with `tag` after `from`, as a number.
double svg_number(const std::string& svg, const std::string& tag, const std::string& name, std::size_t from = 0) {
  const std::size_t at = svg.find(tag, from);
  const std::size_t key = svg.find(" " + name + "=\"", at);
  return std::stod(svg.substr(key + name.size() + 3));
}

// The washer's square covers pixel columns 500..780 and rows 250..470: in the photo's own
// corner-based frame its middle is (640.5, 360.5). The outline drawn over the photo must share
// that middle (a tone curve or blur may move edges in or out, never the middle).
TEST_F(ScaraCcTest, PreviewOutlinesLieOnThePhotosPixels) {
  ASSERT_EQ(run({path("washer.png"), "-o", path("w.jprog"), "--preview", path("w.svg")}), kExitOk) << err_text;
  const auto svg = formats::read_file(path("w.svg"));
  ASSERT_TRUE(svg.has_value());
  const double x = svg_number(*svg, "<image", "x"), y = svg_number(*svg, "<image", "y");
  const double k = svg_number(*svg, "<image", "width") / 1280;
  ASSERT_DOUBLE_EQ(svg_number(*svg, "<image", "height") / 720, k);
  const std::size_t outer = svg->rfind("<polygon", svg->find("stroke=\"#2ca02c\""));
  std::istringstream points(svg->substr(svg->find("points=\"", outer) + 8));
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (std::string xy; points >> xy && xy.find('"') == std::string::npos;) {
    const double px = std::stod(xy), py = std::stod(xy.substr(xy.find(',') + 1));
    x0 = std::min(x0, px), x1 = std::max(x1, px), y0 = std::min(y0, py), y1 = std::max(y1, py);
  }
  const double mid_u = ((x0 + x1) / 2 - x) / k, mid_v = ((y0 + y1) / 2 - y) / k;  // photo's corner-based px
  std::printf("outline middle in the photo: (%.3f, %.3f) px, the square's (640.5, 360.5)\n", mid_u, mid_v);
  EXPECT_NEAR(mid_u, 640.5, 0.1);
  EXPECT_NEAR(mid_v, 360.5, 0.1);
}

TEST_F(ScaraCcTest, PreviewsShowPhotoToolpathAndOrder) {
  ASSERT_EQ(run({path("parts.png"), "-o", path("p.jprog"), "--preview", path("p.svg"), "--preview", path("p.png")}), kExitOk)
      << err_text;
  const auto svg = formats::read_file(path("p.svg"));
  ASSERT_TRUE(svg.has_value());
  EXPECT_NE(svg->find("<image"), std::string::npos);
  EXPECT_NE(svg->find("stroke-dasharray"), std::string::npos);  // pen-up travel
  EXPECT_NE(svg->find(">3</text>"), std::string::npos);          // third ring in drawing order
  const auto png = formats::read_file(path("p.png"));
  ASSERT_TRUE(png.has_value());
  EXPECT_EQ(png->substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(run({path("parts.png"), "-o", path("p.jprog"), "--preview", path("p.pdf")}), kExitUsage);
}

TEST_F(ScaraCcTest, HelpListsEveryOptionWithDefaults) {
  ASSERT_EQ(run({"--help"}, false), kExitOk);
  for (const auto& key : plan_option_keys()) EXPECT_NE(out_text.find("--" + key), std::string::npos) << key;
  EXPECT_NE(out_text.find("[20.000]"), std::string::npos);
  EXPECT_NE(out_text.find("min_area_mm2=20"), std::string::npos);
  EXPECT_NE(out_text.find("exit codes"), std::string::npos);
  EXPECT_NE(out_text.find("A batch exits with the code of\nthe first photo that failed"), std::string::npos);
}

}  // namespace
}  // namespace scara::compiler::cli
