// Object masks: the paper's HLS ranges, a fixed grey level, Otsu, background-flattened
// Otsu (kept clear of the ground's spread) for uneven lighting, adaptive thresholding; then
// morphological open/close.
#include "compiler/vision/mask/mask.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "compiler/camera/tone_curve.hpp"
#include "compiler/vision/mask/mid_level_mask.hpp"

namespace scara::compiler::vision {
namespace {

// 8-bit sRGB values of a linear 16-bit photo.
cv::Mat srgb_encoded(const cv::Mat& linear) {
  std::vector<std::uint8_t> table(65536);
  const ToneCurve srgb;
  for (std::size_t v = 0; v < table.size(); ++v)
    table[v] = static_cast<std::uint8_t>(std::lround(255 * srgb.to_encoded(static_cast<double>(v) / 65535)));
  cv::Mat out(linear.size(), CV_MAKETYPE(CV_8U, linear.channels()));
  const int values = linear.cols * linear.channels();
  for (int y = 0; y < linear.rows; ++y) {
    const std::uint16_t* in = linear.ptr<std::uint16_t>(y);
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int i = 0; i < values; ++i) o[i] = table[in[i]];
  }
  return out;
}

// The paper's ranges are on encoded values: a linear 16-bit photo is encoded as sRGB again.
cv::Mat bgr_of(const cv::Mat& photo_in) {
  const cv::Mat photo = photo_in.depth() == CV_16U ? srgb_encoded(photo_in) : photo_in;
  cv::Mat bgr;
  if (photo.channels() == 1) cv::cvtColor(photo, bgr, cv::COLOR_GRAY2BGR);
  else if (photo.channels() == 4) cv::cvtColor(photo, bgr, cv::COLOR_BGRA2BGR);
  else bgr = photo;
  return bgr;
}

// LabVIEW's 8-bit hue (0-255 for the full circle) on OpenCV's 8-bit scale (0-180).
int hue_to_opencv(int hue_255, bool upper) {
  const double h = hue_255 * 180.0 / 255.0;
  return std::clamp(static_cast<int>(upper ? std::ceil(h) : std::floor(h)), 0, 180);
}

// One pass over the photo in strips of rows (HLS converted per strip into a small reused
// buffer), so no whole-photo temporaries: a pixel is kept when its L and S are in range and
// its hue is in range or its chroma (max - min over B, G, R) is below hue_min_chroma.
cv::Mat hls_mask(const cv::Mat& photo, const VisionOptions& o) {
  const cv::Mat bgr = bgr_of(photo);
  cv::Mat equalized;  // the whole photo's HLS, L equalized (equalization needs every pixel's L)
  if (o.equalize) {
    cv::cvtColor(bgr, equalized, cv::COLOR_BGR2HLS);
    std::vector<cv::Mat> channels;
    cv::split(equalized, channels);
    cv::equalizeHist(channels[1], channels[1]);
    cv::merge(channels, equalized);
  }
  const int hue_min = hue_to_opencv(o.hue.min, false), hue_max = hue_to_opencv(o.hue.max, true);
  auto in = [](int v, int lo, int hi) { return lo <= v && v <= hi; };
  cv::Mat mask(bgr.size(), CV_8U);
  cv::Mat strip;
  constexpr int kStripRows = 16;
  for (int y0 = 0; y0 < bgr.rows; y0 += kStripRows) {
    const int y1 = std::min(y0 + kStripRows, bgr.rows);
    if (o.equalize) strip = equalized.rowRange(y0, y1);
    else cv::cvtColor(bgr.rowRange(y0, y1), strip, cv::COLOR_BGR2HLS);
    for (int y = y0; y < y1; ++y) {
      const std::uint8_t* c = bgr.ptr<std::uint8_t>(y);
      const std::uint8_t* h = strip.ptr<std::uint8_t>(y - y0);
      std::uint8_t* m = mask.ptr<std::uint8_t>(y);
      for (int x = 0; x < bgr.cols; ++x, c += 3, h += 3) {
        const int chroma = std::max({c[0], c[1], c[2]}) - std::min({c[0], c[1], c[2]});
        const bool hue_ok = in(h[0], hue_min, hue_max) || chroma < o.hue_min_chroma;
        const bool keep = in(h[0], 0, 180) && in(h[1], o.luminance.min, o.luminance.max) &&
                          in(h[2], o.saturation.min, o.saturation.max) && hue_ok;
        m[x] = keep ? 255 : 0;
      }
    }
  }
  return mask;
}

// Divides out the lighting: the background estimate is a large closing (dark parts) or
// opening (light parts) of the grey image, computed at quarter resolution and smoothed.
cv::Mat flattened(const cv::Mat& grey, const VisionOptions& o) {
  const int shorter = std::min(grey.cols, grey.rows);
  const int kernel_px = o.flatten_kernel_px > 0 ? o.flatten_kernel_px : std::max(15, shorter / 3);
  const double scale = 0.25;
  cv::Mat small;
  cv::resize(grey, small, cv::Size(), scale, scale, cv::INTER_AREA);
  const int k = std::max(3, static_cast<int>(kernel_px * scale) | 1);
  cv::Mat background;
  cv::morphologyEx(small, background, o.dark_objects ? cv::MORPH_CLOSE : cv::MORPH_OPEN,
                   cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  cv::GaussianBlur(background, background, cv::Size(), k / 4.0 + 1);
  cv::resize(background, background, grey.size(), 0, 0, cv::INTER_LINEAR);
  // grey / max(background, 1) * 200 in float, rounded to 8 bits, row by row (no float images).
  cv::Mat flat(grey.size(), CV_8U);
  for (int y = 0; y < grey.rows; ++y) {
    const std::uint8_t* g = grey.ptr<std::uint8_t>(y);
    const std::uint8_t* b = background.ptr<std::uint8_t>(y);
    std::uint8_t* f = flat.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x)
      f[x] = cv::saturate_cast<std::uint8_t>(static_cast<float>(g[x]) * 200.0f / std::max(static_cast<float>(b[x]), 1.0f));
  }
  return flat;
}

// Whether at least half the mask's pixels (objects of at least 16 px) lie in objects that stand
// out of the ground around them (ObjectLevels::stands_out, measured on `flat`); the objects are
// measured until the answer is known.
bool mostly_standing_out(const cv::Mat& flat, const cv::Mat& mask) {
  constexpr int kMinPixels = 16, kRoom = 9;  // object_levels' ground ring reaches 8 px out
  cv::Mat labels, boxes, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, boxes, centroids, 8, CV_32S);
  const cv::Rect image(0, 0, mask.cols, mask.rows);
  long all = 0;
  for (int label = 1; label < count; ++label)
    if (const int area = boxes.at<int>(label, cv::CC_STAT_AREA); area >= kMinPixels) all += area;
  if (all == 0) return true;
  long standing = 0, unmeasured = all;
  for (int label = 1; label < count; ++label) {
    const int area = boxes.at<int>(label, cv::CC_STAT_AREA);
    if (area < kMinPixels) continue;
    if (2 * standing >= all) return true;
    if (2 * (standing + unmeasured) < all) return false;
    const cv::Rect box(boxes.at<int>(label, cv::CC_STAT_LEFT) - kRoom, boxes.at<int>(label, cv::CC_STAT_TOP) - kRoom,
                       boxes.at<int>(label, cv::CC_STAT_WIDTH) + 2 * kRoom, boxes.at<int>(label, cv::CC_STAT_HEIGHT) + 2 * kRoom);
    const cv::Rect around = box & image;
    unmeasured -= area;
    if (object_levels(flat(around), labels(around) == label).stands_out()) standing += area;
  }
  return 2 * standing >= all;
}

