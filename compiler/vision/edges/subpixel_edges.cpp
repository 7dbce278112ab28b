// Sub-pixel edge location by the half-contrast iso-line.
//
// Contract: for a straight edge blurred by a symmetric point-spread function, the grey
// level at the true edge is the mean of the two plateau levels, whatever the blur; so the
// midpoint crossing along the edge normal is an unbiased edge estimate (the pixel-centre
// trace of findContours lies about 0.5 px inside). Levels are taken locally (2-3 px either
// side), which also cancels slowly varying lighting. Stages: outward normal from the
// gradient of the Gaussian-blurred mask (over each object's bounding box only); grey
// profile sampled bicubically every 0.1 px over ±5 px; the crossing nearest to the expected
// 0.5 px (edge_crossing.hpp: half level, then the balance of areas), then again with the
// levels re-centred on that crossing; across a part or gap thinner than the blur, where those
// levels are not its plateaus, the edge of the bar that has the dip's area and centroid
// (thin_bar_edge); spikes and slots standing on a straight edge (hairpins of the mask) rebuilt
// as the rectangle of a blurred-bar model fitted to the photo (spikes_and_slots.hpp); loops cut;
// corners rebuilt (corner_sharpening).
// Corners are rounded by the blur itself (by ~0.77 σ on a 90° corner); see harris_outline.
#include "compiler/vision/edges/subpixel_edges.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <vector>

#include "compiler/vision/edges/edge_crossing.hpp"
#include "compiler/vision/mask/mid_level_mask.hpp"
#include "compiler/vision/shared/parallel_work.hpp"
#include "compiler/vision/edges/spikes_and_slots.hpp"

namespace scara::compiler::vision {
namespace {

// Keys' cubic convolution kernel (a = -0.5) at offset t.
double cubic_weight(double t) {
  t = std::abs(t);
  if (t < 1) return (1.5 * t - 2.5) * t * t + 1;
  if (t < 2) return ((-0.5 * t + 2.5) * t - 4) * t + 2;
  return 0;
}

// Bicubic interpolation (Keys 1981) of an 8-bit image, clamped at its border: on a steep
// edge (σ under 1 px) bilinear interpolation moves the half-level crossing by up to ~0.03 px
// with the edge's phase against the pixel grid, which along a nearly axis-parallel edge does
// not average out and tilts its fitted line.
float bicubic(const cv::Mat& m, double x, double y) {
  x = std::clamp(x, 0.0, static_cast<double>(m.cols - 1));
  y = std::clamp(y, 0.0, static_cast<double>(m.rows - 1));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const double fx = x - x0, fy = y - y0;
  double wx[4], wy[4];
  int cols[4];
  for (int k = 0; k < 4; ++k) {
    wx[k] = cubic_weight(fx - (k - 1));
    wy[k] = cubic_weight(fy - (k - 1));
    cols[k] = std::clamp(x0 + k - 1, 0, m.cols - 1);
  }
  double sum = 0;
  for (int j = 0; j < 4; ++j) {
    const std::uint8_t* row = m.ptr<std::uint8_t>(std::clamp(y0 + j - 1, 0, m.rows - 1));
    sum += wy[j] * (wx[0] * row[cols[0]] + wx[1] * row[cols[1]] + wx[2] * row[cols[2]] + wx[3] * row[cols[3]]);
  }
  return static_cast<float>(sum);
}

double cross(PointPx o, PointPx a, PointPx b) {
  return (a.x_px - o.x_px) * (b.y_px - o.y_px) - (a.y_px - o.y_px) * (b.x_px - o.x_px);
}

bool proper_or_touching(PointPx a, PointPx b, PointPx c, PointPx d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) && ((d3 > 0) != (d4 > 0) || d3 == 0 || d4 == 0) &&
         std::max(a.x_px, b.x_px) >= std::min(c.x_px, d.x_px) && std::max(c.x_px, d.x_px) >= std::min(a.x_px, b.x_px) &&
         std::max(a.y_px, b.y_px) >= std::min(c.y_px, d.y_px) && std::max(c.y_px, d.y_px) >= std::min(a.y_px, b.y_px);
}

}  // namespace

