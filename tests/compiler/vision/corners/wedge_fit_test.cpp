// The corner fits on the photo's grey levels: the blurred wedge's model against the corner
// model's independent integral and its vertex on rendered tips of known position; the fillet
// fit's radius on rendered fillets of known radius (fixed seeds).
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "compiler/vision/corners/corner_model.hpp"
#include "compiler/vision/corners/fillet_fit.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"
#include "compiler/vision/corners/wedge_fit.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"
#include "written_out.hpp"

namespace scara::compiler {
namespace {

constexpr double kPi = std::numbers::pi;

// On the bisector the wedge's share is the corner model's level (a Simpson integral there).
TEST(CornerWedgeFit, ShareOnTheBisectorIsTheCornerModelsLevel) {
  for (double wedge_deg : {20.0, 45.0, 90.0, 140.0})
    for (double sigma : {0.7, 1.2}) {
      const vision::BlurredWedgeBisector levels(wedge_deg * kPi / 180, sigma, -9, 0.05);  // s = -9 + i / 20
      for (int i : {0, 130, 164, 180, 190, 240})
        EXPECT_NEAR(vision::blurred_wedge_share(wedge_deg * kPi / 180, sigma, 9 - i * 0.05, 0.0), levels.level(i), 2e-4)
            << wedge_deg << "° σ " << sigma << " x " << 9 - i * 0.05;
    }
  // Far along an edge the share is a straight edge's Φ(d/σ).
  const double half = 10 * kPi / 180;
  const double d = 0.6;  // px outside the edge y = x tan(half), 40 px from the vertex
  const double x = 40 * std::cos(half) - d * std::sin(half), y = 40 * std::sin(half) + d * std::cos(half);
  EXPECT_NEAR(vision::blurred_wedge_share(2 * half, 1.0, x, y), 0.5 * std::erfc(d / std::numbers::sqrt2), 1e-4);
}

// The share's slopes in closed form against the central differences of its integral written
// out (the wedge moved by 1e-3 and 2e-3 each way): within 1e-6 at points around the vertex and along
// both edges.
TEST(CornerWedgeFit, ShareSlopesAreItsDerivatives) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> wedge_deg(15, 170), sigma_px(0.4, 2), unit(-1, 1);
  constexpr double kStep = 1e-3;
  double largest = 0;
  for (int k = 0; k < 300; ++k) {
    const double wedge = wedge_deg(random) * kPi / 180, sigma = sigma_px(random);
    const double x = 8 * sigma * unit(random) + 2 * sigma, y = 8 * sigma * unit(random);
    // The share of the wedge with its edges at angles a and b (from +x), vertex at (vx, vy).
    const auto moved = [&](double vx, double vy, double s, double a, double b) {
      const double bisector = (a + b) / 2, c = std::cos(bisector), sn = std::sin(bisector);
      const double dx = x - vx, dy = y - vy;
      return testing::wedge_share_written_out(b - a, s, dx * c + dy * sn, -dx * sn + dy * c, 2000);
    };
    const double h = wedge / 2;
    const auto difference = [&](auto at) {  // fourth order
      return (8 * (at(kStep) - at(-kStep)) - (at(2 * kStep) - at(-2 * kStep))) / (12 * kStep);
    };
    const vision::WedgeShareSlopes slopes = vision::blurred_wedge_share_slopes(wedge, sigma, x, y);
    const double expected[5] = {difference([&](double e) { return moved(e, 0, sigma, -h, h); }),
                                difference([&](double e) { return moved(0, e, sigma, -h, h); }),
                                difference([&](double e) { return moved(0, 0, sigma + e, -h, h); }),
                                difference([&](double e) { return moved(0, 0, sigma, -h + e, h); }),
                                difference([&](double e) { return moved(0, 0, sigma, -h, h + e); })};
    const double got[5] = {slopes.vertex_x, slopes.vertex_y, slopes.sigma, slopes.first_edge, slopes.second_edge};
    for (int j = 0; j < 5; ++j) {
      largest = std::max(largest, std::abs(expected[j]));
      ASSERT_NEAR(got[j], expected[j], 1e-6) << "slope " << j << ": " << wedge << " rad, σ " << sigma << " at " << x << "," << y;
    }
  }
  EXPECT_GT(largest, 0.3);  // the points see the edges' blur, not only its tails
}

using Tip = vision::CornerRays;
using testing::corner_between;

// The tips of a rendered star in px, with their edges.
std::vector<Tip> star_tips(const testing::SyntheticScene& scene, const geometry::RingMm& star) {
  std::vector<Tip> tips;
  const std::size_t n = star.points.size();
  for (std::size_t i = 0; i < n; i += 2)
    tips.push_back(corner_between(testing::photo_px(scene, star.points[i]), testing::photo_px(scene, star.points[(i + n - 1) % n]),
                                  testing::photo_px(scene, star.points[(i + 1) % n])));
  return tips;
}

// Seeded 0.8 px and 2° off (about what the edge lines give on the hard photo), the fit finds
// every 20° tip: within 0.08 px noise-free (most within 0.015: the pixel's box is not quite a
// Gaussian), within 0.25 px on the hard photo (blur 1.2, noise 5, JPEG 75; measured up to
// 0.19), where the lines' intersection put them up to 0.9 px off (0.54 mm on the bench).
TEST(CornerWedgeFit, FindsTheVertexOfAcuteTips) {
  struct Case {
    double blur, noise;
    int jpeg;
    double bound_px;
  };
  for (const Case& c : {Case{1.0, 0, 0, 0.08}, Case{1.2, 5, 75, 0.25}})
    for (int seed = 1; seed <= 2; ++seed) {
      testing::SyntheticScene scene;
      const geometry::RingMm star = testing::star(62, 165, 36, 12, 20, 0.37 * seed);
      scene.shapes_mm = {{star, {}}};
      scene.mm_to_px = testing::reference_mm_to_px();
      scene.object_level = 10;
      scene.blur_sigma_px = c.blur;
      scene.noise_sigma = c.noise;
      scene.jpeg_quality = c.jpeg;
      scene.seed = static_cast<std::uint64_t>(seed);
      const cv::Mat grey = testing::render(scene);
      int tip_index = 0;
      for (const Tip& tip : star_tips(scene, star)) {
        const double turn = 2 * kPi / 180 * (tip_index % 2 ? 1 : -1);
        auto rotate = [&](double dx, double dy, double angle) {
          return std::pair{dx * std::cos(angle) - dy * std::sin(angle), dx * std::sin(angle) + dy * std::cos(angle)};
        };
        const auto [a_dx, a_dy] = rotate(tip.a_dx, tip.a_dy, turn);
        const auto [b_dx, b_dy] = rotate(tip.b_dx, tip.b_dy, -turn);
        const vision::WedgeSeed seed_wedge{{{tip.vertex_px.x_px + 0.64, tip.vertex_px.y_px - 0.48}, a_dx, a_dy, b_dx, b_dy},
                                           c.blur, 17};
        const auto fit = vision::fit_wedge(grey, seed_wedge);
        ASSERT_TRUE(fit) << "tip " << tip_index << " seed " << seed;
        EXPECT_LE(distance_px(fit->vertex_px, tip.vertex_px),
                  c.bound_px)
            << "tip " << tip_index << " seed " << seed << " blur " << c.blur;
        const double opening = std::acos(tip.a_dx * tip.b_dx + tip.a_dy * tip.b_dy);  // in px (the mapping is not conformal)
        EXPECT_NEAR(fit->opening_rad, opening, c.noise > 0 ? 3 * kPi / 180 : 0.5 * kPi / 180) << "tip " << tip_index;
        ++tip_index;
      }
    }
}

// The fillet model's Φ table against erfc's, across the nodes and beyond the table's ends.
TEST(CornerFilletFit, TabledNormalCdfIsErfcs) {
  double worst = 0;
  for (double z = -12; z <= 12; z += 1.0 / 4096 + 1e-9) worst = std::max(worst, std::abs(vision::fast_normal_cdf(z) - vision::normal_cdf(z)));
  EXPECT_LT(worst, 1e-15);
  EXPECT_TRUE(std::isnan(vision::fast_normal_cdf(std::nan(""))));
  EXPECT_EQ(vision::fast_normal_cdf(-INFINITY), 0);
  EXPECT_EQ(vision::fast_normal_cdf(INFINITY), 1);
  // At its inner nodes the table is erfc's to the bit: computed by the C library, as every other
  // Φ, not by the compiler's folding (which differs in the last bits, and so the sample programs).
  using namespace vision::normal_cdf_table;
  for (int i = 1; i + 1 < kNodes; ++i) {
    const double z = kFrom + i / kPerUnit;
    ASSERT_EQ(vision::fast_normal_cdf(z), vision::normal_cdf(z)) << z;
  }
}

// A rectangle's four corners rounded with radius_px (at about the reference camera's
// 0.565 mm/px), rendered. Noise-free, the estimate lies within a grid step (0.25 px) of a
// fillet's radius and a sharp corner's within 0.3 px of 0 (measured up to 0.29: the pixel's box
// against the model's Gaussian). With noise and JPEG (3 and 85, 5 and 75) the interval, which
// the sharp-or-fillet decision reads, is the noise's: it holds 0 for a sharp corner (whose
// estimate reaches 1.25 px on the hard photo), excludes it for a fillet of 2 px or more, and
// reaches to within that grid step of the true radius (the 4 px fillets' fits err by up to
// 0.08 px noise-free, and their intervals are 0.3 px wide under noise 3).
TEST(CornerFilletFit, FindsTheRadiusOfRenderedFillets) {
  struct Case {
    double blur, noise;
    int jpeg;
  };
  for (const Case& c : {Case{1.0, 0, 0}, Case{1.0, 3, 85}, Case{1.2, 5, 75}})
    for (double radius_px : {0.0, 2.0, 4.0}) {
      const double r_mm = radius_px * 0.565;
      testing::SyntheticScene scene;
      scene.shapes_mm = {{testing::rounded_rectangle(35, 145, 90, 185, {r_mm, r_mm, r_mm, r_mm}), {}}};
      scene.mm_to_px = testing::reference_mm_to_px();
      scene.object_level = 10;
      scene.blur_sigma_px = c.blur;
      scene.noise_sigma = c.noise;
      scene.jpeg_quality = c.jpeg;
      scene.seed = 3;
      const cv::Mat grey = testing::render(scene);
      const geometry::PointMm sharp[] = {{35, 145}, {90, 145}, {90, 185}, {35, 185}};
      for (int k = 0; k < 4; ++k) {
        const PointPx v = testing::photo_px(scene, sharp[k]);
        const Tip t = corner_between(v, testing::photo_px(scene, sharp[(k + 3) % 4]), testing::photo_px(scene, sharp[(k + 1) % 4]));
        // The fillet's radius in px where it is, at the homography's local px per mm there.
        const double px_per_mm = 0.5 * (distance_px(v, testing::photo_px(scene, {sharp[k].x_mm + 1, sharp[k].y_mm})) +
                                        distance_px(v, testing::photo_px(scene, {sharp[k].x_mm, sharp[k].y_mm + 1})));
        const double true_px = r_mm * px_per_mm;
        const auto fit = vision::fit_fillet(grey, {{v, t.a_dx, t.a_dy, t.b_dx, t.b_dy}, c.blur, 15, 12});
        const std::string where = "r " + std::to_string(radius_px) + " px, corner " + std::to_string(k) +
                                  ", noise " + std::to_string(c.noise);
        ASSERT_TRUE(fit) << where;
        if (c.noise == 0) {
          EXPECT_NEAR(fit->radius_px, true_px, radius_px > 0 ? 0.25 : 0.3) << where;
        } else {
          if (radius_px == 0) EXPECT_EQ(fit->radius_low_px, 0) << where;
          else EXPECT_GT(fit->radius_low_px, 0) << where;
          EXPECT_LE(fit->radius_low_px - 0.25, true_px) << where;
          EXPECT_GE(fit->radius_high_px + 0.25, true_px) << where;
        }
      }
    }
}

// The interval is the noise's: on sharp corners (a rectangle rotated 0.3 rad per seed, blur
// 1.0, noise 3, JPEG 85, 128 corners) the fitted caps' areas A = R² (1 - π/4) scatter as the
// intervals say. A is clipped at 0, so its root mean square is s/√2 for a standard error s; the
// interval's upper end lies 3 s above A where A > 0. Measured 0.95 of the scatter; with the
// variance inflated by the residuals' lag-one correlation as for a whole window's mean, 1.40;
// with no inflation at all, 0.81. And the interval's lower end, which the decision reads, is
// above 0 on at most one of them: at three standard errors 0.17 are expected, two or more with
// a chance of 1.3 % (measured: one).
TEST(CornerFilletFit, IntervalsMatchTheScatterOfSharpCorners) {
  const double cap_per_r2 = 1 - kPi / 4;
  double square_sum = 0;
  std::vector<double> claimed;
  int fillets = 0;  // sharp corners whose interval excludes 0
  constexpr int seeds = 32;
  for (int seed = 1; seed <= seeds; ++seed) {
    testing::SyntheticScene scene;
    geometry::ShapeMm part{testing::rounded_rectangle(35, 145, 90, 185, {0, 0, 0, 0}), {}};
    const double cos_a = std::cos(0.3 * seed), sin_a = std::sin(0.3 * seed);
    for (auto& p : part.outer.points)  // about the rectangle's centre
      p = {62.5 + cos_a * (p.x_mm - 62.5) - sin_a * (p.y_mm - 165), 165 + sin_a * (p.x_mm - 62.5) + cos_a * (p.y_mm - 165)};
    scene.shapes_mm = {part};
    scene.mm_to_px = testing::reference_mm_to_px();
    scene.object_level = 10;
    scene.blur_sigma_px = 1.0;
    scene.noise_sigma = 3;
    scene.jpeg_quality = 85;
    scene.seed = static_cast<std::uint64_t>(seed);
    const cv::Mat grey = testing::render(scene);
    const auto& q = part.outer.points;
    for (std::size_t k = 0; k < 4; ++k) {
      const PointPx v = testing::photo_px(scene, q[k]);
      const Tip t = corner_between(v, testing::photo_px(scene, q[(k + 3) % 4]), testing::photo_px(scene, q[(k + 1) % 4]));
      const auto fit = vision::fit_fillet(grey, {{v, t.a_dx, t.a_dy, t.b_dx, t.b_dy}, 1.0, 15, 12});
      ASSERT_TRUE(fit) << "seed " << seed << " corner " << k;
      const double area = cap_per_r2 * fit->radius_px * fit->radius_px;
      square_sum += area * area;
      if (fit->radius_px > 0) claimed.push_back((cap_per_r2 * fit->radius_high_px * fit->radius_high_px - area) / 3);
      if (fit->radius_low_px > 0) ++fillets;
    }
  }
  ASSERT_FALSE(claimed.empty());
  std::nth_element(claimed.begin(), claimed.begin() + claimed.size() / 2, claimed.end());
  const double scatter = std::sqrt(2 * square_sum / (4.0 * seeds));
  const double ratio = claimed[claimed.size() / 2] / scatter;
  EXPECT_GT(ratio, 0.8);
  EXPECT_LT(ratio, 1.25);
  EXPECT_LE(fillets, 1);
}

// A window that holds no wedge (the seed on a flat ground) gives no fit.
TEST(CornerWedgeFit, NoWedgeNoFit) {
  cv::Mat flat(64, 64, CV_8U, cv::Scalar(200));
  EXPECT_FALSE(vision::fit_wedge(flat, {{{32, 32}, 1, 0, std::cos(0.35), std::sin(0.35)}, 1.0, 15}));
}

}  // namespace
}  // namespace scara::compiler
