// Crosses from strokes: groups, two bars, straight centre lines, their crossing.
#include "compiler/calibration/marks_detect.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "compiler/vision/strokes/strokes.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;

// Strokes closer than this (px) belong to one mark: the finder cuts them at their junction.
constexpr double kJoinPx = 3.0;
// Largest rms distance (px) of a bar's centreline points from its straight line.
constexpr double kMaxBarRmsPx = 0.6;
// A point farther than this (px) from its bar's line is a spur or a blot, not the bar.
constexpr double kOutlierPx = 1.5;
// The part of a cross's centre error that no scatter along its bars shows: the stroke finder's
// sub-pixel bias, the same along a whole bar at one sub-pixel phase, and the drawn cross's tick
// steps against its commanded crossing. Per image axis, px: noise-free synthetic photos leave
// 0.018-0.030 mm rms over the 20 default marks at 0.56 mm/px (marks_tests
// --gtest_filter=FitJudgement.TheFloorOfANoiseFreePhoto), 0.035-0.042 px per axis.
constexpr double kCentreFloorPx = 0.04;
// Dark spots smaller than this (px) are noise, not blots.
constexpr int kMinSpotPx = 4;

struct Piece {
  Xy p;
  double weight = 0;
  double angle = 0;  // of the stroke there, rad
};

double distance_to(const FittedLine& l, const Xy& p) {
  return std::abs(-(p[0] - l.point[0]) * l.direction[1] + (p[1] - l.point[1]) * l.direction[0]);
}

double along(const FittedLine& l, const Xy& from, const Xy& p) {
  return (p[0] - from[0]) * l.direction[0] + (p[1] - from[1]) * l.direction[1];
}

struct Groups {
  std::vector<std::size_t> parent;
  std::size_t find(std::size_t a) { return parent[a] == a ? a : parent[a] = find(parent[a]); }
};

bool touching(const std::vector<Xy>& a, const std::vector<Xy>& b) {
  for (const Xy& p : a)
    for (const Xy& q : b)
      if (std::hypot(p[0] - q[0], p[1] - q[1]) < kJoinPx) return true;
  return false;
}

PointPx to_px(const Xy& p) { return {p[0], p[1]}; }

// Dark spots the stroke finder gives no stroke for (an ink dot has no centreline): the pixels
// darker than the local background as the finder measures it, in components that hold no
// stroke point. Only so that they are reported; they never reach the fit either way.
std::vector<RejectedBlot> spots_without_strokes(const cv::Mat& photo, const StrokeOptions& o, const std::vector<StrokePx>& strokes) {
  cv::Mat grey = photo;
  if (photo.channels() == 3) cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  const int k = 2 * static_cast<int>(std::ceil(o.max_width_px)) + 3;
  cv::Mat background, darkness;
  cv::morphologyEx(grey, background, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  cv::subtract(background, grey, darkness, cv::noArray(), CV_32F);
  const cv::Mat mask = darkness >= o.min_contrast;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<bool> has_stroke(static_cast<std::size_t>(n), false);
  for (const StrokePx& s : strokes)
    for (const PointPx& p : s.points) {
      const int x = static_cast<int>(std::lround(p.x_px)), y = static_cast<int>(std::lround(p.y_px));
      if (x >= 0 && y >= 0 && x < labels.cols && y < labels.rows) has_stroke[static_cast<std::size_t>(labels.at<int>(y, x))] = true;
    }
  std::vector<RejectedBlot> out;
  for (int c = 1; c < n; ++c)
    if (!has_stroke[static_cast<std::size_t>(c)] && stats.at<int>(c, cv::CC_STAT_AREA) >= kMinSpotPx)
      out.push_back({{centroids.at<double>(c, 0), centroids.at<double>(c, 1)},
                     concat("a dark spot of ", std::to_string(stats.at<int>(c, cv::CC_STAT_AREA)), " px with no stroke in it")});
  return out;
}

// The geometric factor of a line's offset variance at `c` (px² per unit of scatter variance) for
// points at positions t along it, weighted by w: 1/W + (t̄ - t_c)²/S_tt (W the weights' sum,
// S_tt the weighted second moment of t about t̄).
double offset_factor(const FittedLine& line, const std::vector<Xy>& pts, const std::vector<double>& w, const Xy& c) {
  double total = 0, mean_t = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    total += w[k];
    mean_t += w[k] * along(line, c, pts[k]);
  }
  if (!(total > 0)) return 0;
  mean_t /= total;
  double s_tt = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) s_tt += w[k] * (along(line, c, pts[k]) - mean_t) * (along(line, c, pts[k]) - mean_t);
  return s_tt > 0 ? 1 / total + mean_t * mean_t / s_tt : 0;
}

