// Synthetic photo rendering with exact coverage.
//
// Contract: a pixel (i, j) covers [i-0.5, i+0.5] x [j-0.5, j+0.5] (OpenCV's centre
// convention). Coverage is integrated exactly along x and sampled at rows_per_px sub-rows
// along y (even-odd rule over all rings), so edges carry no half-pixel bias by
// construction. Lighting multiplies the radiance, blur is a Gaussian PSF (both in linear light),
// then the camera's tone curve, noise, quantisation and an optional JPEG round trip (cv::imencode).
#include "synthetic_photo.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstddef>

#include "compiler/verify/segment_index.hpp"
#include <cmath>
#include <numbers>

namespace scara::testing {
namespace {

struct Edge {
  double x0, y0, x1, y1;
};

cv::Point2d apply(const std::array<double, 9>& h, double x, double y) {
  const double w = h[6] * x + h[7] * y + h[8];
  return {(h[0] * x + h[1] * y + h[2]) / w, (h[3] * x + h[4] * y + h[5]) / w};
}

// Adds the exact x-coverage of the span [a, b) on one sub-row to the row's pixels.
void add_span(float* row, int width, double a, double b, float weight) {
  a = std::max(a, -0.5);
  b = std::min(b, width - 0.5);
  if (b <= a) return;
  const int ia = static_cast<int>(std::floor(a + 0.5));
  const int ib = static_cast<int>(std::floor(b + 0.5));
  if (ia == ib) {
    row[std::min(ia, width - 1)] += static_cast<float>((b - a) * weight);
    return;
  }
  row[ia] += static_cast<float>((ia + 0.5 - a) * weight);
  for (int i = ia + 1; i < ib && i < width; ++i) row[i] += weight;
  if (ib < width) row[ib] += static_cast<float>((b - (ib - 0.5)) * weight);
}

// Pen strokes: the share of each pixel's sub-samples within half a width of the polyline in mm
// (sub-samples through the lens model's inverse and the homography's inverse).
void add_pen_strokes(const SyntheticScene& scene, cv::Mat& coverage) {
  const compiler::Calibration to_mm = truth_calibration(scene);
  const int n = std::max(1, scene.stroke_samples_per_px);
  for (const PenStrokeMm& stroke : scene.pen_strokes_mm) {
    std::vector<compiler::verify::SegmentMm> segments;
    const auto& p = stroke.points;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) segments.push_back({p[i], p[i + 1]});
    if (stroke.closed && p.size() > 2) segments.push_back({p.back(), p.front()});
    if (p.size() == 1) segments.push_back({p[0], p[0]});
    const compiler::verify::SegmentIndex index(segments, 1.0);
    // Pixels that may hold ink: the polyline through the camera, widened.
    cv::Mat candidate = cv::Mat::zeros(coverage.size(), CV_8U);
    const cv::Point2d a0 = apply(scene.mm_to_px, p[0].x_mm, p[0].y_mm), a1 = apply(scene.mm_to_px, p[0].x_mm + 1, p[0].y_mm);
    const int thickness = static_cast<int>(std::ceil(stroke.width_mm * cv::norm(a1 - a0))) + 6;
    std::vector<cv::Point> line;
    for (const auto& s : segments) {
      const int pieces = std::max(1, static_cast<int>(std::ceil(std::hypot(s.b.x_mm - s.a.x_mm, s.b.y_mm - s.a.y_mm) / 0.5)));
      for (int k = 0; k <= pieces; ++k) {
        const double t = static_cast<double>(k) / pieces;
        cv::Point2d q = apply(scene.mm_to_px, s.a.x_mm + t * (s.b.x_mm - s.a.x_mm), s.a.y_mm + t * (s.b.y_mm - s.a.y_mm));
        if (scene.lens) q = distort(*scene.lens, q);
        line.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
      }
    }
    cv::polylines(candidate, line, false, 255, thickness);
    std::vector<cv::Point> pixels;
    cv::findNonZero(candidate, pixels);
    std::vector<compiler::PointPx> samples;
    samples.reserve(pixels.size() * static_cast<std::size_t>(n * n));
    for (const cv::Point& px : pixels)
      for (int b = 0; b < n; ++b)
        for (int a = 0; a < n; ++a) samples.push_back({px.x - 0.5 + (a + 0.5) / n, px.y - 0.5 + (b + 0.5) / n});
    if (scene.lens) samples = compiler::undistort(*scene.lens, samples);
    const double half = 0.5 * stroke.width_mm;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      int inside = 0;
      for (std::size_t k = 0; k < static_cast<std::size_t>(n * n); ++k)
        if (index.nearest_within(compiler::px_to_mm(to_mm, samples[i * static_cast<std::size_t>(n * n) + k]), half)) ++inside;
      float& c = coverage.at<float>(pixels[i]);
      c = std::max(c, static_cast<float>(inside) / static_cast<float>(n * n));
    }
  }
}

}  // namespace

