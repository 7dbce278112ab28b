// Corners, tips and fillets at the reference camera's scale (0.565 mm/px): fixed-seed property
// tests over the part classes of shape_classes.hpp, and the blurred-corner model itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "compiler/vision/corners/corner_model.hpp"
#include "compiler/vision/corners/edge_lines.hpp"
#include "compiler/vision/corners/fillet_fit.hpp"
#include "compiler/vision/edges/edge_crossing.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "class_photo.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"
#include "written_out.hpp"

namespace scara::compiler {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::Imaging;
constexpr const Imaging& kMild = testing::kMildImaging;
constexpr const Imaging& kTiltedLens = testing::kTiltedLensImaging;

using testing_kit::Photo;
using testing_kit::run;

// The count a note of the vision stage starts with (0 without the note).
int noted(const ContourResult& r, const std::string& what) {
  for (const auto& note : r.report.notes)
    if (note.find(what) != std::string::npos) return std::stoi(note);
  return 0;
}

int corners_rebuilt(const ContourResult& r) { return noted(r, "corners rebuilt"); }

// The goals at blur <= 1 px: max <= 0.3 mm both directions, rms <= 0.08 mm, for every class
// that has no feature under the corner model's resolution (slots and spikes), in the default
// mode and in the paper's; under the strong tilt and lens too (the 20° and 28° stars measured
// up to 0.41 mm there before their tips' vertices came from the wedge fit), and the gear (seed 11
// measured 0.35 mm before a flank split by noise got its line from the run of pieces; on seed 12
// 0.39 mm while the outline's recession alone decided: a 124° sharp corner receded past the limit
// and stayed round).
class PartClasses : public ::testing::TestWithParam<std::tuple<std::string, const char*>> {};

TEST_P(PartClasses, MeetTheGoalsInBothDirections) {
  const auto& [name, threshold] = GetParam();
  for (const Imaging& imaging : {kMild, kTiltedLens})
    for (int seed = 11; seed <= 13; ++seed) {
      std::vector<geometry::ShapeMm> shapes;
      for (const auto& c : testing::shape_classes(0.29 * seed))
        if (c.name == name) shapes = c.shapes;
      ASSERT_FALSE(shapes.empty()) << name;
      const Photo r = run(shapes, imaging, seed, *parse_threshold(threshold, VisionOptions{}));
      ASSERT_EQ(r.result.shapes_mm.size(), shapes.size()) << name << " seed " << seed;
      const auto ot = geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05);
      const auto to = geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05);
      const std::string where = name + " " + threshold + " seed " + std::to_string(seed) + " blur " +
                                std::to_string(imaging.blur_sigma_px);
      EXPECT_LE(ot.max_mm, 0.3) << where;
      EXPECT_LE(to.max_mm, 0.3) << where;
      EXPECT_LE(ot.rms_mm, 0.08) << where;
      EXPECT_LE(to.rms_mm, 0.08) << where;
    }
}

INSTANTIATE_TEST_SUITE_P(Classes, PartClasses,
                         ::testing::Combine(::testing::Values("rectangle", "L-shape", "star5-36", "star6-60",
                                                              "star7-45", "star11-28", "star12-20", "gear8", "fillets"),
                                            ::testing::Values("auto", "paper")),
                         [](const auto& info) {
                           std::string n = std::get<0>(info.param) + "_" + std::get<1>(info.param);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// The goal on the hard photo (blur 1.2, noise 5, light -40 %, JPEG 75): max <= 0.45 mm both
// directions, for every class but the slots and spikes (see the vision README); the 20° star
// measured 0.54 mm before its tips' vertices came from the wedge fit.
class HardPhoto : public ::testing::TestWithParam<std::string> {};

TEST_P(HardPhoto, MeetsTheGoalInBothDirections) {
  const std::string& name = GetParam();
  const Imaging& hard = testing::kHardImaging;
  for (int seed = 11; seed <= 13; ++seed) {
    std::vector<geometry::ShapeMm> shapes;
    for (const auto& c : testing::shape_classes(0.29 * seed))
      if (c.name == name) shapes = c.shapes;
    ASSERT_FALSE(shapes.empty()) << name;
    const Photo r = run(shapes, hard, seed);
    ASSERT_EQ(r.result.shapes_mm.size(), shapes.size()) << name << " seed " << seed;
    EXPECT_LE(geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05).max_mm, 0.45) << name << " seed " << seed;
    EXPECT_LE(geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05).max_mm, 0.45) << name << " seed " << seed;
  }
}

