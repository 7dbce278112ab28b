#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "compiler/calibration/calibration.hpp"
#include "formats/atomic_file.hpp"

namespace scara::compiler {
namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

Calibration sample() {
  Calibration c;
  c.model = PlaneModel::kHomography;
  c.px_to_mm = {0.001, 0.55, -250, 0.57, -0.01, -220, 2e-6, -1.1e-4, 1};
  c.rms_mm = 0.12;
  c.max_mm = 0.3;
  c.point_count = 9;
  c.loo_rms_mm = 0.2;
  c.loo_max_mm = 0.4;
  return c;
}

TEST(CalibrationYaml, RoundTripKeepsTheFingerprint) {
  const Calibration c = sample();
  auto back = parse_calibration_yaml(calibration_yaml(c));
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(canonical_text(*back), canonical_text(c));
  EXPECT_EQ(fingerprint(*back), fingerprint(c));
  EXPECT_EQ(fingerprint(c).size(), 64u);
  Calibration other = c;
  other.px_to_mm[2] += 1e-9;
  EXPECT_NE(fingerprint(other), fingerprint(c));
}

TEST(CalibrationYaml, SamplesLoad) {
  for (const char* name : {"reference-camera.yaml", "pca_test1.yaml"}) {
    auto c = load_calibration(kSamples + "/calib/" + name);
    EXPECT_TRUE(c) << name << ": " << (c ? "" : c.error());
  }
}

std::string error_of(const std::string& text) {
  auto c = parse_calibration_yaml(text);
  return c ? "" : c.error();
}

const std::string kValid =
    "format: scara-calibration/1\nmodel: affine\npx_to_mm:\n  - [0.5, 0, 1]\n  - [0, 0.5, 2]\n  - [0, 0, 1]\n"
    "points: 4\nrms_mm: 0.1\nmax_mm: 0.2\n";

TEST(CalibrationYaml, StrictErrorsNameKeyAndLine) {
  EXPECT_EQ(error_of(kValid), "");
  EXPECT_EQ(error_of(kValid + "colour: red\n"), "line 10, key 'colour': unknown key");
  EXPECT_EQ(error_of(kValid + "rms_mm: 0.3\n"), "line 10, key 'rms_mm': appears twice");
  std::string no_model = kValid;
  no_model.replace(no_model.find("model: affine\n"), 14, "");
  EXPECT_NE(error_of(no_model).find("key 'model': missing"), std::string::npos);
  std::string bad_number = kValid;
  bad_number.replace(bad_number.find("0.1"), 3, "0.1x");
  EXPECT_EQ(error_of(bad_number), "line 8, key 'rms_mm': '0.1x' is not a finite number");
  std::string short_row = kValid;
  short_row.replace(short_row.find("[0, 0.5, 2]"), 11, "[0, 0.5]");
  EXPECT_NE(error_of(short_row).find("px_to_mm[1]"), std::string::npos);
  std::string projective_affine = kValid;
  projective_affine.replace(projective_affine.find("[0, 0, 1]"), 9, "[0.001, 0, 1]");
  EXPECT_NE(error_of(projective_affine).find("last row"), std::string::npos);
  std::string singular = kValid;
  singular.replace(singular.find("[0, 0.5, 2]"), 11, "[1, 0, 2]");
  singular.replace(singular.find("[0.5, 0, 1]"), 11, "[1, 0, 1]");
  EXPECT_NE(error_of(singular).find("singular"), std::string::npos);
  EXPECT_NE(error_of("model: [").find("line"), std::string::npos);
  EXPECT_NE(error_of("- 1\n- 2\n").find("mapping"), std::string::npos);
}

TEST(CalibrationYaml, PaperMatrixMustMatchItsCoefficients) {
  const std::string paper =
      "format: scara-calibration/1\nmodel: paper\npx_to_mm:\n  - [0, 0.5, 1]\n  - [0.6, 0, 2]\n  - [0, 0, 1]\n"
      "m: 0.5\nn: 1\nk: 0.6\nl: 2\npoints: 4\nrms_mm: 0\nmax_mm: 0\n";
  EXPECT_EQ(error_of(paper), "");
  std::string wrong = paper;
  wrong.replace(wrong.find("l: 2"), 4, "l: 3");
  EXPECT_NE(error_of(wrong).find("does not match m, n, k, l"), std::string::npos);
  std::string missing = paper;
  missing.replace(missing.find("k: 0.6\n"), 7, "");
  EXPECT_NE(error_of(missing).find("key 'k': missing"), std::string::npos);
  EXPECT_NE(error_of(kValid + "m: 1\n").find("paper model only"), std::string::npos);
}

TEST(CameraYaml, RoundTripAndErrors) {
  CameraModel m;
  m.image_width_px = 640;
  m.image_height_px = 480;
  m.fx_px = 538.3;
  m.fy_px = 538.5;
  m.cx_px = 337.4;
  m.cy_px = 236.4;
  m.distortion = {-0.27, 0.037, 0.0024, -0.0013, 0.057};
  m.rms_px = 0.52;
  m.image_count = 6;
  const std::string text = camera_yaml(m);
  auto back = parse_camera_yaml(text);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(fingerprint(*back), fingerprint(m));
  std::string bad = text;
  bad.replace(bad.find("distortion: ["), 13, "distortion: [1, ");
  auto e = parse_camera_yaml(bad);
  ASSERT_FALSE(e);
  EXPECT_NE(e.error().find("key 'distortion': must be a list of 5 numbers"), std::string::npos);
  std::string negative = text;
  negative.replace(negative.find("fx_px: 538.3"), 12, "fx_px: -1");
  EXPECT_FALSE(parse_camera_yaml(negative));
  EXPECT_TRUE(load_camera(kSamples + "/calib/opencv-left-camera.yaml"));
}

TEST(CameraYaml, AbsurdLensValuesAreRefused) {
  const auto text = *formats::read_file(kSamples + "/calib/opencv-left-camera.yaml");
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string edited = text;
    edited.replace(edited.find(from), from.size(), to);
    return parse_camera_yaml(edited);
  };
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"distortion: [-0.2683026372983396", "distortion: [1e300"},
           {"cx_px: 337.4084272848836", "cx_px: 1e9"},
           {"cy_px: 236.4121952540267", "cy_px: -5"},
           {"fx_px: 538.3459149958679", "fx_px: 1e12"},
           {"image_width_px: 640", "image_width_px: 1000000000"},
           {"images: 6", "images: 6\n---\nformat: scara-camera/1"}}) {
    const auto m = with(from, to);
    EXPECT_FALSE(m) << to;
  }
}

