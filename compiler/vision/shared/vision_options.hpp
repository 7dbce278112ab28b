#pragma once
// The vision stage's options: how the mask is made, which outline is traced, the models' limits.
// Their text forms (--threshold, --vision KEY=VALUE, the program header) are vision_options.cpp.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/expected.hpp"
#include "compiler/option_error.hpp"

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

}  // namespace scara::compiler
