#pragma once
// Synthetic "after" photos for scara-verify: a program's own pen-down path, drawn by an arm
// with known errors (offset, scale, link length, joint zero), photographed through a known
// camera (homography, lens, blur, noise, JPEG) by the vision test kit's renderer.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/verify/path_error.hpp"
#include "formats/program.hpp"
#include "robot/description.hpp"
#include "synthetic_photo.hpp"
#include "shape_classes.hpp"

namespace scara::testing {

//! How the drawing arm differs from the program's model.
struct Deviation {
  double dx_mm = 0, dy_mm = 0;     //!< constant offset of the drawing
  double scale = 1;                //!< about scale_centre_mm
  geometry::PointMm scale_centre_mm{65, 165};
  double dl2_mm = 0, dl3_mm = 0;   //!< link-length errors of the drawing arm
  double dtheta2_deg = 0, dtheta3_deg = 0;  //!< joint-zero errors
};

//! The path the pen really takes: FK with the deviation of the pen-down samples, one per draw segment.
std::vector<compiler::verify::PathMm> drawn_path(const robot::RobotDescription& robot, const robot::SampledProgram& program,
                                                 const Deviation& deviation);

struct AfterPhoto {
  cv::Mat image;
  compiler::Calibration calibration;
  compiler::CameraModel camera;
};

//! Renders the drawn paths with a pen of pen_width_mm (and any extra strokes).
AfterPhoto render_after_photo(const std::vector<compiler::verify::PathMm>& drawn, double pen_width_mm,
                              std::uint64_t seed = 7);

//! The exact error of every intended point: its distance to the drawn paths.
std::vector<double> exact_errors(const compiler::verify::Measurement& m, const std::vector<compiler::verify::PathMm>& drawn);

//! The other direction: the largest distance from the drawn pen-centre paths (every 0.1 mm) to
//! the intended rings.
double exact_ink_max_mm(const std::vector<compiler::verify::IntendedRing>& intended,
                        const std::vector<compiler::verify::PathMm>& drawn);

//! The line-art sample (samples/photos/line-art.jpg): pen strokes 0.8 mm wide through the
//! reference camera (no lens): a wave, a crossing, a tee, a circle and a zigzag.
SyntheticScene line_art_scene();

}  // namespace scara::testing
