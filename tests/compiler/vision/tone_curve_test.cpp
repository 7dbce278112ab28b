// The camera's tone curve: its text, the camera file's `tone`, linear photos, edges located in
// linear light, and the tone measured on chessboard squares.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <cmath>
#include <string>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/chessboard_tone.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

const ToneCurve kGamma22{ToneCurve::Kind::kGamma, 2.2};
const ToneCurve kLinear{ToneCurve::Kind::kLinear, 1};

TEST(ToneCurve, TextRoundTripsAndNamesTheAllowedForms) {
  for (const char* text : {"srgb", "linear", "gamma 2.2", "gamma 1.8"}) {
    const auto tone = parse_tone(text);
    ASSERT_TRUE(tone) << text;
    EXPECT_EQ(tone_text(*tone), text);
  }
  EXPECT_EQ(parse_tone("srgb")->kind, ToneCurve::Kind::kSrgb);
  for (const char* bad : {"", "sRGB", "gamma", "gamma 0.5", "gamma 5", "gamma x", "log"}) EXPECT_FALSE(parse_tone(bad)) << bad;
  EXPECT_NE(parse_tone("log").error().find("srgb, linear or gamma G"), std::string::npos);
}

TEST(ToneCurve, SrgbIsTheStandardsCurve) {
  const ToneCurve srgb;
  EXPECT_NEAR(srgb.to_linear(0.5), 0.2140, 1e-4);  // IEC 61966-2-1
  EXPECT_NEAR(srgb.to_linear(0.02), 0.02 / 12.92, 1e-9);
  for (double v : {0.0, 0.01, 0.2, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(srgb.to_encoded(srgb.to_linear(v)), v, 1e-9);
    EXPECT_NEAR(kGamma22.to_encoded(kGamma22.to_linear(v)), v, 1e-9);
  }
  EXPECT_NEAR(kGamma22.to_linear(0.5), std::pow(0.5, 2.2), 1e-12);
}

TEST(LinearPhoto, SixteenBitsKeepTheDarksAndLinearPhotosPassUnchanged) {
  cv::Mat encoded(1, 256, CV_8UC1);
  for (int v = 0; v < 256; ++v) encoded.at<std::uint8_t>(0, v) = static_cast<std::uint8_t>(v);
  const cv::Mat linear = linear_photo(encoded, ToneCurve{});
  ASSERT_EQ(linear.type(), CV_16UC1);
  EXPECT_EQ(linear.at<std::uint16_t>(0, 255), 65535);
  EXPECT_NEAR(linear.at<std::uint16_t>(0, 128), 65535 * ToneCurve{}.to_linear(128 / 255.0), 0.5);
  for (int v = 1; v < 256; ++v) EXPECT_GT(linear.at<std::uint16_t>(0, v), linear.at<std::uint16_t>(0, v - 1)) << v;
  const cv::Mat same = linear_photo(encoded, kLinear);
  EXPECT_EQ(same.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(same != encoded), 0);
  const cv::Mat colour(4, 4, CV_8UC3, cv::Scalar(10, 100, 200));
  EXPECT_EQ(linear_photo(colour, kGamma22).type(), CV_16UC3);
}

TEST(CameraYaml, ToneIsPartOfTheCameraModel) {
  CameraModel m;
  m.image_width_px = 640;
  m.image_height_px = 480;
  m.fx_px = m.fy_px = 500;
  m.cx_px = 320;
  m.cy_px = 240;
  m.tone = kGamma22;
  const std::string text = camera_yaml(m);
  EXPECT_NE(text.find("\ntone: gamma 2.2\n"), std::string::npos) << text;
  const auto back = parse_camera_yaml(text);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->tone, kGamma22);
  CameraModel srgb = m;
  srgb.tone = ToneCurve{};
  EXPECT_NE(fingerprint(srgb), fingerprint(m));
  std::string without = text;
  without.erase(without.find("tone: "));
  const auto absent = parse_camera_yaml(without);
  ASSERT_TRUE(absent) << absent.error();
  EXPECT_EQ(absent->tone.kind, ToneCurve::Kind::kSrgb);
  std::string bad = text;
  bad.replace(bad.find("tone: gamma 2.2"), 15, "tone: log");
  const auto refused = parse_camera_yaml(bad);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().find("tone"), std::string::npos) << refused.error();
}

testing::SyntheticScene webcam_scene(std::optional<ToneCurve> tone) {
  testing::SyntheticScene scene;
  scene.shapes_mm = testing::part_with_hole_mm();
  scene.mm_to_px = testing::reference_mm_to_px();
  scene.object_level = 30;
  scene.blur_sigma_px = 0.7;
  scene.noise_sigma = 2;
  scene.tone = tone;
  return scene;
}

