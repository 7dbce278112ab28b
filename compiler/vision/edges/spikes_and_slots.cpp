// Spikes and slots rebuilt from a fitted blurred-bar model (see spikes_and_slots.hpp).
//
// Across a bar thinner than the blur the profile never reaches the bar's level, and at its end
// the blur is separable: the half-level crossing recedes by σ Φ⁻¹(1 - 1/(2 depth)) beyond a
// wide edge's (depth = the dip's share of the full contrast), and its corners are two edges too
// short to be fitted. The bar's pixels as a whole are not short of information: fitted to the
// model of a blurred rectangle standing on a straight edge, they give its width, centre line,
// end and base, whatever the blur.
#include "compiler/vision/edges/spikes_and_slots.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "compiler/vision/shared/normal_cdf.hpp"
#include "compiler/vision/shared/work_budget.hpp"

namespace scara::compiler::vision {
namespace {

constexpr double kParallelPx = 1.8;  // sides' spacing may vary this much along a hairpin
constexpr double kGrowthPerStep = 0.1;  // px per contour step
constexpr std::size_t kMinSteps = 10;
constexpr std::size_t kBaseSteps = 6;
constexpr double kBaseGrowthPx = 4;  // over kBaseSteps
constexpr double kWindowPx = 4;      // pixels this far around the guessed bar are fitted
constexpr double kBaseSidePx = 7;    // and the base edge this far either side of it
constexpr double kEndBeyondPx = 6;   // the mask stops short of a thin bar's end by up to this

// The contour steps over which a hairpin's sides are compared: clear of its end and its base.
std::size_t first_side_step(std::size_t reach) { return std::min<std::size_t>(6, reach / 2); }
std::size_t last_side_step(std::size_t reach) { return reach - std::min<std::size_t>(3, reach / 3); }

double chord(const std::vector<cv::Point>& c, std::size_t apex, std::size_t k) {
  const std::size_t n = c.size();
  const cv::Point d = c[(apex + k) % n] - c[(apex + n - k % n) % n];
  return std::hypot(d.x, d.y);
}

// The bar's frame coordinates of a photo point.
struct Frame {
  double u, v;
};

Frame frame_of(const BlurredBar& bar, double x, double y) {
  const double dx = x - bar.origin.x_px, dy = y - bar.origin.y_px;
  return {-bar.axis_y * dx + bar.axis_x * dy, bar.axis_x * dx + bar.axis_y * dy};
}

PointPx point_of(const BlurredBar& bar, double u, double v) {
  return {bar.origin.x_px + v * bar.axis_x - u * bar.axis_y, bar.origin.y_px + v * bar.axis_y + u * bar.axis_x};
}

constexpr int kParams = 10;  // turn of the axis, centre, width, base, end, σ, bar level, surround level, slopes
// Model evaluations per fit (a Jacobian's not counted): the bars the fit accepts converge within
// 30; one that has not by 100 is no bar.
constexpr int kMaxEvaluations = 100;
constexpr int kGradientCost = 3;
using Params = Eigen::Matrix<double, kParams, 1>;

BlurredBar with(const BlurredBar& guess, const Params& p) {
  BlurredBar b = guess;
  const double c = std::cos(p[0]), s = std::sin(p[0]);
  b.axis_x = c * guess.axis_x - s * guess.axis_y;
  b.axis_y = s * guess.axis_x + c * guess.axis_y;
  b.centre_px = p[1];
  b.width_px = p[2];
  b.base_px = p[3];
  b.end_px = p[4];
  b.sigma_px = p[5];
  b.bar_level = p[6];
  b.surround_level = p[7];
  b.base_slope = p[8];
  b.end_slope = p[9];
  return b;
}

}  // namespace

std::vector<Hairpin> find_hairpins(const std::vector<cv::Point>& contour, double max_width_px) {
  const std::size_t n = contour.size();
  std::vector<Hairpin> found;
  if (n < 4 * kMinSteps) return found;
  const std::size_t max_reach = std::min<std::size_t>(n / 2 - 1, 120);
  std::vector<Hairpin> candidates;
  for (std::size_t apex = 0; apex < n; ++apex) {
    std::size_t reach = 1;
    while (reach < max_reach && chord(contour, apex, reach) <= max_width_px) ++reach;
    if (reach < kMinSteps || reach + kBaseSteps >= max_reach) continue;
    // On its base the sides turn away (the spacing grows by 1-2 px a step; a blurred acute tip's
    // mask, parallel near its end, goes on widening by 0.35 px a step at 20°).
    if (chord(contour, apex, reach + kBaseSteps) - chord(contour, apex, reach - 1) < kBaseGrowthPx) continue;
    // Parallel: the spacing neither spreads (within kParallelPx) nor grows along the sides (a
    // 20° tip's grows by 0.35 px a step, wherever its apex is taken).
    double lo = 1e9, hi = -1e9, sk = 0, sc = 0, skk = 0, skc = 0, m = 0;
    for (std::size_t k = first_side_step(reach); k <= last_side_step(reach); ++k, ++m) {
      const double c = chord(contour, apex, k), kk = static_cast<double>(k);
      lo = std::min(lo, c);
      hi = std::max(hi, c);
      sk += kk, sc += c, skk += kk * kk, skc += kk * c;
    }
    const double growth = (m * skc - sk * sc) / std::max(1e-9, m * skk - sk * sk);
    if (hi - lo <= kParallelPx && growth <= kGrowthPerStep) candidates.push_back({apex, reach});
  }
  // The longest hairpin of each group: its apex is the bar's end, symmetric between its sides.
  std::stable_sort(candidates.begin(), candidates.end(), [](const Hairpin& a, const Hairpin& b) { return a.reach > b.reach; });
  for (const Hairpin& h : candidates) {
    bool overlaps = false;
    for (const Hairpin& f : found) {
      const std::size_t d = (h.apex + n - f.apex) % n;
      overlaps |= std::min(d, n - d) <= f.reach + h.reach;
    }
    if (!overlaps) found.push_back(h);
  }
  return found;
}

double blurred_bar_level(const BlurredBar& bar, double x_px, double y_px) {
  const Frame f = frame_of(bar, x_px, y_px);
  const double s = bar.sigma_px, half = bar.width_px / 2, u = f.u - bar.centre_px;
  const double across = fast_normal_cdf((u + half) / s) - fast_normal_cdf((u - half) / s);
  const double base = bar.base_px + bar.base_slope * u, end = bar.end_px + bar.end_slope * u;
  const double base_distance = (f.v - base) / std::sqrt(1 + bar.base_slope * bar.base_slope);
  const double end_distance = (end - f.v) / std::sqrt(1 + bar.end_slope * bar.end_slope);
  const double along = fast_normal_cdf(base_distance / s) - fast_normal_cdf(-end_distance / s);
  const double beside = bar.flush_side < 0   ? fast_normal_cdf((u + half) / s)
                        : bar.flush_side > 0 ? fast_normal_cdf((half - u) / s)
                                             : 1.0;
  const double share = fast_normal_cdf(-base_distance / s) * beside + across * along;
  return bar.surround_level + (bar.bar_level - bar.surround_level) * share;
}

// By the chain rule through blurred_bar_level's terms.
double blurred_bar_level(const BlurredBar& bar, double x_px, double y_px, std::array<double, 10>& gradient) {
  constexpr double kDensity = 0.3989422804014327;  // 1 / sqrt(2π)
  const auto density = [](double z) { return kDensity * std::exp(-0.5 * z * z); };
  const Frame f = frame_of(bar, x_px, y_px);
  const double s = bar.sigma_px, half = bar.width_px / 2, u = f.u - bar.centre_px;
  const double a1 = (u + half) / s, a2 = (u - half) / s, d1 = density(a1), d2 = density(a2);
  const double across = fast_normal_cdf(a1) - fast_normal_cdf(a2);
  const double across_u = (d1 - d2) / s, across_h = (d1 + d2) / s, across_s = -(d1 * a1 - d2 * a2) / s;
  const double nb = std::sqrt(1 + bar.base_slope * bar.base_slope), ne = std::sqrt(1 + bar.end_slope * bar.end_slope);
  const double base = bar.base_px + bar.base_slope * u, end = bar.end_px + bar.end_slope * u;
  const double bd = (f.v - base) / nb, ed = (end - f.v) / ne;
  const double zb = bd / s, ze = -ed / s, db = density(zb), de = density(ze);
  const double along = fast_normal_cdf(zb) - fast_normal_cdf(ze);
  const double along_bd = db / s, along_ed = de / s, along_s = (-db * zb + de * ze) / s;
  double beside = 1, beside_u = 0, beside_h = 0, beside_s = 0;
  if (bar.flush_side < 0) {
    beside = fast_normal_cdf(a1), beside_u = d1 / s, beside_h = d1 / s, beside_s = -d1 * a1 / s;
  } else if (bar.flush_side > 0) {
    beside = fast_normal_cdf(-a2), beside_u = -d2 / s, beside_h = d2 / s, beside_s = d2 * a2 / s;
  }
  const double stands = fast_normal_cdf(-zb);  // the share of what the bar stands on
  const double stands_bd = -db / s, stands_s = db * zb / s;
  const double share = stands * beside + across * along;
  // The share's derivatives in the distances to the base and the end, and in u, v, half, σ.
  const double share_bd = stands_bd * beside + across * along_bd, share_ed = across * along_ed;
  const double share_u = stands * beside_u + across_u * along + share_bd * (-bar.base_slope / nb) + share_ed * (bar.end_slope / ne);
  const double share_v = share_bd / nb - share_ed / ne;
  const double share_h = stands * beside_h + across_h * along;
  const double share_s = stands * beside_s + stands_s * beside + across_s * along + across * along_s;
  const double contrast = bar.bar_level - bar.surround_level;
  gradient[0] = contrast * (share_u * -f.v + share_v * f.u);  // the turn: du = -v, dv = u
  gradient[1] = contrast * -share_u;
  gradient[2] = contrast * share_h / 2;
  gradient[3] = contrast * -share_bd / nb;
  gradient[4] = contrast * share_ed / ne;
  gradient[5] = contrast * share_s;
  gradient[6] = share;
  gradient[7] = 1 - share;
  gradient[8] = contrast * share_bd * (-u / nb - bd * bar.base_slope / (nb * nb));
  gradient[9] = contrast * share_ed * (u / ne - ed * bar.end_slope / (ne * ne));
  return bar.surround_level + contrast * share;
}

BlurredBar guess_bar(const std::vector<cv::Point>& contour, const Hairpin& h, bool bar_is_object, double object_level,
                     double ground_level) {
  const std::size_t n = contour.size();
  auto at = [&](std::ptrdiff_t k) { return contour[(h.apex + n + static_cast<std::size_t>(k + static_cast<std::ptrdiff_t>(n))) % n]; };
  const auto r = static_cast<std::ptrdiff_t>(h.reach);
  // The axis: from the middle of the sides' points towards the apex.
  cv::Point2d mid(0, 0);
  double spacing = 0;
  int count = 0;
  for (auto k = static_cast<std::ptrdiff_t>(first_side_step(h.reach)); k <= static_cast<std::ptrdiff_t>(last_side_step(h.reach));
       ++k, ++count) {
    mid += 0.5 * (cv::Point2d(at(-k)) + cv::Point2d(at(k)));
    spacing += chord(contour, h.apex, static_cast<std::size_t>(k));
  }
  mid /= count;
  spacing /= count;
  const cv::Point2d apex(at(0));
  cv::Point2d axis = apex - mid;
  axis /= std::max(1e-9, std::hypot(axis.x, axis.y));
  BlurredBar bar;
  bar.origin = {apex.x, apex.y};
  bar.axis_x = axis.x;
  bar.axis_y = axis.y;
  bar.centre_px = frame_of(bar, mid.x, mid.y).u;
  // Pixel centres of a spike lie half a pixel inside its sides; those of a slot half outside.
  bar.width_px = std::max(1.0, bar_is_object ? spacing + 1 : spacing - 1);
  bar.end_px = bar_is_object ? 0.5 : -0.5;
  // The side that turns first onto the base (the other may go on straight: flush with a side).
  bar.base_px = std::max(frame_of(bar, at(-r).x, at(-r).y).v, frame_of(bar, at(r).x, at(r).y).v);
  bar.sigma_px = 1;
  bar.bar_level = bar_is_object ? object_level : ground_level;
  bar.surround_level = bar_is_object ? ground_level : object_level;
  return bar;
}

namespace {


std::optional<BlurredBar> fit_once(const cv::Mat& grey, const BlurredBar& guess, WorkBudget* budget) {
  if (budget && !budget->available()) return std::nullopt;
  // The pixels: around the bar, and along its base's edge either side.
  std::vector<cv::Point> pixels;
  const double half = guess.width_px / 2 + kWindowPx;
  const double corners[4][2] = {{-half - kBaseSidePx, guess.base_px - kWindowPx},
                                {half + kBaseSidePx, guess.base_px - kWindowPx},
                                {-half - kBaseSidePx, guess.end_px + kEndBeyondPx + kWindowPx},
                                {half + kBaseSidePx, guess.end_px + kEndBeyondPx + kWindowPx}};
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (const auto& c : corners) {
    const PointPx p = point_of(guess, guess.centre_px + c[0], c[1]);
    x0 = std::min(x0, p.x_px), y0 = std::min(y0, p.y_px), x1 = std::max(x1, p.x_px), y1 = std::max(y1, p.y_px);
  }
  if (x0 < 0 || y0 < 0 || x1 > grey.cols - 1 || y1 > grey.rows - 1) return std::nullopt;
  for (int y = static_cast<int>(std::floor(y0)); y <= static_cast<int>(std::ceil(y1)); ++y)
    for (int x = static_cast<int>(std::floor(x0)); x <= static_cast<int>(std::ceil(x1)); ++x) {
      const Frame f = frame_of(guess, x, y);
      const double u = std::abs(f.u - guess.centre_px);
      const bool near_base = f.v >= guess.base_px - kWindowPx && f.v <= guess.base_px + 1 && u <= half + kBaseSidePx;
      const bool near_bar = f.v > guess.base_px + 1 && f.v <= guess.end_px + kEndBeyondPx + kWindowPx && u <= half;
      if (near_base || near_bar) pixels.emplace_back(x, y);
    }
  const int m = static_cast<int>(pixels.size());
  if (m < 4 * kParams) return std::nullopt;
  Eigen::VectorXd grey_at(m);
  for (int j = 0; j < m; ++j) grey_at[j] = grey.at<std::uint8_t>(pixels[static_cast<std::size_t>(j)]);
  // The model's levels minus the photo's at the pixels; σ and the width kept positive.
  struct Residuals : Eigen::DenseFunctor<double> {
    const BlurredBar& guess;
    const std::vector<cv::Point>& pixels;
    const Eigen::VectorXd& grey_at;
    Residuals(const BlurredBar& g, const std::vector<cv::Point>& px, const Eigen::VectorXd& levels)
        : Eigen::DenseFunctor<double>(kParams, static_cast<int>(px.size())), guess(g), pixels(px), grey_at(levels) {}
    static Params kept_positive(Params p) {
      p[5] = std::max(p[5], 0.2);
      p[2] = std::max(p[2], 0.1);
      return p;
    }
    int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
      const BlurredBar b = with(guess, kept_positive(p));
      for (int j = 0; j < values(); ++j) {
        const cv::Point& q = pixels[static_cast<std::size_t>(j)];
        r[j] = blurred_bar_level(b, q.x, q.y) - grey_at[j];
      }
      return 0;
    }
    // Analytic; nothing from a width or σ held at its floor.
    int df(const Eigen::VectorXd& p, Eigen::MatrixXd& jacobian) const {
      const BlurredBar b = with(guess, kept_positive(p));
      std::array<double, kParams> gradient{};
      for (int j = 0; j < values(); ++j) {
        const cv::Point& q = pixels[static_cast<std::size_t>(j)];
        blurred_bar_level(b, q.x, q.y, gradient);
        if (p[2] < 0.1) gradient[2] = 0;
        if (p[5] < 0.2) gradient[5] = 0;
        for (int k = 0; k < kParams; ++k) jacobian(j, k) = gradient[static_cast<std::size_t>(k)];
      }
      return 0;
    }
  };
  Residuals residuals(guess, pixels, grey_at);
  Eigen::VectorXd fitted(kParams);
  fitted << 0, guess.centre_px, guess.width_px, guess.base_px, guess.end_px, guess.sigma_px, guess.bar_level,
      guess.surround_level, guess.base_slope, guess.end_slope;
  Eigen::LevenbergMarquardt<Residuals> solver(residuals);
  solver.setMaxfev(kMaxEvaluations);
  solver.minimize(fitted);
  // Its evaluations and Jacobians (a pixel's gradient costs about kGradientCost evaluations), the
  // two below included.
  if (budget) budget->spend(static_cast<std::int64_t>(m) * (solver.nfev() + kGradientCost * (solver.njev() + 1) + 1));
  const Params p = Residuals::kept_positive(fitted);
  Eigen::VectorXd r(m);
  residuals(p, r);
  const double cost = r.squaredNorm();
  Eigen::MatrixXd jacobian(m, kParams);
  residuals.df(p, jacobian);
  BlurredBar bar = with(guess, p);
  bar.rms = std::sqrt(cost / m);
  const Eigen::Matrix<double, kParams, kParams> normal = jacobian.transpose() * jacobian;
  const double variance = cost / std::max(1, m - kParams);
  const Eigen::Matrix<double, kParams, kParams> covariance = normal.inverse() * variance;
  bar.width_error_px = std::sqrt(std::max(0.0, covariance(2, 2)));
  if (!std::isfinite(bar.rms) || !std::isfinite(bar.width_error_px)) return std::nullopt;
  return bar;
}

}  // namespace

