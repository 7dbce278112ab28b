// The fit judged against the photo's noise, and the arm calibrating itself: marks drawn with both
// elbows by an arm whose links, joint zeros and pen differ from its description, photographed,
// fitted with --fit-arm; the identifiable parameters against the truth, and a part compiled with
// the fitted description and drawn by that arm against the object.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <regex>

#include "compiler/calibration/calibration.hpp"
#include "calib_cli.hpp"
#include "compiler/calibration/marks_layout.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "marks_photo.hpp"
#include "robot/description_yaml.hpp"
#include "shape_classes.hpp"
#include "base/exit_codes.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::testing {
namespace {

namespace fs = std::filesystem;

const std::string kRobot = SCARA_SAMPLES_DIR "/robot/scara.yaml";

// What differs in the "true" arm from its description: links (mm), joint offsets (true joint
// value at a tick minus the description's, rad), and the pen's offset to the left of link 4.
struct ArmErrors {
  robot::Links dl;
  std::array<double, robot::kJointCount> offset_rad{};
  double pen_lateral_mm = 0;
};

const robot::RobotDescription& nominal() {
  static const robot::RobotDescription robot = *robot::load_robot_description(kRobot);
  return robot;
}

// The true arm as a description: other links, zero ticks moved by the offsets.
robot::RobotDescription true_arm(const ArmErrors& e) {
  robot::RobotDescription r = nominal();
  r.links.l1_mm += e.dl.l1_mm;
  r.links.l2_mm += e.dl.l2_mm;
  r.links.l3_mm += e.dl.l3_mm;
  r.links.l4_mm += e.dl.l4_mm;
  for (std::size_t k = 1; k < robot::kJointCount; ++k) {
    auto& j = r.joints[k];
    j.servo.zero_tick -= j.servo.sign * e.offset_rad[k] / robot::joint_units_per_tick(j);
  }
  return r;
}

// Joint offset of a description's zero tick against the nominal one, rad.
double offset_of(const robot::RobotDescription& r, std::size_t k) {
  const auto& n = nominal().joints[k];
  return n.servo.sign * (n.servo.zero_tick - r.joints[k].servo.zero_tick) * robot::joint_units_per_tick(n);
}

struct Photo {
  fs::path dir;
  std::string marks_path, photo_path, camera_path;
  SyntheticScene scene;
};

// The marks program made by the CLI (`marks_args`), drawn by the true arm, photographed through the
// reference camera with its lens.
Photo marks_photo(const std::string& name, const std::string& marks_args, const ArmErrors& errors, std::uint64_t seed = 3,
                  const std::optional<MarksCamera>& camera = std::nullopt) {
  Photo p;
  p.dir = temp_dir(name);
  p.marks_path = (p.dir / "marks.jprog").string();
  const CliRun made = run("marks --robot " + kRobot + " " + marks_args + " -o " + p.marks_path, p.dir);
  EXPECT_EQ(made.code, kExitOk) << made.out;
  std::printf("[ figures ] marks %s: %s", marks_args.c_str(), made.out.c_str());
  const auto program = *formats::load_jprog(p.marks_path);
  MarksCamera cam;
  cam.lens = reference_lens();
  cam.seed = seed;
  if (camera) cam = *camera;
  p.scene = marks_scene(drawn_marks(true_arm(errors), program.body, 0.8, errors.pen_lateral_mm), cam);
  p.photo_path = (p.dir / "marks.png").string();
  cv::imwrite(p.photo_path, render(p.scene));
  p.camera_path = (p.dir / "camera.yaml").string();
  formats::write_file_atomically(p.camera_path, compiler::camera_yaml(*cam.lens));
  return p;
}

CliRun fit_plain(const Photo& p) {
  return run("--marks-photo " + p.photo_path + " --marks " + p.marks_path + " --camera " + p.camera_path + " -o " +
                 (p.dir / "calib.yaml").string(),
             p.dir);
}

CliRun fit_with_arm(const Photo& p) {
  return run("--marks-photo " + p.photo_path + " --marks " + p.marks_path + " --camera " + p.camera_path + " --fit-arm --robot " + kRobot +
                 " --robot-out " + (p.dir / "arm.yaml").string() + " -o " + (p.dir / "calib.yaml").string(),
             p.dir);
}

// "rms A mm measured, B mm expected": A / B.
double measured_over_expected(const std::string& out) {
  std::smatch m;
  const std::regex line(R"(rms ([0-9.]+) mm measured, ([0-9.]+) mm expected)");
  if (!std::regex_search(out, m, line)) return -1;
  std::printf("[ figures ] %s\n", m[0].str().c_str());
  return std::stod(m[1]) / std::stod(m[2]);
}

// Exact (fractional) tick -> joint value, as tick_to_joint does for whole ticks.
double joint_at(const robot::JointDescription& j, double tick) {
  return j.servo.sign * (tick - j.servo.zero_tick) * robot::joint_units_per_tick(j);
}

// The largest distance between points of the sample parts' outlines and where the true arm puts
// its pen when a program made with (calibration, description) sends it there: photo pixel ->
// calibration -> IK of the description -> unrounded ticks -> the true arm's joints -> its pen.
double part_error_mm(const SyntheticScene& scene, const compiler::Calibration& calibration, const robot::RobotDescription& used,
                     const ArmErrors& errors) {
  const compiler::Calibration truth = truth_calibration(scene);
  const robot::RobotDescription arm = true_arm(errors);
  double worst = 0;
  for (const geometry::ShapeMm& shape : several_objects_mm())
    for (const geometry::PointMm& p : shape.outer.points) {
      const auto px = compiler::mm_to_px(truth, p);
      EXPECT_TRUE(px);
      const geometry::PointMm m = compiler::px_to_mm(calibration, *px);
      std::optional<robot::JointVector> q;
      for (int phi_deg = 0; phi_deg < 360 && !q; phi_deg += 15) {
        auto ik = robot::inverse_kinematics(used, {m.x_mm, m.y_mm, 2, robot::deg_to_rad(phi_deg)}, robot::Elbow::positive);
        if (ik) q = *ik;
      }
      EXPECT_TRUE(q) << p.x_mm << "," << p.y_mm;
      if (!q) continue;
      const auto qa = q->as_array();
      std::array<double, robot::kJointCount> t{};
      for (std::size_t k = 0; k < robot::kJointCount; ++k)
        t[k] = joint_at(arm.joints[k], robot::joint_to_tick(used.joints[k], qa[k]).exact_tick);
      const geometry::PointMm drawn = pen_point(arm.links, robot::JointVector::from_array(t), errors.pen_lateral_mm);
      worst = std::max(worst, std::hypot(drawn.x_mm - p.x_mm, drawn.y_mm - p.y_mm));
    }
  return worst;
}

ArmErrors injected() {
  ArmErrors e;
  e.dl.l2_mm = 0.5;
  e.dl.l3_mm = -0.5;
  e.dl.l4_mm = 0.4;
  e.offset_rad = {0, robot::deg_to_rad(0.3), robot::deg_to_rad(-0.3), robot::deg_to_rad(0.25)};
  e.pen_lateral_mm = 0.5;
  return e;
}

TEST(FitJudgement, AHealthyFitIsWithinItsNoise) {
  const Photo p = marks_photo("healthy", "", ArmErrors{});
  const CliRun r = fit_plain(p);
  ASSERT_EQ(r.code, kExitOk) << r.out;
  const double ratio = measured_over_expected(r.out);
  EXPECT_GT(ratio, 0.5) << r.out;
  EXPECT_LT(ratio, 2.0) << r.out;
  EXPECT_EQ(r.out.find("warning: the fit's rms"), std::string::npos) << r.out;
  const auto c = compiler::load_calibration((p.dir / "calib.yaml").string());
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->image_width_px, p.scene.width_px);
  EXPECT_EQ(c->image_height_px, p.scene.height_px);
  // The marks' box and half a pitch: x 10..110, y 127.5..202.5 mm around the default grid.
  ASSERT_TRUE(c->area_mm);
  const std::array<double, 4> area{-2.5, 115, 122.5, 215};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR((*c->area_mm)[k], area[k], 0.02) << k;
  fs::remove_all(p.dir);
}

