// Parts with known geometry (see shape_classes.hpp). Sizes are in mm at the reference
// camera's ~0.565 mm/px: 1 px = 0.565 mm.
#include "shape_classes.hpp"

#include <cmath>
#include <numbers>

#include "synthetic_photo.hpp"

namespace scara::testing {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kCx = 62, kCy = 165;  // centre of the reference camera's view, mm
constexpr double kPx = 0.565;          // mm per px

geometry::RingMm rotated(geometry::RingMm ring, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto& p : ring.points) {
    const double x = p.x_mm - kCx, y = p.y_mm - kCy;
    p = {kCx + c * x - s * y, kCy + s * x + c * y};
  }
  return ring;
}

geometry::ShapeMm rotated(geometry::ShapeMm shape, double angle) {
  shape.outer = rotated(std::move(shape.outer), angle);
  for (auto& hole : shape.holes) hole = rotated(std::move(hole), angle);
  return shape;
}

// A gear: `teeth` trapezoidal teeth between root radius r0 and tip radius r1.
geometry::RingMm gear(double r0, double r1, int teeth) {
  geometry::RingMm ring;
  const double pitch = 2 * kPi / teeth;
  for (int t = 0; t < teeth; ++t) {
    const double a = t * pitch;
    ring.points.push_back({kCx + r0 * std::cos(a), kCy + r0 * std::sin(a)});
    ring.points.push_back({kCx + r1 * std::cos(a + 0.15 * pitch), kCy + r1 * std::sin(a + 0.15 * pitch)});
    ring.points.push_back({kCx + r1 * std::cos(a + 0.5 * pitch), kCy + r1 * std::sin(a + 0.5 * pitch)});
    ring.points.push_back({kCx + r0 * std::cos(a + 0.65 * pitch), kCy + r0 * std::sin(a + 0.65 * pitch)});
  }
  return ring;
}

// A plate with slots 2, 3 and 4 px wide cut into its top edge and spikes 2, 3 and 4 px wide
// standing on its bottom edge.
geometry::RingMm slots_and_spikes() {
  const double x0 = kCx - 30, x1 = kCx + 30, y0 = kCy - 12, y1 = kCy + 12, depth = 10;
  geometry::RingMm ring;
  ring.points.push_back({x0, y0});
  for (int k = 0; k < 3; ++k) {  // spikes below the bottom edge (y0), left to right
    const double w = (2 + k) * kPx, x = x0 + 12 + 15 * k;
    ring.points.push_back({x, y0});
    ring.points.push_back({x, y0 - depth});
    ring.points.push_back({x + w, y0 - depth});
    ring.points.push_back({x + w, y0});
  }
  ring.points.push_back({x1, y0});
  ring.points.push_back({x1, y1});
  for (int k = 2; k >= 0; --k) {  // slots into the top edge (y1), right to left
    const double w = (2 + k) * kPx, x = x0 + 12 + 15 * k;
    ring.points.push_back({x + w, y1});
    ring.points.push_back({x + w, y1 - depth});
    ring.points.push_back({x, y1 - depth});
    ring.points.push_back({x, y1});
  }
  ring.points.push_back({x0, y1});
  return ring;
}

}  // namespace

geometry::RingMm star(double cx, double cy, double r, int points, double tip_deg, double angle) {
  const double a = kPi / points;
  const double t = std::tan(tip_deg * kPi / 360);
  const double inner = r * t / (std::sin(a) + t * std::cos(a));  // inner radius giving that tip angle
  geometry::RingMm ring;
  for (int i = 0; i < 2 * points; ++i) {
    const double radius = i % 2 == 0 ? r : inner;
    const double b = angle + i * a;
    ring.points.push_back({cx + radius * std::cos(b), cy + radius * std::sin(b)});
  }
  return ring;
}

geometry::RingMm rounded_rectangle(double x0, double y0, double x1, double y1, const std::vector<double>& radii) {
  const double cx[4] = {x0, x1, x1, x0}, cy[4] = {y0, y0, y1, y1};
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};  // towards the inside
  geometry::RingMm ring;
  for (int c = 0; c < 4; ++c) {
    const double r = radii[static_cast<std::size_t>(c)];
    if (r <= 0) {
      ring.points.push_back({cx[c], cy[c]});
      continue;
    }
    const double ox = cx[c] + sx[c] * r, oy = cy[c] + sy[c] * r;
    const double start = kPi + c * kPi / 2;  // lower left starts at 180°
    for (int i = 0; i <= 45; ++i) {
      const double b = start + i * (kPi / 2) / 45;
      ring.points.push_back({ox + r * std::cos(b), oy + r * std::sin(b)});
    }
  }
  return ring;
}