// Area difference over perimeter: the outline's mean offset from the truth, mm (+ outward).
double mean_offset_mm(const ContourResult& r, const std::vector<geometry::ShapeMm>& truth) {
  double da = 0, perimeter = 0;
  for (const auto& s : r.shapes_mm) da += geometry::area_mm2(s);
  for (const auto& s : truth) {
    da -= geometry::area_mm2(s);
    perimeter += geometry::perimeter_mm(s.outer);
    for (const auto& h : s.holes) perimeter += geometry::perimeter_mm(h);
  }
  return da / perimeter;
}

// A blurred edge mixes linear light; read in its own tone the outline is true, read as if
// linear it lies a quarter of a millimetre inside.
TEST(LinearLight, EdgesOfAGammaPhotoAreTrueInItsOwnTone) {
  const testing::SyntheticScene scene = webcam_scene(kGamma22);
  const cv::Mat photo = testing::render(scene);
  const auto calibration = testing::truth_calibration(scene);
  const auto right = extract_outlines(linear_photo(photo, kGamma22), calibration, std::nullopt, VisionOptions{});
  ASSERT_TRUE(right) << right.error().message;
  EXPECT_LE(std::abs(mean_offset_mm(*right, scene.shapes_mm)), 0.02);
  EXPECT_LE(geometry::boundary_distance(scene.shapes_mm, right->shapes_mm, 0.05).max_mm, 0.2);
  const auto wrong = extract_outlines(linear_photo(photo, kLinear), calibration, std::nullopt, VisionOptions{});
  ASSERT_TRUE(wrong) << wrong.error().message;
  EXPECT_LT(mean_offset_mm(*wrong, scene.shapes_mm), -0.15);
}

TEST(LinearLight, LinearPhotosKeepTheirAccuracyWithToneLinear) {
  const testing::SyntheticScene scene = webcam_scene(std::nullopt);
  const auto r = extract_outlines(linear_photo(testing::render(scene), kLinear), testing::truth_calibration(scene),
                                  std::nullopt, VisionOptions{});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_LE(std::abs(mean_offset_mm(*r, scene.shapes_mm)), 0.02);
}

// A 9x6 board of 10 mm squares, tilted a little, blurred in linear light, encoded with `tone`.
ChessboardView chessboard_view(std::optional<ToneCurve> tone, double blur_px, std::uint64_t seed) {
  testing::SyntheticScene scene;
  scene.mm_to_px = testing::reference_mm_to_px();
  scene.blur_sigma_px = blur_px;
  scene.noise_sigma = 1.5;
  scene.tone = tone;
  scene.seed = seed;
  const double x0 = 10 + seed, y0 = 120, side = 10;
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 10; ++c)
      if ((r + c) % 2 == 0)
        scene.shapes_mm.push_back({testing::rectangle(x0 + r * side, y0 + c * side, x0 + (r + 1) * side, y0 + (c + 1) * side), {}});
  ChessboardView view;
  view.grey = testing::render(scene);
  view.columns = 9;
  for (int r = 1; r <= 6; ++r)
    for (int c = 1; c <= 9; ++c) {
      const PointPx p = testing::photo_px(scene, {x0 + r * side, y0 + c * side});
      view.corners.emplace_back(static_cast<float>(p.x_px), static_cast<float>(p.y_px));
    }
  return view;
}

TEST(ChessboardTone, TheSquaresBalanceAtThePhotosGamma) {
  for (const double gamma : {1.0, 1.8, 2.2, 2.6}) {
    std::vector<ChessboardView> views;
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      views.push_back(chessboard_view(ToneCurve{ToneCurve::Kind::kGamma, gamma}, 1.0, seed));
    const auto measured = chessboard_gamma(views);
    ASSERT_TRUE(measured) << gamma;
    EXPECT_NEAR(*measured, gamma, 0.15) << gamma;
  }
}

// Squares on whole pixels, no edge pixel between black and white: any tone reads the same.
TEST(ChessboardTone, APhotoWithoutMixedPixelsCannotTell) {
  ChessboardView view;
  view.grey = cv::Mat(240, 320, CV_8UC1, cv::Scalar(220));
  view.columns = 9;
  constexpr int kSide = 20, kOrigin = 40;
  for (int r = 0; r < 7; ++r)
    for (int c = 0; c < 10; ++c)
      if ((r + c) % 2 == 0) view.grey(cv::Rect(kOrigin + c * kSide, kOrigin + r * kSide, kSide, kSide)).setTo(25);
  for (int r = 1; r <= 6; ++r)
    for (int c = 1; c <= 9; ++c)
      view.corners.emplace_back(kOrigin - 0.5f + static_cast<float>(c * kSide), kOrigin - 0.5f + static_cast<float>(r * kSide));
  const auto measured = chessboard_gamma({view});
  EXPECT_FALSE(measured) << *measured;
}

}  // namespace
}  // namespace scara::compiler
