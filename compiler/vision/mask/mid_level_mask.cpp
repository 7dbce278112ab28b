// Per-object re-thresholding at the half-contrast level (see mid_level_mask.hpp).
#include "compiler/vision/mask/mid_level_mask.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstdint>
#include <vector>

#include "compiler/vision/mask/disc_morphology.hpp"
#include "compiler/vision/shared/parallel_work.hpp"

namespace scara::compiler::vision {
namespace {

// Median of grey where `where` is set, of |grey - centre| when centre >= 0; -1 if none.
int median_of(const cv::Mat& grey, const cv::Mat& where, int centre = -1) {
  int histogram[256] = {};
  int count = 0;
  for (int y = 0; y < grey.rows; ++y) {
    const std::uint8_t* g = grey.ptr<std::uint8_t>(y);
    const std::uint8_t* w = where.ptr<std::uint8_t>(y);
    for (int x = 0; x < grey.cols; ++x)
      if (w[x]) {
        ++histogram[centre < 0 ? g[x] : std::abs(g[x] - centre)];
        ++count;
      }
  }
  if (count == 0) return -1;
  int seen = 0;
  for (int v = 0; v < 256; ++v)
    if ((seen += histogram[v]) * 2 >= count) return v;
  return 255;
}

// How far a pixel stands out on the crest of a dip towards a level across a bar a few px wide:
// by how many grey levels it is nearer that level than both pixels 2 px away, on the best of the
// four axes (0 when on none), for the pixels at least a quarter of the contrast from the other
// level; -1 for the others. `rows` are the five rows around the pixel's, `x` its column.
class CrestHeight {
 public:
  CrestHeight(double towards, double from)
      : sign_(towards < from ? -1 : 1), floor_(sign_ * (from + 0.25 * (towards - from))) {}
  int operator()(const std::uint8_t* const rows[5], int x) const {
    const int g = sign_ * rows[2][x];
    if (g < floor_) return -1;
    constexpr int kSteps[4][2] = {{2, 0}, {0, 2}, {2, 2}, {2, -2}};
    int best = 0;
    for (const auto& d : kSteps) {
      const int a = sign_ * rows[2 - d[1]][x - d[0]];
      const int b = sign_ * rows[2 + d[1]][x + d[0]];
      best = std::max(best, g - std::max(a, b));
    }
    return best;
  }

