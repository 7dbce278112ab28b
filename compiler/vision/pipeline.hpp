#pragma once
// Stage 1 of scara-cc: a photo of dark parts on a light ground -> outlines in px.
//
//   photo (BGR or grey) -> object mask (threshold, clean-up) -> objects with holes (contour
//   hierarchy) -> edges refined to sub-pixel (grey-level iso-line) or Harris corners ->
//   undistort (CameraModel). compiler/outline maps them to mm and simplifies them.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "compiler/camera/lens.hpp"
#include "compiler/camera/plane_mapping.hpp"
#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/strokes/strokes.hpp"
#include "compiler/vision/vision_failure.hpp"
#include "compiler/option_error.hpp"
#include "geometry/polygon.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

//! How object pixels are told from the background.
enum class ThresholdMode {
  kHls,       //!< fixed HLS ranges on 0-255 scales (the paper's method, `--threshold paper`)
  kGrey,      //!< fixed grey level: object where grey <= grey_level (or >= for light parts)
  kOtsu,      //!< Otsu's global threshold on the grey image
  kAuto,      //!< background flattening (large-scale closing divides out the lighting), then Otsu kept clear of the ground's spread (the default)
  kAdaptive,  //!< cv::adaptiveThreshold (local Gaussian mean minus adaptive_c)
};

//! An inclusive range on a 0-255 scale.
struct Range255 {
  int min = 0;
  int max = 255;
};

//! What to do with an object that touches the image border.
enum class BorderPolicy {
  kSkip,  //!< leave it out and report it (default)
  kFail,  //!< fail the stage
  kKeep,  //!< keep it (its outline follows the image border)
};

//! How the outline polygon is made.
enum class OutlineMode {
  kSubpixel,  //!< every boundary pixel moved to the grey-level iso-line (default)
  kHarris,    //!< Harris corners refined with cornerSubPix, ordered along the outline (paper)
  kCenterline,//!< line art: the centerline of every thin dark line, a single stroke (vision/strokes/strokes.hpp)
};

//! Every option of the vision stage (printed into the program header by vision_options_text).
struct VisionOptions {
  //! Mask method (--threshold). `auto` finds every part of ordinary photos (uneven light,
  //! vignetting, parts of any darkness); the paper's fixed ranges miss parts above L 29.
  ThresholdMode threshold = ThresholdMode::kAuto;
  //! HLS ranges on LabVIEW's 0-255 scales, inclusive (the paper's: hue 0-184, sat 0-255,
  //! lum 0-29); hue is mapped to OpenCV's 8-bit 0-180 scale internally.
  Range255 hue{0, 184};
  Range255 saturation{0, 255};  //!< see hue
  Range255 luminance{0, 29};    //!< see hue
  //! Hue is undefined for grey pixels: the hue range applies only where the chroma
  //! (max - min of B, G, R) is at least this, in grey levels (noise alone gives dark pixels random hues).
  int hue_min_chroma = 16;
  int grey_level = 100;         //!< kGrey threshold, grey level 0-255
  bool dark_objects = true;     //!< objects darker than the ground (false: lighter), kGrey/kOtsu/kAuto/kAdaptive
  int adaptive_block_px = 51;   //!< kAdaptive neighbourhood side, px (odd, >= 3)
  int adaptive_c = 10;          //!< kAdaptive offset below the local mean, grey levels
  int flatten_kernel_px = 0;    //!< kAuto background-closing kernel side, px (0: 1/8 of the shorter image side)
  bool equalize = false;        //!< histogram equalization of the grey/lightness channel first
  int open_px = 1;              //!< morphological opening radius, px (0: none)
  int close_px = 1;             //!< morphological closing radius, px (0: none)
  bool fill_holes = false;      //!< fill every hole of every object (holes lost)
  double min_area_mm2 = 20;     //!< objects smaller than this are removed (and counted), mm²
  double min_hole_area_mm2 = 2; //!< holes smaller than this are filled (and counted), mm²
  BorderPolicy border = BorderPolicy::kSkip;  //!< objects touching the image border
  OutlineMode outline = OutlineMode::kSubpixel;  //!< sub-pixel iso-line, Harris corners, or centerlines (line art)
  bool refine_edges = true;     //!< kSubpixel: move edges to the iso-line (false: raw pixel-centre trace, ~0.5 px inside)
  bool sharpen_corners = true;  //!< kSubpixel: rebuild corners between straight edges by line intersection
  double corner_min_turn_deg = 20;  //!< sharpen only corners turning at least this much, degrees
  double harris_quality = 0.001;  //!< Harris: corner response relative to the strongest near the outlines (0-1); tuned by vision_accuracy_bench
  double harris_min_distance_px = 10;  //!< Harris: smallest distance between corners, px
  double harris_max_offset_px = 3;    //!< Harris: corners farther than this from the outline are ignored, px
  double harris_max_deviation_px = 0.2;  //!< Harris: largest outline-to-polygon distance away from corners, px
  double simplify_tolerance_mm = 0.05;  //!< CGAL topology-preserving simplification, mm (0: none)
};

