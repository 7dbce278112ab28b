#pragma once
// Synthetic photos of drawn calibration marks: the pen path is FK of the marks program's goal
// ticks (where the servos go), photographed by the vision test kit's renderer through a known
// mapping, lens, blur, noise and pen width.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "robot/description.hpp"
#include "robot/program.hpp"
#include "synthetic_photo.hpp"

namespace scara::testing {

struct MarksCamera {
  double keystone_px = 6;                       //!< tilt (reference_mm_to_px)
  std::optional<compiler::CameraModel> lens;    //!< lens distortion, none: a pinhole
  double blur_sigma_px = 0.8;
  double noise_sigma = 2;
  int jpeg_quality = 0;
  double pen_width_mm = 0.8;
  std::uint64_t seed = 3;
};

//! The drawn path of every draw segment: FK of the goal ticks of its pen-down samples, the ticks
//! read and the links taken from `robot` (an arm other than the program's when it is "true" one:
//! other links, other zero ticks), the pen pen_lateral_mm to the left of link 4's line.
std::vector<PenStrokeMm> drawn_marks(const robot::RobotDescription& robot, const robot::SampledProgram& program,
                                     double pen_width_mm, double pen_lateral_mm = 0);

//! Where that arm's pen is at joint values q (FK plus the lateral offset).
geometry::PointMm pen_point(const robot::Links& links, const robot::JointVector& q, double pen_lateral_mm);

//! The scene of the strokes through the camera (blots: extra filled shapes).
SyntheticScene marks_scene(std::vector<PenStrokeMm> strokes, const MarksCamera& camera,
                           const std::vector<geometry::ShapeMm>& blots = {});

//! Largest distance (mm) between the true mm of a point and the fitted calibration's mm of its
//! true undistorted pixel, over a grid of step_mm of the points that the robot reaches and the
//! photo shows (inside the image by margin_px), within `within` when given (x0, y0, x1, y1 mm).
//! Also the number of points checked.
struct MappingError {
  double max_mm = 0;
  geometry::PointMm worst{};
  int points = 0;
};
MappingError mapping_error(const SyntheticScene& scene, const compiler::Calibration& fitted, const robot::RobotDescription& robot,
                           double step_mm, double margin_px, std::optional<std::array<double, 4>> within = std::nullopt);

}  // namespace scara::testing