 private:
  int sign_;      // grey * sign rises towards the bar's level
  double floor_;  // in grey * sign
};

// The crests of thin parts (towards the object's level) by `margin` and by `strong` grey levels,
// and of thin gaps (towards the ground's) by `margin`; both margins > 0, 2 px in from the edge.
struct Crests {
  cv::Mat spikes, strong_spikes, slots;
};

Crests crests_of(const cv::Mat& grey, double object_level, double ground_level, double margin, double strong) {
  Crests c{cv::Mat::zeros(grey.size(), CV_8U), cv::Mat::zeros(grey.size(), CV_8U), cv::Mat::zeros(grey.size(), CV_8U)};
  const CrestHeight spike(object_level, ground_level), slot(ground_level, object_level);
  const int rows = grey.rows, cols = grey.cols;  // locals: the byte stores could alias the Mats' fields
  for (int y = 2; y + 2 < rows; ++y) {
    const std::uint8_t* around[5] = {grey.ptr<std::uint8_t>(y - 2), grey.ptr<std::uint8_t>(y - 1), grey.ptr<std::uint8_t>(y),
                                     grey.ptr<std::uint8_t>(y + 1), grey.ptr<std::uint8_t>(y + 2)};
    std::uint8_t* spikes = c.spikes.ptr<std::uint8_t>(y);
    std::uint8_t* strong_spikes = c.strong_spikes.ptr<std::uint8_t>(y);
    std::uint8_t* slots = c.slots.ptr<std::uint8_t>(y);
    for (int x = 2; x + 2 < cols; ++x) {
      const int up = spike(around, x), down = slot(around, x);
      if (up >= margin) spikes[x] = 255;
      if (up >= strong) strong_spikes[x] = 255;
      if (down >= margin) slots[x] = 255;
    }
  }
  return c;
}

// Where a bar thinner than the blur dips to within the noise of the mid level, its pixel centres
// fall either side of it and the bar breaks into pieces (a 2 px spike cut off, a 2 px slot
// closed into holes). The crest pixels that join two pieces of `pieces` are given to them.
void join_pieces_along_crests(cv::Mat& pieces, const cv::Mat& crests) {
  cv::Mat piece_labels, crest_labels;
  const int crest_count = cv::connectedComponents(crests, crest_labels, 8, CV_32S);
  if (crest_count == 1) return;  // no crest
  cv::connectedComponents(pieces, piece_labels, 8, CV_32S);
  std::vector<int> first(static_cast<std::size_t>(crest_count), 0);
  std::vector<bool> joins(static_cast<std::size_t>(crest_count), false);
  bool any = false;
  for (int y = 0; y < pieces.rows; ++y) {
    const int* cl = crest_labels.ptr<int>(y);
    const int* pl = piece_labels.ptr<int>(y);
    for (int x = 0; x < pieces.cols; ++x) {
      const int c = cl[x], p = pl[x];
      if (c == 0 || p == 0) continue;
      int& f = first[static_cast<std::size_t>(c)];
      if (f == 0) f = p;
      else if (f != p) any = joins[static_cast<std::size_t>(c)] = true;
    }
  }
  if (!any) return;
  for (int y = 0; y < pieces.rows; ++y) {
    const int* cl = crest_labels.ptr<int>(y);
    std::uint8_t* out = pieces.ptr<std::uint8_t>(y);
    for (int x = 0; x < pieces.cols; ++x)
      if (joins[static_cast<std::size_t>(cl[x])]) out[x] = 255;
  }
}

// The contours trace parts 8-connected and gaps 4-connected: a gap whose crest steps diagonally
// would be closed where it steps. The pixel across each such step nearer the gap's level joins
// it, unless it lies on a part's crest (`keep`: where a thin part's crest dips, it is a crest of
// the gap's level along the part; a pixel beside a gap stepping diagonally is a weak crest of the
// part's level along the gap, kept out by a stronger margin).
void open_diagonal_steps(cv::Mat& gap, const cv::Mat& crests, const cv::Mat& keep, const cv::Mat& grey, bool gap_is_dark) {
  auto nearer = [&](cv::Point a, cv::Point b) {
    return (grey.at<std::uint8_t>(a) < grey.at<std::uint8_t>(b)) == gap_is_dark ? a : b;
  };
  for (int y = 0; y + 1 < gap.rows; ++y)
    for (int x = 0; x + 1 < gap.cols; ++x)
      for (const int dx : {1, -1}) {
        const cv::Point p(x, y), q(x + dx, y + 1), across1(x + dx, y), across2(x, y + 1);
        if (q.x < 0 || q.x >= gap.cols || !gap.at<std::uint8_t>(p) || !gap.at<std::uint8_t>(q)) continue;
        if (!crests.at<std::uint8_t>(p) && !crests.at<std::uint8_t>(q)) continue;
        if (gap.at<std::uint8_t>(across1) || gap.at<std::uint8_t>(across2)) continue;
        const cv::Point opened = nearer(across1, across2);
        if (!keep.at<std::uint8_t>(opened)) gap.at<std::uint8_t>(opened) = 255;
      }
}

}  // namespace

bool ObjectLevels::stands_out() const {
  return object_level >= 0 && ground_level >= 0 && contrast() >= std::max(8.0, 5 * ground_noise);
}

ObjectLevels object_levels(const cv::Mat& whole_grey, const cv::Mat& whole_object) {
  // What is read lies within 8 px of the object: the work stays in its box and 9 px around.
  cv::Rect room = cv::boundingRect(whole_object);
  if (room.empty()) room = cv::Rect(0, 0, whole_object.cols, whole_object.rows);
  room = cv::Rect(room.x - 9, room.y - 9, room.width + 18, room.height + 18) & cv::Rect(0, 0, whole_object.cols, whole_object.rows);
  const cv::Mat grey = whole_grey(room), object = whole_object(room);
  cv::Mat inner = eroded_by_disc(object, 3);
  if (cv::countNonZero(inner) == 0) inner = object;
  const cv::Mat near = dilated_by_disc(object, 4), far = dilated_by_disc(object, 8);
  const cv::Mat ring = far & ~near;
  ObjectLevels levels;
  levels.object_level = median_of(grey, inner);
  levels.ground_level = median_of(grey, ring);
  if (levels.ground_level >= 0) levels.ground_noise = 1.4826 * median_of(grey, ring, levels.ground_level);
  return levels;
}

namespace {

// One object moved to its mid level: its area of the photo, its pixels before and after.
struct Regrown {
  cv::Rect around;
  cv::Mat object, grown;  //!< over `around`; `grown` empty when the object stays as it is
};

Regrown regrown(const cv::Mat& labels, const cv::Mat& grey, int label, cv::Rect box, bool dark, int reach_px) {
  const int margin = reach_px + 9;  // the ground ring reaches 8 px out, the blur/dilation 1 more
  Regrown r;
  r.around = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin) &
             cv::Rect(0, 0, labels.cols, labels.rows);
  r.object = labels(r.around) == label;
  const cv::Mat& object = r.object;
  const cv::Mat g = grey(r.around);
  const ObjectLevels levels = object_levels(g, object);
  if (!levels.stands_out()) return r;  // e.g. a blob of background texture: left as it is
  const double mid = (levels.object_level + levels.ground_level) / 2.0;
  cv::Mat side;  // pixels on the object's side of the mid level
  cv::threshold(g, side, mid, 255, dark ? cv::THRESH_BINARY_INV : cv::THRESH_BINARY);
  // Thin parts and gaps whose pixel centres straddle the mid level, joined up again.
  const double crest_margin = std::max(8.0, 3 * levels.ground_noise);
  const double strong = std::max(crest_margin, 0.15 * levels.contrast());  // across a thin part, not along a gap
  const Crests crests = crests_of(g, levels.object_level, levels.ground_level, crest_margin, strong);
  cv::Mat ground_side = ~side;
  join_pieces_along_crests(ground_side, crests.slots);
  open_diagonal_steps(ground_side, crests.slots, crests.strong_spikes, g, levels.ground_level < levels.object_level);
  side = ~ground_side;
  join_pieces_along_crests(side, crests.spikes);
  side &= dilated_by_disc(object, reach_px);
  // Keep what is connected to the object's own pixels on that side, at most so many steps away.
  cv::Mat grown = grown_within(side & object, side, 4 * reach_px + 4 * std::max(box.width, box.height));
  if (cv::countNonZero(grown) > 0) r.grown = std::move(grown);
  return r;
}

}  // namespace