//! Parses the text of `scara-cc --threshold` into options (leaving the others unchanged):
//!   paper | hls:H0-H1,S0-S1,L0-L1 (0-255 scales) | grey:T | otsu | auto | adaptive[:BLOCK,C]
//! each optionally followed by ",light" for parts lighter than the ground.
Expected<VisionOptions, std::string> parse_threshold(std::string_view text, VisionOptions options);

//! The mode's name as --threshold spells it: "hls", "grey", "otsu", "auto" or "adaptive".
const char* threshold_name(ThresholdMode mode);

//! Sets one option by its key in vision_options_text() (e.g. "min_area_mm2", "20"; "threshold"
//! takes parse_threshold's text); the CLI forwards `--threshold`, `--outline` and `--vision
//! KEY=VALUE` here. Leaves options unchanged on error, which names the allowed values.
std::optional<OptionError> set_vision_option(VisionOptions& options, std::string_view key, std::string_view value);

//! Canonical key/value pairs of all options, in a fixed order (for the program header).
std::vector<std::pair<std::string, std::string>> vision_options_text(const VisionOptions& options);

//! Counts and notes of what the stage did (for the report and the program header).
struct VisionReport {
  int objects_found = 0;        //!< connected objects in the cleaned mask
  int skipped_at_border = 0;    //!< objects left out because they touch the border
  int removed_small = 0;        //!< objects under min_area_mm2
  int holes_found = 0;          //!< holes kept in the outlines
  int holes_filled_small = 0;   //!< holes under min_hole_area_mm2 (filled)
  int threshold_level = -1;     //!< grey level Otsu/auto picked, or -1
  double mask_fraction = 0;     //!< share of the image the mask covers (0-1)
  //! The model fits' work, in evaluations of a thin bar's level (vision/work_budget.hpp); over
  //! the budget a photo of its size has, the stage fails (kOutlineFailed).
  long long fit_evaluations = 0;
  //! What the stage did, one line each, nothing to act on (corners rebuilt, the mask moved).
  std::vector<std::string> notes;
  //! What a person should look at in the preview before running, one line each: border objects,
  //! features cut or missed, weak edges, the threshold's doubts, parts outside the calibration.
  std::vector<std::string> checks;
};

//! The stage's result: outlines in pixels, in a fixed order (objects by the top-left corner of
//! their bounding box in the image, y then x), or with kCenterline the photo's strokes.
struct OutlinesPx {
  std::vector<ShapePx> shapes_ideal_px;  //!< undistorted px (the plane mapping's input), orientation as found
  std::vector<ShapePx> shapes_px;        //!< the same outlines in the photo's px, for previews
  bool centerlines = false;              //!< kCenterline: strokes, not shapes
  std::vector<StrokePx> strokes;         //!< kCenterline: the strokes in the photo's px (vision/strokes/strokes.hpp)
  int junction_count = 0;                //!< kCenterline: where three or more strokes meet
  VisionReport report;
};

//! Runs the stage on an 8-bit BGR or grey photo (or linear 16-bit from linear_photo). The
//! calibration is read only to refuse a photo it cannot map and to measure areas against the
//! mm² options; the outlines stay in px.
Expected<OutlinesPx, VisionFailure> find_outlines(const cv::Mat& photo_bgr_or_grey, const Calibration& calibration,
                                                  const std::optional<CameraModel>& camera, const VisionOptions& options);

}  // namespace scara::compiler
