#include "marks_photo.hpp"

#include <cmath>
#include <numbers>

#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"

namespace scara::testing {

geometry::PointMm pen_point(const robot::Links& links, const robot::JointVector& q, double pen_lateral_mm) {
  const robot::ToolPose p = robot::forward_kinematics(links, q);
  return {p.x_mm - pen_lateral_mm * std::sin(p.phi_rad), p.y_mm + pen_lateral_mm * std::cos(p.phi_rad)};
}

std::vector<PenStrokeMm> drawn_marks(const robot::RobotDescription& robot, const robot::SampledProgram& program, double pen_width_mm,
                                     double pen_lateral_mm) {
  std::vector<PenStrokeMm> out;
  for (const auto& seg : program.segments) {
    if (seg.kind != robot::SegmentKind::draw) continue;
    PenStrokeMm stroke;
    stroke.width_mm = pen_width_mm;
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count; ++i) {
      const auto& s = program.samples[i];
      if (!s.pen_down) continue;
      const auto joint = [&](std::size_t k) { return robot::tick_to_joint(robot.joints[k], s.goal_tick[k]); };
      stroke.points.push_back(pen_point(robot.links, {joint(0), joint(1), joint(2), joint(3)}, pen_lateral_mm));
    }
    out.push_back(std::move(stroke));
  }
  return out;
}

SyntheticScene marks_scene(std::vector<PenStrokeMm> strokes, const MarksCamera& c, const std::vector<geometry::ShapeMm>& blots) {
  SyntheticScene scene;
  scene.mm_to_px = reference_mm_to_px(c.keystone_px);
  scene.ground_level = 205;
  scene.object_level = 35;
  scene.lighting_falloff = 0.1;
  scene.blur_sigma_px = c.blur_sigma_px;
  scene.noise_sigma = c.noise_sigma;
  scene.jpeg_quality = c.jpeg_quality;
  scene.seed = c.seed;
  scene.lens = c.lens;
  for (auto& s : strokes) s.width_mm = c.pen_width_mm;
  scene.pen_strokes_mm = std::move(strokes);
  scene.shapes_mm = blots;
  return scene;
}

MappingError mapping_error(const SyntheticScene& scene, const compiler::Calibration& fitted, const robot::RobotDescription& robot,
                           double step_mm, double margin_px, std::optional<std::array<double, 4>> within) {
  const compiler::Calibration truth = truth_calibration(scene);
  MappingError e;
  for (double x = -300; x <= 300; x += step_mm)
    for (double y = -300; y <= 300; y += step_mm) {
      if (within && (x < (*within)[0] || y < (*within)[1] || x > (*within)[2] || y > (*within)[3])) continue;
      const auto u = compiler::mm_to_px(truth, {x, y});
      if (!u) continue;
      cv::Point2d seen{u->x_px, u->y_px};
      if (scene.lens) seen = distort(*scene.lens, seen);
      if (seen.x < margin_px || seen.y < margin_px || seen.x > scene.width_px - 1 - margin_px || seen.y > scene.height_px - 1 - margin_px)
        continue;
      bool reachable = false;
      for (robot::Elbow elbow : {robot::Elbow::positive, robot::Elbow::negative})
        for (int phi = -180; phi < 180 && !reachable; phi += 30)
          reachable = robot::inverse_kinematics(robot, {x, y, robot.joint(robot::JointId::d1).limits.min, phi * std::numbers::pi / 180}, elbow)
                          .has_value();
      if (!reachable) continue;
      const geometry::PointMm f = compiler::px_to_mm(fitted, *u);
      const double d = std::hypot(f.x_mm - x, f.y_mm - y);
      ++e.points;
      if (d > e.max_mm) {
        e.max_mm = d;
        e.worst = {x, y};
      }
    }
  return e;
}

}  // namespace scara::testing