// Variance (px²) of the bar's offset at the crossing c, from the photo itself: the two arms of
// the bar (either side of c), fitted apart, place the bar at c with offsets that differ by Δ.
// Whatever scatters the centreline about the straight line (sensor noise, the pen's wobble, the
// servos' tick steps, at any frequency along the arm) makes Δ; with independent arms
// E[Δ²] = s²(k_fwd + k_back), s² the scatter's effective variance and k the arms' geometric
// factors (offset_factor), and the whole bar's offset has variance s² k_bar.
double offset_variance_at(const FittedLine& line, const std::vector<Xy>& pts, const std::vector<double>& w, const Xy& c) {
  std::vector<Xy> arm_pts[2];
  std::vector<double> arm_w[2];
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const int side = along(line, c, pts[k]) >= 0 ? 0 : 1;
    arm_pts[side].push_back(pts[k]);
    arm_w[side].push_back(w[k]);
  }
  double offset[2] = {0, 0}, factor[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    const auto arm = fit_line(arm_pts[side], arm_w[side]);
    if (!arm || arm_pts[side].size() < 3) return 0;
    offset[side] = -(c[0] - arm->point[0]) * arm->direction[1] + (c[1] - arm->point[1]) * arm->direction[0];
    factor[side] = offset_factor(*arm, arm_pts[side], arm_w[side], c);
  }
  // The two arms' normals point the same way when their directions do.
  const auto a = fit_line(arm_pts[0], arm_w[0]), b = fit_line(arm_pts[1], arm_w[1]);
  if (a->direction[0] * b->direction[0] + a->direction[1] * b->direction[1] < 0) offset[1] = -offset[1];
  const double delta = offset[0] - offset[1];
  if (!(factor[0] + factor[1] > 0)) return 0;
  return delta * delta / (factor[0] + factor[1]) * offset_factor(line, pts, w, c);
}

// One group of strokes as a cross, or why it is not one.
Expected<FoundCross, std::string> cross_of(const std::vector<Piece>& pieces, double width_px) {
  double c4 = 0, s4 = 0;
  for (const Piece& q : pieces) {
    c4 += q.weight * std::cos(4 * q.angle);
    s4 += q.weight * std::sin(4 * q.angle);
  }
  const double a0 = std::atan2(s4, c4) / 4;
  const Xy d[2] = {{std::cos(a0), std::sin(a0)}, {-std::sin(a0), std::cos(a0)}};
  const auto bar_of_direction = [&](double angle) {
    const double c = std::abs(std::cos(angle) * d[0][0] + std::sin(angle) * d[0][1]);
    return c >= std::sqrt(0.5) ? 0 : 1;
  };
  std::vector<Xy> pts[2];
  std::vector<double> w[2];
  for (const Piece& q : pieces) {
    const int b = bar_of_direction(q.angle);
    pts[b].push_back(q.p);
    w[b].push_back(q.weight);
  }
  std::optional<FittedLine> line[2] = {fit_line(pts[0], w[0]), fit_line(pts[1], w[1])};
  if (!line[0] || !line[1]) return Unexpected(std::string("one straight stroke, not a cross"));
  // Refit twice: each point to the nearer line, without the points where the bars meet and the spurs.
  const double gap = width_px + 1.5;
  for (int round = 0; round < 2; ++round) {
    for (auto& v : pts) v.clear();
    for (auto& v : w) v.clear();
    for (const Piece& q : pieces) {
      const double e0 = distance_to(*line[0], q.p), e1 = distance_to(*line[1], q.p);
      const int b = e0 <= e1 ? 0 : 1;
      const double own = std::min(e0, e1), other = std::max(e0, e1);
      if (other < gap || own > kOutlierPx) continue;
      pts[b].push_back(q.p);
      w[b].push_back(q.weight);
    }
    for (int b = 0; b < 2; ++b) {
      line[b] = fit_line(pts[b], w[b]);
      if (!line[b]) return Unexpected(std::string("a single bar, not a cross"));
    }
  }
  const auto c = crossing(*line[0], *line[1]);
  const double cos_angle = std::abs(line[0]->direction[0] * line[1]->direction[0] + line[0]->direction[1] * line[1]->direction[1]);
  if (!c || cos_angle > 0.5) return Unexpected(std::string("its strokes are not two bars crossing near a right angle"));
  FoundCross cross;
  cross.centre_px = to_px(*c);
  for (int b = 0; b < 2; ++b) {
    if (line[b]->rms > kMaxBarRmsPx)
      return Unexpected(concat("a bar is not straight (rms ", format_fixed(line[b]->rms, 2), " px from a line)"));
    CrossBar& bar = cross.bars[b];
    bar.line = *line[b];
    for (const Xy& p : pts[b]) {
      const double t = along(bar.line, *c, p);
      bar.reach_forward_px = std::max(bar.reach_forward_px, t);
      bar.reach_back_px = std::max(bar.reach_back_px, -t);
    }
    if (bar.reach_forward_px < gap || bar.reach_back_px < gap)
      return Unexpected(std::string("its strokes meet but do not cross (an L or a T, not a cross)"));
  }
  // Two near-perpendicular bars: each fixes the centre across itself; per axis, half the sum.
  const double sin2 = 1 - cos_angle * cos_angle;
  cross.centre_sigma_px = std::sqrt(
      0.5 * (offset_variance_at(*line[0], pts[0], w[0], *c) + offset_variance_at(*line[1], pts[1], w[1], *c)) / sin2 +
      kCentreFloorPx * kCentreFloorPx);
  return cross;
}

}  // namespace

