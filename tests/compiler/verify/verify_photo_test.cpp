// scara-verify on synthetic after-photos: the measured error along the path against the
// error computed exactly from the drawing arm's perturbed FK.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "after_photo.hpp"
#include "compiler/verify/path_error.hpp"
#include "compiler/verify/verify_report.hpp"
#include "compiler/outline/strokes_mm.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"

namespace scara::testing {
namespace {

using compiler::verify::Measurement;
using compiler::verify::PathMm;

struct Fixture {
  robot::RobotDescription robot;
  formats::Program program;
  std::vector<compiler::verify::IntendedRing> intended;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x{*robot::load_robot_description(SCARA_SAMPLES_DIR "/robot/scara.yaml"),
              *formats::load_jprog(SCARA_SAMPLES_DIR "/golden/part-with-hole.jprog"), {}};
    x.intended = compiler::verify::intended_path(x.robot, x.program.body);
    return x;
  }();
  return f;
}

Measurement measure_photo(const AfterPhoto& photo) {
  auto strokes = compiler::find_strokes(photo.image, {});
  EXPECT_TRUE(strokes) << (strokes ? "" : strokes.error().message);
  std::vector<PathMm> drawn;
  for (auto& s : compiler::strokes_to_mm(strokes->strokes, photo.calibration, photo.camera)) drawn.push_back({s.points, s.closed});
  auto m = compiler::verify::measure(fixture().intended, drawn);
  EXPECT_TRUE(m);
  return *m;
}

struct Agreement {
  double rms_mm = 0, max_mm = 0;
  double exact_max_mm = 0;
};

Agreement compare(const Measurement& m, const std::vector<double>& exact) {
  Agreement a;
  double sum2 = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const double d = m.points[i].error_mm - exact[i];
    sum2 += d * d;
    a.max_mm = std::max(a.max_mm, std::abs(d));
    a.exact_max_mm = std::max(a.exact_max_mm, exact[i]);
  }
  a.rms_mm = std::sqrt(sum2 / static_cast<double>(exact.size()));
  return a;
}

void expect_agreement(const Deviation& d, double min_exact_max_mm) {
  const auto drawn = drawn_path(fixture().robot, fixture().program.body, d);
  const AfterPhoto photo = render_after_photo(drawn, 0.8);
  const Measurement m = measure_photo(photo);
  const Agreement a = compare(m, exact_errors(m, drawn));
  std::printf("deviation: exact max %.3f mm, measured max %.3f mm; |measured - exact| rms %.4f mm, max %.4f mm\n",
              a.exact_max_mm, m.total.max_mm, a.rms_mm, a.max_mm);
  EXPECT_GE(a.exact_max_mm, min_exact_max_mm);  // the deviation is really there
  EXPECT_LE(a.rms_mm, 0.05);
  EXPECT_LE(a.max_mm, 0.15);
  EXPECT_GT(m.total.covered_fraction, 0.99);
  const double exact_ink_max = exact_ink_max_mm(fixture().intended, drawn);
  std::printf("ink -> path: exact max %.3f mm, measured %.3f mm\n", exact_ink_max, m.total.ink_max_mm);
  EXPECT_NEAR(m.total.ink_max_mm, exact_ink_max, 0.15);
  EXPECT_FALSE(compiler::verify::verdict(m));
}

TEST(VerifyPhoto, FaithfulDrawingMeasuresNearZero) {
  const auto drawn = drawn_path(fixture().robot, fixture().program.body, {});
  const Measurement m = measure_photo(render_after_photo(drawn, 0.8));
  std::printf("faithful: rms %.4f mm, p95 %.4f, max %.4f mm, covered %.4f, ink rms %.4f max %.4f, stray %.2f mm\n",
              m.total.rms_mm, m.total.p95_mm, m.total.max_mm, m.total.covered_fraction, m.total.ink_rms_mm, m.total.ink_max_mm,
              m.total.stray_mm);
  EXPECT_LE(m.total.rms_mm, 0.05);
  EXPECT_LE(m.total.max_mm, 0.15);
  EXPECT_DOUBLE_EQ(m.total.covered_fraction, 1.0);
  EXPECT_LE(m.total.ink_rms_mm, 0.05);
  EXPECT_LE(m.total.stray_mm, 0.5);
  EXPECT_FALSE(compiler::verify::verdict(m));
}

// Complete but displaced 1.2 mm: the band alone would read it half undrawn; the wide band and the
// ink's own distance say it is all there, moved.
TEST(VerifyPhoto, DisplacedDrawingReadsCompleteButOffThePath) {
  const auto drawn = drawn_path(fixture().robot, fixture().program.body, {.dx_mm = 1.2});
  const Measurement m = measure_photo(render_after_photo(drawn, 0.8));
  std::printf("displaced: covered %.4f, wide %.4f, ink %.1f mm rms %.4f max %.4f, stray %.2f mm\n", m.total.covered_fraction,
              m.total.covered_wide_fraction, m.total.ink_mm, m.total.ink_rms_mm, m.total.ink_max_mm, m.total.stray_mm);
  EXPECT_LT(m.total.covered_fraction, 0.9);
  EXPECT_DOUBLE_EQ(m.total.covered_wide_fraction, 1.0);
  EXPECT_NEAR(m.total.ink_max_mm, exact_ink_max_mm(fixture().intended, drawn), 0.15);
  EXPECT_GT(m.total.ink_rms_mm, 0.5);
  EXPECT_LE(m.total.stray_mm, 0.5);
  EXPECT_NEAR(m.total.ink_mm, m.total.length_mm, 0.05 * m.total.length_mm);
  const auto note = compiler::verify::verdict(m);
  ASSERT_TRUE(note);
  EXPECT_NE(note->find("all there but lies off the path"), std::string::npos) << *note;
  EXPECT_EQ(note->find("undrawn"), std::string::npos) << *note;
}

