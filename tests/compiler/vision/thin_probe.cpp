// TEMPORARY probe (not committed): per-region errors of the slots-and-spikes class.
#include <opencv2/imgproc.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "compiler/vision/pipeline.hpp"
#include "compiler/vision/mid_level_mask.hpp"
#include "geometry/ring_ops.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

using namespace scara;

namespace {
constexpr double kCx = 62, kCy = 165, kPx = 0.565;
double seg_dist(double px, double py, geometry::PointMm a, geometry::PointMm b) {
  const double dx = b.x_mm - a.x_mm, dy = b.y_mm - a.y_mm, l2 = dx * dx + dy * dy;
  double t = l2 > 0 ? ((px - a.x_mm) * dx + (py - a.y_mm) * dy) / l2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(px - a.x_mm - t * dx, py - a.y_mm - t * dy);
}
double ring_dist(double x, double y, const geometry::RingMm& r) {
  double best = 1e9;
  for (std::size_t i = 0; i < r.points.size(); ++i)
    best = std::min(best, seg_dist(x, y, r.points[i], r.points[(i + 1) % r.points.size()]));
  return best;
}
std::string region(double x, double y) {  // un-rotated mm
  const double x0 = kCx - 30, y0 = kCy - 12, y1 = kCy + 12, depth = 10;
  for (int k = 0; k < 3; ++k) {
    const double w = (2 + k) * kPx, xs = x0 + 12 + 15 * k;
    if (x > xs - 2 && x < xs + w + 2) {
      if (y < y0 + 2) {
        if (y < y0 - depth + 2) return "spike" + std::to_string(2 + k) + " end";
        if (y > y0 - 2) return "spike" + std::to_string(2 + k) + " base";
        return "spike" + std::to_string(2 + k) + " side";
      }
      if (y > y1 - depth - 2) {
        if (y < y1 - depth + 2) return "slot" + std::to_string(2 + k) + " end";
        if (y > y1 - 2) return "slot" + std::to_string(2 + k) + " mouth";
        return "slot" + std::to_string(2 + k) + " side";
      }
    }
  }
  return "plate";
}
}  // namespace

