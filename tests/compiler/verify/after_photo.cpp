#include "after_photo.hpp"

#include <cmath>
#include <numbers>

#include "compiler/verify/segment_index.hpp"
#include "robot/kinematics.hpp"

namespace scara::testing {

std::vector<compiler::verify::PathMm> drawn_path(const robot::RobotDescription& robot, const robot::SampledProgram& program,
                                                 const Deviation& d) {
  robot::Links links = robot.links;
  links.l2_mm += d.dl2_mm;
  links.l3_mm += d.dl3_mm;
  std::vector<compiler::verify::PathMm> out;
  for (const auto& seg : program.segments) {
    if (seg.kind != robot::SegmentKind::draw) continue;
    compiler::verify::PathMm path;
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count; ++i) {
      if (!program.samples[i].pen_down) continue;
      robot::JointVector q = program.samples[i].q;
      q.theta2_rad += d.dtheta2_deg * std::numbers::pi / 180;
      q.theta3_rad += d.dtheta3_deg * std::numbers::pi / 180;
      const robot::ToolPose pose = robot::forward_kinematics(links, q);
      const double x = d.scale_centre_mm.x_mm + d.scale * (pose.x_mm - d.scale_centre_mm.x_mm) + d.dx_mm;
      const double y = d.scale_centre_mm.y_mm + d.scale * (pose.y_mm - d.scale_centre_mm.y_mm) + d.dy_mm;
      path.points.push_back({x, y});
    }
    out.push_back(std::move(path));
  }
  return out;
}

AfterPhoto render_after_photo(const std::vector<compiler::verify::PathMm>& drawn, double pen_width_mm, std::uint64_t seed) {
  SyntheticScene scene;
  scene.mm_to_px = reference_mm_to_px(6.0);
  scene.ground_level = 205;
  scene.object_level = 35;
  scene.lighting_falloff = 0.15;
  scene.blur_sigma_px = 0.8;
  scene.noise_sigma = 2.0;
  scene.jpeg_quality = 90;
  scene.seed = seed;
  scene.lens = reference_lens();
  for (const auto& p : drawn) scene.pen_strokes_mm.push_back({p.points, p.closed, pen_width_mm});
  return {render(scene), truth_calibration(scene), *scene.lens};
}

std::vector<double> exact_errors(const compiler::verify::Measurement& m, const std::vector<compiler::verify::PathMm>& drawn) {
  std::vector<compiler::verify::SegmentMm> segments;
  for (const auto& p : drawn)
    for (std::size_t i = 0; i + 1 < p.points.size(); ++i) segments.push_back({p.points[i], p.points[i + 1]});
  const compiler::verify::SegmentIndex index(segments);
  std::vector<double> out;
  for (const auto& point : m.points) out.push_back(index.nearest(point.p_mm)->distance_mm);
  return out;
}

double exact_ink_max_mm(const std::vector<compiler::verify::IntendedRing>& intended,
                        const std::vector<compiler::verify::PathMm>& drawn) {
  std::vector<compiler::verify::SegmentMm> segments;
  for (const auto& r : intended) {
    const auto& p = r.path.points;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) segments.push_back({p[i], p[i + 1]});
    if (r.path.closed && p.size() > 2) segments.push_back({p.back(), p.front()});
  }
  const compiler::verify::SegmentIndex index(segments);
  double worst = 0;
  for (const auto& d : drawn)
    for (std::size_t i = 0; i + 1 < d.points.size(); ++i) {
      const geometry::PointMm a = d.points[i], b = d.points[i + 1];
      const int steps = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm) / 0.1)));
      for (int k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        worst = std::max(worst, index.nearest({a.x_mm + t * (b.x_mm - a.x_mm), a.y_mm + t * (b.y_mm - a.y_mm)})->distance_mm);
      }
    }
  return worst;
}

SyntheticScene line_art_scene() {
  SyntheticScene scene;
  scene.mm_to_px = reference_mm_to_px();
  scene.ground_level = 205;
  scene.object_level = 35;
  scene.lighting_falloff = 0.1;
  scene.blur_sigma_px = 0.8;
  scene.noise_sigma = 2.0;
  scene.seed = 5;
  PenStrokeMm wave{{}, false, 0.8};
  for (double y = 130; y <= 200; y += 0.5) wave.points.push_back({30 + 5 * std::sin((y - 130) / 7), y});
  PenStrokeMm circle{{}, true, 0.8};
  for (int i = 0; i < 120; ++i)
    circle.points.push_back({90 + 10 * std::cos(i * std::numbers::pi / 60), 145 + 10 * std::sin(i * std::numbers::pi / 60)});
  scene.pen_strokes_mm = {wave,
                          {{{50, 140}, {70, 160}}, false, 0.8},
                          {{{50, 160}, {70, 140}}, false, 0.8},
                          {{{50, 180}, {80, 180}}, false, 0.8},
                          {{{65, 180}, {65, 200}}, false, 0.8},
                          circle,
                          {{{88, 175}, {106, 175}, {88, 200}, {106, 200}}, false, 0.8}};
  return scene;
}

}  // namespace scara::testing
