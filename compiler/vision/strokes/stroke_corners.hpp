#pragma once
// Sharp corners of a stroke centerline (internal to the stroke finder): blur and the profile
// across the stroke round a pen's corner by up to a width; where two straight runs meet at a
// turn, the points near the turn are replaced by the intersection of the runs' lines.
#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

struct StrokeCornerTuning {
  double min_turn_deg = 25;     //!< turns less than this are left alone
  double trim_px = 3;           //!< points this close to the turn are not used to fit the runs, px
  //! How far across the stroke the blurred ink reaches, px (about half the width plus the blur):
  //! a corner turning by a is rounded over rounding_px / tan(a / 2) along each run, which is trimmed too.
  double rounding_px = 2;
  double fit_px = 10;           //!< length of each run fitted beyond the trim, px
  double straight_rms_px = 0.25;//!< a run counts as straight when its line fit rms is below this, px
  double max_shift_px = 2.5;    //!< the rebuilt corner is at most this far from the nearest centerline point, px
};

//! Rebuilds the corners of a centerline (points about 1 px apart; widths follow the points).
//! Returns the number of corners rebuilt.
int sharpen_stroke_corners(std::vector<PointPx>& points, std::vector<double>& widths, bool closed,
                           const StrokeCornerTuning& tuning = {});

}  // namespace scara::compiler::vision