// The marks method's floor: a photo without sensor noise, its residual in pixels.
TEST(FitJudgement, TheFloorOfANoiseFreePhoto) {
  for (double blur : {0.6, 0.8, 1.2}) {
    MarksCamera cam;
    cam.lens = reference_lens();
    cam.noise_sigma = 0;
    cam.blur_sigma_px = blur;
    const Photo p = marks_photo("floor", "", ArmErrors{}, 3, cam);
    const CliRun r = fit_plain(p);
    ASSERT_EQ(r.code, kExitOk) << r.out;
    const auto c = compiler::load_calibration((p.dir / "calib.yaml").string());
    ASSERT_TRUE(c);
    std::printf("[ figures ] noise-free photo, blur %.1f px: fit rms %.4f mm\n", blur, c->rms_mm);
    measured_over_expected(r.out);
    fs::remove_all(p.dir);
  }
}

TEST(FitJudgement, ALinkHalfAMillimetreLongWarnsNamingTheArm) {
  ArmErrors e;
  e.dl.l3_mm = 0.5;
  const Photo p = marks_photo("long-link", "", e);
  const CliRun r = fit_plain(p);
  ASSERT_EQ(r.code, kExitOk) << r.out;
  EXPECT_GT(measured_over_expected(r.out), 3.0) << r.out;
  EXPECT_NE(r.out.find("warning: the fit's rms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the arm's own geometry"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--elbows both"), std::string::npos) << r.out;
  fs::remove_all(p.dir);
}

TEST(FitJudgement, APhotoOfAnotherSizeIsRefused) {
  compiler::Calibration c = truth_calibration(marks_scene({}, MarksCamera{}));
  c.image_width_px = 1280;
  c.image_height_px = 720;
  EXPECT_FALSE(compiler::photo_size_problem(c, 1280, 720));
  const auto problem = compiler::photo_size_problem(c, 640, 360);
  ASSERT_TRUE(problem);
  EXPECT_NE(problem->find("the camera must not move"), std::string::npos) << *problem;
  const cv::Mat small(360, 640, CV_8UC1, cv::Scalar(200));
  const auto outlines = compiler::extract_outlines(small, c, std::nullopt, {});
  ASSERT_FALSE(outlines);
  EXPECT_EQ(outlines.error().kind, compiler::VisionFailure::Kind::kBadImage);
  EXPECT_NE(outlines.error().message.find("640x360 px but the calibration was made from a 1280x720"), std::string::npos)
      << outlines.error().message;
}

TEST(FitJudgement, TheImageSizeRoundTripsAndNeedsBothKeys) {
  compiler::Calibration c = truth_calibration(marks_scene({}, MarksCamera{}));
  c.image_width_px = 1280;
  c.image_height_px = 720;
  const std::string text = compiler::calibration_yaml(c);
  const auto back = compiler::parse_calibration_yaml(text);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->image_width_px, 1280);
  EXPECT_EQ(back->image_height_px, 720);
  EXPECT_EQ(compiler::fingerprint(*back), compiler::fingerprint(c));
  compiler::Calibration unsized = c;
  unsized.image_width_px.reset();
  unsized.image_height_px.reset();
  EXPECT_NE(compiler::fingerprint(unsized), compiler::fingerprint(c));
  EXPECT_EQ(compiler::calibration_yaml(unsized).find("image_"), std::string::npos);
  const std::string one = std::regex_replace(text, std::regex("image_height_px: 720\n"), "");
  const auto refused = compiler::parse_calibration_yaml(one);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("image_height_px"), std::string::npos) << refused.error();
}

