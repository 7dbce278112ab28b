// Text forms of the vision options: --threshold, --vision KEY=VALUE, and the header list.
#include <cmath>
#include <functional>
#include <map>

#include "compiler/vision/shared/vision_options.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using Result = Expected<VisionOptions, std::string>;

using scara::format_shortest;

std::optional<int> to_int(std::string_view text) {
  const auto v = scara::parse_number(text);
  if (!v || *v != std::floor(*v) || std::abs(*v) > 1e6) return std::nullopt;
  return static_cast<int>(*v);
}

std::optional<bool> to_bool(std::string_view text) {
  if (text == "true" || text == "on" || text == "yes" || text == "1") return true;
  if (text == "false" || text == "off" || text == "no" || text == "0") return false;
  return std::nullopt;
}

// "A-B" with 0 <= A <= B <= 255.
std::optional<Range255> to_range(std::string_view text) {
  const auto dash = text.find('-');
  if (dash == std::string_view::npos) return std::nullopt;
  const auto lo = to_int(text.substr(0, dash));
  const auto hi = to_int(text.substr(dash + 1));
  if (!lo || !hi || *lo < 0 || *hi > 255 || *lo > *hi) return std::nullopt;
  return Range255{*lo, *hi};
}

std::string range_text(Range255 r) { return std::to_string(r.min) + "-" + std::to_string(r.max); }

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const auto end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

const char* border_name(BorderPolicy b) {
  switch (b) {
    case BorderPolicy::kSkip: return "skip";
    case BorderPolicy::kFail: return "fail";
    case BorderPolicy::kKeep: return "keep";
  }
  return "?";
}

constexpr const char* kThresholdSyntax =
    "paper | hls:H0-H1,S0-S1,L0-L1 | grey:T | otsu | auto | adaptive[:BLOCK,C], optionally followed by ,light";

}  // namespace

Result parse_threshold(std::string_view text, VisionOptions o) {
  auto bad = [&](const std::string& why) {
    return Result(Unexpected(scara::concat("'", text, "': ", why, " (expected ", kThresholdSyntax, ")")));
  };
  std::string_view spec = text;
  o.dark_objects = true;
  for (std::string_view suffix : {",light", ",dark"}) {
    if (spec.size() > suffix.size() && spec.substr(spec.size() - suffix.size()) == suffix) {
      o.dark_objects = suffix == ",dark";
      spec.remove_suffix(suffix.size());
      break;
    }
  }
  const auto colon = spec.find(':');
  const std::string_view mode = spec.substr(0, colon);
  const std::string_view args = colon == std::string_view::npos ? std::string_view{} : spec.substr(colon + 1);
  const bool has_args = colon != std::string_view::npos;
  if (mode == "paper" && !has_args) {
    const VisionOptions defaults;
    o.threshold = ThresholdMode::kHls;
    o.hue = defaults.hue;
    o.saturation = defaults.saturation;
    o.luminance = defaults.luminance;
    if (!o.dark_objects) return bad("the paper's ranges select dark parts only");
    return o;
  }
  if (mode == "hls") {
    const auto parts = split(args, ',');
    if (!has_args || parts.size() != 3) return bad("hls needs three ranges H0-H1,S0-S1,L0-L1 on 0-255 scales");
    const auto h = to_range(parts[0]), s = to_range(parts[1]), l = to_range(parts[2]);
    if (!h || !s || !l) return bad("each range must be A-B with 0 <= A <= B <= 255");
    o.threshold = ThresholdMode::kHls;
    o.hue = *h;
    o.saturation = *s;
    o.luminance = *l;
    return o;
  }
  if (mode == "grey" || mode == "gray") {
    const auto level = to_int(args);
    if (!has_args || !level || *level < 0 || *level > 255) return bad("grey needs a level 0-255, e.g. grey:100");
    o.threshold = ThresholdMode::kGrey;
    o.grey_level = *level;
    return o;
  }
  if ((mode == "otsu" || mode == "auto") && !has_args) {
    o.threshold = mode == "otsu" ? ThresholdMode::kOtsu : ThresholdMode::kAuto;
    return o;
  }
  if (mode == "adaptive") {
    o.threshold = ThresholdMode::kAdaptive;
    if (!has_args) return o;
    const auto parts = split(args, ',');
    const auto block = parts.size() == 2 ? to_int(parts[0]) : std::nullopt;
    const auto c = parts.size() == 2 ? to_int(parts[1]) : std::nullopt;
    if (!block || !c || *block < 3 || *block % 2 == 0) return bad("adaptive needs BLOCK,C with an odd BLOCK >= 3 px");
    o.adaptive_block_px = *block;
    o.adaptive_c = *c;
    return o;
  }
  return bad("unknown mode");
}

