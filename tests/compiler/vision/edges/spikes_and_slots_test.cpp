// Spikes and slots 2-4 px wide at the reference camera's scale (0.565 mm/px): the blurred-bar
// model itself, and fixed-seed property tests over the slots-and-spikes class of shape_classes.hpp.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

#include "compiler/vision/shared/normal_cdf.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "compiler/vision/edges/spikes_and_slots.hpp"
#include "geometry/ring_ops.hpp"
#include "class_photo.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

namespace scara::compiler {
namespace {

constexpr double kPx = 0.565;  // mm per px

using testing::Imaging;
// The bench's three conditions (seeds differ from the bench's).
constexpr const Imaging& kMild = testing::kMildImaging;
constexpr const Imaging& kTiltedLens = testing::kTiltedLensImaging;
constexpr const Imaging& kHard = testing::kHardImaging;

using testing_kit::Photo;
using testing_kit::run;

bool reports_a_cut(const ContourResult& r) {
  for (const auto& note : r.report.checks)
    if (note.find("object 1: ") == 0 && note.find("cut from the outline") != std::string::npos) return true;
  return false;
}

std::vector<geometry::ShapeMm> slots_and_spikes(double angle) {
  for (const auto& c : testing::shape_classes(angle))
    if (c.name == "slots-spikes") return c.shapes;
  return {};
}

// The model against what can be worked out by hand.
TEST(ThinBars, ModelLevels) {
  vision::BlurredBar bar;  // along +x from the origin, base at v = -10, end at 0, 2 px wide
  bar.bar_level = 0;
  bar.surround_level = 100;
  bar.sigma_px = 1;
  EXPECT_NEAR(vision::blurred_bar_level(bar, -30, 0), 0, 1e-6);   // deep in what it stands on
  EXPECT_NEAR(vision::blurred_bar_level(bar, -5, 20), 100, 1e-3);  // far beside it
  // Across the bar's middle the dip reaches 2 Φ(w / 2σ) - 1 of the contrast.
  EXPECT_NEAR(vision::blurred_bar_level(bar, -5, 0), 100 * (1 - (2 * vision::normal_cdf(1) - 1)), 1e-3);
  // At the end, on the centre line, half of that: the end's half level recedes.
  EXPECT_NEAR(vision::blurred_bar_level(bar, 0, 0), 100 * (1 - 0.5 * (2 * vision::normal_cdf(1) - 1)), 1e-3);
  // A wide bar's side: half the contrast.
  bar.width_px = 40;
  EXPECT_NEAR(vision::blurred_bar_level(bar, -5, 20), 50, 1e-3);
}

// The fit recovers a bar from its own noisy pixels (fixed seed), and finds it from a guess off
// by a pixel, a few degrees and σ.
TEST(ThinBars, FitRecoversTheBar) {
  vision::BlurredBar truth;
  truth.origin = {40.3, 30.6};
  truth.axis_x = std::cos(0.6);
  truth.axis_y = std::sin(0.6);
  truth.width_px = 2.3;
  truth.base_px = -14.2;
  truth.end_px = 0.4;
  truth.sigma_px = 1.1;
  truth.bar_level = 12;
  truth.surround_level = 180;
  truth.base_slope = 0.03;
  cv::Mat grey(64, 80, CV_8U);
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0.0, 3.0);
  for (int y = 0; y < grey.rows; ++y)
    for (int x = 0; x < grey.cols; ++x)
      grey.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>(vision::blurred_bar_level(truth, x, y) + noise(random));
  vision::BlurredBar guess = truth;
  guess.axis_x = std::cos(0.65);
  guess.axis_y = std::sin(0.65);
  guess.width_px = 3;
  guess.base_px = -13;
  guess.end_px = -0.6;
  guess.sigma_px = 0.8;
  guess.base_slope = 0;
  guess.bar_level = 20;
  guess.surround_level = 170;
  const auto fit = vision::fit_blurred_bar(grey, guess);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->width_px, truth.width_px, 0.05);
  EXPECT_NEAR(fit->end_px, truth.end_px, 0.1);
  EXPECT_NEAR(fit->base_px, truth.base_px, 0.1);
  EXPECT_NEAR(fit->sigma_px, truth.sigma_px, 0.05);
  EXPECT_NEAR(std::atan2(fit->axis_y, fit->axis_x), 0.6, 0.01);
  EXPECT_GT(fit->width_error_px, 0);
  EXPECT_TRUE(vision::fits_a_bar(*fit, guess, 6, 8));
  // The pixels of a 20° wedge are not a bar: its fit is refused.
  cv::Mat wedge(64, 80, CV_8U);
  for (int y = 0; y < wedge.rows; ++y)
    for (int x = 0; x < wedge.cols; ++x) {
      const double u = (y - 30.6) * std::cos(0.6) - (x - 40.3) * std::sin(0.6);
      const double v = (x - 40.3) * std::cos(0.6) + (y - 30.6) * std::sin(0.6);
      const double half = (0.4 - v) * std::tan(10 * std::numbers::pi / 180);
      const double inside = v < 0.4 ? vision::normal_cdf((half - std::abs(u)) / 1.1) : 0.0;
      wedge.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(180 - 168 * inside + noise(random));
    }
  const auto wedge_fit = vision::fit_blurred_bar(wedge, guess);
  EXPECT_TRUE(!wedge_fit || !vision::fits_a_bar(*wedge_fit, guess, 6, 8));
}