EdgeField edge_field(const cv::Mat& grey, const cv::Mat& mask, cv::Rect region) {
  constexpr double kSigma = 2.0;
  const int ksize = cvRound(kSigma * 4 * 2 + 1) | 1;  // OpenCV's choice for CV_32F at this σ
  const int margin = ksize / 2 + 1;                   // blur radius + the Sobel's 1 px
  const cv::Rect image(0, 0, mask.cols, mask.rows);
  region &= image;
  // The mask around the region: where the margin is cut by the photo's border, the blur and
  // the Sobel reflect there, as on the whole photo; elsewhere they only read real mask pixels.
  const cv::Rect around =
      cv::Rect(region.x - margin, region.y - margin, region.width + 2 * margin, region.height + 2 * margin) & image;
  EdgeField f;
  f.grey = grey;
  f.origin = around.tl();
  cv::Mat soft;
  mask(around).convertTo(soft, CV_32F, 1.0 / 255.0);
  cv::GaussianBlur(soft, soft, cv::Size(ksize, ksize), kSigma);
  cv::Sobel(soft, f.outward_x, CV_32F, 1, 0, 3, -1.0);
  cv::Sobel(soft, f.outward_y, CV_32F, 0, 1, 3, -1.0);
  constexpr int kLevelRoom = 9;  // object_levels' ground ring reaches 8 px out
  const cv::Rect room = cv::Rect(region.x - kLevelRoom, region.y - kLevelRoom, region.width + 2 * kLevelRoom,
                                 region.height + 2 * kLevelRoom) & image;
  const ObjectLevels levels = object_levels(grey(room), mask(room) != 0);
  f.object_level = levels.object_level;
  f.ground_level = levels.ground_level;
  return f;
}

RingPx remove_loops(RingPx ring, int& loops_removed) {
  auto& p = ring.points;
  bool changed = true;
  while (changed && p.size() > 3) {
    changed = false;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n && !changed; ++i) {
      // Loops from refinement are short: look a limited distance ahead.
      for (std::size_t step = 2; step < std::min<std::size_t>(n - 1, 40) && !changed; ++step) {
        const std::size_t j = (i + step) % n;
        if ((j + 1) % n == i) continue;
        if (!proper_or_touching(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) continue;
        // Edges i and j cross: drop the vertices i+1 .. j (the loop between them).
        std::vector<PointPx> kept;
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t offset = (k + n - i) % n;  // position after i
          if (offset >= 1 && offset <= step) continue;
          kept.push_back(p[k]);
        }
        if (kept.size() < 3) return ring;
        p = std::move(kept);
        ++loops_removed;
        changed = true;
      }
    }
  }
  return ring;
}

