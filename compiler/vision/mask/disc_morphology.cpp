// The disc is a stack of centred rows: the dilation is, for each row of the disc, the runs of set
// pixels of the mask's row that far away, each widened by that row's half width. Filling runs
// costs about 2r + 1 byte stores a pixel near the set ones (whole words at a time), against
// OpenCV's one comparison a disc pixel over the whole mask.
#include "compiler/vision/mask/disc_morphology.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdint>
#include <utility>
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

// The runs of pixels whose setness is `set`, row by row: row y's are runs[starts[y]] up to
// runs[starts[y + 1]], each [begin, end).
struct Runs {
  std::vector<std::size_t> starts;
  std::vector<std::pair<int, int>> runs;
};

Runs runs_of(const cv::Mat& mask, bool set) {
  Runs r;
  r.starts.reserve(static_cast<std::size_t>(mask.rows) + 1);
  const int cols = mask.cols;
  for (int y = 0; y < mask.rows; ++y) {
    r.starts.push_back(r.runs.size());
    const std::uint8_t* m = mask.ptr<std::uint8_t>(y);
    for (int x = 0; x < cols;) {
      while (x < cols && (m[x] != 0) != set) ++x;
      const int begin = x;
      while (x < cols && (m[x] != 0) == set) ++x;
      if (x > begin) r.runs.emplace_back(begin, x);
    }
  }
  r.starts.push_back(r.runs.size());
  return r;
}

// 255 where a pixel whose setness is `set` lies within the disc, else 0: each run of such pixels
// widened by the half width of each row of the disc.
cv::Mat reached(const cv::Mat& mask, int radius, bool set) {
  const std::vector<std::uint8_t> widths = row_half_widths(radius);
  const Runs runs = runs_of(mask, set);
  cv::Mat out = cv::Mat::zeros(mask.size(), CV_8U);
  const int rows = mask.rows, cols = mask.cols;
  for (int y = 0; y < rows; ++y) {
    std::uint8_t* o = out.ptr<std::uint8_t>(y);
    for (int dy = std::max(-radius, -y); dy <= radius && y + dy < rows; ++dy) {
      const int w = widths[static_cast<std::size_t>(dy + radius)];
      const auto row = static_cast<std::size_t>(y + dy);
      for (std::size_t i = runs.starts[row]; i < runs.starts[row + 1]; ++i) {
        const auto [begin, end] = runs.runs[i];
        std::fill(o + std::max(begin - w, 0), o + std::min(end + w, cols), std::uint8_t{255});
      }
    }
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

cv::Mat grown_within(const cv::Mat& seeds, const cv::Mat& within, int steps) {
  cv::Mat out = seeds.clone();
  const int last_row = out.rows - 1, last_col = out.cols - 1;
  std::vector<cv::Point> front, next;
  for (int y = 0; y < seeds.rows; ++y) {
    const std::uint8_t* s = seeds.ptr<std::uint8_t>(y);
    for (int x = 0; x < seeds.cols; ++x)
      if (s[x]) front.emplace_back(x, y);
  }
  for (int step = 0; step < steps && !front.empty(); ++step) {
    next.clear();
    for (const cv::Point p : front)
      for (int y = std::max(p.y - 1, 0); y <= std::min(p.y + 1, last_row); ++y) {
        const std::uint8_t* w = within.ptr<std::uint8_t>(y);
        std::uint8_t* o = out.ptr<std::uint8_t>(y);
        for (int x = std::max(p.x - 1, 0); x <= std::min(p.x + 1, last_col); ++x)
          if (w[x] && !o[x]) {
            o[x] = 255;
            next.emplace_back(x, y);
          }
      }
    front.swap(next);
  }
  return out;
}

}  // namespace scara::compiler::vision