INSTANTIATE_TEST_SUITE_P(Classes, HardPhoto,
                         ::testing::Values("rectangle", "L-shape", "star5-36", "star6-60", "star7-45", "star11-28",
                                           "star12-20", "gear8", "fillets"),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// The 20° star on the bench's hard photo of seed 10: noise split one of its 130° reflex corners
// into two pieces too short to fit, whose middle points made a "straight edge" nearly along one
// neighbour; merged as an edge, it left the corner unpaired and round (1.05 mm). Two such pieces
// make an edge only if it turns like one from both fitted neighbours.
TEST(StarTips, ReflexCornerSplitInTwoPiecesIsRebuiltOnTheHardPhoto) {
  constexpr int kSeed = 10;
  std::vector<geometry::ShapeMm> shapes;
  for (const auto& c : testing::shape_classes(0.37 * kSeed))
    if (c.name == "star12-20") shapes = c.shapes;
  ASSERT_FALSE(shapes.empty());
  const Photo r = run(shapes, testing::kHardImaging, kSeed);
  ASSERT_EQ(r.result.shapes_mm.size(), shapes.size());
  EXPECT_LE(geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05).max_mm, 0.45);
  EXPECT_LE(geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05).max_mm, 0.45);
}

// A 55 × 40 mm rectangle with all four corners rounded with radius_px (at the bench's 0.565 mm/px).
Photo rounded_rectangle_photo(double radius_px, const Imaging& imaging, int seed) {
  const double r = radius_px * 0.565;
  return run({geometry::ShapeMm{testing::rounded_rectangle(35, 145, 90, 185, {r, r, r, r}), {}}}, imaging, seed);
}

// A fillet of 3 px or more is the part's shape, not blur: no corner is rebuilt, and the outline
// stays on the arc (a rebuilt 3 px fillet would sit r(√2 - 1) = 0.70 mm out).
TEST(Fillets, ThreePixelsAndMoreStayRound) {
  for (double radius_px : {3.0, 4.0, 6.0})
    for (const Imaging& imaging : {kMild, kTiltedLens})
      for (int seed = 1; seed <= 2; ++seed) {
        const Photo run_result = rounded_rectangle_photo(radius_px, imaging, seed);
        const std::string where = "r " + std::to_string(radius_px) + " px, seed " + std::to_string(seed);
        EXPECT_EQ(corners_rebuilt(run_result.result), 0) << where;
        EXPECT_LE(geometry::boundary_distance(run_result.result.shapes_mm, run_result.truth, 0.05).max_mm, 0.3) << where;
        EXPECT_LE(geometry::boundary_distance(run_result.truth, run_result.result.shapes_mm, 0.05).max_mm, 0.3) << where;
      }
}

// The bench's rows that missed their goal over 20 seeds while the outline's recession alone
// decided sharp or fillet (class table, rotation 0.37 rad x seed): the 60° star's reflex corner
// that receded past the limit on the hard photo (0.524 mm), the gear's under the tilt and lens
// (0.365), a piece of the 12 px fillet's arc rebuilt under the tilt and lens (0.337), the 3 px
// fillet rebuilt on the hard photo (0.707), a 4 px fillet at a 60° turn rebuilt under the tilt
// and lens (0.360). The fillet's radius fitted to the photo decides now. Then the gear's root
// lands at 45° to the pixel grid, whose points lie √2 px apart: too few were left for a line
// beyond the trim (seed 11, 0.331 mm) or the model's reach (seed 9, 0.330; hard seed 13, 0.380).
// Then the small fillets at 90°: a 1.5 px one whose outline receded within a sharp corner's
// allowances was rebuilt sharp without asking the photo (mild, seed 10, 0.358 mm), a 2.5 px one
// whose interval, then two inflated standard errors, reached down to 0.26 px (hard, seed 13,
// 0.565). And a gear's sharp corner that the photo shows as a 1.6 px fillet at 3.9 standard
// errors (tilt and lens, seed 2: 0.372 mm as that arc, within the goal as the arc of the radius's
// lower end).
struct BenchCase {
  const char* name;
  const Imaging* imaging;
  int seed;
  double goal_mm;
};