cv::Mat mid_level_mask(const cv::Mat& mask, const cv::Mat& grey, bool dark, int reach_px, MidLevelStats& stats) {
  constexpr int kMinPixels = 16;
  cv::Mat labels, boxes, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, boxes, centroids, 8, CV_32S);
  std::vector<int> measured;
  for (int label = 1; label < count; ++label)
    if (boxes.at<int>(label, cv::CC_STAT_AREA) >= kMinPixels) measured.push_back(label);
  // Each object reads only the first mask and the photo: on all cores, then written in label order.
  std::vector<Regrown> objects(measured.size());
  for_each_index(measured.size(), [&](std::size_t i) {
    const int label = measured[i];
    const cv::Rect box(boxes.at<int>(label, cv::CC_STAT_LEFT), boxes.at<int>(label, cv::CC_STAT_TOP),
                       boxes.at<int>(label, cv::CC_STAT_WIDTH), boxes.at<int>(label, cv::CC_STAT_HEIGHT));
    objects[i] = regrown(labels, grey, label, box, dark, reach_px);
  });
  cv::Mat out = mask.clone();
  for (const Regrown& r : objects) {
    if (r.grown.empty()) continue;
    ++stats.objects;
    stats.pixels_added += cv::countNonZero(r.grown & ~r.object);
    stats.pixels_removed += cv::countNonZero(r.object & ~r.grown);
    cv::Mat target = out(r.around);
    target.setTo(0, r.object);
    target.setTo(255, r.grown);
  }
  return out;
}

}  // namespace scara::compiler::vision
