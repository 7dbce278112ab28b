// The outline's photo against the photo (see outline_vs_photo.hpp): the outline's coverage of
// each pixel, blurred with the ring's σ, between planes fitted to the object's and the ground's
// levels; regions of the difference over half the contrast that touch the outline.
#include "compiler/vision/checks/outline_vs_photo.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "compiler/vision/mask/mid_level_mask.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"

namespace scara::compiler::vision {
namespace {

constexpr int kMarginPx = 16;     // around the box: as far as the mid-level mask reaches
constexpr int kMinPiecePx = 16;   // smaller pieces of the mask are no neighbouring object
constexpr int kScale = 4;         // coverage drawn at a quarter pixel
constexpr int kPhotoBorderPx = 2; // the photo's outermost pixels are not compared
constexpr double kMinAreaPx2 = 4;   // a feature 2 px wide and 2 px long (the summed difference is its area)

// The outline's coverage of each pixel of `area` (0..1): rings filled at a quarter pixel
// (outer ring filled, holes cleared), averaged over each pixel.
cv::Mat coverage(const std::vector<std::vector<PointPx>>& rings_px, cv::Rect area) {
  constexpr int kShift = 4;  // fillPoly's fixed-point bits
  cv::Mat fine(area.height * kScale, area.width * kScale, CV_8U, cv::Scalar(0));
  for (std::size_t r = 0; r < rings_px.size(); ++r) {
    std::vector<cv::Point> points;
    for (const PointPx& p : rings_px[r])  // pixel centres at integers, a fine pixel's centre at +0.5
      points.emplace_back(cvRound(((p.x_px - area.x + 0.5) * kScale - 0.5) * (1 << kShift)),
                          cvRound(((p.y_px - area.y + 0.5) * kScale - 0.5) * (1 << kShift)));
    const cv::Point* first = points.data();
    const int count = static_cast<int>(points.size());
    cv::fillPoly(fine, &first, &count, 1, cv::Scalar(r == 0 ? 255 : 0), cv::LINE_8, kShift);
  }
  cv::Mat coarse;
  cv::resize(fine, coarse, area.size(), 0, 0, cv::INTER_AREA);
  coarse.convertTo(coarse, CV_32F, 1.0 / 255);
  return coarse;
}

// A plane a + b x + c y fitted to grey where `where` is set, refitted once without the pixels
// over 3 noise σ from the first (a missed feature's pixels among the ground's); empty when
// under 12 pixels.
cv::Mat plane(const cv::Mat& grey, const cv::Mat& where, double noise) {
  const double limit = 3 * std::max(noise, 1.0);
  cv::Vec3d fit;
  for (int pass = 0; pass < 2; ++pass) {
    // The normal equations' sums: integers, so summed exactly in any order.
    std::int64_t n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, sg = 0, sxg = 0, syg = 0;
    for (int y = 0; y < grey.rows; ++y) {
      const std::uint8_t* use = where.ptr<std::uint8_t>(y);
      const std::uint8_t* level = grey.ptr<std::uint8_t>(y);
      for (int x = 0; x < grey.cols; ++x) {
        if (!use[x] || (pass == 1 && std::abs(level[x] - (fit[0] + fit[1] * x + fit[2] * y)) > limit)) continue;
        ++n;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
        sg += level[x];
        sxg += x * level[x];
        syg += y * level[x];
      }
    }
    if (n < 12) return {};
    const auto d = [](std::int64_t v) { return static_cast<double>(v); };
    const cv::Matx33d normal(d(n), d(sx), d(sy), d(sx), d(sxx), d(sxy), d(sy), d(sxy), d(syy));
    cv::solve(normal, cv::Vec3d(d(sg), d(sxg), d(syg)), fit, cv::DECOMP_SVD);
  }
  return cv::Mat(fit, true);
}

double at(const cv::Mat& fit, int x, int y, double fallback) {
  return fit.empty() ? fallback : fit.at<double>(0) + fit.at<double>(1) * x + fit.at<double>(2) * y;
}

}  // namespace

std::vector<MissedFeature> missed_features(const cv::Mat& grey, const cv::Mat& mask, cv::Point inside_px, cv::Rect box,
                                           const std::vector<std::vector<PointPx>>& rings_px, double blur_sigma_px) {
  std::vector<MissedFeature> missed;
  const cv::Rect photo(0, 0, grey.cols, grey.rows);
  // An object the photo's border cuts is skipped, or kept with a note that says so.
  const bool at_border = box.x <= 0 || box.y <= 0 || box.br().x >= photo.width || box.br().y >= photo.height;
  if (blur_sigma_px <= 0 || rings_px.empty() || rings_px[0].size() < 3 || at_border) return missed;
  const cv::Rect area =
      cv::Rect(box.x - kMarginPx, box.y - kMarginPx, box.width + 2 * kMarginPx, box.height + 2 * kMarginPx) & photo;
  const cv::Mat g = grey(area);
  cv::Mat labels;
  const auto pieces = static_cast<std::size_t>(cv::connectedComponents(mask(area), labels, 8, CV_32S));
  const int own = labels.at<int>(inside_px - area.tl());
  if (own == 0) return missed;
  std::vector<int> piece_px(pieces, 0);
  for (int y = 0; y < area.height; ++y) {
    const int* label = labels.ptr<int>(y);
    for (int x = 0; x < area.width; ++x) ++piece_px[static_cast<std::size_t>(label[x])];
  }
  std::vector<std::uint8_t> other_piece(pieces, 0);
  bool any_other = false;
  for (std::size_t label = 1; label < pieces; ++label)
    if (static_cast<int>(label) != own && piece_px[label] >= kMinPiecePx) {
      other_piece[label] = 255;
      any_other = true;
    }
  cv::Mat object(area.size(), CV_8U), others(area.size(), CV_8U);
  for (int y = 0; y < area.height; ++y) {
    const int* label = labels.ptr<int>(y);
    std::uint8_t* o = object.ptr<std::uint8_t>(y);
    std::uint8_t* n = others.ptr<std::uint8_t>(y);
    for (int x = 0; x < area.width; ++x) {
      o[x] = label[x] == own ? 255 : 0;
      n[x] = other_piece[static_cast<std::size_t>(label[x])];
    }
  }
  const ObjectLevels levels = object_levels(g, object);
  if (!levels.stands_out()) return missed;

  // The prediction: coverage blurred by the ring's σ less the pixel's box (coverage has it).
  const cv::Mat cover = coverage(rings_px, area);
  cv::Mat blurred;
  const double sigma = std::sqrt(std::max(blur_sigma_px * blur_sigma_px - 1.0 / 12, 0.09));
  cv::GaussianBlur(cover, blurred, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  // Compared only where this object is nearer than any other (everywhere when there is none, as
  // long as the object leaves some of the area: a distance transform without a zero pixel gives
  // every pixel the same huge distance).
  const cv::Mat own_side = (cover > 0.5f) | object;
  cv::Mat nearer;
  if (any_other) {
    cv::Mat to_own, to_others;
    cv::distanceTransform(~own_side, to_own, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    cv::distanceTransform(~others, to_others, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    nearer = (to_own < to_others) & ~others;
  } else {
    nearer = cv::Mat(area.size(), CV_8U, cv::Scalar(static_cast<std::size_t>(cv::countNonZero(own_side)) < own_side.total() ? 255 : 0));
  }
  const cv::Mat ground_where = (blurred < 0.01f) & nearer;
  const cv::Mat object_where = (blurred > 0.99f) & nearer;
  const cv::Mat ground_fit = plane(g, ground_where, levels.ground_noise);
  const cv::Mat object_fit = plane(g, object_where, levels.ground_noise);
  // The outline's own pixels (partly covered), grown by a pixel: a missed feature touches them.
  cv::Mat edge = (cover > 0.02f) & (cover < 0.98f);
  cv::dilate(edge, edge, cv::Mat());

  // Difference in units of the contrast, positive where the photo is nearer the object's level.
  cv::Mat difference(area.size(), CV_32F, cv::Scalar(0));
  for (int y = 0; y < area.height; ++y) {
    const int py = y + area.y;
    if (py < kPhotoBorderPx || py >= grey.rows - kPhotoBorderPx) continue;
    const std::uint8_t* compared = nearer.ptr<std::uint8_t>(y);
    const std::uint8_t* photo_level = g.ptr<std::uint8_t>(y);
    const float* share = blurred.ptr<float>(y);
    float* out = difference.ptr<float>(y);
    for (int x = 0; x < area.width; ++x) {
      const int px = x + area.x;
      if (!compared[x] || px < kPhotoBorderPx || px >= grey.cols - kPhotoBorderPx) continue;
      const double ground = at(ground_fit, x, y, levels.ground_level);
      const double level = at(object_fit, x, y, levels.object_level);
      const double contrast = level - ground;
      if (std::abs(contrast) < 0.5 * levels.contrast()) continue;  // planes gone astray far from their pixels
      const double predicted = ground + contrast * share[x];
      out[x] = static_cast<float>((photo_level[x] - predicted) / contrast);
    }
  }
  // An outline a pixel off a straight edge (the least the pixel grid shows) leaves a difference
  // Φ((x + 1)/σ) − Φ(x/σ) whose sampled peak (a pixel centre up to half a pixel from it) is at
  // least Φ(1/σ) − ½; a spike 2 px wide (the narrowest the refinement rebuilds) that the outline
  // lacks leaves at least Φ(1.5/σ) − Φ(−0.5/σ). A region's pixels lie over half the first and
  // over three noise σ off the prediction (noise alone makes none: about 1 pixel in 740). Ground
  // inside the outline is a feature when it reaches the first (a slot closed, an outline that
  // swells over a bend), the part outside when it reaches the second (a soft shadow, on a sharp
  // photo, does not). Either not past the other level by over a quarter of the contrast and
  // three noise σ (another material: a pencil's bare wood, lighter than its ground).
  const double noise = 3 * levels.ground_noise / levels.contrast();
  const double pixel_off = normal_cdf(1 / blur_sigma_px) - 0.5;
  const double spike = normal_cdf(1.5 / blur_sigma_px) - normal_cdf(-0.5 / blur_sigma_px);
  const double least = std::max(pixel_off / 2, noise), beyond = 1.25 + noise;
  // Each sign's regions: their summed difference, farthest pixel, box, contact.
  struct Region {
    MissedFeature feature;
    double farthest = 0;
    cv::Rect box;
    bool touches = false;
  };
  cv::Mat regions[2];
  std::vector<Region> found[2];
  for (const int side : {0, 1}) {
    const cv::Mat off = side == 0 ? difference > least : difference < -least;
    const int count = cv::connectedComponents(off, regions[side], 8, CV_32S);
    found[side].resize(static_cast<std::size_t>(count));
    for (int y = 0; y < area.height; ++y) {
      const int* label = regions[side].ptr<int>(y);
      const float* value = difference.ptr<float>(y);
      const std::uint8_t* at_edge = edge.ptr<std::uint8_t>(y);
      for (int x = 0; x < area.width; ++x) {
        if (label[x] == 0) continue;
        Region& f = found[side][static_cast<std::size_t>(label[x])];
        const double d = std::abs(value[x]);
        f.feature.area_px2 += d;
        if (d > f.farthest) {
          f.farthest = d;
          f.feature.where_px = {static_cast<double>(x + area.x), static_cast<double>(y + area.y)};
        }
        f.box = f.box.empty() ? cv::Rect(x, y, 1, 1) : f.box | cv::Rect(x, y, 1, 1);
        f.touches = f.touches || at_edge[x];
      }
    }
  }
  // An edge that a highlight or a shadow moved leaves both signs side by side, of like size,
  // within the blur's reach 2σ + 1 px; a feature gained or lost leaves the other sign under half
  // its own there.
  const int pair_px = static_cast<int>(std::ceil(2 * blur_sigma_px + 1));
  const cv::Mat reach = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * pair_px + 1, 2 * pair_px + 1));
  const cv::Rect whole(0, 0, area.width, area.height);
  for (const int side : {0, 1}) {
    const bool object_side = side == 0;
    for (std::size_t r = 1; r < found[side].size(); ++r) {
      Region& f = found[side][r];
      f.feature.object_side = object_side;
      const double needed = object_side ? spike : pixel_off;
      if (!f.touches || f.feature.area_px2 < kMinAreaPx2 || f.farthest < needed || f.farthest > beyond) continue;
      // Width and other sign only for a region the tests above keep, each over its box: the
      // pixel nearest a region's pixel outside it is in no other region (that one would touch
      // it) and lies within a pixel of the box; the other sign is read within the reach.
      const cv::Rect near = cv::Rect(f.box.x - 1, f.box.y - 1, f.box.width + 2, f.box.height + 2) & whole;
      const cv::Mat own_pixels = regions[side](near) == static_cast<int>(r);
      cv::Mat inscribed;
      cv::distanceTransform(own_pixels, inscribed, cv::DIST_L2, cv::DIST_MASK_PRECISE);
      double half_width = 0;
      cv::minMaxLoc(inscribed, nullptr, &half_width);
      // Thin: half as wide as the widest thin feature (4 px) and the blur's reach 2σ either side;
      // wider regions are a level the threshold stage speaks for (a shadow, a lighter area).
      if (half_width > 2 + 2 * blur_sigma_px) continue;
      const cv::Rect within = cv::Rect(f.box.x - pair_px, f.box.y - pair_px, f.box.width + 2 * pair_px,
                                       f.box.height + 2 * pair_px) & whole;
      cv::Mat other_sign, opposite;
      cv::max(side == 0 ? -difference(within) : difference(within), 0, other_sign);
      cv::dilate(other_sign, opposite, reach);
      double other = 0;
      cv::minMaxLoc(opposite, nullptr, &other, nullptr, nullptr, regions[side](within) == static_cast<int>(r));
      if (other < f.farthest / 2) missed.push_back(f.feature);
    }
  }
  return missed;
}

}  // namespace scara::compiler::vision