TEST(FitJudgement, ScaraCcNotesAPartOutsideTheCalibratedArea) {
  SyntheticScene scene;
  scene.mm_to_px = reference_mm_to_px();
  scene.shapes_mm = several_objects_mm();
  scene.noise_sigma = 2;
  const cv::Mat photo = render(scene);
  compiler::Calibration c = truth_calibration(scene);
  const auto note_of = [&](const compiler::Calibration& calibration) {
    const auto outlines = compiler::extract_outlines(photo, calibration, std::nullopt, {});
    EXPECT_TRUE(outlines);
    std::string found;
    if (outlines)
      for (const std::string& note : outlines->report.checks)
        if (note.find("outside the area the calibration covers") != std::string::npos) found = note;
    return found;
  };
  c.area_mm = std::array<double, 4>{-300, -300, 300, 300};
  EXPECT_EQ(note_of(c), "");
  // The triangle's corner at x 10 and the star's tip at x 14 lie left of an area from x 20.
  c.area_mm = std::array<double, 4>{20, 115, 122.5, 215};
  const std::string note = note_of(c);
  std::printf("[ figures ] %s\n", note.c_str());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      note, m, std::regex(R"(^2 of 4 outlines reach outside the area the calibration covers \(x 20\.0\.\.122\.5, y 115\.0\.\.215\.0 mm\), up to ([0-9.]+) mm)")))
      << note;
  EXPECT_NEAR(std::stod(m[1]), 10, 0.3) << note;
  c.area_mm = std::array<double, 4>{200, 200, 210, 210};
  EXPECT_NE(note_of(c).find("4 of 4 outlines"), std::string::npos) << note_of(c);
}