namespace {

// The options with one more set, or why not (without the key: OptionError adds it).
Result with_option(std::string_view key, std::string_view value, VisionOptions o) {
  const std::string k(key);
  auto bad = [&](const std::string& allowed) {
    return Result(Unexpected(scara::concat("'", value, "': expected ", allowed)));
  };
  auto set_int = [&](int& field, int lo, int hi) -> Result {
    const auto v = to_int(value);
    if (!v || *v < lo || *v > hi) return bad("an integer " + std::to_string(lo) + "-" + std::to_string(hi));
    field = *v;
    return o;
  };
  auto set_double = [&](double& field, double lo, double hi) -> Result {
    const auto v = scara::parse_number(value);
    if (!v || *v < lo || *v > hi) return bad("a number " + format_shortest(lo) + "-" + format_shortest(hi));
    field = *v;
    return o;
  };
  auto set_bool = [&](bool& field) -> Result {
    const auto v = to_bool(value);
    if (!v) return bad("true or false");
    field = *v;
    return o;
  };
  auto set_range = [&](Range255& field) -> Result {
    const auto v = to_range(value);
    if (!v) return bad("a range A-B with 0 <= A <= B <= 255");
    field = *v;
    return o;
  };
  if (k == "threshold") return parse_threshold(value, o);
  if (k == "hue") return set_range(o.hue);
  if (k == "saturation") return set_range(o.saturation);
  if (k == "luminance") return set_range(o.luminance);
  if (k == "hue_min_chroma") return set_int(o.hue_min_chroma, 0, 255);
  if (k == "grey_level") return set_int(o.grey_level, 0, 255);
  if (k == "polarity") {
    if (value == "dark") o.dark_objects = true;
    else if (value == "light") o.dark_objects = false;
    else return bad("dark or light");
    return o;
  }
  if (k == "adaptive_block_px") {
    auto r = set_int(o.adaptive_block_px, 3, 1001);
    if (r && r->adaptive_block_px % 2 == 0) return bad("an odd integer 3-1001");
    return r;
  }
  if (k == "adaptive_c") return set_int(o.adaptive_c, -255, 255);
  if (k == "flatten_kernel_px") return set_int(o.flatten_kernel_px, 0, 10000);
  if (k == "equalize") return set_bool(o.equalize);
  if (k == "open_px") return set_int(o.open_px, 0, 50);
  if (k == "close_px") return set_int(o.close_px, 0, 50);
  if (k == "fill_holes") return set_bool(o.fill_holes);
  if (k == "min_area_mm2") return set_double(o.min_area_mm2, 0, 1e7);
  if (k == "min_hole_area_mm2") return set_double(o.min_hole_area_mm2, 0, 1e7);
  if (k == "border") {
    if (value == "skip") o.border = BorderPolicy::kSkip;
    else if (value == "fail") o.border = BorderPolicy::kFail;
    else if (value == "keep") o.border = BorderPolicy::kKeep;
    else return bad("skip, fail or keep");
    return o;
  }
  if (k == "outline") {
    if (value == "subpixel") o.outline = OutlineMode::kSubpixel;
    else if (value == "harris") o.outline = OutlineMode::kHarris;
    else if (value == "centerline") o.outline = OutlineMode::kCenterline;
    else return bad("subpixel, harris or centerline");
    return o;
  }
  if (k == "refine_edges") return set_bool(o.refine_edges);
  if (k == "sharpen_corners") return set_bool(o.sharpen_corners);
  if (k == "corner_min_turn_deg") return set_double(o.corner_min_turn_deg, 1, 179);
  if (k == "harris_quality") {
    auto r = set_double(o.harris_quality, 0, 1);
    if (r && !(r->harris_quality > 0 && r->harris_quality < 1)) return bad("a number strictly between 0 and 1");
    return r;
  }
  if (k == "harris_min_distance_px") return set_double(o.harris_min_distance_px, 1, 1000);
  if (k == "harris_max_deviation_px") return set_double(o.harris_max_deviation_px, 0.01, 10);
  if (k == "harris_max_offset_px") return set_double(o.harris_max_offset_px, 0.5, 50);
  if (k == "simplify_tolerance_mm") return set_double(o.simplify_tolerance_mm, 0, 5);
  std::string keys;
  for (const auto& [name, v] : vision_options_text(VisionOptions{})) {
    if (!keys.empty()) keys += ", ";
    keys += name;
  }
  return Result(Unexpected("unknown vision option (known: " + keys + ")"));
}

}  // namespace