class BenchRows : public ::testing::TestWithParam<BenchCase> {};

TEST_P(BenchRows, MeetTheGoalWithTheFilletFittedToThePhoto) {
  const BenchCase& c = GetParam();
  std::vector<geometry::ShapeMm> shapes;
  for (const auto& k : testing::shape_classes(0.37 * c.seed))
    if (k.name == c.name) shapes = k.shapes;
  ASSERT_FALSE(shapes.empty()) << c.name;
  const Photo r = run(shapes, *c.imaging, c.seed);
  ASSERT_EQ(r.result.shapes_mm.size(), shapes.size());
  EXPECT_LE(geometry::boundary_distance(r.result.shapes_mm, r.truth, 0.05).max_mm, c.goal_mm);
  EXPECT_LE(geometry::boundary_distance(r.truth, r.result.shapes_mm, 0.05).max_mm, c.goal_mm);
}

INSTANTIATE_TEST_SUITE_P(Corners, BenchRows,
                         ::testing::Values(BenchCase{"star6-60", &testing::kHardImaging, 11, 0.45},
                                           BenchCase{"gear8", &kTiltedLens, 20, 0.3},
                                           BenchCase{"gear8", &kTiltedLens, 11, 0.3},
                                           BenchCase{"gear8", &kTiltedLens, 9, 0.3},
                                           BenchCase{"gear8", &testing::kHardImaging, 13, 0.45},
                                           BenchCase{"fillets", &kTiltedLens, 16, 0.3},
                                           BenchCase{"fillets", &testing::kHardImaging, 17, 0.45},
                                           BenchCase{"hexagon-fillets", &kTiltedLens, 9, 0.3},
                                           BenchCase{"small-fillets", &kMild, 10, 0.3},
                                           BenchCase{"small-fillets", &testing::kHardImaging, 13, 0.45},
                                           BenchCase{"gear8", &kTiltedLens, 2, 0.3}),
                         [](const auto& info) {
                           std::string n = std::string(info.param.name) + "_seed" + std::to_string(info.param.seed);
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// Fillets of 2 and 2.5 px at 90° (blur 0.7 and 1.0), and of 1.5 px at blur 0.7: the outline
// alone rebuilt them sharp (0.37, 0.49 and 0.56 mm outside the arc), or kept the blur's
// rounding, which lies 0.4 px inside a small arc; now each is kept as its arc, of the smallest
// radius the photo allows.
TEST(Fillets, OneAndAHalfToThreePixelsFollowTheirArc) {
  struct Case {
    double radius_px;
    const Imaging* imaging;
  };
  for (const Case& c : {Case{1.5, &kMild}, Case{2, &kMild}, Case{2, &kTiltedLens}, Case{2.5, &kMild}, Case{2.5, &kTiltedLens}})
    for (int seed = 1; seed <= 2; ++seed) {
      const Photo run_result = rounded_rectangle_photo(c.radius_px, *c.imaging, seed);
      const std::string where = "r " + std::to_string(c.radius_px) + " px, blur " +
                                std::to_string(c.imaging->blur_sigma_px) + ", seed " + std::to_string(seed);
      EXPECT_LE(geometry::boundary_distance(run_result.result.shapes_mm, run_result.truth, 0.05).max_mm, 0.3) << where;
      EXPECT_LE(geometry::boundary_distance(run_result.truth, run_result.result.shapes_mm, 0.05).max_mm, 0.3) << where;
      EXPECT_EQ(noted(run_result.result, "fillets kept as the arc"), 4) << where;
      EXPECT_EQ(corners_rebuilt(run_result.result), 0) << where;
    }
}

// Every tip of a star comes through the default simplification as a vertex near the true tip.
TEST(StarTips, SurviveSimplificationAtTheDefaultTolerance) {
  for (const auto& [points, tip_deg] : {std::pair{7, 45.0}, std::pair{11, 28.0}, std::pair{5, 36.0}})
    for (int seed = 1; seed <= 3; ++seed) {
      const geometry::RingMm star = testing::star(62, 165, 32, points, tip_deg, 0.41 * seed);
      const Photo r = run({{star, {}}}, kMild, seed);
      ASSERT_EQ(r.result.shapes_mm.size(), 1u);
      const auto& outline = r.result.shapes_mm[0].outer.points;
      for (int tip = 0; tip < points; ++tip) {
        const auto& t = star.points[static_cast<std::size_t>(2 * tip)];
        double nearest = 1e9;
        for (const auto& p : outline) nearest = std::min(nearest, std::hypot(p.x_mm - t.x_mm, p.y_mm - t.y_mm));
        EXPECT_LE(nearest, 0.3) << points << "-point star, tip " << tip << ", seed " << seed;
      }
    }
}

// The model against what can be worked out by hand.
TEST(CornerModel, LevelsOfBlurredWedges) {
  const vision::BlurredWedgeBisector quarter(kPi / 2, 1.0, -50, 0.05);  // s = -50 + i / 20
  EXPECT_NEAR(quarter.level(1000), 0.25, 1e-4);  // a quarter plane at its vertex
  EXPECT_NEAR(quarter.level(0), 1.0, 1e-4);      // deep inside
  // A quarter plane 1 px inside on its bisector: Φ(1/√2)² (each edge 1/√2 px away).
  const double phi = 0.5 * std::erfc(-1 / std::numbers::sqrt2 / std::numbers::sqrt2);
  EXPECT_NEAR(quarter.level(980), phi * phi, 1e-4);
  // A quarter plane's half level on the bisector: Φ(u)² = 1/2 at u = t/(√2 σ) -> t = 0.771 σ;
  // the refinement's local levels move it by under 0.02 σ.
  EXPECT_NEAR(vision::sharp_corner_recession_px(kPi / 2, 1.0), 0.771, 0.02);
  EXPECT_NEAR(vision::sharp_corner_recession_px(kPi / 2, 2.0), 2 * vision::sharp_corner_recession_px(kPi / 2, 1.0), 0.05);
  double previous = 1e9;
  for (double wedge_deg = 20; wedge_deg <= 160; wedge_deg += 10) {
    const double d = vision::sharp_corner_recession_px(wedge_deg * kPi / 180, 1.0);
    EXPECT_LT(d, previous) << wedge_deg;  // sharper corners recede farther
    previous = d;
    // A 3 px fillet recedes farther than the blur alone, so the two can be told apart.
    EXPECT_GT(vision::fillet_recession_px(wedge_deg * kPi / 180, 3.0, 1.0), d) << wedge_deg;
  }
}

// The bisector's levels against the wedge's share written out there (Simpson's rule on 20000
// intervals within 9σ, Φ from erfc): within 1e-10 inside, at and outside the vertex (the profile
// keeps 7 digits).
TEST(CornerModel, BisectorLevelsAreTheirIntegral) {
  std::mt19937 random(13);
  std::uniform_real_distribution<double> wedge_deg(5, 175), sigma_px(0.3, 2.5);
  double worst = 0;
  for (int k = 0; k < 30; ++k) {
    const double wedge = wedge_deg(random) * kPi / 180, sigma = sigma_px(random);
    const vision::BlurredWedgeBisector levels(wedge, sigma, -12, 0.05);
    for (int i = 0; i <= 360; i += 9) {
      const double expected = testing::wedge_share_written_out(wedge, sigma, 12 - i * 0.05, 0, 20000);
      worst = std::max(worst, std::abs(levels.level(i) - expected));
      ASSERT_NEAR(levels.level(i), expected, 1e-10) << wedge << " rad, σ " << sigma << ", sample " << i;
    }
  }
  std::cout << "[ figures ] the bisector's levels, worst error against their integral: " << worst << "\n";
  const vision::BlurredWedgeBisector step(kPi / 2, 1e-7, -12, 0.05);
  EXPECT_EQ(step.level(239), 1.0);
  EXPECT_EQ(step.level(241), 0.0);
}

// The recession reads its profile only where the half-level search and the crossing rule look:
// the same value, to the bit, as from the whole profile (361 samples, the last half-level
// crossing, the rule twice), over openings, blurs down to the step function and pathological ones.
double recession_from_the_whole_profile(double wedge_rad, double sigma_px) {
  constexpr double kStep = 0.05, kFrom = -12;
  constexpr int kSamples = 361;
  float profile[kSamples];
  const vision::BlurredWedgeBisector levels(wedge_rad, sigma_px, kFrom, kStep);
  for (int i = 0; i < kSamples; ++i) profile[i] = static_cast<float>(1 - levels.level(i));
  double s = 0;
  for (int i = 0; i + 1 < kSamples; ++i)
    if (profile[i] < 0.5 && profile[i + 1] >= 0.5) s = kFrom + (i + (0.5 - profile[i]) / (profile[i + 1] - profile[i])) * kStep;
  const vision::EdgeProfile along{profile, kSamples, kFrom, kStep};
  for (int pass = 0; pass < 2; ++pass)
    if (const auto next = vision::edge_crossing(along, s, s, 0.0)) s = next->s_px;
  return -s;
}

TEST(CornerModel, RecessionReadsOnlyWhatTheRuleLooksAt) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> wedge_deg(5, 175), sigma_px(0.3, 2.5);
  std::vector<std::pair<double, double>> cases{{90, 1}, {20, 0.7}, {160, 1.2}, {90, 1e-7}, {1, 1}, {179, 3}, {90, 8}};
  for (int k = 0; k < 60; ++k) cases.emplace_back(wedge_deg(random), sigma_px(random));
  for (const auto& [deg, sigma] : cases) {
    const double whole = recession_from_the_whole_profile(deg * kPi / 180, sigma);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(vision::sharp_corner_recession_px(deg * kPi / 180, sigma)),
              std::bit_cast<std::uint64_t>(whole))
        << deg << "° σ " << sigma << ": " << whole;
  }
}