int main(int argc, char** argv) {
  const int cond_i = argc > 1 ? std::atoi(argv[1]) : 0;
  const int seed_from = argc > 2 ? std::atoi(argv[2]) : 1, seed_to = argc > 3 ? std::atoi(argv[3]) : seed_from;
  const char* mode = argc > 4 ? argv[4] : "auto";
  struct C { double blur, noise, light; int jpeg; double key; bool lens; };
  const C conds[] = {{0.7, 2, 0.25, 92, 6, false}, {1.0, 3, 0.25, 85, 40, true}, {1.2, 5, 0.40, 75, 6, false}, {1.0, 0, 0, 0, 6, false}, {1.0, 0, 0, 0, 40, false}, {1.0, 0, 0, 0, 6, true}, {1.0, 3, 0.25, 0, 6, false}, {1.0, 0, 0.25, 85, 6, false}};
  const C& c = conds[cond_i];
  std::map<std::string, std::pair<double, double>> worst;  // o->t, t->o
  for (int seed = seed_from; seed <= seed_to; ++seed) {
    const double angle = std::getenv("ANGLE") ? std::atof(std::getenv("ANGLE")) * seed + 0.1 : 0.37 * seed;
    testing::SyntheticScene scene;
    for (const auto& k : testing::shape_classes(angle)) if (k.name == (std::getenv("CLASS") ? std::getenv("CLASS") : "slots-spikes")) scene.shapes_mm = k.shapes;
    if (std::getenv("BENT")) {
      const double x0 = 35, x1 = 90, y0 = 150, y1 = 180, w = 2 * kPx, xs = 60;
      scene.shapes_mm = {{geometry::RingMm{{{x0, y0}, {xs, y0}, {xs, y0 - 5}, {xs - 5, y0 - 10}, {xs - 5 + w, y0 - 10}, {xs + w, y0 - 5},
                             {xs + w, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}, {}}};
    }
    if (std::getenv("FLUSH")) {
      const double x0 = 35, x1 = 90, y0 = 150, y1 = 180, w = 2 * kPx, depth = 10;
      scene.shapes_mm = {{geometry::RingMm{{{x0, y0 - depth}, {x0 + w, y0 - depth}, {x0 + w, y0}, {x1, y0}, {x1, y1}, {x0, y1}}}, {}}};
    }
    scene.mm_to_px = testing::reference_mm_to_px(c.key);
    scene.object_level = 10;
    scene.blur_sigma_px = c.blur; scene.noise_sigma = c.noise; scene.lighting_falloff = c.light; scene.colour = true; scene.jpeg_quality = c.jpeg; if (std::getenv("GREY")) scene.colour = false;
    scene.seed = static_cast<std::uint64_t>(seed);
    std::optional<compiler::CameraModel> camera;
    if (c.lens) camera = scene.lens = testing::wide_angle_lens();
    const cv::Mat photo = testing::render(scene);
    if (std::getenv("AROUND")) {
      int ax, ay; std::sscanf(std::getenv("AROUND"), "%d,%d", &ax, &ay);
      cv::Mat g; if (photo.channels() == 3) cv::cvtColor(photo, g, cv::COLOR_BGR2GRAY); else g = photo;
      for (int y = ay - 12; y <= ay + 12; ++y) { for (int x = ax - 12; x <= ax + 12; ++x) std::printf("%4d", g.at<unsigned char>(y, x)); std::printf("\n"); }
    }
    auto r = compiler::extract_outlines(photo, testing::truth_calibration(scene), camera,
                                        *compiler::parse_threshold(mode, compiler::VisionOptions{}));
    if (!r) { std::printf("fail %s\n", r.error().message.c_str()); return 1; }
    for (const auto& n : r->report.notes) std::printf("seed %d note: %s\n", seed, n.c_str());
    std::printf("seed %d holes %zu shapes %zu bd ot %.3f to %.3f\n", seed, r->shapes_mm[0].holes.size(), r->shapes_mm.size(),
                geometry::boundary_distance(r->shapes_mm, scene.shapes_mm, 0.05).max_mm, geometry::boundary_distance(scene.shapes_mm, r->shapes_mm, 0.05).max_mm);
    for (const auto& hole : r->shapes_px[0].holes) {
      const int hx = (int)hole.points[0].x_px, hy = (int)hole.points[0].y_px;
      std::printf("  hole px %d %d\n", hx, hy);
      if (std::getenv("HOLEDUMP")) {
        cv::Mat g; cv::cvtColor(photo, g, cv::COLOR_BGR2GRAY);
        cv::Mat m = g < 82; compiler::vision::MidLevelStats st;
        cv::Mat mm = compiler::vision::mid_level_mask(m, g, true, 16, st);
        for (int y = hy - 10; y <= hy + 10; ++y) { for (int x = hx - 10; x <= hx + 10; ++x) std::printf("%4d%c", g.at<unsigned char>(y, x), mm.at<unsigned char>(y, x) ? '#' : ' '); std::printf("\n"); }
      }
    }
    for (const auto& hole : r->shapes_mm[0].holes) { const auto [hx, hy] = std::pair{hole.points[0].x_mm, hole.points[0].y_mm}; std::printf("  hole %zu points near %.2f %.2f\n", hole.points.size(), hx, hy); }
    const auto& truth = scene.shapes_mm[0].outer;
    const auto& out = r->shapes_mm[0].outer;
    auto unrot = [&](double x, double y) {
      const double cs = std::cos(-angle), sn = std::sin(-angle), dx = x - kCx, dy = y - kCy;
      return std::pair{kCx + cs * dx - sn * dy, kCy + sn * dx + cs * dy};
    };
    auto sample = [&](const geometry::RingMm& from, const geometry::RingMm& to, bool ot) {
      for (std::size_t i = 0; i < from.points.size(); ++i) {
        const auto a = from.points[i], b = from.points[(i + 1) % from.points.size()];
        const double l = std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm);
        const int n = std::max(1, static_cast<int>(l / 0.05));
        for (int k = 0; k < n; ++k) {
          const double t = double(k) / n, x = a.x_mm + t * (b.x_mm - a.x_mm), y = a.y_mm + t * (b.y_mm - a.y_mm);
          const double d = ring_dist(x, y, to);
          const auto [ux, uy] = unrot(x, y);
          auto& w = worst[region(ux, uy)];
          double& v = ot ? w.first : w.second;
          v = std::max(v, d);
          if (std::getenv("DUMP") && d > std::atof(std::getenv("DUMP")))
            std::printf("%s seed %d (%.2f, %.2f) %.3f\n", ot ? "o->t" : "t->o", seed, x, y, d);
          if (false)
            std::printf("%s seed %d %s (%.2f, %.2f) %.3f\n", ot ? "o->t" : "t->o", seed, region(ux, uy).c_str(), ux, uy, d);
        }
      }
    };
    sample(out, truth, true);
    sample(truth, out, false);
  }
  for (const auto& [k, v] : worst) std::printf("%-14s o->t %.3f  t->o %.3f\n", k.c_str(), v.first, v.second);
}