TEST(FitJudgement, ScaraVerifyRefusesAPhotoOfAnotherSize) {
  const Photo p = marks_photo("verify-size", "", ArmErrors{});
  ASSERT_EQ(fit_plain(p).code, kExitOk);
  const std::string small = (p.dir / "small.png").string();
  cv::imwrite(small, cv::Mat(360, 640, CV_8UC1, cv::Scalar(200)));
  const CliRun r = run_tool(SCARA_VERIFY_EXE, p.marks_path + " --robot " + kRobot + " --calib " + (p.dir / "calib.yaml").string() +
                                                  " --photo " + small,
                            p.dir);
  EXPECT_EQ(r.code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("640x360 px but the calibration was made from a 1280x720 px photo"), std::string::npos) << r.out;
  fs::remove_all(p.dir);
}

TEST(ArmFit, UsageErrors) {
  const fs::path d = temp_dir("arm-usage");
  const std::string base = "--marks-photo x.png --marks x.jprog -o " + (d / "c.yaml").string();
  for (const std::string& args : {base + " --fit-arm", base + " --fit-arm --robot " + kRobot, base + " --robot " + kRobot,
                                  base + " --fit-arm --robot " + kRobot + " --robot-out " + kRobot,
                                  base + " --fit-arm --robot " + kRobot + " --robot-out " + (d / "c.yaml").string(),
                                  base + " --fit-arm --model affine --robot " + kRobot + " --robot-out " + (d / "r.yaml").string()}) {
    const CliRun r = run(args, d);
    EXPECT_EQ(r.code, kExitUsage) << args << ": " << r.out;
  }
  EXPECT_EQ(run("marks --robot " + kRobot + " --elbows three -o " + (d / "m.jprog").string(), d).code, kExitUsage);
  EXPECT_FALSE(fs::exists(d / "c.yaml"));
  fs::remove_all(d);
}

TEST(MarksProgram, BothElbowsACheckerboardWithTheWristTurnedOnOddRows) {
  const fs::path d = temp_dir("elbows");
  const std::string path = (d / "both.jprog").string();
  const CliRun made = run("marks --robot " + kRobot + " --elbows both -o " + path, d);
  ASSERT_EQ(made.code, kExitOk) << made.out;
  const auto program = *formats::load_jprog(path);
  const auto set = compiler::marks_from_options(program.header.options);
  ASSERT_TRUE(set) << set.error();
  ASSERT_TRUE(set->grid.both_elbows);
  const robot::RobotDescription robot = nominal();
  int positive = 0;
  for (const compiler::Mark& m : set->marks) {
    ASSERT_TRUE(m.phi_rad);
    EXPECT_EQ(m.elbow, compiler::mark_elbow(m.i, m.j));
    positive += m.elbow == robot::Elbow::positive;
    auto q = robot::inverse_kinematics(robot, {m.commanded_mm.x_mm, m.commanded_mm.y_mm, 2, *m.phi_rad}, m.elbow);
    ASSERT_TRUE(q) << compiler::mark_name(m.i, m.j);
    EXPECT_EQ(q->theta3_rad >= 0, m.elbow == robot::Elbow::positive);
    // A turned mark's phi is at least 30 deg from its unturned neighbour's on the same elbow (the row below).
    if (compiler::mark_turns_wrist(m.i, m.j)) {
      const auto below = std::find_if(set->marks.begin(), set->marks.end(), [&](const compiler::Mark& o) {
        return o.j == m.j - 1 && std::abs(o.i - m.i) == 1;
      });
      ASSERT_NE(below, set->marks.end());
      const double turn = std::remainder(*m.phi_rad - *below->phi_rad, 2 * std::numbers::pi);
      EXPECT_GT(std::abs(robot::rad_to_deg(turn)), 20) << compiler::mark_name(m.i, m.j);
    }
  }
  EXPECT_EQ(positive, 10);
  auto written = compiler::mark_options(*set);
  std::vector<std::pair<std::string, std::string>> marks_lines;
  for (const auto& kv : program.header.options)
    if (kv.first.rfind("plan.", 0) != 0) marks_lines.push_back(kv);
  EXPECT_EQ(written, marks_lines);
  std::printf("[ figures ] --elbows both, default grid: %s", made.out.c_str());
  fs::remove_all(d);
}

