#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "compiler/calibration/calibration.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

std::vector<PointPair> paper_points() {
  auto pairs = read_point_pairs_csv(kSamples + "/calib/paper-points.csv");
  EXPECT_TRUE(pairs) << (pairs ? "" : pairs.error());
  return pairs ? *pairs : std::vector<PointPair>{};
}

TEST(CalibrationFit, PaperModelReproducesThePaper) {
  auto report = fit(paper_points(), PlaneModel::kPaper);
  ASSERT_TRUE(report) << report.error().message;
  const Calibration& c = report->calibration;
  ASSERT_TRUE(c.paper);
  EXPECT_NEAR(c.paper->m, 0.563607, 5e-7);
  EXPECT_NEAR(c.paper->n, -277.7600, 5e-4);
  EXPECT_NEAR(c.paper->k, 0.584577, 5e-7);
  EXPECT_NEAR(c.paper->l, -232.923, 5e-4);
  EXPECT_NEAR(c.max_mm, 4.37, 0.005);
  // Point 2's y is the worst (docs/paper.md, calibration).
  EXPECT_NEAR(report->residuals[1].norm_mm, c.max_mm, 1e-12);
  EXPECT_EQ(c.px_to_mm[0], 0.0);
  EXPECT_EQ(c.px_to_mm[1], c.paper->m);
}

TEST(CalibrationFit, AffineFitsThePaperPointsWithin062) {
  auto report = fit(paper_points(), PlaneModel::kAffine);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_LE(report->calibration.max_mm, 0.62);
  EXPECT_GT(report->calibration.max_mm, 0.5);  // the points are not exactly affine
  ASSERT_TRUE(report->calibration.loo_rms_mm);
  EXPECT_GT(*report->calibration.loo_rms_mm, report->calibration.rms_mm);
}

TEST(CalibrationFit, DefaultModelByPointCount) {
  EXPECT_EQ(default_model(2), PlaneModel::kPaper);
  EXPECT_EQ(default_model(4), PlaneModel::kAffine);
  EXPECT_EQ(default_model(6), PlaneModel::kHomography);
}

// Pixels from a known homography; the fit must recover it.
std::vector<PointPair> projected(const std::array<double, 9>& h, int count, double noise_mm, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> px(0, 1280), py(0, 720);
  std::normal_distribution<double> noise(0, noise_mm);
  std::vector<PointPair> pairs;
  Calibration truth;
  truth.px_to_mm = h;
  for (int i = 0; i < count; ++i) {
    const PointPx p{px(rng), py(rng)};
    geometry::PointMm q = px_to_mm(truth, p);
    if (noise_mm > 0) {
      q.x_mm += noise(rng);
      q.y_mm += noise(rng);
    }
    pairs.push_back({p, q});
  }
  return pairs;
}

TEST(CalibrationFit, HomographyRecoversAProjectiveMap) {
  const std::array<double, 9> h{0.002, 0.55, -250, 0.57, -0.01, -220, 2e-6, -1.1e-4, 1};
  auto report = fit(projected(h, 12, 0.0, 3), PlaneModel::kHomography);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_LT(report->calibration.max_mm, 1e-6);
  ASSERT_TRUE(report->calibration.loo_max_mm);
  EXPECT_LT(*report->calibration.loo_max_mm, 1e-5);
  // The affine model cannot follow the perspective: it leaves a visible error.
  auto affine = fit(projected(h, 12, 0.0, 3), PlaneModel::kAffine);
  ASSERT_TRUE(affine);
  EXPECT_GT(affine->calibration.max_mm, 0.5);
}

TEST(CalibrationFit, NoisyPointsGiveHonestLeaveOneOut) {
  const std::array<double, 9> h{0.0, 0.5636, -277.76, 0.5846, 0.0, -232.92, 0, 0, 1};
  auto report = fit(projected(h, 20, 0.2, 5), PlaneModel::kAffine);
  ASSERT_TRUE(report);
  EXPECT_NEAR(report->calibration.rms_mm, 0.2 * std::sqrt(2.0), 0.15);
  EXPECT_GT(*report->calibration.loo_rms_mm, report->calibration.rms_mm);
}

TEST(CalibrationFit, TooFewPointsFail) {
  auto pairs = paper_points();
  pairs.resize(2);
  auto affine = fit(pairs, PlaneModel::kAffine);
  ASSERT_FALSE(affine);
  EXPECT_NE(affine.error().message.find("at least 3 points, got 2"), std::string::npos);
  pairs.resize(3);
  EXPECT_FALSE(fit(pairs, PlaneModel::kHomography));
}

TEST(CalibrationFit, CollinearPointsAreDegenerate) {
  std::vector<PointPair> line;
  for (int i = 0; i < 5; ++i) line.push_back({{100.0 + 10 * i, 200.0 + 5 * i}, {10.0 * i, 5.0 * i}});
  auto affine = fit(line, PlaneModel::kAffine);
  ASSERT_FALSE(affine);
  EXPECT_NE(affine.error().message.find("collinear"), std::string::npos);
  EXPECT_FALSE(fit(line, PlaneModel::kHomography));
  // Paper model with every point at the same py cannot fit x.
  std::vector<PointPair> same_row{{{1, 5}, {0, 0}}, {{2, 5}, {1, 1}}, {{3, 5}, {2, 2}}};
  EXPECT_FALSE(fit(same_row, PlaneModel::kPaper));
}

