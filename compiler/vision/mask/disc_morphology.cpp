// The disc is a stack of centred rows: a pixel is in the dilation when, on some row of it, the
// nearest set pixel along the row (an integer distance, two passes) lies within that row's half
// width. About 2r + 1 byte compares a pixel, which vectorise, against OpenCV's one a disc pixel.
#include "compiler/vision/mask/disc_morphology.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace scara::compiler::vision {
namespace {

// The half width of each row of OpenCV's elliptic element of radius r, top row first.
std::vector<std::uint8_t> row_half_widths(int radius) {
  const cv::Mat element = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
  std::vector<std::uint8_t> widths(static_cast<std::size_t>(element.rows));
  for (int i = 0; i < element.rows; ++i)
    widths[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>((cv::countNonZero(element.row(i)) - 1) / 2);
  return widths;
}

// Per pixel, the distance along its row to the nearest pixel whose setness is `set`, capped at 255.
cv::Mat row_distances(const cv::Mat& mask, bool set) {
  cv::Mat out(mask.size(), CV_8U);
  const int cols = mask.cols;  // a local: the byte stores below could alias the Mat's fields
  for (int y = 0; y < mask.rows; ++y) {
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    std::uint8_t* d = out.ptr<std::uint8_t>(y);
    int last = 255;
    for (int x = 0; x < cols; ++x) d[x] = static_cast<std::uint8_t>(last = ((m[x] != 0) == set) ? 0 : std::min(last + 1, 255));
    last = 255;
    for (int x = cols - 1; x >= 0; --x) {
      last = ((m[x] != 0) == set) ? 0 : std::min(last + 1, 255);
      d[x] = static_cast<std::uint8_t>(std::min<int>(d[x], last));
    }
  }
  return out;
}

// 255 where a pixel whose setness is `set` lies within the disc, else 0.
cv::Mat reached(const cv::Mat& mask, int radius, bool set) {
  const std::vector<std::uint8_t> widths = row_half_widths(radius);
  const cv::Mat distances = row_distances(mask, set);
  cv::Mat out(mask.size(), CV_8U);
  const int rows = mask.rows, cols = mask.cols;  // locals: the byte stores could alias the Mats' fields
  for (int y = 0; y < rows; ++y) {
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    std::fill(o, o + cols, std::uint8_t{0});
    for (int dy = std::max(-radius, -y); dy <= radius && y + dy < rows; ++dy) {
      const std::uint8_t* d = distances.ptr<std::uint8_t>(y + dy);
      const std::uint8_t w = widths[static_cast<std::size_t>(dy + radius)];
      for (int x = 0; x < cols; ++x) o[x] |= static_cast<std::uint8_t>(d[x] <= w);
    }
    for (int x = 0; x < cols; ++x) o[x] = static_cast<std::uint8_t>(-o[x]);
  }
  return out;
}

}  // namespace

cv::Mat dilated_by_disc(const cv::Mat& mask, int radius) { return reached(mask, radius, true); }

cv::Mat eroded_by_disc(const cv::Mat& mask, int radius) {
  cv::Mat out = reached(mask, radius, false);
  cv::bitwise_not(out, out);
  return out;
}

}  // namespace scara::compiler::vision