std::optional<BlurredBar> fit_blurred_bar(const cv::Mat& grey, BlurredBar guess, WorkBudget* budget) {
  std::optional<BlurredBar> bar = fit_once(grey, guess, budget);
  // A mask that closed part of a thin slot (or lost part of a spike) stops short of its end,
  // and a hairpin cut short by the mask's corners short of its base: the fit finds the bar
  // going on, and is repeated from farther on.
  auto beyond = [&] { return bar->end_px > guess.end_px + 3 || bar->base_px < guess.base_px - 3; };
  for (int again = 0; again < 3 && bar && beyond(); ++again) {
    const double end = std::min(bar->end_px, guess.end_px + kEndBeyondPx);
    const double base = std::max(bar->base_px, guess.base_px - kEndBeyondPx);
    guess = *bar;  // its axis too: the next window follows the bar
    guess.end_px = end;
    guess.base_px = base;
    bar = fit_once(grey, guess, budget);
  }
  if (bar && !(bar->end_px <= guess.end_px + kEndBeyondPx && bar->base_px >= guess.base_px - kEndBeyondPx))
    return std::nullopt;  // no end or no base found
  return bar;
}

bool fits_a_bar(const BlurredBar& fit, const BlurredBar& guess, double max_width_px, double min_contrast) {
  const double contrast = fit.bar_level - fit.surround_level;
  const bool same_sign = (contrast > 0) == (guess.bar_level > guess.surround_level);
  return fit.end_px - guess.end_px >= -3 && fit.base_px - guess.base_px <= 3 &&
         fit.end_px - fit.base_px >= 3 && fit.width_px >= 0.5 && fit.width_px <= max_width_px &&
         fit.width_px >= 4 * fit.width_error_px && fit.width_error_px > 0 && fit.sigma_px >= 0.3 &&
         fit.sigma_px <= 2.5 && std::abs(fit.base_slope) <= 0.2 && std::abs(fit.end_slope) <= 0.2 && same_sign &&
         std::abs(contrast) >= min_contrast && fit.rms <= 0.08 * std::abs(contrast);
}

