// The fillet fit's interval against the scatter of its estimates, and how far small fillets
// lie from a sharp corner in its units, under the accuracy bench's three conditions:
//
//   fillet_fit_bench [SEEDS]   (default 20, at most 1000)
//
// The corners are the bench's `rectangle` (sharp) and `small-fillets` (1, 1.5, 2, 2.5 px) at 90°,
// rotated 0.37 rad per seed, the fit seeded at the true corner in the photo. A = R² (1 - π/4) is
// the area of the cap a fillet of radius R cuts; a fit's standard error s of A is a third of the
// way from A to its interval's upper end (for A > 0: the interval is three standard errors).
// Per condition and radius: the corners fitted, the median s, A's spread (for sharp corners, A
// being clipped at 0, √2 times its root mean square; else its standard deviation), the
// intervals whose lower end is above 0, and the least and greatest A / s. Then the tips of the
// bench's 28° star (`star11-28`) on a noise-free photo at blur 1.2, where only the model's own
// mismatch can show a fillet: the greatest radius fitted and the intervals above 0.
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

#include "compiler/vision/corners/fillet_fit.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

namespace {

using scara::compiler::PointPx;
using scara::geometry::PointMm;
namespace testing = scara::testing;
namespace vision = scara::compiler::vision;

constexpr double kCapPerR2 = 1 - std::numbers::pi / 4;  // a 90° corner's cap area per R²

// A corner of a ring: where the lines of the straight edges before and after it meet, and a
// point 4 mm along each edge from there.
struct TrueCorner {
  PointMm vertex, along_in, along_out;
};

PointMm along(PointMm from, PointMm to, double mm) {
  const double length = std::hypot(to.x_mm - from.x_mm, to.y_mm - from.y_mm);
  return {from.x_mm + mm * (to.x_mm - from.x_mm) / length, from.y_mm + mm * (to.y_mm - from.y_mm) / length};
}

// The corners between a ring's straight edges (its segments longer than 5 mm), in ring order,
// the first between its last edge and its first.
std::vector<TrueCorner> true_corners(const scara::geometry::RingMm& ring) {
  const auto& p = ring.points;
  std::vector<std::pair<PointMm, PointMm>> edges;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const PointMm a = p[i], b = p[(i + 1) % p.size()];
    if (std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm) > 5) edges.push_back({a, b});
  }
  std::vector<TrueCorner> corners;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const auto& [a, b] = edges[(k + edges.size() - 1) % edges.size()];
    const auto& [c, d] = edges[k];
    const double ux = b.x_mm - a.x_mm, uy = b.y_mm - a.y_mm, vx = d.x_mm - c.x_mm, vy = d.y_mm - c.y_mm;
    const double t = ((c.x_mm - a.x_mm) * vy - (c.y_mm - a.y_mm) * vx) / (ux * vy - uy * vx);
    const PointMm vertex{a.x_mm + t * ux, a.y_mm + t * uy};
    corners.push_back({vertex, along(vertex, a, 4), along(vertex, d, 4)});
  }
  return corners;
}

struct Row {
  int corners = 0, failed = 0, low_above_0 = 0;
  std::vector<double> areas, errors, z;
};

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void print(const char* condition, double radius_px, const Row& row) {
  double mean = 0, square = 0;
  for (double a : row.areas) mean += a / static_cast<double>(row.areas.size());
  for (double a : row.areas) square += (radius_px == 0 ? a * a : (a - mean) * (a - mean)) / static_cast<double>(row.areas.size());
  const double spread = radius_px == 0 ? std::sqrt(2 * square) : std::sqrt(square);
  const auto [z_min, z_max] = std::minmax_element(row.z.begin(), row.z.end());
  std::printf("%-44s %6.1f %7d %6d %9.3f %9.3f %9.3f %8d %7.1f %7.1f\n", condition, radius_px, row.corners, row.failed,
              kCapPerR2 * radius_px * radius_px, median(row.errors), spread, row.low_above_0, row.z.empty() ? NAN : *z_min,
              row.z.empty() ? NAN : *z_max);
}

}  // namespace