geometry::RingMm rounded_polygon(double cx, double cy, double r, const std::vector<double>& radii) {
  const auto n = static_cast<int>(radii.size());
  const double turn = 2 * kPi / n;
  geometry::RingMm ring;
  for (int c = 0; c < n; ++c) {
    const double a = c * turn;  // the corner's direction from the centre
    const double f = radii[static_cast<std::size_t>(c)];
    if (f <= 0) {
      ring.points.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
      continue;
    }
    // The arc's centre lies on the corner's bisector, f / cos(turn / 2) inside the vertex.
    const double d = r - f / std::cos(turn / 2);
    const double ox = cx + d * std::cos(a), oy = cy + d * std::sin(a);
    for (int i = 0; i <= 30; ++i) {
      const double b = a - turn / 2 + i * turn / 30;
      ring.points.push_back({ox + f * std::cos(b), oy + f * std::sin(b)});
    }
  }
  return ring;
}

std::vector<ShapeClass> shape_classes(double angle) {
  auto one = [&](std::string name, geometry::RingMm outer) {
    return ShapeClass{std::move(name), {rotated(geometry::ShapeMm{std::move(outer), {}}, angle)}};
  };
  std::vector<ShapeClass> classes;
  classes.push_back(one("rectangle", rectangle(kCx - 28, kCy - 18, kCx + 28, kCy + 18)));
  classes.push_back(one("L-shape", geometry::RingMm{{{kCx - 25, kCy - 25}, {kCx + 25, kCy - 25}, {kCx + 25, kCy - 8},
                                                     {kCx - 8, kCy - 8}, {kCx - 8, kCy + 25}, {kCx - 25, kCy + 25}}}));
  classes.push_back(one("star5-36", star(kCx, kCy, 32, 5, 36)));
  classes.push_back(one("star6-60", star(kCx, kCy, 32, 6, 60)));
  classes.push_back(one("star7-45", star(kCx, kCy, 32, 7, 45)));
  classes.push_back(one("star11-28", star(kCx, kCy, 36, 11, 28)));
  classes.push_back(one("star12-20", star(kCx, kCy, 36, 12, 20)));
  classes.push_back(one("gear8", gear(27, 36, 8)));
  // Fillets of 3, 5, 8 and 12 px.
  classes.push_back(one("fillets", rounded_rectangle(kCx - 28, kCy - 20, kCx + 28, kCy + 20,
                                                     {3 * kPx, 5 * kPx, 8 * kPx, 12 * kPx})));
  // Fillets of 1, 1.5, 2 and 2.5 px at 90°, which may be kept round or rebuilt sharp.
  classes.push_back(one("small-fillets", rounded_rectangle(kCx - 28, kCy - 20, kCx + 28, kCy + 20,
                                                           {1 * kPx, 1.5 * kPx, 2 * kPx, 2.5 * kPx})));
  // A hexagon (60° turns): one sharp corner and fillets of 2, 3, 4, 5 and 8 px.
  classes.push_back(one("hexagon-fillets", rounded_polygon(kCx, kCy, 32, {0, 2 * kPx, 3 * kPx, 4 * kPx, 5 * kPx, 8 * kPx})));
  classes.push_back(one("slots-spikes", slots_and_spikes()));
  return classes;
}

compiler::CameraModel reference_lens() {
  compiler::CameraModel lens;
  lens.image_width_px = 1280;
  lens.image_height_px = 720;
  lens.fx_px = lens.fy_px = 1100;
  lens.cx_px = 652;
  lens.cy_px = 355;
  lens.distortion = {-0.12, 0.03, 0.0008, -0.0004, 0};
  return lens;
}

compiler::CameraModel wide_angle_lens() {
  compiler::CameraModel lens;
  lens.image_width_px = 1280;
  lens.image_height_px = 720;
  lens.fx_px = lens.fy_px = 1000;
  lens.cx_px = 640;
  lens.cy_px = 360;
  lens.distortion = {-0.25, 0.05, 0.001, -0.0005, 0};
  return lens;
}

SyntheticScene class_scene(std::vector<geometry::ShapeMm> shapes, const Imaging& imaging, int seed) {
  SyntheticScene scene;
  scene.shapes_mm = std::move(shapes);
  scene.mm_to_px = reference_mm_to_px(imaging.keystone_px);
  scene.object_level = 10;
  scene.blur_sigma_px = imaging.blur_sigma_px;
  scene.noise_sigma = imaging.noise_sigma;
  scene.lighting_falloff = imaging.lighting_falloff;
  scene.jpeg_quality = imaging.jpeg_quality;
  scene.colour = true;
  scene.seed = static_cast<std::uint64_t>(seed);
  if (imaging.lens) scene.lens = wide_angle_lens();
  return scene;
}

}  // namespace scara::testing
