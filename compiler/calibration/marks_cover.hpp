#pragma once
// A marks grid over all the arm reaches in a calibrated camera's photo, in few enough marks to
// draw in a few minutes: the layout of `scara-calib marks --cover CALIB.yaml`.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/marks_layout.hpp"
#include "base/expected.hpp"
#include "robot/description.hpp"

namespace scara::compiler {

//! Marks of a cover grid: about this many fall where the arm reaches and the photo shows. The
//! reference arm draws a mark in about 5 s (its pen lift is a 4 mm/s lead screw), so 24 marks
//! take under 3 minutes; a homography over the whole area needs far fewer than a dense grid.
inline constexpr int kCoverMarks = 24;

//! The photo a cover grid is laid in: the calibration's mapping and recorded image size, and the
//! lens the calibration's pixels were undistorted with (none: a pinhole).
struct CoverView {
  Calibration calibration;
  std::optional<CameraModel> camera;
};

struct CoverLayout {
  MarkGrid grid;                     //!< pitch, counts and centre chosen; mark_mm and elbows as given
  std::vector<LeftOutMark> left_out; //!< marks the photo does not show whole or the arm cannot reach
  std::array<double, 4> reach_box_mm{};  //!< x0, y0, x1, y1 of what the arm reaches in the photo
};

//! Lays `style`'s marks (its mark_mm and elbows kept) over the part of the plane the arm's pen
//! reaches at some tool orientation and the photo shows with every arm of a cross at least a
//! mark's length inside its border: a square grid whose pitch puts about kCoverMarks marks
//! there. Fails when the calibration records no image size or the arm reaches nothing it shows.
Expected<CoverLayout, std::string> cover_layout(const robot::RobotDescription& robot, const CoverView& view, MarkGrid style);

}  // namespace scara::compiler
