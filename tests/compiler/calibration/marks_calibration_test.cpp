// scara-calib marks and --marks-photo end to end: the marks program, synthetic photos of the
// drawn marks through known mappings, the fitted calibration against the true one everywhere
// the arm reaches and the photo sees; a missing mark, a stray blot, and the refusals.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compiler/calibration/calibration.hpp"
#include "calib_cli.hpp"
#include "compiler/calibration/marks_layout.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "marks_photo.hpp"
#include "shape_classes.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"

namespace scara::testing {
namespace {

namespace fs = std::filesystem;

const std::string kRobot = SCARA_SAMPLES_DIR "/robot/scara.yaml";

struct Marks {
  fs::path dir;
  std::string program_path;
  formats::Program program;
  robot::RobotDescription robot;
};

// The default marks program, written once by the CLI.
const Marks& default_marks() {
  static const Marks m = [] {
    Marks x;
    x.dir = temp_dir("program");
    x.program_path = (x.dir / "marks.jprog").string();
    const CliRun r = run("marks --robot " + kRobot + " -o " + x.program_path, x.dir);
    EXPECT_EQ(r.code, kExitOk) << r.out;
    x.program = *formats::load_jprog(x.program_path);
    x.robot = *robot::load_robot_description(kRobot);
    return x;
  }();
  return m;
}

struct Calibrated {
  CliRun run;
  std::optional<compiler::Calibration> calibration;
  SyntheticScene scene;
  fs::path dir;
};

// Renders the strokes, runs scara-calib --marks-photo on them (with the lens as CAMERA.yaml, and
// `extra` arguments), reads CALIB.yaml back when one was written.
Calibrated calibrate(const std::string& name, const MarksCamera& camera, std::vector<PenStrokeMm> strokes,
                     const std::vector<geometry::ShapeMm>& blots = {}, std::string extra = "",
                     const std::string& marks_path = "") {
  Calibrated c;
  c.dir = temp_dir(name);
  c.scene = marks_scene(std::move(strokes), camera, blots);
  const std::string photo = (c.dir / "marks.png").string();
  cv::imwrite(photo, render(c.scene));
  if (extra.find("{truth}") != std::string::npos) {
    // A rough prior: the true calibration 3 mm off in x and y.
    compiler::Calibration prior = truth_calibration(c.scene);
    prior.px_to_mm[2] += 3;
    prior.px_to_mm[5] += 3;
    const std::string path = (c.dir / "prior.yaml").string();
    formats::write_file_atomically(path, compiler::calibration_yaml(prior));
    extra.replace(extra.find("{truth}"), 7, path);
  }
  std::string args = "--marks-photo " + photo + " --marks " + (marks_path.empty() ? default_marks().program_path : marks_path) + " -o " + (c.dir / "calib.yaml").string() + extra;
  if (camera.lens) {
    const std::string cam = (c.dir / "camera.yaml").string();
    formats::write_file_atomically(cam, compiler::camera_yaml(*camera.lens));
    args += " --camera " + cam;
  }
  c.run = run(args, c.dir);
  if (fs::exists(c.dir / "calib.yaml")) {
    auto loaded = compiler::load_calibration((c.dir / "calib.yaml").string());
    if (loaded) c.calibration = *loaded;
  }
  fs::remove_all(c.dir);
  return c;
}

std::vector<PenStrokeMm> all_marks() { return drawn_marks(default_marks().robot, default_marks().program.body, 0.8); }

// The grid's area: the marks' rectangle and half a pitch around it (default grid: x 10..110, y 127.5..202.5 mm).
std::array<double, 4> grid_area(const compiler::MarkGrid& g = {}) {
  const double hx = 0.5 * ((g.count_x - 1) * g.pitch_mm + g.pitch_mm), hy = 0.5 * ((g.count_y - 1) * g.pitch_mm + g.pitch_mm);
  return {g.centre_mm.x_mm - hx, g.centre_mm.y_mm - hy, g.centre_mm.x_mm + hx, g.centre_mm.y_mm + hy};
}

// Asserts the fitted mapping within limit_mm of the truth over the grid's area (every reachable
// point the photo sees there, 0.5 mm apart) and prints the figure for the whole reachable area
// the photo sees (asserted too when whole_area_too), where a small grid's fit extrapolates up to
// ~250 mm beyond the marks.
void expect_within(const Calibrated& c, double limit_mm, const char* what, const compiler::MarkGrid& grid = {},
                   bool whole_area_too = false) {
  ASSERT_EQ(c.run.code, kExitOk) << c.run.out;
  ASSERT_TRUE(c.calibration);
  const MappingError near = mapping_error(c.scene, *c.calibration, default_marks().robot, 0.5, 2.0, grid_area(grid));
  const MappingError all = mapping_error(c.scene, *c.calibration, default_marks().robot, 2.0, 2.0);
  std::printf("[ figures ] %s: grid area max %.4f mm (%d points, 0.5 mm grid); whole reachable area in the photo max %.4f mm "
              "at (%.0f, %.0f) (%d points, 2 mm grid); fit rms %.4f mm, leave-one-out max %.4f mm\n",
              what, near.max_mm, near.points, all.max_mm, all.worst.x_mm, all.worst.y_mm, all.points, c.calibration->rms_mm,
              c.calibration->loo_max_mm.value_or(-1));
  std::istringstream lines(c.run.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("left out", 0) == 0 || line.rfind("missing", 0) == 0) std::printf("[ reported ] %s\n", line.c_str());
  EXPECT_GT(near.points, 10000);
  EXPECT_LT(near.max_mm, limit_mm) << c.run.out;
  if (whole_area_too) {
    EXPECT_LT(all.max_mm, limit_mm) << c.run.out;
  }
}

TEST(MarksProgram, HeaderListsEveryMarkNearItsGridPoint) {
  const Marks& m = default_marks();
  auto set = compiler::marks_from_options(m.program.header.options);
  ASSERT_TRUE(set) << set.error();
  ASSERT_EQ(set->marks.size(), 20u);
  for (const auto& mark : set->marks) {
    const double d = std::hypot(mark.commanded_mm.x_mm - mark.nominal_mm.x_mm, mark.commanded_mm.y_mm - mark.nominal_mm.y_mm);
    EXPECT_LT(d, 0.1) << compiler::mark_name(mark.i, mark.j);
  }
  EXPECT_EQ(m.program.header.calibration_model, "none");
  EXPECT_EQ(m.program.header.summary.lifts, 20);
}

TEST(MarksProgram, HeaderLinesRoundTripAndRefuseDamage) {
  auto options = default_marks().program.header.options;
  auto set = compiler::marks_from_options(options);
  ASSERT_TRUE(set);
  std::vector<std::pair<std::string, std::string>> plan_options;
  for (const auto& kv : options)
    if (kv.first.rfind("plan.", 0) == 0) plan_options.push_back(kv);
  auto written = compiler::mark_options(*set);
  written.insert(written.begin(), plan_options.begin(), plan_options.end());
  EXPECT_EQ(written, options);
  const auto without = [&](const std::string& key) {
    auto copy = options;
    std::erase_if(copy, [&](const auto& kv) { return kv.first == key; });
    return copy;
  };
  EXPECT_FALSE(compiler::marks_from_options(plan_options));
  const auto missing = compiler::marks_from_options(without("mark.3.2"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("mark.3.2: missing"), std::string::npos) << missing.error();
  auto bad = options;
  for (auto& kv : bad)
    if (kv.first == "marks.pitch_mm") kv.second = "25";
  const auto malformed = compiler::marks_from_options(bad);
  ASSERT_FALSE(malformed);
  EXPECT_NE(malformed.error().find("marks.pitch_mm"), std::string::npos) << malformed.error();
}

TEST(MarksProgram, BadGridsAreUsageErrors) {
  const fs::path d = temp_dir("usage");
  for (const char* args : {"--grid 1x4", "--grid 5by4", "--pitch-mm 0", "--mark-mm 20", "--center 60"}) {
    const CliRun r = run("marks --robot " + kRobot + " " + args + " -o " + (d / "m.jprog").string(), d);
    EXPECT_EQ(r.code, kExitUsage) << args << ": " << r.out;
  }
  EXPECT_FALSE(fs::exists(d / "m.jprog"));
  fs::remove_all(d);
}

TEST(MarksProgram, CoverRefusesAChosenGridAndACalibrationWithoutImageSize) {
  const fs::path d = temp_dir("cover-usage");
  const std::string out = " -o " + (d / "m.jprog").string();
  const std::string calib = SCARA_SAMPLES_DIR "/calib/pca_test1.yaml";  // hand-measured points: no image size
  for (const char* chosen : {"--grid 5x4", "--pitch-mm 30", "--center 0,0", "--skip-unreachable"}) {
    const CliRun r = run("marks --robot " + kRobot + " --cover " + calib + " " + chosen + out, d);
    EXPECT_EQ(r.code, kExitUsage) << chosen << ": " << r.out;
    EXPECT_NE(r.out.find("--cover chooses the grid"), std::string::npos) << r.out;
  }
  const CliRun lens_alone = run("marks --robot " + kRobot + " --camera " SCARA_SAMPLES_DIR "/calib/reference-camera.yaml" + out, d);
  EXPECT_EQ(lens_alone.code, kExitUsage) << lens_alone.out;
  const CliRun no_size = run("marks --robot " + kRobot + " --cover " + calib + out, d);
  EXPECT_EQ(no_size.code, kExitBadInput) << no_size.out;
  EXPECT_NE(no_size.out.find("records no image size"), std::string::npos) << no_size.out;
  const CliRun missing = run("marks --robot " + kRobot + " --cover " + (d / "none.yaml").string() + out, d);
  EXPECT_EQ(missing.code, kExitBadInput) << missing.out;
  EXPECT_FALSE(fs::exists(d / "m.jprog"));
  fs::remove_all(d);
}

TEST(MarksProgram, AnOutputOverAnInputIsRefusedAndTheInputKept) {
  const fs::path d = temp_dir("over-input");
  const std::string robot = (d / "robot.yaml").string(), calib = (d / "calib.yaml").string();
  fs::copy_file(kRobot, robot);
  fs::copy_file(SCARA_SAMPLES_DIR "/calib/pca_test1.yaml", calib);
  const auto robot_text = formats::read_file(robot), calib_text = formats::read_file(calib);
  ASSERT_TRUE(robot_text && calib_text);
  const CliRun over_robot = run("marks --robot " + robot + " -o " + robot, d);
  EXPECT_EQ(over_robot.code, kExitUsage) << over_robot.out;
  const CliRun over_cover = run("marks --robot " + robot + " --cover " + calib + " -o " + calib, d);
  EXPECT_EQ(over_cover.code, kExitUsage) << over_cover.out;
  EXPECT_EQ(formats::read_file(robot), robot_text);
  EXPECT_EQ(formats::read_file(calib), calib_text);
  fs::remove_all(d);
}

TEST(MarksProgram, SameInputsSameBytes) {
  const fs::path d = temp_dir("again");
  ASSERT_EQ(run("marks --robot " + kRobot + " -o " + (d / "again.jprog").string(), d).code, kExitOk);
  EXPECT_EQ(formats::read_file((d / "again.jprog").string()), formats::read_file(default_marks().program_path));
  fs::remove_all(d);
}

TEST(MarksProgram, UnreachableGridFailsNamingTheMark) {
  const fs::path d = temp_dir("far");
  const CliRun r = run("marks --robot " + kRobot + " --center 200,165 -o " + (d / "far.jprog").string(), d);
  EXPECT_EQ(r.code, kExitUnreachable) << r.out;
  EXPECT_NE(r.out.find("mark 4,"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "far.jprog"));
  fs::remove_all(d);
}

// All 20 marks of the default grid found and fitted, nothing left out.
void expect_every_mark(const Calibrated& c) {
  EXPECT_NE(c.run.out.find("model homography, 20 points"), std::string::npos) << c.run.out;
  EXPECT_EQ(c.run.out.find("left out"), std::string::npos) << c.run.out;
  EXPECT_EQ(c.run.out.find("missing"), std::string::npos) << c.run.out;
}

TEST(MarksPhoto, TiltedPinholeCamera) {
  MarksCamera cam;
  cam.keystone_px = 30;
  const Calibrated c = calibrate("tilt", cam, all_marks());
  expect_within(c, 0.1, "tilt 30 px keystone, blur 0.8, noise 2, pen 0.8");
  expect_every_mark(c);
}

TEST(MarksPhoto, LensDistortionBlurNoiseJpeg) {
  MarksCamera cam;
  cam.lens = reference_lens();
  cam.blur_sigma_px = 1.2;
  cam.noise_sigma = 3;
  cam.jpeg_quality = 90;
  cam.pen_width_mm = 1.0;
  const Calibrated c = calibrate("lens", cam, all_marks());
  expect_within(c, 0.1, "lens k1 -0.12, blur 1.2, noise 3, JPEG 90, pen 1.0");
  expect_every_mark(c);
}

TEST(MarksPhoto, ThinPen) {
  MarksCamera cam;
  cam.lens = reference_lens();
  cam.pen_width_mm = 0.5;
  cam.blur_sigma_px = 0.6;
  const Calibrated c = calibrate("thin", cam, all_marks());
  expect_within(c, 0.1, "lens, pen 0.5, blur 0.6, noise 2");
  expect_every_mark(c);
}

TEST(MarksPhoto, MissingMarkAndStrayBlotAreReportedAndLeftOut) {
  auto strokes = all_marks();
  // Drawing order is serpentine: stroke 7 is mark 2,1 (row 1 runs 4..0).
  strokes.erase(strokes.begin() + 7);
  // A blot of ink (3 mm) and a slip of the pen (8 mm) between the marks.
  const std::vector<geometry::ShapeMm> blot{{regular_polygon(72, 140, 1.5, 32), {}}};
  strokes.push_back({{{40, 190}, {46, 195}}, false, 0.8});
  MarksCamera cam;
  cam.lens = reference_lens();
  const Calibrated c = calibrate("missing", cam, strokes, blot);
  expect_within(c, 0.1, "one mark missing, one blot");
  EXPECT_NE(c.run.out.find("missing: mark 2,1 was not found"), std::string::npos) << c.run.out;
  EXPECT_NE(c.run.out.find("one straight stroke, not a cross"), std::string::npos) << c.run.out;
  EXPECT_NE(c.run.out.find("with no stroke in it"), std::string::npos) << c.run.out;
  EXPECT_NE(c.run.out.find("model homography, 19 points"), std::string::npos) << c.run.out;
}

TEST(MarksPhoto, AWideGridCoversMoreOfTheReachableArea) {
  const fs::path d = temp_dir("wide");
  const std::string wide = (d / "wide.jprog").string();
  ASSERT_EQ(run("marks --robot " + kRobot + " --grid 9x7 --center 10,127.5 -o " + wide, d).code, kExitOk);
  const auto program = *formats::load_jprog(wide);
  MarksCamera cam;
  cam.lens = reference_lens();
  compiler::MarkGrid grid;
  grid.count_x = 9;
  grid.count_y = 7;
  grid.centre_mm = {10, 127.5};
  const Calibrated c = calibrate("wide-photo", cam, drawn_marks(default_marks().robot, program.body, 0.8), {}, "", wide);
  expect_within(c, 0.1, "9x7 grid x -90..110, y 52.5..202.5, lens", grid);
  EXPECT_NE(c.run.out.find("model homography, 63 points"), std::string::npos) << c.run.out;
  fs::remove_all(d);
}

TEST(MarksPhoto, AGridAroundTheArmWithTheUnreachableMarksLeftOut) {
  const fs::path d = temp_dir("around");
  const std::string around = (d / "around.jprog").string();
  const CliRun made = run("marks --robot " + kRobot + " --grid 11x11 --center -15,0 --skip-unreachable -o " + around, d);
  ASSERT_EQ(made.code, kExitOk) << made.out;
  EXPECT_NE(made.out.find("left out: mark 6,5 (10.000, 0.000) mm, its cross at ("), std::string::npos) << made.out;
  EXPECT_EQ(made.out.find("ring"), std::string::npos) << "planner words instead of marks: " << made.out;
  const auto program = *formats::load_jprog(around);
  const auto set = compiler::marks_from_options(program.header.options);
  ASSERT_TRUE(set) << set.error();
  std::size_t not_drawn = 0;
  for (const auto& m : set->marks) not_drawn += !m.drawn;
  EXPECT_GT(not_drawn, 0u);
  MarksCamera cam;
  cam.lens = reference_lens();
  compiler::MarkGrid grid;
  grid.count_x = grid.count_y = 11;
  grid.centre_mm = {-15, 0};
  const Calibrated c = calibrate("around-photo", cam, drawn_marks(default_marks().robot, program.body, 0.8), {}, "", around);
  expect_within(c, 0.1, "11x11 grid x -140..110, y -125..125 without the marks out of reach, lens", grid, true);
  EXPECT_NE(c.run.out.find("model homography, " + std::to_string(121 - not_drawn) + " points"), std::string::npos) << c.run.out;
  EXPECT_EQ(c.run.out.find("missing"), std::string::npos) << c.run.out;
  fs::remove_all(d);
}

// The cover grid from a first fit's calibration: the whole area the arm reaches in the photo to
// 0.1 mm, drawn in under 3 minutes.
TEST(MarksPhoto, ACoverGridCoversAllTheArmReachesInThePhotoInUnderThreeMinutes) {
  const fs::path d = temp_dir("cover");
  MarksCamera cam;
  cam.lens = reference_lens();
  // The first round: the default grid's fit, which extrapolates beyond its own area.
  const Calibrated default_fit = calibrate("cover-first", cam, all_marks());
  ASSERT_TRUE(default_fit.calibration) << default_fit.run.out;
  const compiler::Calibration& first = *default_fit.calibration;
  const std::string first_path = (d / "first.yaml").string(), camera_path = (d / "camera.yaml").string();
  formats::write_file_atomically(first_path, compiler::calibration_yaml(first));
  formats::write_file_atomically(camera_path, compiler::camera_yaml(*cam.lens));
  const std::string cover = (d / "cover.jprog").string();
  const CliRun made = run("marks --robot " + kRobot + " --cover " + first_path + " --camera " + camera_path + " -o " + cover, d);
  ASSERT_EQ(made.code, kExitOk) << made.out;
  std::printf("[ figures ] %s", made.out.substr(0, made.out.find('\n') + 1).c_str());
  const auto program = *formats::load_jprog(cover);
  EXPECT_LT(program.header.summary.duration_s, 180) << made.out;
  const auto set = compiler::marks_from_options(program.header.options);
  ASSERT_TRUE(set) << set.error();
  std::size_t drawn = 0;
  for (const auto& m : set->marks) drawn += m.drawn;
  std::printf("[ figures ] cover grid: %zu marks drawn, duration %.1f s\n", drawn, program.header.summary.duration_s);
  const Calibrated c = calibrate("cover-photo", cam, drawn_marks(default_marks().robot, program.body, 0.8), {}, "", cover);
  expect_within(c, 0.1, "cover grid from the default grid's fit, lens", set->grid, true);
  EXPECT_NE(c.run.out.find("model homography, " + std::to_string(drawn) + " points"), std::string::npos) << c.run.out;
  EXPECT_EQ(c.run.out.find("missing"), std::string::npos) << c.run.out;
  fs::remove_all(d);
}

TEST(MarksPhoto, MatchedByARoughPriorCalibration) {
  MarksCamera cam;
  cam.lens = reference_lens();
  const Calibrated c = calibrate("prior", cam, all_marks(), {}, " --calib {truth}");
  expect_within(c, 0.1, "matched by a prior 3 mm off");
  EXPECT_NE(c.run.out.find("model homography, 20 points"), std::string::npos) << c.run.out;
}

TEST(MarksPhoto, AnEdgeRowMissingIsAmbiguousWithoutAPrior) {
  auto strokes = all_marks();
  strokes.erase(strokes.begin(), strokes.begin() + 5);  // the row j = 0
  MarksCamera cam;
  const Calibrated c = calibrate("edge", cam, strokes);
  EXPECT_EQ(c.run.code, kExitBadInput) << c.run.out;
  EXPECT_NE(c.run.out.find("span 5x3 grid places, the program drew 5x4"), std::string::npos) << c.run.out;
  EXPECT_NE(c.run.out.find("ambiguous"), std::string::npos) << c.run.out;
  EXPECT_FALSE(c.calibration);
  // With a prior the same photo calibrates from its 15 marks.
  const Calibrated p = calibrate("edge-prior", cam, strokes, {}, " --calib {truth}");
  EXPECT_EQ(p.run.code, kExitOk) << p.run.out;
  EXPECT_NE(p.run.out.find("model homography, 15 points"), std::string::npos) << p.run.out;
  EXPECT_NE(p.run.out.find("missing: mark 4,0 was not found"), std::string::npos) << p.run.out;
}

TEST(MarksPhoto, APhotoOfAnotherGridFails) {
  const fs::path d = temp_dir("other");
  const std::string other = (d / "other.jprog").string();
  ASSERT_EQ(run("marks --robot " + kRobot + " --grid 6x4 --pitch-mm 24 -o " + other, d).code, kExitOk);
  const auto program = *formats::load_jprog(other);
  const Calibrated c = calibrate("other-photo", MarksCamera{}, drawn_marks(default_marks().robot, program.body, 0.8));
  EXPECT_EQ(c.run.code, kExitBadInput) << c.run.out;
  EXPECT_NE(c.run.out.find("span 6x4 grid places, the program drew 5x4: a photo of another grid"), std::string::npos) << c.run.out;
  EXPECT_FALSE(c.calibration);
  fs::remove_all(d);
}

TEST(MarksPhoto, TooFewMarksFail) {
  auto strokes = all_marks();
  strokes.resize(5);
  const Calibrated c = calibrate("few", MarksCamera{}, strokes, {}, " --calib {truth}");
  EXPECT_EQ(c.run.code, kExitBadInput) << c.run.out;
  EXPECT_NE(c.run.out.find("5 marks found, homography needs at least 6"), std::string::npos) << c.run.out;
  EXPECT_FALSE(c.calibration);
}

TEST(MarksPhoto, AProgramWithoutMarksIsRefused) {
  const Calibrated c = calibrate("golden", MarksCamera{}, all_marks(), {}, "", SCARA_SAMPLES_DIR "/golden/part-with-hole.jprog");
  EXPECT_EQ(c.run.code, kExitBadInput) << c.run.out;
  EXPECT_NE(c.run.out.find("not a marks program"), std::string::npos) << c.run.out;
  EXPECT_FALSE(c.calibration);
}

TEST(MarksPhoto, APhotoWithoutMarksFails) {
  const Calibrated c = calibrate("blank", MarksCamera{}, {});
  EXPECT_NE(c.run.code, kExitOk) << c.run.out;
  EXPECT_NE(c.run.code, kExitInternal) << c.run.out;
  EXPECT_FALSE(c.calibration);
}

class RemoveProgramDir : public ::testing::Environment {
 public:
  void TearDown() override { fs::remove_all(default_marks().dir); }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveProgramDir);

}  // namespace
}  // namespace scara::testing