std::vector<PointPx> bar_corners(const BlurredBar& bar, PointPx from) {
  const double a = bar.centre_px - bar.width_px / 2, b = bar.centre_px + bar.width_px / 2;
  auto base = [&](double u) { return bar.base_px + bar.base_slope * (u - bar.centre_px); };
  auto end = [&](double u) { return bar.end_px + bar.end_slope * (u - bar.centre_px); };
  std::vector<PointPx> corners{point_of(bar, a, base(a)), point_of(bar, a, end(a)), point_of(bar, b, end(b)),
                               point_of(bar, b, base(b))};
  if (frame_of(bar, from.x_px, from.y_px).u > bar.centre_px) std::reverse(corners.begin(), corners.end());
  return corners;
}

bool replace_bar_outline(RingPx& ring, std::vector<std::size_t>& contour_index, std::size_t contour_size,
                         const Hairpin& hairpin, const BlurredBar& bar) {
  const std::size_t n = contour_size, extra = 6;
  const std::size_t span = 2 * (hairpin.reach + extra);
  const std::size_t first = (hairpin.apex + n - (hairpin.reach + extra) % n) % n;
  auto offset = [&](std::size_t index) { return (index + n - first) % n; };  // along the hairpin
  const double margin = 2.5 * bar.sigma_px + 0.5;
  auto on_bar = [&](const PointPx& p) {
    const Frame f = frame_of(bar, p.x_px, p.y_px);
    const double u = f.u - bar.centre_px;
    return std::abs(u) <= bar.width_px / 2 + margin && f.v >= bar.base_px + bar.base_slope * u - margin;
  };
  auto& pts = ring.points;
  std::optional<std::size_t> lo, hi;  // ring positions of the first and last point to replace
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (offset(contour_index[i]) > span || !on_bar(pts[i])) continue;
    if (!lo || offset(contour_index[i]) < offset(contour_index[*lo])) lo = i;
    if (!hi || offset(contour_index[i]) > offset(contour_index[*hi])) hi = i;
  }
  if (!lo) return false;
  const std::vector<PointPx> corners = bar_corners(bar, pts[*lo]);
  const std::vector<std::size_t> indices(corners.size(), hairpin.apex);
  if (*lo <= *hi) {
    pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(*lo), pts.begin() + static_cast<std::ptrdiff_t>(*hi + 1));
    contour_index.erase(contour_index.begin() + static_cast<std::ptrdiff_t>(*lo),
                        contour_index.begin() + static_cast<std::ptrdiff_t>(*hi + 1));
    pts.insert(pts.begin() + static_cast<std::ptrdiff_t>(*lo), corners.begin(), corners.end());
    contour_index.insert(contour_index.begin() + static_cast<std::ptrdiff_t>(*lo), indices.begin(), indices.end());
  } else {  // the run wraps past the ring's seam
    pts.erase(pts.begin() + static_cast<std::ptrdiff_t>(*lo), pts.end());
    pts.erase(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(*hi + 1));
    contour_index.erase(contour_index.begin() + static_cast<std::ptrdiff_t>(*lo), contour_index.end());
    contour_index.erase(contour_index.begin(), contour_index.begin() + static_cast<std::ptrdiff_t>(*hi + 1));
    pts.insert(pts.end(), corners.begin(), corners.end());
    contour_index.insert(contour_index.end(), indices.begin(), indices.end());
  }
  return true;
}

}  // namespace scara::compiler::vision