int main(int argc, char** argv) {
  char* end = nullptr;
  const long seeds = argc > 1 ? std::strtol(argv[1], &end, 10) : 20;
  if (argc > 2 || (argc > 1 && (*end != '\0' || seeds < 1 || seeds > 1000))) {
    std::fprintf(stderr, "usage: fillet_fit_bench [SEEDS]   (SEEDS 1-1000)\n");
    return 64;
  }
  std::printf("fillet fit at 90° corners seeded at the truth: %ld seeds per row (rotation 0.37 rad x seed)\n", seeds);
  std::printf("%-44s %6s %7s %6s %9s %9s %9s %8s %7s %7s\n", "condition", "R px", "corners", "no fit", "A at R", "median s",
              "A spread", "R_lo > 0", "min A/s", "max A/s");
  const double small_radii_px[] = {1, 1.5, 2, 2.5};
  for (const testing::Imaging& imaging : {testing::kMildImaging, testing::kTiltedLensImaging, testing::kHardImaging}) {
    Row sharp;
    Row fillets[4];
    for (int seed = 1; seed <= seeds; ++seed)
      for (const auto& part : testing::shape_classes(0.37 * seed)) {
        if (part.name != "rectangle" && part.name != "small-fillets") continue;
        const testing::SyntheticScene scene = testing::class_scene(part.shapes, imaging, seed);
        cv::Mat grey;
        cv::cvtColor(testing::render(scene), grey, cv::COLOR_BGR2GRAY);
        const std::vector<TrueCorner> corners = true_corners(part.shapes[0].outer);
        for (std::size_t k = 0; k < corners.size(); ++k) {
          const bool is_sharp = part.name == "rectangle";
          Row& row = is_sharp ? sharp : fillets[k % 4];
          ++row.corners;
          const TrueCorner& c = corners[k];
          const PointPx vertex = testing::photo_px(scene, c.vertex);
          const auto fit = vision::fit_fillet(grey, {testing::corner_between(vertex, testing::photo_px(scene, c.along_in),
                                                                             testing::photo_px(scene, c.along_out)),
                                                     imaging.blur_sigma_px, 15, 12});
          if (!fit) {
            ++row.failed;
            continue;
          }
          const double area = kCapPerR2 * fit->radius_px * fit->radius_px;
          row.areas.push_back(area);
          if (fit->radius_low_px > 0) ++row.low_above_0;
          if (fit->radius_px > 0) {
            const double error = (kCapPerR2 * fit->radius_high_px * fit->radius_high_px - area) / 3;
            row.errors.push_back(error);
            row.z.push_back(area / error);
          } else {
            row.z.push_back(0);
          }
        }
      }
    print(imaging.name, 0, sharp);
    for (int k = 0; k < 4; ++k) print(imaging.name, small_radii_px[k], fillets[k]);
  }
  constexpr testing::Imaging kNoiseFree{"blur 1.2, noise-free", 1.2, 0, 0.40, 0, 6, false};
  int tips = 0, failed = 0, low_above_0 = 0;
  double largest_px = 0;
  for (int seed = 1; seed <= seeds; ++seed)
    for (const auto& part : testing::shape_classes(0.37 * seed)) {
      if (part.name != "star11-28") continue;
      const testing::SyntheticScene scene = testing::class_scene(part.shapes, kNoiseFree, seed);
      cv::Mat grey;
      cv::cvtColor(testing::render(scene), grey, cv::COLOR_BGR2GRAY);
      for (const TrueCorner& c : true_corners(part.shapes[0].outer)) {
        const double cross = (c.vertex.x_mm - c.along_in.x_mm) * (c.along_out.y_mm - c.vertex.y_mm) -
                             (c.vertex.y_mm - c.along_in.y_mm) * (c.along_out.x_mm - c.vertex.x_mm);
        if (cross <= 0) continue;  // a reflex corner of the counter-clockwise ring
        ++tips;
        const PointPx vertex = testing::photo_px(scene, c.vertex);
        const auto fit = vision::fit_fillet(grey, {testing::corner_between(vertex, testing::photo_px(scene, c.along_in),
                                                                           testing::photo_px(scene, c.along_out)),
                                                   kNoiseFree.blur_sigma_px, 15, 12});
        if (!fit) {
          ++failed;
          continue;
        }
        largest_px = std::max(largest_px, fit->radius_px);
        if (fit->radius_low_px > 0) ++low_above_0;
      }
    }
  std::printf("\n28° star tips, %s: %d tips, %d not fitted, largest radius %.2f px, %d intervals above 0\n",
              kNoiseFree.name, tips, failed, largest_px, low_above_0);
  return 0;
}