// Otsu's level, unless its mask follows the ground's texture: when most of the mask lies in
// objects that do not stand out of the ground around them (a small part on a textured table,
// where the histogram has no second mode and Otsu cuts the ground into blobs), the level moves
// 6σ below the ground's peak. σ comes from the peak's far side only (1.4826 × the median
// distance to the peak of the pixels lighter than it, for dark parts), which no part, clutter or
// second surface reaches; the whole photo's spread does, and would put the level below the
// parts' own. mid_level_mask then moves each found part to its own edge.
int texture_free_level(const cv::Mat& flat, int otsu, bool dark) {
  cv::Mat otsu_mask;
  cv::threshold(flat, otsu_mask, dark ? otsu : otsu - 1, 255, dark ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
  cv::morphologyEx(otsu_mask, otsu_mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(3, 3)));
  if (mostly_standing_out(flat, otsu_mask)) return otsu;
  // Levels seen from the ground: 0 at white for dark parts, so the ground's far side is below the peak.
  std::array<double, 256> histogram{};
  for (int y = 0; y < flat.rows; ++y) {
    const std::uint8_t* f = flat.ptr<std::uint8_t>(y);
    for (int x = 0; x < flat.cols; ++x) ++histogram[static_cast<std::size_t>(dark ? 255 - f[x] : f[x])];
  }
  const int ground_end = dark ? 255 - otsu : otsu;  // the ground's side of Otsu's level: [0, ground_end)
  int peak = 0;
  double best = -1;
  for (int v = 0; v < ground_end; ++v) {
    double around = 0;  // a 5-level box against single-level spikes of 8-bit rounding
    for (int d = -2; d <= 2; ++d)
      if (v + d >= 0 && v + d < ground_end) around += histogram[static_cast<std::size_t>(v + d)];
    if (around > best) {
      best = around;
      peak = v;
    }
  }
  if (best <= 0) return otsu;  // no ground: the photo is all one level
  double far_side = 0, seen = 0;
  for (int v = 0; v <= peak; ++v) far_side += histogram[static_cast<std::size_t>(v)];
  int distance = 0;
  for (int v = peak; v >= 0; --v)
    if (2 * (seen += histogram[static_cast<std::size_t>(v)]) >= far_side) {
      distance = peak - v;
      break;
    }
  const double spread = 1.4826 * std::max(distance, 1);
  const int level = static_cast<int>(std::ceil(peak + 6 * spread));  // seen from the ground
  return dark ? std::min(otsu, 255 - level) : std::max(otsu, level);
}

}  // namespace

