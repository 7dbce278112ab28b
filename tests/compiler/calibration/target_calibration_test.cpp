// scara-calib target and --target: the printable SVG, and synthetic photos of a printed target
// lying at a known place through a known camera; the fitted mapping against the true one.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "compiler/calibration/calibration.hpp"
#include "calib_cli.hpp"
#include "compiler/calibration/target_pattern.hpp"
#include "formats/atomic_file.hpp"
#include "marks_photo.hpp"
#include "shape_classes.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"

namespace scara::testing {
namespace {

namespace fs = std::filesystem;

// The target's dark parts in robot mm at the placement.
std::vector<geometry::ShapeMm> printed(const compiler::TargetSpec& spec, const compiler::TargetPlacement& place) {
  std::vector<geometry::ShapeMm> shapes;
  const double cs = std::cos(place.rot_rad), sn = std::sin(place.rot_rad);
  for (const auto& ring : compiler::target_dark_rings(spec, 96)) {
    geometry::RingMm r;
    for (const auto& q : ring)
      r.points.push_back({place.origin_mm.x_mm + cs * q[0] - sn * q[1], place.origin_mm.y_mm + sn * q[0] + cs * q[1]});
    shapes.push_back({r, {}});
  }
  return shapes;
}

struct Case {
  std::string pattern;
  double pitch_mm;
  compiler::TargetPlacement place;
  std::string origin_text;
  MarksCamera camera;
};

void check(const std::string& name, const Case& k, const char* what) {
  const fs::path d = temp_dir(name);
  const auto spec = compiler::parse_target_pattern(k.pattern, k.pitch_mm);
  ASSERT_TRUE(spec);
  const SyntheticScene scene = marks_scene({}, k.camera, printed(*spec, k.place));
  cv::imwrite((d / "target.png").string(), render(scene));
  std::string args = "--target " + (d / "target.png").string() + " --pattern " + k.pattern + " --pitch-mm " +
                     std::to_string(k.pitch_mm) + " --target-origin " + k.origin_text + " -o " + (d / "calib.yaml").string();
  if (k.camera.lens) {
    formats::write_file_atomically((d / "camera.yaml").string(), compiler::camera_yaml(*k.camera.lens));
    args += " --camera " + (d / "camera.yaml").string();
  }
  const CliRun r = run(args, d);
  ASSERT_EQ(r.code, kExitOk) << r.out;
  const auto fitted = compiler::load_calibration((d / "calib.yaml").string());
  ASSERT_TRUE(fitted);
  // The target's area: its points' bounding box in robot mm.
  std::array<double, 4> area{1e9, 1e9, -1e9, -1e9};
  for (int c = 0; c < spec->columns; ++c)
    for (int rr = 0; rr < spec->rows; ++rr) {
      const auto p = compiler::target_point_mm(*spec, k.place, c, rr);
      area = {std::min(area[0], p.x_mm), std::min(area[1], p.y_mm), std::max(area[2], p.x_mm), std::max(area[3], p.y_mm)};
    }
  const auto robot = *robot::load_robot_description(SCARA_SAMPLES_DIR "/robot/scara.yaml");
  const MappingError e = mapping_error(scene, *fitted, robot, 0.5, 2.0, area);
  std::printf("[ figures ] %s: target area max %.4f mm (%d points); fit rms %.4f mm\n", what, e.max_mm, e.points, fitted->rms_mm);
  EXPECT_GT(e.points, 10000);
  EXPECT_LT(e.max_mm, 0.1) << r.out;
  fs::remove_all(d);
}

TEST(Target, SvgIsTrueSizeAndDeterministic) {
  const fs::path d = temp_dir("svg");
  ASSERT_EQ(run("target --pattern circles:7x5 --pitch-mm 20 -o " + (d / "a.svg").string(), d).code, kExitOk);
  ASSERT_EQ(run("target --pattern circles:7x5 --pitch-mm 20 -o " + (d / "b.svg").string(), d).code, kExitOk);
  const auto a = formats::read_file((d / "a.svg").string());
  ASSERT_TRUE(a);
  EXPECT_EQ(a, formats::read_file((d / "b.svg").string()));
  EXPECT_NE(a->find("width=\"185.000mm\" height=\"155.000mm\""), std::string::npos) << a->substr(0, 300);
  EXPECT_NE(a->find("r=\"5.000\""), std::string::npos);
  EXPECT_EQ(run("target --pattern circles:5x5 --pitch-mm 20 -o " + (d / "c.svg").string(), d).code, kExitUsage);
  EXPECT_FALSE(fs::exists(d / "c.svg"));
  fs::remove_all(d);
}

TEST(Target, CirclesWithLens) {
  Case k{"circles:7x5", 20, {{95, 125}, std::numbers::pi / 2}, "95,125,90", {}};
  k.camera.lens = reference_lens();
  check("circles", k, "circles:7x5 pitch 20, lens, blur 0.8, noise 2");
}

TEST(Target, ChessboardTurnedAndTilted) {
  Case k{"chessboard:9x6", 12, {{30, 220}, -std::numbers::pi / 2}, "30,220,-90", {}};
  k.camera.keystone_px = 30;
  check("chess", k, "chessboard:9x6 pitch 12, turned -90 deg, keystone 30 px");
}

TEST(Target, AMissingTargetFails) {
  const fs::path d = temp_dir("none");
  const SyntheticScene scene = marks_scene({}, MarksCamera{}, {});
  cv::imwrite((d / "blank.png").string(), render(scene));
  const CliRun r = run("--target " + (d / "blank.png").string() + " --pattern circles:7x5 --pitch-mm 20 --target-origin 0,0,0 -o " +
                           (d / "calib.yaml").string(),
                       d);
  EXPECT_EQ(r.code, kExitNothingFound) << r.out;
  EXPECT_FALSE(fs::exists(d / "calib.yaml"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace scara::testing