TEST(VerifyPhoto, ConstantOffset) { expect_agreement({.dx_mm = 0.6, .dy_mm = -0.4}, 0.6); }
TEST(VerifyPhoto, ScaleError) { expect_agreement({.scale = 1.01}, 0.3); }
TEST(VerifyPhoto, LinkLengthError) { expect_agreement({.dl2_mm = 0.5}, 0.3); }
TEST(VerifyPhoto, JointZeroError) { expect_agreement({.dtheta2_deg = 0.25}, 0.5); }

// Pens from 0.5 mm (0.9 px at the reference camera) to 1 mm (1.8 px).
class PenWidth : public ::testing::TestWithParam<double> {};
TEST_P(PenWidth, FaithfulDrawingMeasuresNearZero) {
  const auto drawn = drawn_path(fixture().robot, fixture().program.body, {});
  const Measurement m = measure_photo(render_after_photo(drawn, GetParam(), 11));
  std::printf("pen %.2f mm: rms %.4f mm, max %.4f mm\n", GetParam(), m.total.rms_mm, m.total.max_mm);
  EXPECT_LE(m.total.rms_mm, 0.05);
  EXPECT_LE(m.total.max_mm, 0.15);
  EXPECT_DOUBLE_EQ(m.total.covered_fraction, 1.0);
}
INSTANTIATE_TEST_SUITE_P(Pens, PenWidth, ::testing::Values(0.5, 1.0));

TEST(VerifyPhoto, UndrawnStretchLowersCoveredFractionByItsShare) {
  auto drawn = drawn_path(fixture().robot, fixture().program.body, {});
  // The pen skips 30 mm of the first ring, from s = 40 mm.
  const auto& ring = drawn[0].points;
  std::vector<geometry::PointMm> before, after;
  double s = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (i) s += std::hypot(ring[i].x_mm - ring[i - 1].x_mm, ring[i].y_mm - ring[i - 1].y_mm);
    if (s < 40) before.push_back(ring[i]);
    else if (s > 70) after.push_back(ring[i]);
  }
  drawn[0].points = before;
  drawn.push_back({after, false});
  const Measurement m = measure_photo(render_after_photo(drawn, 0.8));
  // Points within the band (1 mm) of the gap's two ends are still covered; within the wide band
  // (3 mm), counted from the exact drawing (the ink's caps reach 0.4 mm beyond its pen centre).
  const double band = compiler::verify::kDefaultBandMm, wide = compiler::verify::kWideBandFactor * band;
  const double expected = 1 - (30.0 - 2 * band) / m.total.length_mm;
  const auto exact = exact_errors(m, drawn);
  const double expected_wide =
      static_cast<double>(std::count_if(exact.begin(), exact.end(), [&](double e) { return e <= wide + 0.4; })) /
      static_cast<double>(exact.size());
  std::printf("gap: covered %.4f, expected %.4f; within 3 mm %.4f, expected %.4f; ring 0 covered %.4f\n",
              m.total.covered_fraction, expected, m.total.covered_wide_fraction, expected_wide,
              m.rings[0].figures.covered_fraction);
  EXPECT_NEAR(m.total.covered_fraction, expected, 2.0 / m.total.points);
  EXPECT_NEAR(m.total.covered_wide_fraction, expected_wide, 2.0 / m.total.points);
  const auto note = compiler::verify::verdict(m);
  ASSERT_TRUE(note);
  EXPECT_NE(note->find("undrawn"), std::string::npos) << *note;
  EXPECT_NEAR(m.rings[0].figures.covered_fraction, 1 - 28.0 / m.rings[0].figures.length_mm, 2.0 / m.rings[0].figures.points);
  EXPECT_DOUBLE_EQ(m.rings[1].figures.covered_fraction, 1.0);
}

TEST(VerifyPhoto, StrayMarksShowInStrayLength) {
  auto drawn = drawn_path(fixture().robot, fixture().program.body, {});
  // Each stroke's ink reaches half the pen's width (0.4 mm) beyond its ends, which counts.
  drawn.push_back({{{110, 140}, {110, 160}}, false});  // 20 + 0.8 mm, 10 mm away from the part
  // 20 + 0.8 mm across the edge x = 30, from x = 19.6 to 40.4: 14.8 mm beyond 3 mm of it and of
  // the hole's edge at x = 45, the last 2.9 mm (x > 37.5) nearer to the hole.
  drawn.push_back({{{20, 150}, {40, 150}}, false});
  const Measurement m = measure_photo(render_after_photo(drawn, 0.8));
  std::printf("stray: %.3f mm (expected 35.6), ring 0 %.3f, ring 1 %.3f; rms %.4f\n", m.total.stray_mm,
              m.rings[0].figures.stray_mm, m.rings[1].figures.stray_mm, m.total.rms_mm);
  EXPECT_NEAR(m.total.stray_mm, 35.6, 0.5);
  EXPECT_NEAR(m.rings[0].figures.stray_mm, 32.7, 0.5);
  EXPECT_NEAR(m.rings[1].figures.stray_mm, 2.9, 0.3);
  const auto note = compiler::verify::verdict(m);
  ASSERT_TRUE(note);
  EXPECT_NE(note->find("stray marks"), std::string::npos) << *note;
  EXPECT_DOUBLE_EQ(m.total.covered_fraction, 1.0);
  EXPECT_LE(m.total.rms_mm, 0.05);
}

}  // namespace
}  // namespace scara::testing