cv::Point2d distort(const compiler::CameraModel& m, cv::Point2d p) {
  const double x = (p.x - m.cx_px) / m.fx_px, y = (p.y - m.cy_px) / m.fy_px;
  const auto& d = m.distortion;  // k1, k2, p1, p2, k3
  const double r2 = x * x + y * y;
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {m.fx_px * xd + m.cx_px, m.fy_px * yd + m.cy_px};
}

compiler::PointPx photo_px(const SyntheticScene& scene, const geometry::PointMm& p) {
  cv::Point2d q = apply(scene.mm_to_px, p.x_mm, p.y_mm);
  if (scene.lens) q = distort(*scene.lens, q);
  return {q.x, q.y};
}

compiler::vision::CornerRays corner_between(compiler::PointPx v, compiler::PointPx a, compiler::PointPx b) {
  const double la = compiler::distance_px(a, v), lb = compiler::distance_px(b, v);
  return {v, (a.x_px - v.x_px) / la, (a.y_px - v.y_px) / la, (b.x_px - v.x_px) / lb, (b.y_px - v.y_px) / lb};
}

std::array<double, 9> reference_mm_to_px(double keystone_px) {
  // The paper's fit, inverted: x_px = (y_mm - l)/k, y_px = (x_mm - n)/m.
  const double m = 0.563607, n = -277.7600, k = 0.584577, l = -232.923;
  auto paper_px = [&](double x_mm, double y_mm) { return cv::Point2f(static_cast<float>((y_mm - l) / k), static_cast<float>((x_mm - n) / m)); };
  const cv::Point2f mm[4] = {{0, 110}, {150, 110}, {150, 220}, {0, 220}};
  cv::Point2f px[4];
  for (int i = 0; i < 4; ++i) px[i] = paper_px(mm[i].x, mm[i].y);
  // Keystone: the far edge (x_mm = 150, larger y_px) a little narrower.
  const auto s = static_cast<float>(keystone_px / 2);
  px[1].x += s;
  px[2].x -= s;
  px[1].y -= s / 2;
  px[2].y -= s / 2;
  const cv::Mat h = cv::getPerspectiveTransform(mm, px);
  std::array<double, 9> out{};
  for (int i = 0; i < 9; ++i) out[static_cast<std::size_t>(i)] = h.at<double>(i / 3, i % 3) / h.at<double>(2, 2);
  return out;
}

compiler::Calibration truth_calibration(const SyntheticScene& scene) {
  cv::Matx33d h;
  for (int i = 0; i < 9; ++i) h(i / 3, i % 3) = scene.mm_to_px[static_cast<std::size_t>(i)];
  const cv::Matx33d inv = h.inv();
  compiler::Calibration c;
  c.model = compiler::PlaneModel::kHomography;
  for (int i = 0; i < 9; ++i) c.px_to_mm[static_cast<std::size_t>(i)] = inv(i / 3, i % 3) / inv(2, 2);
  c.point_count = 0;
  return c;
}

cv::Mat render(const SyntheticScene& scene) {
  std::vector<Edge> edges;
  auto add_ring = [&](const geometry::RingMm& ring) {
    const auto& p = ring.points;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const cv::Point2d a = apply(scene.mm_to_px, p[i].x_mm, p[i].y_mm);
      const cv::Point2d b = apply(scene.mm_to_px, p[(i + 1) % p.size()].x_mm, p[(i + 1) % p.size()].y_mm);
      if (!scene.lens) {
        edges.push_back({a.x, a.y, b.x, b.y});
        continue;
      }
      const int pieces = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y))));
      cv::Point2d previous = distort(*scene.lens, a);
      for (int k = 1; k <= pieces; ++k) {
        const cv::Point2d next = distort(*scene.lens, a + (b - a) * (static_cast<double>(k) / pieces));
        edges.push_back({previous.x, previous.y, next.x, next.y});
        previous = next;
      }
    }
  };
  for (const auto& shape : scene.shapes_mm) {
    add_ring(shape.outer);
    for (const auto& hole : shape.holes) add_ring(hole);
  }
  cv::Mat coverage = cv::Mat::zeros(scene.height_px, scene.width_px, CV_32F);
  const int sub = std::max(1, scene.rows_per_px);
  const auto weight = static_cast<float>(1.0 / sub);
  std::vector<double> xs;
  for (int j = 0; j < scene.height_px; ++j) {
    float* row = coverage.ptr<float>(j);
    for (int s = 0; s < sub; ++s) {
      const double y = j - 0.5 + (s + 0.5) / sub;
      xs.clear();
      for (const Edge& e : edges) {
        if ((e.y0 <= y) == (e.y1 <= y)) continue;
        xs.push_back(e.x0 + (y - e.y0) * (e.x1 - e.x0) / (e.y1 - e.y0));
      }
      std::sort(xs.begin(), xs.end());
      for (std::size_t i = 0; i + 1 < xs.size(); i += 2) add_span(row, scene.width_px, xs[i], xs[i + 1], weight);
    }
  }
  add_pen_strokes(scene, coverage);
  // Radiance in linear light on the 0-255 scale of the encoded levels.
  const auto linear = [&](double level) { return scene.tone ? 255 * scene.tone->to_linear(level / 255) : level; };
  const double ground = linear(scene.ground_level), object = linear(scene.object_level);
  cv::Mat radiance = ground + coverage * (object - ground);
  if (scene.lighting_falloff > 0) {
    const double cx = scene.width_px / 2.0, cy = scene.height_px / 2.0;
    const double r2 = cx * cx + cy * cy;
    for (int j = 0; j < scene.height_px; ++j) {
      float* row = radiance.ptr<float>(j);
      for (int i = 0; i < scene.width_px; ++i) {
        const double ramp = 1 - scene.lighting_falloff * i / scene.width_px;
        const double vignette = 1 - 0.5 * scene.lighting_falloff * ((i - cx) * (i - cx) + (j - cy) * (j - cy)) / r2;
        row[i] = static_cast<float>(row[i] * ramp * vignette);
      }
    }
  }
  if (scene.blur_sigma_px > 0) cv::GaussianBlur(radiance, radiance, cv::Size(0, 0), scene.blur_sigma_px);
  if (scene.tone)
    for (int j = 0; j < radiance.rows; ++j) {
      float* row = radiance.ptr<float>(j);
      for (int i = 0; i < radiance.cols; ++i) row[i] = static_cast<float>(255 * scene.tone->to_encoded(row[i] / 255.0));
    }
  cv::Mat image;
  if (scene.colour) {
    std::vector<cv::Mat> channels = {radiance * 0.93, radiance * 1.0, radiance * 1.04};
    cv::merge(channels, image);
  } else {
    image = radiance;
  }
  if (scene.noise_sigma > 0) {
    cv::Mat noise(image.size(), image.type());
    cv::RNG rng(scene.seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, scene.noise_sigma);
    image += noise;
  }
  cv::Mat out;
  image.convertTo(out, scene.colour ? CV_8UC3 : CV_8UC1);
  if (scene.jpeg_quality > 0) {
    std::vector<unsigned char> bytes;
    cv::imencode(".jpg", out, bytes, {cv::IMWRITE_JPEG_QUALITY, scene.jpeg_quality});
    out = cv::imdecode(bytes, scene.colour ? cv::IMREAD_COLOR : cv::IMREAD_GRAYSCALE);
  }
  return out;
}