TEST(ArmFit, MarksOfOneElbowAreRefused) {
  const Photo p = marks_photo("one-elbow", "", ArmErrors{});
  const CliRun r = fit_with_arm(p);
  EXPECT_EQ(r.code, kExitBadInput) << r.out;
  EXPECT_NE(r.out.find("--elbows both"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(p.dir / "arm.yaml"));
  EXPECT_FALSE(fs::exists(p.dir / "calib.yaml"));
  fs::remove_all(p.dir);
}

// theta4_zero_too: theta4's zero alone to 0.02 deg as well (a grid over the whole reach turns
// the wrist through angles far enough apart to see it; the default grid's do not).
void expect_arm_recovered(const std::string& grid_args, const ArmErrors& e, std::uint64_t seed, bool theta4_zero_too = false) {
  const Photo p = marks_photo("arm-" + std::to_string(seed), "--elbows both " + grid_args, e, seed);
  const CliRun r = fit_with_arm(p);
  ASSERT_EQ(r.code, kExitOk) << r.out;
  std::printf("%s", r.out.substr(r.out.find("rms ")).c_str());
  EXPECT_EQ(r.out.find("warning: the fit's rms"), std::string::npos) << r.out;
  EXPECT_LT(measured_over_expected(r.out), 2.0) << r.out;
  const auto fitted = robot::load_robot_description((p.dir / "arm.yaml").string());
  ASSERT_TRUE(fitted) << fitted.error().describe();
  const auto calibration = compiler::load_calibration((p.dir / "calib.yaml").string());
  ASSERT_TRUE(calibration) << calibration.error();
  // What the photo can see: the lengths in the scale l2 sets, theta3's offset, and the pen as
  // l4 and theta4's offset together.
  const robot::RobotDescription truth = true_arm(e);
  const double s = nominal().links.l2_mm / truth.links.l2_mm;
  const double pen_reach = std::hypot(truth.links.l4_mm, e.pen_lateral_mm), pen_turn = std::atan2(e.pen_lateral_mm, truth.links.l4_mm);
  const double l3_error = fitted->links.l3_mm - s * truth.links.l3_mm, l4_error = fitted->links.l4_mm - s * pen_reach;
  const double zero3_error = robot::rad_to_deg(offset_of(*fitted, 2) - e.offset_rad[2]);
  const double zero4_error = robot::rad_to_deg(offset_of(*fitted, 3) - (e.offset_rad[3] + pen_turn));
  // The pen's place in link 4's frame (along the link, to its left): l4 and theta4's zero together.
  // theta4's zero alone turns a 30 mm lever, 0.02 deg of it is 0.01 mm at the pen.
  const double d4_fit = offset_of(*fitted, 3), d4_true = e.offset_rad[3];
  const double pen_error = std::hypot(fitted->links.l4_mm * std::cos(d4_fit) - s * (truth.links.l4_mm * std::cos(d4_true) - e.pen_lateral_mm * std::sin(d4_true)),
                                      fitted->links.l4_mm * std::sin(d4_fit) - s * (truth.links.l4_mm * std::sin(d4_true) + e.pen_lateral_mm * std::cos(d4_true)));
  std::printf("[ figures ] seed %llu: fitted minus truth: l3 %+.4f mm, theta3 zero %+.4f deg; the pen in link 4's frame %.4f mm "
              "(l4 %+.4f mm, theta4 zero %+.4f deg)\n",
              static_cast<unsigned long long>(seed), l3_error, zero3_error, pen_error, l4_error, zero4_error);
  EXPECT_LT(std::abs(l3_error), 0.05);
  EXPECT_LT(std::abs(zero3_error), 0.02);
  EXPECT_LT(pen_error, 0.05);
  EXPECT_LT(std::abs(l4_error), 0.05);
  if (theta4_zero_too) {
    EXPECT_LT(std::abs(zero4_error), 0.02);
  }
  EXPECT_EQ(fitted->links.l1_mm, nominal().links.l1_mm);
  EXPECT_EQ(fitted->links.l2_mm, nominal().links.l2_mm);
  EXPECT_EQ(fitted->joints[1].servo.zero_tick, nominal().joints[1].servo.zero_tick);
  EXPECT_NE(fitted->joints[2].servo.zero_tick, std::round(fitted->joints[2].servo.zero_tick));  // fractional

  const double with_arm = part_error_mm(p.scene, *calibration, *fitted, e);
  const Photo plain_photo = marks_photo("plain-" + std::to_string(seed), "", e, seed);
  const CliRun plain = fit_plain(plain_photo);
  ASSERT_EQ(plain.code, kExitOk) << plain.out;
  const double without = part_error_mm(plain_photo.scene, *compiler::load_calibration((plain_photo.dir / "calib.yaml").string()), nominal(), e);
  std::printf("[ figures ] seed %llu: the sample parts drawn by the true arm, max from the object (unrounded ticks): %.3f mm with the "
              "fitted arm, %.3f mm with the plain calibration and the description\n",
              static_cast<unsigned long long>(seed), with_arm, without);
  EXPECT_LT(with_arm, 0.15);
  EXPECT_GT(without, 0.3);

  // The fitted description is a description like any: plan and check a program with it.
  const std::string arm = (p.dir / "arm.yaml").string(), again = (p.dir / "again.jprog").string();
  const CliRun made = run("marks --robot " + arm + " -o " + again, p.dir);
  EXPECT_EQ(made.code, kExitOk) << made.out;
  const CliRun checked = run_tool(SCARA_PROG_EXE, "check " + again + " --robot " + arm, p.dir);
  EXPECT_EQ(checked.code, kExitOk) << checked.out;
  const CliRun dry = run_tool(SCARA_EXEC_EXE, again + " --robot " + arm + " --dry-run", p.dir);
  EXPECT_EQ(dry.code, kExitOk) << dry.out;
  const CliRun other = run_tool(SCARA_PROG_EXE, "check " + again + " --robot " + kRobot, p.dir);
  EXPECT_EQ(other.code, kExitValidation) << other.out;  // made for the fitted arm, not the description
  fs::remove_all(p.dir);
  fs::remove_all(plain_photo.dir);
}

TEST(ArmFit, InjectedLinkZeroAndPenErrorsComeBack) { expect_arm_recovered("", injected(), 3); }

// A first fit's calibration of the reference camera with its lens, and the lens, as files for
// scara-calib marks --cover.
std::string cover_args(const fs::path& dir) {
  MarksCamera cam;
  cam.lens = reference_lens();
  const SyntheticScene empty = marks_scene({}, cam);
  compiler::Calibration first = truth_calibration(empty);  // as a default grid's fit, 3 mm off
  first.px_to_mm[2] -= 3;
  first.px_to_mm[5] += 3;
  first.image_width_px = empty.width_px;
  first.image_height_px = empty.height_px;
  fs::create_directories(dir);
  formats::write_file_atomically((dir / "first.yaml").string(), compiler::calibration_yaml(first));
  formats::write_file_atomically((dir / "camera.yaml").string(), compiler::camera_yaml(*cam.lens));
  return "--cover " + (dir / "first.yaml").string() + " --camera " + (dir / "camera.yaml").string();
}

ArmErrors other_signs() {
  ArmErrors e = injected();
  e.dl = {0, -0.5, 0.5, -0.3};
  e.offset_rad = {0, robot::deg_to_rad(-0.3), robot::deg_to_rad(0.3), robot::deg_to_rad(-0.2)};
  e.pen_lateral_mm = -0.4;
  return e;
}

TEST(ArmFit, InjectedErrorsOtherSignsAndSeed) { expect_arm_recovered("", other_signs(), 11); }

TEST(ArmFit, OnACoverGridTheta4sZeroComesBackToo) {
  const fs::path d = temp_dir("cover-arm");
  expect_arm_recovered(cover_args(d), injected(), 3, true);
  expect_arm_recovered(cover_args(d), other_signs(), 11, true);
  fs::remove_all(d);
}

}  // namespace
}  // namespace scara::testing