// The blurred fillet cap against what can be worked out by hand: its share summed over the
// plane is the cap's area, R² (cot(β/2) - (π - β)/2); deep inside the cap (between the vertex
// and the arc) it is 1 at a small blur, and nothing beyond the arc or behind the vertex.
TEST(CornerModel, BlurredFilletCap) {
  for (double wedge_deg : {60.0, 90.0, 120.0})
    for (double radius_px : {1.5, 3.0, 6.0}) {
      const double wedge = wedge_deg * kPi / 180, h = wedge / 2;
      const double area = radius_px * radius_px * (1 / std::tan(h) - (kPi / 2 - h));
      const vision::BlurredFilletCap blurred(wedge, radius_px, 0.8), sharp(wedge, radius_px, 0.05);
      double sum = 0;
      constexpr double kStep = 0.1;
      for (double x = -6; x <= 25; x += kStep)
        for (double y = -15; y <= 15; y += kStep) sum += blurred.share(x, y);
      EXPECT_NEAR(sum * kStep * kStep, area, 0.01 * area + 0.002) << wedge_deg << "° r " << radius_px;
      const double apex = radius_px * (1 / std::sin(h) - 1);  // the arc on the bisector
      EXPECT_NEAR(sharp.share(apex + 0.3, 0), 0.0, 1e-6);
      EXPECT_NEAR(sharp.share(-0.3, 0), 0.0, 1e-6);
    }
  // 6 px at 90°: the arc 2.49 px from the vertex; halfway, 4σ from the arc and 2.9σ from the edges.
  EXPECT_GT(vision::BlurredFilletCap(kPi / 2, 6.0, 0.3).share(1.24, 0), 0.99);
}