Expected<MarkFinding, std::string> find_crosses(const cv::Mat& photo, const std::optional<CameraModel>& camera) {
  const StrokeOptions stroke_options;
  auto strokes = find_strokes(photo, stroke_options);
  if (!strokes) return Unexpected(strokes.error().message);
  const auto& found = strokes->strokes;
  // Undistorted centrelines, their pieces' directions and arc-length weights.
  std::vector<std::vector<Xy>> lines;
  std::vector<double> widths;
  for (const StrokePx& s : found) {
    std::vector<PointPx> pts = s.points;
    if (s.closed && !pts.empty()) pts.push_back(pts.front());
    if (camera) pts = undistort(*camera, pts);
    std::vector<Xy> line;
    for (const PointPx& p : pts) line.push_back({p.x_px, p.y_px});
    lines.push_back(std::move(line));
    widths.insert(widths.end(), s.width_px.begin(), s.width_px.end());
  }
  double width_px = 1.5;
  if (!widths.empty()) {
    std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2), widths.end());
    width_px = widths[widths.size() / 2];
  }
  Groups groups{std::vector<std::size_t>(lines.size())};
  std::iota(groups.parent.begin(), groups.parent.end(), std::size_t{0});
  for (std::size_t a = 0; a < lines.size(); ++a)
    for (std::size_t b = a + 1; b < lines.size(); ++b)
      if (groups.find(a) != groups.find(b) && touching(lines[a], lines[b])) groups.parent[groups.find(a)] = groups.find(b);
  MarkFinding finding;
  for (std::size_t root = 0; root < lines.size(); ++root) {
    if (groups.find(root) != root) continue;
    std::vector<Piece> pieces;
    std::vector<PointPx> photo_points;
    for (std::size_t s = 0; s < lines.size(); ++s) {
      if (groups.find(s) != root) continue;
      const auto& l = lines[s];
      const std::vector<double> w = arc_length_weights(l);
      for (std::size_t k = 0; k < l.size(); ++k) {
        const Xy& a = l[k > 0 ? k - 1 : k];
        const Xy& b = l[k + 1 < l.size() ? k + 1 : k];
        pieces.push_back({l[k], w[k], std::atan2(b[1] - a[1], b[0] - a[0])});
      }
      photo_points.insert(photo_points.end(), found[s].points.begin(), found[s].points.end());
    }
    auto cross = cross_of(pieces, width_px);
    if (cross) {
      cross->photo_px = camera ? distort(*camera, {cross->centre_px}).front() : cross->centre_px;
      finding.crosses.push_back(*cross);
    } else {
      PointPx mean{};
      for (const PointPx& p : photo_points) {
        mean.x_px += p.x_px / static_cast<double>(photo_points.size());
        mean.y_px += p.y_px / static_cast<double>(photo_points.size());
      }
      finding.rejected.push_back({mean, cross.error()});
    }
  }
  for (const RejectedBlot& spot : spots_without_strokes(photo, stroke_options, found)) finding.rejected.push_back(spot);
  const auto by_place = [](PointPx a, PointPx b) { return a.y_px != b.y_px ? a.y_px < b.y_px : a.x_px < b.x_px; };
  std::sort(finding.crosses.begin(), finding.crosses.end(),
            [&](const FoundCross& a, const FoundCross& b) { return by_place(a.photo_px, b.photo_px); });
  std::sort(finding.rejected.begin(), finding.rejected.end(),
            [&](const RejectedBlot& a, const RejectedBlot& b) { return by_place(a.photo_px, b.photo_px); });
  return finding;
}

}  // namespace scara::compiler