TEST(CalibrationYaml, ASecondDocumentOrAGiantFileIsRefused) {
  const auto text = *formats::read_file(kSamples + "/calib/reference-camera.yaml");
  ASSERT_TRUE(parse_calibration_yaml(text));
  const auto two = parse_calibration_yaml(text + "---\nformat: other\n");
  ASSERT_FALSE(two);
  EXPECT_NE(two.error().find("second YAML document"), std::string::npos);
  EXPECT_FALSE(parse_calibration_yaml(text + "# " + std::string(2 << 20, 'x') + "\n"));
}

TEST(Undistort, PrincipalPointStaysAndCornersMove) {
  auto m = load_camera(kSamples + "/calib/opencv-left-camera.yaml");
  ASSERT_TRUE(m);
  const auto out = undistort(*m, {{m->cx_px, m->cy_px}, {10, 10}});
  EXPECT_NEAR(out[0].x_px, m->cx_px, 1e-6);
  EXPECT_NEAR(out[0].y_px, m->cy_px, 1e-6);
  // Barrel distortion: an image corner maps farther from the centre once undistorted.
  EXPECT_LT(out[1].x_px, 10);
  EXPECT_LT(out[1].y_px, 10);
}

std::string csv_error(const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("scara-points-" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << text;
  auto r = read_point_pairs_csv(path.string());
  std::filesystem::remove(path);
  if (r) return "";
  return r.error().substr(r.error().find(".csv") + 4);
}

TEST(PointPairsCsv, ErrorsNameLineAndColumn) {
  EXPECT_EQ(csv_error("# comment\npx,py,x_mm,y_mm\n 1 , 2 ,3,4\n\n"), "");
  EXPECT_EQ(csv_error("px,py,x_mm,y_mm\n1,2,3,4\n5,6,7e,8\n"), " line 3, column x_mm: '7e' is not a finite number");
  EXPECT_EQ(csv_error("px,py,x_mm,y_mm\n1,2,3\n"), " line 2: expected 4 values, got 3");
  EXPECT_EQ(csv_error("px,py,x_mm,y_mm\n1,2,3,nan\n"), " line 2, column y_mm: 'nan' is not a finite number");
  EXPECT_EQ(csv_error("x,y\n"), " line 1: the header must be px,py,x_mm,y_mm, got 'x,y'");
  EXPECT_EQ(csv_error(""), ": empty file, expected the header px,py,x_mm,y_mm");
}

}  // namespace
}  // namespace scara::compiler