// Pixels spread over the photo but every robot point on one line, or at one point: the fit would
// map the plane onto a line; it is refused as singular, not written with an rms of 0.
TEST(CalibrationFit, RobotPointsOnALineOrAtOnePointAreSingular) {
  std::vector<PointPair> on_line, at_point;
  for (int i = 0; i < 6; ++i) {
    const PointPx px{100.0 + 37 * (i % 3), 200.0 + 53 * (i / 3)};
    on_line.push_back({px, {10.0 * i, 5.0 * i}});
    at_point.push_back({px, {20.0, 30.0}});
  }
  // The paper model fits x and y apart: robot points on a line other than an axis still map the
  // plane onto the plane, so only points all at one place are singular for it.
  const std::vector<std::pair<const std::vector<PointPair>*, PlaneModel>> cases{
      {&on_line, PlaneModel::kAffine}, {&on_line, PlaneModel::kHomography}, {&at_point, PlaneModel::kPaper},
      {&at_point, PlaneModel::kAffine}, {&at_point, PlaneModel::kHomography}};
  for (const auto& [pairs, model] : cases) {
    auto report = fit(*pairs, model);
    ASSERT_FALSE(report) << to_string(model) << ": rms " << report->calibration.rms_mm;
    // A homography of such points is refused earlier, as not fixing a projective map.
    if (model != PlaneModel::kHomography) {
      EXPECT_NE(report.error().message.find("singular"), std::string::npos) << report.error().message;
    }
  }
}

TEST(CalibrationFit, NearlyCollinearPointsWarn) {
  std::vector<PointPair> thin;
  for (int i = 0; i < 6; ++i) thin.push_back({{100.0 + 50 * i, 200.0 + (i % 2) * 2.0}, {28.0 * i, 1.1 * (i % 2)}});
  auto report = fit(thin, PlaneModel::kAffine);
  ASSERT_TRUE(report);
  bool warned = false;
  for (const auto& w : report->warnings) warned |= w.find("nearly collinear") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(CalibrationFit, DuplicatePixelsFail) {
  auto pairs = paper_points();
  pairs.push_back(pairs[0]);
  EXPECT_FALSE(fit(pairs, PlaneModel::kAffine));
}

// ---- the scara-calib command ----

int run(const std::string& args) {
  const int status = std::system((std::string(SCARA_CALIB_EXE) + " " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("scara-calib-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(ScaraCalib, WritesThePaperCalibration) {
  const auto out = temp_dir() / "paper.yaml";
  ASSERT_EQ(run("--points " + kSamples + "/calib/paper-points.csv --model paper -o " + out.string()), 0);
  auto c = load_calibration(out.string());
  ASSERT_TRUE(c) << c.error();
  EXPECT_EQ(c->model, PlaneModel::kPaper);
  EXPECT_NEAR(c->paper->m, 0.563607, 5e-7);
  EXPECT_NEAR(c->max_mm, 4.37, 0.005);
}

TEST(ScaraCalib, BadInputsFailWithoutOutput) {
  const auto dir = temp_dir();
  const auto out = dir / "never.yaml";
  const auto bad = dir / "bad.csv";
  std::ofstream(bad) << "px,py,x_mm,y_mm\n1,2,3,4\n5,six,7,8\n";
  EXPECT_EQ(run("--points " + bad.string() + " -o " + out.string()), 3);
  const auto few = dir / "few.csv";
  std::ofstream(few) << "px,py,x_mm,y_mm\n1,2,3,4\n5,6,7,8\n";
  EXPECT_EQ(run("--points " + few.string() + " --model affine -o " + out.string()), 3);
  EXPECT_EQ(run("--points " + dir.string() + "/missing.csv -o " + out.string()), 3);
  EXPECT_EQ(run("--points " + kSamples + "/calib/paper-points.csv --model cubic -o " + out.string()), 2);
  EXPECT_EQ(run("--points " + kSamples + "/calib/paper-points.csv"), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ScaraCalib, CameraModelUndistortsThePointsFirst) {
  const auto dir = temp_dir();
  const auto plain = dir / "plain.yaml";
  const auto undistorted = dir / "undistorted.yaml";
  const std::string points = "--points " + kSamples + "/calib/paper-points.csv --model affine ";
  ASSERT_EQ(run(points + "-o " + plain.string()), 0);
  ASSERT_EQ(run(points + "--camera " + kSamples + "/calib/opencv-left-camera.yaml -o " + undistorted.string()), 0);
  auto a = load_calibration(plain.string());
  auto b = load_calibration(undistorted.string());
  ASSERT_TRUE(a && b);
  EXPECT_NE(a->px_to_mm, b->px_to_mm);
  EXPECT_EQ(run(points + "--camera " + dir.string() + "/missing.yaml -o " + (dir / "x.yaml").string()), 3);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.yaml"));
}

TEST(ScaraCalib, ChessboardGivesTheCameraModel) {
  const auto out = temp_dir() / "camera.yaml";
  ASSERT_EQ(run("--chessboard '" + kSamples + "/calib/chessboard/left*.jpg' --pattern 9x6 --square-mm 25 -o " +
                out.string()),
            0);
  auto m = load_camera(out.string());
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->image_width_px, 640);
  EXPECT_EQ(m->image_count, 6);
  EXPECT_LT(m->rms_px, 1.0);
  EXPECT_NEAR(m->cx_px, 320, 40);
  EXPECT_LT(m->distortion[0], 0);  // these photos show barrel distortion
}

TEST(Chessboard, WrongPatternFindsNoBoard) {
  std::vector<std::string> paths;
  for (int i = 1; i <= 3; ++i) paths.push_back(kSamples + "/calib/chessboard/left0" + std::to_string(i) + ".jpg");
  auto r = calibrate_chessboard(paths, {7, 4, 25});
  EXPECT_FALSE(r);
  auto missing = calibrate_chessboard({kSamples + "/calib/chessboard/none.jpg"}, {9, 6, 25});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("cannot read"), std::string::npos);
}

}  // namespace
}  // namespace scara::compiler