// The cap's share against its integral written out at each point, each piece by Simpson's rule
// on 2000 intervals (u before the disk, θ along the arc) and Φ from erfc: within 3e-5 wherever a
// fit looks (radii up to 12 px, σ from 0.5 px, any opening), however many σ deep the cap is.
double cap_share_written_out(double wedge_rad, double radius_px, double sigma_px, double x_px, double y_px) {
  if (radius_px <= 0) return 0;
  const double h = wedge_rad / 2, slope = std::tan(h), centre = radius_px / std::sin(h), apex = centre - radius_px;
  const auto weight = [&](double u) { return std::exp(-0.5 * ((u - x_px) / sigma_px) * ((u - x_px) / sigma_px)); };
  const auto across = [&](double u, double disk) {
    const double w = u * slope;
    return vision::normal_cdf((w - y_px) / sigma_px) - vision::normal_cdf((disk - y_px) / sigma_px) +
           vision::normal_cdf((-disk - y_px) / sigma_px) - vision::normal_cdf((-w - y_px) / sigma_px);
  };
  const double open = testing::simpson([&](double u) { return weight(u) * across(u, 0); }, 0, apex, 2000);
  const double arc = testing::simpson(
      [&](double theta) {
        const double u = centre - radius_px * std::cos(theta), disk = radius_px * std::sin(theta);
        return weight(u) * across(u, disk) * disk;
      },
      0, kPi / 2 - h, 2000);
  return (open + arc) / (sigma_px * std::sqrt(2 * kPi));
}

