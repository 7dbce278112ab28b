#pragma once
// scara-cc --preview: what the arm will do, at a glance. Left: the photo with the detected
// outlines (outer rings green, holes orange, object numbers). Right: the robot's base frame in
// mm (x right, y up) with the reach annulus about axis 2, the toolpath's drawn rings (blue),
// pen-up travels (red, dashed), start points (dots) and drawing order numbers.
#include <string>

#include <opencv2/core/mat.hpp>

#include "compiler/toolpath/toolpath.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "robot/description.hpp"

namespace scara::compiler::cli {

struct PreviewInput {
  const cv::Mat* photo = nullptr;               //!< decoded 8-bit BGR photo
  const std::string* photo_bytes = nullptr;     //!< the photo file (embedded in the SVG), or null
  const ContourResult* contours = nullptr;
  const Toolpath* toolpath = nullptr;           //!< null when compiling stopped before planning
  const robot::RobotDescription* robot = nullptr;
};

//! SVG text (the photo embedded as a data URI). Deterministic.
std::string preview_svg(const PreviewInput& input);
//! PNG bytes of the same picture. Deterministic.
std::string preview_png(const PreviewInput& input);

}  // namespace scara::compiler::cli