namespace {

// The σ of a Gaussian-blurred step that puts `share` of its contrast within ±0.5 px of the edge.
double sigma_of_share(double share) {
  if (share >= 0.9999) return 0.05;
  double lo = 0.05, hi = 10;  // share = erf(0.5 / (σ √2)) falls with σ
  for (int i = 0; i < 40; ++i) {
    const double mid = (lo + hi) / 2;
    (std::erf(0.5 / (mid * std::numbers::sqrt2)) > share ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

// A part (or a gap) thinner than the blur never reaches its full level, so the levels 2-3 px
// either side of its edge are not the two plateaus. Its width does not need them: across a bar
// of width w the blurred dip's area is w times the full contrast, whatever the blur, and the
// bar's centre is the dip's centroid. On the profile `level` (inward to outward, samples at
// first + i step), the dip towards bar_level (the object's for a thin part, inward of the
// point; the ground's for a gap, outward), against its surround read where the profile ends;
// the near edge's offset, or nothing when the dip is not a bar under max_width_px within it.
std::optional<double> thin_bar_edge(const float* level, int samples, double first, double step, double bar_level,
                                    bool inward, double max_width_px) {
  auto at = [&](int i) { return first + i * step; };
  const int zero = static_cast<int>(std::lround(-first / step));
  const int reach = static_cast<int>(4 / step);
  const int from = inward ? std::max(0, zero - reach) : zero;
  const int to = inward ? zero : std::min(samples - 1, zero + reach);
  const double surround = 0.5 * (level[0] + level[samples - 1]);
  const double contrast = bar_level - surround;
  if (std::abs(contrast) < 8) return std::nullopt;
  auto depth = [&](int i) { return (level[i] - surround) / contrast; };  // 1 at the bar's full level
  int deepest = from;
  for (int i = from; i <= to; ++i)
    if (depth(i) > depth(deepest)) deepest = i;
  // A bar whose blurred dip reaches under 3/4 of its full level has its end's half level
  // σ Φ⁻¹(1 - 1/(2 · depth)) > 0.43 σ short of the end (the blur is separable along and across
  // it), where the iso-line cuts it without a trace in the mask: left to the usual rule, which
  // drops such points, so the cut is reported (outline_vs_mask.hpp).
  if (depth(deepest) < 0.75) return std::nullopt;
  constexpr double kEnd = 0.03;
  int lo = deepest, hi = deepest;
  while (lo > 0 && depth(lo - 1) > kEnd) --lo;
  while (hi + 1 < samples && depth(hi + 1) > kEnd) ++hi;
  if (lo == 0 || hi == samples - 1) return std::nullopt;  // not a bar within the profile
  double area = 0, moment = 0;
  for (int i = lo; i <= hi; ++i) {
    const double d = std::max(0.0, depth(i));
    area += d * step;
    moment += d * step * at(i);
  }
  if (area <= 0 || area > max_width_px) return std::nullopt;
  const double centre = moment / area;
  return inward ? centre + area / 2 : centre - area / 2;
}

// The bar of a hairpin of the mask, fitted to the photo (spikes_and_slots.hpp), if it is one.
std::optional<BlurredBar> thin_bar(const EdgeField& f, const std::vector<cv::Point>& contour, const Hairpin& h,
                                   double sigma_px, double max_width_px, double min_contrast) {
  // A spike when the grey between the hairpin's sides is nearer the object's level than the
  // ground's (the outward directions cannot tell on a spike one pixel wide in the mask).
  const std::size_t n = contour.size();
  double between = 0;
  int count = 0;
  for (std::size_t k = h.reach / 3; k <= 2 * h.reach / 3; ++k, ++count) {
    const cv::Point& a = contour[(h.apex + k) % n];
    const cv::Point& b = contour[(h.apex + n - k) % n];
    between += bicubic(f.grey, 0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
  }
  const bool spike = std::abs(between / count - f.object_level) < std::abs(between / count - f.ground_level);
  const BlurredBar guess = guess_bar(contour, h, spike, f.object_level, f.ground_level);
  for (const int flush_side : {0, -1, 1}) {  // standing on an edge, or else flush with one of its sides
    BlurredBar g = guess;
    g.sigma_px = sigma_px;
    g.flush_side = flush_side;
    const auto bar = fit_blurred_bar(f.grey, g, f.budget);
    if (bar && fits_a_bar(*bar, g, max_width_px, min_contrast)) return bar;
  }
  return std::nullopt;
}

}  // namespace

RefinedRing refine_ring(const EdgeField& f, const std::vector<cv::Point>& contour, RefineStats& stats) {
  constexpr double kReach = 5.0;
  constexpr double kStep = 0.1;
  constexpr int kSamples = static_cast<int>(2 * kReach / kStep) + 1;
  RingPx ring;
  ring.points.reserve(contour.size());
  std::vector<std::size_t> contour_index;  // of each ring point
  contour_index.reserve(contour.size());
  std::vector<double> shares;  // of the contrast within ±0.5 px of each crossing
  shares.reserve(contour.size());
  float profile[kSamples];
  auto index_of = [&](double s) { return std::clamp(static_cast<int>(std::lround((s + kReach) / kStep)), 0, kSamples - 1); };
  const EdgeProfile along{profile, kSamples, -kReach, kStep};
  constexpr double kMinContrast = 8;  // grey levels
  constexpr double kThinShare = 0.25;  // local level this far from its plateau: a thin part or gap
  constexpr double kThinWidthPx = 4.5;  // wider parts reach their level 2-3 px inside at σ <= 1.2
  // The contour's own normal, turned to the side the outward directions mostly point to: on a
  // part one pixel wide the contour passes each pixel once per side, while the blurred mask
  // gives that pixel one direction.
  const std::size_t count = contour.size();
  auto across = [&](std::size_t i) {
    const cv::Point& a = contour[(i + count - 1) % count];
    const cv::Point& b = contour[(i + 1) % count];
    return cv::Point2d(b.y - a.y, -(b.x - a.x));
  };
  auto outward_at = [&](const cv::Point& c) {
    return cv::Point2d(f.outward_x.at<float>(c.y - f.origin.y, c.x - f.origin.x),
                       f.outward_y.at<float>(c.y - f.origin.y, c.x - f.origin.x));
  };
  double vote = 0;
  for (std::size_t i = 0; i < count; ++i) vote += across(i).dot(outward_at(contour[i]));
  const double side = vote < 0 ? -1.0 : 1.0;
  for (std::size_t i = 0; i < count; ++i) {
    const cv::Point& c = contour[i];
    double nx = outward_at(c).x, ny = outward_at(c).y;
    const cv::Point2d own = side * across(i);
    if (nx * own.x + ny * own.y < 0) {  // this pass is on the pixel's other side
      nx = own.x;
      ny = own.y;
    }
    const double norm = std::hypot(nx, ny);
    if (norm < 1e-6) {
      ring.points.push_back({static_cast<double>(c.x), static_cast<double>(c.y)});
      contour_index.push_back(i);
      continue;
    }
    nx /= norm;
    ny /= norm;
    for (int i = 0; i < kSamples; ++i) {
      const double s = -kReach + i * kStep;
      profile[i] = bicubic(f.grey, c.x + s * nx, c.y + s * ny);
    }
    // Pass 1 around the pixel centre; pass 2 re-centred on the first estimate, so a mask
    // boundary that sits off the edge (tight fixed thresholds) does not bias the levels.
    std::optional<EdgeCrossing> s = edge_crossing(along, 0.0, 0.5, kMinContrast);
    if (s) {
      const double first = std::clamp(s->s_px, -2.0, 2.0);
      if (auto second = edge_crossing(along, first, first, kMinContrast)) s = second;
    }
    // A part or gap thinner than the blur: the local levels are not its plateaus.
    if (f.object_level >= 0 && f.ground_level >= 0 && std::abs(f.ground_level - f.object_level) >= kMinContrast) {
      const double centre = s ? std::clamp(s->s_px, -2.0, 2.0) : 0.0;
      const double inside = along.mean(centre - 3, centre - 2), outside = along.mean(centre + 2, centre + 3);
      const double full = f.ground_level - f.object_level;
      // Thin: the local level is off its plateau, and the profile's far end is back on the
      // other side of the mid level (the bar's other edge lies within it).
      auto share = [&](double level) { return (level - f.object_level) / full; };  // 0 object, 1 ground
      const bool thin_part = share(inside) > kThinShare && share(profile[0]) > 0.5;
      const bool thin_gap = 1 - share(outside) > kThinShare && share(profile[kSamples - 1]) < 0.5;
      if (thin_part != thin_gap)
        if (const auto e = thin_bar_edge(profile, kSamples, -kReach, kStep, thin_part ? f.object_level : f.ground_level,
                                         thin_part, kThinWidthPx))
          s = EdgeCrossing{*e, full};
    }
    if (!s) {
      // No edge across this point (e.g. a notch of mask noise inside the part): drop it.
      ++stats.low_contrast;
      continue;
    }
    const double best_s = std::clamp(s->s_px, -2.5, 2.5);
    ring.points.push_back({c.x + best_s * nx, c.y + best_s * ny});
    contour_index.push_back(i);
    const double rise = profile[index_of(best_s + 0.5)] - profile[index_of(best_s - 0.5)];
    shares.push_back(std::clamp(rise / s->contrast, 0.0, 1.0));
  }
  if (ring.points.size() < 3) {
    ring.points.clear();
    for (const cv::Point& c : contour) ring.points.push_back({static_cast<double>(c.x), static_cast<double>(c.y)});
    ++stats.unrefined_rings;
    return {ring, 0};
  }
  std::nth_element(shares.begin(), shares.begin() + static_cast<std::ptrdiff_t>(shares.size() / 2), shares.end());
  const double blur_sigma_px = sigma_of_share(shares[shares.size() / 2]);
  if (f.object_level >= 0 && f.ground_level >= 0 && std::abs(f.ground_level - f.object_level) >= kMinContrast) {
    const std::vector<Hairpin> hairpins = find_hairpins(contour, kThinWidthPx + 2);
    std::vector<std::optional<BlurredBar>> bars(hairpins.size());
    for_each_index(hairpins.size(), [&](std::size_t k) {
      bars[k] = thin_bar(f, contour, hairpins[k], blur_sigma_px, kThinWidthPx + 1.5, kMinContrast);
    });
    for (std::size_t k = 0; k < hairpins.size(); ++k)
      if (bars[k]) replace_bar_outline(ring, contour_index, contour.size(), hairpins[k], *bars[k]);
  }
  // Drop points that landed on their predecessor.
  RingPx clean;
  for (const PointPx& p : ring.points)
    if (clean.points.empty() || distance_px(p, clean.points.back()) > 0.02)
      clean.points.push_back(p);
  while (clean.points.size() > 3 && distance_px(clean.points.front(), clean.points.back()) <= 0.02)
    clean.points.pop_back();
  return {remove_loops(std::move(clean), stats.loops_removed), blur_sigma_px};
}

}  // namespace scara::compiler::vision
