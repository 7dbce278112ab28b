#pragma once
// Thin dark lines (pen strokes, drawn marks) -> centerline polylines in image pixels.
//
//   grey -> darkness above the local background (grey closing) -> mask -> skeleton (topology:
//   ends, junctions, loops) -> every skeleton point moved across the stroke to the centroid of
//   the darkness profile (the grey-level valley), width = profile area / ink contrast.
// Pure function of the image; compiler/outline/strokes_mm.hpp maps strokes to mm.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <vector>

#include "compiler/camera/pixel_point.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

struct StrokeOptions {
  double max_width_px = 6;     //!< widest stroke looked for, px (sets the background kernel and the profile window)
  double min_contrast = 20;    //!< least darkness below the local background, grey levels
  double min_length_px = 4;    //!< strokes shorter than this (specks, skeleton spurs) are dropped, px
};

//! Why the options cannot be used (a CLI checks them before reading the photo), or nothing.
std::optional<std::string> stroke_options_problem(const StrokeOptions& o);

//! One end of a stroke: where it stops, or the junction it meets.
enum class StrokeEnd { kFree, kJunction };

//! A centerline in (distorted) image px with the width measured at every point.
struct StrokePx {
  std::vector<PointPx> points;     //!< along the stroke; a closed stroke does not repeat its first point
  std::vector<double> width_px;    //!< one per point: stroke width across the line, px
  bool closed = false;             //!< a loop without ends or junctions
  StrokeEnd start = StrokeEnd::kFree;
  StrokeEnd end = StrokeEnd::kFree;
};

//! Where three or more strokes meet (a crossing is a junction of degree 4).
struct JunctionPx {
  PointPx p_img_px;
  int degree = 0;  //!< number of stroke ends that meet here (a stroke passing through counts 2)
};

struct StrokeResult {
  std::vector<StrokePx> strokes;  //!< in a fixed order: by their first point (y, then x)
  std::vector<JunctionPx> junctions;
  double ink_contrast = 0;        //!< darkness of the stroke core used for the widths, grey levels
};

struct StrokeFailure {
  std::string message;  //!< e.g. "no stroke darker than the ground by 20 grey levels"
};

//! Finds the strokes of an 8-bit grey or BGR image. At a crossing (two strokes through one
//! junction in roughly opposite directions) the strokes continue through it.
Expected<StrokeResult, StrokeFailure> find_strokes(const cv::Mat& image, const StrokeOptions& options);

}  // namespace scara::compiler