std::optional<OptionError> set_vision_option(VisionOptions& options, std::string_view key, std::string_view value) {
  Result changed = with_option(key, value, options);
  if (!changed) return OptionError{std::string(key), std::move(changed.error())};
  options = std::move(*changed);
  return std::nullopt;
}

std::vector<std::pair<std::string, std::string>> vision_options_text(const VisionOptions& o) {
  return {
      {"threshold", threshold_name(o.threshold)},
      {"hue", range_text(o.hue)},
      {"saturation", range_text(o.saturation)},
      {"luminance", range_text(o.luminance)},
      {"hue_min_chroma", std::to_string(o.hue_min_chroma)},
      {"grey_level", std::to_string(o.grey_level)},
      {"polarity", o.dark_objects ? "dark" : "light"},
      {"adaptive_block_px", std::to_string(o.adaptive_block_px)},
      {"adaptive_c", std::to_string(o.adaptive_c)},
      {"flatten_kernel_px", std::to_string(o.flatten_kernel_px)},
      {"equalize", o.equalize ? "true" : "false"},
      {"open_px", std::to_string(o.open_px)},
      {"close_px", std::to_string(o.close_px)},
      {"fill_holes", o.fill_holes ? "true" : "false"},
      {"min_area_mm2", format_shortest(o.min_area_mm2)},
      {"min_hole_area_mm2", format_shortest(o.min_hole_area_mm2)},
      {"border", border_name(o.border)},
      {"outline", o.outline == OutlineMode::kHarris ? "harris" : o.outline == OutlineMode::kCenterline ? "centerline" : "subpixel"},
      {"refine_edges", o.refine_edges ? "true" : "false"},
      {"sharpen_corners", o.sharpen_corners ? "true" : "false"},
      {"corner_min_turn_deg", format_shortest(o.corner_min_turn_deg)},
      {"harris_quality", format_shortest(o.harris_quality)},
      {"harris_min_distance_px", format_shortest(o.harris_min_distance_px)},
      {"harris_max_offset_px", format_shortest(o.harris_max_offset_px)},
      {"harris_max_deviation_px", format_shortest(o.harris_max_deviation_px)},
      {"simplify_tolerance_mm", format_shortest(o.simplify_tolerance_mm)},
  };
}

const char* threshold_name(ThresholdMode m) {
  switch (m) {
    case ThresholdMode::kHls: return "hls";
    case ThresholdMode::kGrey: return "grey";
    case ThresholdMode::kOtsu: return "otsu";
    case ThresholdMode::kAuto: return "auto";
    case ThresholdMode::kAdaptive: return "adaptive";
  }
  return "?";
}

}  // namespace scara::compiler