geometry::RingMm regular_polygon(double cx, double cy, double r, int sides, double angle) {
  geometry::RingMm ring;
  for (int i = 0; i < sides; ++i) {
    const double a = angle + 2 * std::numbers::pi * i / sides;
    ring.points.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

geometry::RingMm rectangle(double x0, double y0, double x1, double y1) {
  return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

geometry::RingMm reversed(geometry::RingMm ring) {
  std::reverse(ring.points.begin(), ring.points.end());
  return ring;
}

std::vector<geometry::ShapeMm> part_with_hole_mm() {
  // A 70 mm part in the spirit of the paper's: a pentagon-ish plate with a 60° corner,
  // a 90° corner, a notch (concave corner) and a square hole.
  geometry::ShapeMm part;
  part.outer.points = {{30, 130}, {100, 130}, {100, 175}, {80, 175}, {80, 190}, {65, 200}, {30, 200}};
  part.holes.push_back(reversed(rectangle(45, 145, 65, 165)));
  return {part};
}

std::vector<geometry::ShapeMm> several_objects_mm() {
  // All inside x 5..120 mm, y 115..215 mm (the reference camera sees x_mm up to ~127).
  std::vector<geometry::ShapeMm> shapes;
  // Acute triangle.
  shapes.push_back({{{{10, 120}, {45, 125}, {18, 158}}}, {}});
  // Annulus (64-gon approximations of circles): outer r 18 mm, hole r 8 mm.
  shapes.push_back({regular_polygon(90, 136, 18, 64), {reversed(regular_polygon(90, 136, 8, 64))}});
  // Concave five-pointed star.
  geometry::ShapeMm star;
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 == 0 ? 20.0 : 9.0;
    const double a = std::numbers::pi / 2 + std::numbers::pi * i / 5;
    star.outer.points.push_back({33 + r * std::cos(a), 193 + r * std::sin(a)});
  }
  shapes.push_back(star);
  // Plate with two holes: a square and a triangle.
  geometry::ShapeMm plate{rectangle(65, 170, 118, 210), {}};
  plate.holes.push_back(reversed(rectangle(72, 178, 86, 192)));
  plate.holes.push_back(geometry::RingMm{{{96, 180}, {96, 200}, {111, 190}}});
  shapes.push_back(plate);
  return shapes;
}

cv::Mat blurred_with_noise(const cv::Mat& drawn, double blur_px, double noise_sigma, std::uint64_t seed) {
  cv::Mat blurred;
  cv::GaussianBlur(drawn, blurred, cv::Size(0, 0), blur_px);
  cv::Mat noise(drawn.size(), CV_MAKETYPE(CV_16S, drawn.channels()));
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, noise_sigma);
  cv::Mat out;
  cv::add(blurred, noise, out, cv::noArray(), drawn.type());
  return out;
}

}  // namespace scara::testing