TEST(CornerModel, BlurredFilletCapIsItsIntegral) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> wedge_deg(20, 170), radius_px(0, 12), sigma_px(0.5, 2), unit(0, 1);
  double worst = 0;
  int inside = 0;
  for (int k = 0; k < 300; ++k) {
    const double wedge = wedge_deg(random) * kPi / 180, radius = radius_px(random), sigma = sigma_px(random);
    const vision::BlurredFilletCap cap(wedge, radius, sigma);
    const double h = wedge / 2, depth = radius * std::cos(h) * std::cos(h) / std::sin(h);
    for (int j = 0; j < 8; ++j) {  // about the cap and its blur, more often inside the wedge
      const double x = -3 * sigma + (depth + 6 * sigma) * unit(random);
      const double y = (2 * unit(random) - 1) * (std::abs(x) * std::tan(h) + 3 * sigma);
      const double expected = cap_share_written_out(wedge, radius, sigma, x, y);
      inside += expected > 1e-3;
      worst = std::max(worst, std::abs(cap.share(x, y) - expected));
      ASSERT_NEAR(cap.share(x, y), expected, 3e-5) << wedge << " rad, r " << radius << ", σ " << sigma << " at " << x << "," << y;
    }
  }
  EXPECT_GT(inside, 600);  // a quarter of the points or more see the cap
  std::cout << "[ figures ] the blurred fillet cap's share, worst error against its integral: " << worst << "\n";
  EXPECT_EQ(vision::BlurredFilletCap(kPi / 2, 0.0, 1.0).share(0.5, 0.0), 0.0);
}

// The standard error a fitted edge line reports is its real scatter, at its centroid and where
// the line is extrapolated to a corner (fixed seed, 2000 fits of 30 points, 0.1 px noise).
TEST(EdgeLines, StandardErrorAcrossTheLineMatchesItsScatter) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (double beyond_px : {0.0, 25.0}) {
    double sum2 = 0, predicted2 = 0;
    constexpr int kFits = 2000;
    for (int fit = 0; fit < kFits; ++fit) {
      std::vector<PointPx> points;
      for (int i = 0; i < 32; ++i) points.push_back({static_cast<double>(i), noise(random)});
      const auto line = vision::fit_edge_line(points, 0, points.size() - 1, 0.5);
      ASSERT_TRUE(line);
      const double x = line->cx_px + beyond_px;  // along the line from its centroid
      const double y = line->cy_px + (x - line->cx_px) * line->dy / line->dx;
      sum2 += y * y;
      const double e = vision::lateral_error_px(*line, beyond_px);
      predicted2 += e * e;
    }
    EXPECT_NEAR(std::sqrt(predicted2 / kFits), std::sqrt(sum2 / kFits), 0.08 * std::sqrt(sum2 / kFits)) << beyond_px;
  }
}

}  // namespace
}  // namespace scara::compiler
