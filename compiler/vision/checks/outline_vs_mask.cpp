// Mask boundary against the refined outline (see outline_vs_mask.hpp): the outline drawn at a
// quarter pixel, and each mask boundary point's distance to the nearest pixel drawn, as the
// drawing's exact Euclidean distance transform (cv::DIST_MASK_PRECISE) gives it, but found in
// a grid of the drawn pixels' cells near the point instead of over the whole bounding box.
#include "compiler/vision/checks/outline_vs_mask.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace scara::compiler::vision {
namespace {

constexpr int kScale = 4;  // quarter-pixel drawing
constexpr int kCell = 16;  // drawing px a side of the grid's cells

// The outline's drawn pixels (cv::polylines' LINE_8 pixels: its LineIterator's, left to right),
// in the cells of a grid over the drawing's box.
class DrawnOutline {
 public:
  DrawnOutline(const std::vector<cv::Point>& polyline, cv::Size size)
      : columns_(size.width / kCell + 1), rows_(size.height / kCell + 1),
        start_(static_cast<std::size_t>(columns_ * rows_) + 1, 0) {
    std::vector<cv::Point> drawn;
    for (std::size_t i = 0; i < polyline.size(); ++i) {
      cv::LineIterator line(polyline[i], polyline[(i + 1) % polyline.size()], 8, true);
      for (int k = 0; k < line.count; ++k, ++line) drawn.push_back(line.pos());
    }
    for (const cv::Point& p : drawn) ++start_[cell(p.x / kCell, p.y / kCell) + 1];
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    pixels_.resize(drawn.size());
    std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
    for (const cv::Point& p : drawn) pixels_[next[cell(p.x / kCell, p.y / kCell)]++] = p;
  }

  // The distance from drawing pixel q to the nearest drawn one, in drawing px (float, as
  // cv::distanceTransform's).
  float distance(cv::Point q) const {
    const int cx = q.x / kCell, cy = q.y / kCell;
    float best = -1;
    for (int r = 0; r < std::max(columns_, rows_); ++r) {
      for (int y = cy - r; y <= cy + r; ++y) {
        if (y < 0 || y >= rows_) continue;
        const int step = (y == cy - r || y == cy + r) ? 1 : 2 * r;  // the ring's cells only
        for (int x = cx - r; x <= cx + r; x += std::max(1, step)) {
          if (x < 0 || x >= columns_) continue;
          const std::size_t c = cell(x, y);
          for (std::size_t i = start_[c]; i < start_[c + 1]; ++i) {
            const int dx = pixels_[i].x - q.x, dy = pixels_[i].y - q.y;
            const float d2 = static_cast<float>(dx * dx) + static_cast<float>(dy * dy);
            if (best < 0 || d2 < best) best = d2;
          }
        }
      }
      // Cells r + 1 rings out lie at least r cells away.
      if (best >= 0 && best <= static_cast<float>(r * kCell) * static_cast<float>(r * kCell)) break;
    }
    return std::sqrt(best);
  }

 private:
  std::size_t cell(int x, int y) const { return static_cast<std::size_t>(y * columns_ + x); }

  int columns_, rows_;
  std::vector<std::size_t> start_;  // of each cell's pixels in pixels_
  std::vector<cv::Point> pixels_;
};

}  // namespace

std::vector<LostFeature> lost_features(const std::vector<PointPx>& mask, const RingPx& outline, double max_gap_px) {
  if (mask.empty() || outline.points.size() < 3) return {};
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto* ring : {&mask, &outline.points})
    for (const PointPx& p : *ring) {
      x0 = std::min(x0, p.x_px);
      y0 = std::min(y0, p.y_px);
      x1 = std::max(x1, p.x_px);
      y1 = std::max(y1, p.y_px);
    }
  const int margin = 2;
  const double ox = std::floor(x0) - margin, oy = std::floor(y0) - margin;
  const cv::Size size(static_cast<int>((x1 - ox + margin) * kScale) + 1, static_cast<int>((y1 - oy + margin) * kScale) + 1);
  std::vector<cv::Point> polyline;
  for (const PointPx& p : outline.points)
    polyline.emplace_back(cvRound((p.x_px - ox) * kScale), cvRound((p.y_px - oy) * kScale));
  const DrawnOutline drawn(polyline, size);
  auto gap = [&](const PointPx& p) {
    const int x = std::clamp(cvRound((p.x_px - ox) * kScale), 0, size.width - 1);
    const int y = std::clamp(cvRound((p.y_px - oy) * kScale), 0, size.height - 1);
    return drawn.distance({x, y}) / kScale;
  };
  return runs_away_from_outline(mask, gap, max_gap_px);
}

std::vector<LostFeature> runs_away_from_outline(const std::vector<PointPx>& mask,
                                                const std::function<double(const PointPx&)>& gap, double max_gap_px) {
  std::vector<LostFeature> lost;
  const std::size_t n = mask.size();
  std::size_t start = 0;
  while (start < n && gap(mask[start]) > max_gap_px) ++start;
  if (start == n) return lost;
  bool in_run = false;
  for (std::size_t k = 1; k <= n; ++k) {
    const PointPx& p = mask[(start + k) % n];
    const double d = gap(p);
    if (d > max_gap_px) {
      if (!in_run) lost.push_back({p, d});
      else if (d > lost.back().depth_px) lost.back() = {p, d};
      in_run = true;
    } else {
      in_run = false;
    }
  }
  return lost;
}

}  // namespace scara::compiler::vision