// The model's analytic derivatives (the fit's Jacobian) against central differences, over
// random bars standing on an edge or flush with either side, at pixels around them.
TEST(ThinBars, ModelGradientIsTheCentralDifferences) {
  std::mt19937 random(15);
  std::uniform_real_distribution<double> unit(0, 1);
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    vision::BlurredBar bar;
    bar.origin = {30 + unit(random), 40 + unit(random)};
    const double angle = 2 * std::numbers::pi * unit(random);
    bar.axis_x = std::cos(angle);
    bar.axis_y = std::sin(angle);
    bar.centre_px = unit(random) - 0.5;
    bar.width_px = 0.5 + 4 * unit(random);
    bar.base_px = -8 - 6 * unit(random);
    bar.end_px = unit(random) - 0.5;
    bar.sigma_px = 0.4 + 1.6 * unit(random);
    bar.base_slope = 0.4 * unit(random) - 0.2;
    bar.end_slope = 0.4 * unit(random) - 0.2;
    bar.flush_side = trial % 3 - 1;
    bar.bar_level = 255 * unit(random);
    bar.surround_level = 255 * unit(random);
    // Each parameter moved by h: the bar turned about its origin, or the field changed.
    const auto moved = [&](int k, double h) {
      vision::BlurredBar b = bar;
      double* fields[] = {nullptr, &b.centre_px, &b.width_px, &b.base_px, &b.end_px, &b.sigma_px,
                          &b.bar_level, &b.surround_level, &b.base_slope, &b.end_slope};
      if (k == 0) {
        b.axis_x = std::cos(h) * bar.axis_x - std::sin(h) * bar.axis_y;
        b.axis_y = std::sin(h) * bar.axis_x + std::cos(h) * bar.axis_y;
      } else {
        *fields[k] += h;
      }
      return b;
    };
    for (int i = 0; i < 20; ++i) {
      const double x = bar.origin.x_px + 16 * unit(random) - 8, y = bar.origin.y_px + 16 * unit(random) - 8;
      std::array<double, 10> gradient{};
      const double level = vision::blurred_bar_level(bar, x, y, gradient);
      EXPECT_NEAR(level, vision::blurred_bar_level(bar, x, y), 1e-9);
      for (int k = 0; k < 10; ++k) {
        constexpr double kH = 1e-4;
        const double numeric =
            (vision::blurred_bar_level(moved(k, kH), x, y) - vision::blurred_bar_level(moved(k, -kH), x, y)) / (2 * kH);
        EXPECT_NEAR(gradient[static_cast<std::size_t>(k)], numeric, 1e-3 * (1 + std::abs(numeric)))
            << "trial " << trial << " parameter " << k;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 60 * 20 * 10);
}

// A spike on a rectangle's contour is one hairpin; a 20° tip is none.
TEST(ThinBars, HairpinsAreParallelSidesOnly) {
  std::vector<cv::Point> spike;  // a 30 x 20 rectangle with a 3 px spike 15 px tall on its top
  for (int x = 0; x <= 12; ++x) spike.emplace_back(x, 0);
  for (int y = -1; y >= -15; --y) spike.emplace_back(12, y);
  for (int x = 13; x <= 14; ++x) spike.emplace_back(x, -15);
  for (int y = -15; y <= 0; ++y) spike.emplace_back(14, y);
  for (int x = 15; x <= 30; ++x) spike.emplace_back(x, 0);
  for (int y = 1; y <= 20; ++y) spike.emplace_back(30, y);
  for (int x = 29; x >= 0; --x) spike.emplace_back(x, 20);
  for (int y = 19; y >= 1; --y) spike.emplace_back(0, y);
  const auto found = vision::find_hairpins(spike, 5.5);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(spike[found[0].apex].y, -15, 0.5);
  std::vector<cv::Point> tip;  // a 20° wedge 40 px long, closed by its base
  const double t = std::tan(10 * std::numbers::pi / 180);
  for (int v = 0; v <= 40; ++v) tip.emplace_back(v, static_cast<int>(std::lround(v * t)));
  for (int u = static_cast<int>(std::lround(40 * t)) - 1; u > -static_cast<int>(std::lround(40 * t)); --u)
    tip.emplace_back(40, u);
  for (int v = 40; v >= 1; --v) tip.emplace_back(v, -static_cast<int>(std::lround(v * t)));
  EXPECT_TRUE(vision::find_hairpins(tip, 5.5).empty());
}

// The goals, at every condition and in the default and the paper's threshold modes: every
// spike and slot kept at its true edges, corners and ends (max <= 0.3 mm both directions and
// rms <= 0.08 mm at blur <= 1 px; max <= 0.45 mm on the hard photo). Before the bar model:
// 0.55 / 0.95 mm at the mild blur, the 2 px spike cut at blur >= 1.
TEST(ThinFeatures, KeptAtTheirEdgesCornersAndEnds) {
  for (const char* threshold : {"auto", "paper"})
    for (const Imaging& imaging : {kMild, kTiltedLens, kHard})
      for (int seed = 1; seed <= 3; ++seed) {
        const Photo r = run(slots_and_spikes(0.29 * seed + 0.1), imaging, seed, *parse_threshold(threshold, VisionOptions{}));
        ASSERT_EQ(r.result.shapes_mm.size(), 1u);
        const auto ot = geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05);
        const auto to = geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05);
        const std::string where =
            std::string(threshold) + " seed " + std::to_string(seed) + " blur " + std::to_string(imaging.blur_sigma_px);
        const double max_mm = imaging.blur_sigma_px > 1 ? 0.45 : 0.3;
        EXPECT_LE(ot.max_mm, max_mm) << where;
        EXPECT_LE(to.max_mm, max_mm) << where;
        if (imaging.blur_sigma_px <= 1) {
          EXPECT_LE(ot.rms_mm, 0.08) << where;
          EXPECT_LE(to.rms_mm, 0.08) << where;
        }
        EXPECT_FALSE(reports_a_cut(r.result)) << where;
      }
}

// A 2 px spike flush with the plate's side (no edge beside it on that side) is kept at its
// edges, corners and end too.
TEST(ThinFeatures, SpikeFlushWithASideIsKept) {
  const double x0 = 35, x1 = 90, y0 = 150, y1 = 180, w = 2 * kPx, depth = 10;
  for (const Imaging& imaging : {kMild, kTiltedLens, kHard})
    for (int seed = 1; seed <= 2; ++seed) {
      geometry::RingMm ring{{{x0, y0 - depth}, {x0 + w, y0 - depth}, {x0 + w, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
      const Photo r = run({{ring, {}}}, imaging, seed);
      ASSERT_EQ(r.result.shapes_mm.size(), 1u);
      const std::string where = "seed " + std::to_string(seed) + " blur " + std::to_string(imaging.blur_sigma_px);
      const double max_mm = imaging.blur_sigma_px > 1 ? 0.45 : 0.3;
      EXPECT_LE(geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05).max_mm, max_mm) << where;
      EXPECT_LE(geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05).max_mm, max_mm) << where;
    }
}

}  // namespace
}  // namespace scara::compiler
