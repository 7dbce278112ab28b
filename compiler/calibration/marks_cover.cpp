// The cover grid: sample what the arm reaches in the photo, size a square grid to it.
#include "compiler/calibration/marks_cover.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/number_text.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;

constexpr double kSampleStepMm = 5;      // the reached area's sampling
constexpr int kPhiSteps = 12;            // tool orientations tried at a point (30 deg apart)
constexpr double kPitchStepMm = 0.5;     // the pitch is rounded down to this, for a readable header
constexpr int kBorderSamples = 64;       // per side of the photo, to bound it in mm

bool inside_photo(const CoverView& view, geometry::PointMm p_mm) {
  const auto ideal = mm_to_px(view.calibration, p_mm);
  if (!ideal || !maps_forward(view.calibration, *ideal)) return false;
  PointPx seen = *ideal;
  if (view.camera) seen = distort(*view.camera, {*ideal}).front();
  return seen.x_px >= 0 && seen.y_px >= 0 && seen.x_px <= *view.calibration.image_width_px - 1 &&
         seen.y_px <= *view.calibration.image_height_px - 1;
}

// The whole cross seen, each arm's tip a mark's length inside the border.
bool photo_shows_cross(const CoverView& view, geometry::PointMm c, double mark_mm) {
  const double d = 2 * mark_mm;
  for (geometry::PointMm p : {c, geometry::PointMm{c.x_mm + d, c.y_mm}, geometry::PointMm{c.x_mm - d, c.y_mm},
                              geometry::PointMm{c.x_mm, c.y_mm + d}, geometry::PointMm{c.x_mm, c.y_mm - d}})
    if (!inside_photo(view, p)) return false;
  return true;
}

bool arm_reaches(const robot::RobotDescription& robot, geometry::PointMm p) {
  const double z_mm = robot.joint(robot::JointId::d1).limits.min;
  for (robot::Elbow elbow : {robot::Elbow::positive, robot::Elbow::negative})
    for (int k = 0; k < kPhiSteps; ++k) {
      const double phi_rad = -std::numbers::pi + 2 * std::numbers::pi * k / kPhiSteps;
      if (robot::inverse_kinematics(robot, {p.x_mm, p.y_mm, z_mm, phi_rad}, elbow)) return true;
    }
  return false;
}

// The photo's box in mm, within the arm's outer reach.
std::array<double, 4> photo_box_mm(const robot::RobotDescription& robot, const CoverView& view) {
  const double w = *view.calibration.image_width_px - 1, h = *view.calibration.image_height_px - 1;
  std::vector<PointPx> border;
  for (int k = 0; k <= kBorderSamples; ++k) {
    const double s = static_cast<double>(k) / kBorderSamples;
    border.insert(border.end(), {{s * w, 0}, {s * w, h}, {0, s * h}, {w, s * h}});
  }
  if (view.camera) border = undistort(*view.camera, border);
  const double r = robot::tool_reach_annulus(robot.links).outer_mm;
  std::array<double, 4> box{r, r, -r, -r};
  for (const PointPx& u : border) {
    if (!maps_forward(view.calibration, u)) continue;
    const geometry::PointMm p = px_to_mm(view.calibration, u);
    box = {std::min(box[0], p.x_mm), std::min(box[1], p.y_mm), std::max(box[2], p.x_mm), std::max(box[3], p.y_mm)};
  }
  return {std::max(box[0], -r), std::max(box[1], -r), std::min(box[2], r), std::min(box[3], r)};
}

}  // namespace

Expected<CoverLayout, std::string> cover_layout(const robot::RobotDescription& robot, const CoverView& view, MarkGrid style) {
  if (!view.calibration.image_width_px || !view.calibration.image_height_px)
    return Unexpected(std::string("the calibration records no image size (it was fitted from hand-measured points): "
                                  "fit one from a photo first, e.g. of the default marks"));
  const std::array<double, 4> box = photo_box_mm(robot, view);
  std::array<double, 4> reached{box[2], box[3], box[0], box[1]};
  int samples = 0;
  for (double x = box[0]; x <= box[2]; x += kSampleStepMm)
    for (double y = box[1]; y <= box[3]; y += kSampleStepMm) {
      if (!photo_shows_cross(view, {x, y}, style.mark_mm) || !arm_reaches(robot, {x, y})) continue;
      ++samples;
      reached = {std::min(reached[0], x), std::min(reached[1], y), std::max(reached[2], x), std::max(reached[3], y)};
    }
  if (samples < 4) return Unexpected(std::string("the arm reaches nothing the calibration's photo shows whole"));
  const double area_mm2 = samples * kSampleStepMm * kSampleStepMm;
  const double width_mm = reached[2] - reached[0], height_mm = reached[3] - reached[1];
  MarkGrid g = style;
  // Not so fine that the crosses' arms reach their neighbours (grid_problem's rule).
  g.pitch_mm = std::max(std::floor(std::sqrt(area_mm2 / kCoverMarks) / kPitchStepMm) * kPitchStepMm, 2 * style.mark_mm + kPitchStepMm);
  g.count_x = std::max(2, static_cast<int>(std::floor(width_mm / g.pitch_mm)) + 1);
  g.count_y = std::max(2, static_cast<int>(std::floor(height_mm / g.pitch_mm)) + 1);
  g.centre_mm = {0.5 * (reached[0] + reached[2]), 0.5 * (reached[1] + reached[3])};
  CoverLayout layout{g, {}, reached};
  const std::vector<Mark> marks = grid_marks(g);
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const geometry::PointMm c = marks[k].nominal_mm;
    const std::string place = concat("mark ", mark_name(marks[k].i, marks[k].j), " (", format_fixed(c.x_mm, 3), ", ", format_fixed(c.y_mm, 3), ") mm: ");
    if (!photo_shows_cross(view, c, style.mark_mm))
      layout.left_out.push_back({k, place + "the calibration's photo does not show its cross whole"});
    else if (!arm_reaches(robot, c))
      layout.left_out.push_back({k, place + "the arm does not reach it"});
  }
  return layout;
}

}  // namespace scara::compiler