cv::Mat to_grey(const cv::Mat& photo) {
  cv::Mat grey;
  if (photo.channels() == 3) cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  else if (photo.channels() == 4) cv::cvtColor(photo, grey, cv::COLOR_BGRA2GRAY);
  else grey = photo.clone();
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257);  // rounds
  return grey;
}

cv::Mat eight_bit(const cv::Mat& photo) {
  if (photo.depth() != CV_16U) return photo;
  cv::Mat out;
  photo.convertTo(out, CV_8U, 1.0 / 257);
  return out;
}

ObjectMask object_mask(const cv::Mat& photo, const cv::Mat& grey_in, const VisionOptions& o) {
  ObjectMask result;
  cv::Mat grey = grey_in;
  if (o.equalize && o.threshold != ThresholdMode::kHls) cv::equalizeHist(grey_in, grey);
  const int invert = o.dark_objects ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY;
  switch (o.threshold) {
    case ThresholdMode::kHls:
      result.mask = hls_mask(photo, o);
      break;
    case ThresholdMode::kGrey:
      // dark: grey <= level; light: grey >= level.
      cv::threshold(grey, result.mask, o.dark_objects ? o.grey_level : o.grey_level - 1, 255, invert);
      break;
    case ThresholdMode::kOtsu:
      result.threshold_level = static_cast<int>(cv::threshold(grey, result.mask, 0, 255, invert | cv::THRESH_OTSU));
      break;
    case ThresholdMode::kAuto: {
      const cv::Mat flat = flattened(grey, o);
      cv::Mat unused;
      const int otsu = static_cast<int>(cv::threshold(flat, unused, 0, 255, invert | cv::THRESH_OTSU));
      result.threshold_level = texture_free_level(flat, otsu, o.dark_objects);
      // dark: flat <= level; light: flat >= level (as kGrey).
      cv::threshold(flat, result.mask, o.dark_objects ? result.threshold_level : result.threshold_level - 1, 255, invert);
      break;
    }
    case ThresholdMode::kAdaptive:
      cv::adaptiveThreshold(grey, result.mask, 255, cv::ADAPTIVE_THRESH_GAUSSIAN_C, invert, o.adaptive_block_px,
                            o.adaptive_c);
      break;
  }
  if (o.open_px > 0)
    cv::morphologyEx(result.mask, result.mask, cv::MORPH_OPEN,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * o.open_px + 1, 2 * o.open_px + 1)));
  if (o.close_px > 0)
    cv::morphologyEx(result.mask, result.mask, cv::MORPH_CLOSE,
                     cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * o.close_px + 1, 2 * o.close_px + 1)));
  return result;
}

}  // namespace scara::compiler::vision
