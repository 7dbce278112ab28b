// The blurred-corner model (see corner_model.hpp and the vision README).
//
// A wedge of opening β with its bisector on the x axis and its vertex at the origin covers
// {x > 0, |y| < x tan(β/2)}. Blurred with a Gaussian of σ, the level at (x0, 0) is
//   ∫ φσ(x - x0) (2 Φ(x tan(β/2) / σ) - 1) dx   over x > 0
// (the y integral of the Gaussian across the wedge is exact). The refinement's crossing is
// then found on that profile by the refinement's own rule (edge_crossing.hpp), so the model
// includes what the local levels and the balance of areas do near a tip.
#include "compiler/vision/corners/corner_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "compiler/vision/edges/edge_crossing.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"

namespace scara::compiler::vision {

BlurredWedgeBisector::BlurredWedgeBisector(double wedge_rad, double sigma_px, double from_px, double step_px)
    : sigma_(sigma_px), from_(from_px), h_(step_px / 4) {
  if (sigma_px <= 1e-6) return;
  // 20 nodes a σ, or a σ / tan(β/2) where the wedge's width grows faster than the Gaussian
  // falls; an even count a step, so that every other node is a grid too.
  const double slope = std::tan(wedge_rad / 2);
  per_step_ = std::max(4, static_cast<int>(std::ceil(20 * step_px * std::max(1.0, slope) / sigma_px)));
  per_step_ += per_step_ % 2;
  h_ = step_px / per_step_;
  reach_ = static_cast<int>(std::ceil(7 * sigma_px / h_));
  // The deepest point is -from_px inside; the nodes go a reach beyond it, and three for parity.
  const int nodes = static_cast<int>(std::lround(std::max(0.0, -from_px) / h_)) + reach_ + 4;
  width_.resize(static_cast<std::size_t>(nodes));
  for (int j = 0; j < nodes; ++j) width_[static_cast<std::size_t>(j)] = 2 * normal_cdf(j * h_ * slope / sigma_px) - 1;
  weight_.resize(static_cast<std::size_t>(reach_ + 4));
  for (int d = 0; d < reach_ + 4; ++d) {
    const double u = d * h_ / sigma_px;
    weight_[static_cast<std::size_t>(d)] = std::exp(-0.5 * u * u) / (sigma_px * std::sqrt(2 * std::numbers::pi));
  }
}

// Simpson's rule on the nodes and on every other node, extrapolated (Richardson: the error of
// both goes as the step's fourth power, chiefly from the wedge's start at the vertex).
double BlurredWedgeBisector::level(int i) const {
  const double s = from_ + i * (h_ * per_step_);
  if (sigma_ <= 1e-6) return s < 0 ? 1.0 : 0.0;
  const int m = static_cast<int>(std::lround(-s / h_));  // the point's node (x = -s inside)
  const int first = std::max(0, m - reach_);
  int last = m + reach_;
  if (last <= 0) return 0.0;
  last += (4 - (last - first) % 4) % 4;
  while (last >= static_cast<int>(width_.size())) last -= 4;
  double fine = 0, coarse = 0;
  for (int j = first; j <= last; ++j) {
    const double f = weight_[static_cast<std::size_t>(std::abs(j - m))] * width_[static_cast<std::size_t>(j)];
    const int r = j - first;
    const bool end = j == first || j == last;
    fine += f * (end ? 1 : (r % 2 ? 4 : 2));
    if (r % 2 == 0) coarse += f * (end ? 1 : (r % 4 ? 4 : 2));
  }
  const double at_h = fine * h_ / 3, at_2h = coarse * 2 * h_ / 3;
  return at_h + (at_h - at_2h) / 15;
}

double sharp_corner_recession_px(double wedge_rad, double sigma_px) {
  // The profile outward along the bisector, ground = 1, object = 0 (the refinement's view),
  // sampled every 0.05 px from 12 px inside to 6 px outside: each sample where it is read (NaN
  // until then).
  constexpr double kStep = 0.05, kFrom = -12, kTo = 6;
  constexpr int kSamples = static_cast<int>((kTo - kFrom) / kStep) + 1;
  float profile[kSamples];
  std::fill(profile, profile + kSamples, std::numeric_limits<float>::quiet_NaN());
  const BlurredWedgeBisector levels(wedge_rad, sigma_px, kFrom, kStep);
  const auto sample = [&](int i) {
    if (std::isnan(profile[i])) profile[i] = static_cast<float>(1 - levels.level(i));
    return profile[i];
  };
  // Start where the global half level lies (where a mask at mid contrast ends): the blurred
  // wedge's level falls monotonically outward, so the samples under 0.5 come first and their
  // last one is found by bisection.
  double s = 0;
  if (sample(0) < 0.5 && sample(kSamples - 1) >= 0.5) {
    int below = 0, above = kSamples - 1;
    while (above - below > 1) {
      const int mid = (below + above) / 2;
      (sample(mid) < 0.5 ? below : above) = mid;
    }
    s = kFrom + (below + (0.5 - profile[below]) / (profile[above] - profile[below])) * kStep;
  }
  const auto index_of = [&](double px) {
    return std::clamp(static_cast<int>(std::lround((px - kFrom) / kStep)), 0, kSamples - 1);
  };
  const EdgeProfile along{profile, kSamples, kFrom, kStep};
  for (int pass = 0; pass < 2; ++pass) {
    const int first = std::max(0, index_of(s - kEdgeCrossingReachPx) - 1);
    const int last = std::min(kSamples - 1, index_of(s + kEdgeCrossingReachPx) + 1);
    for (int i = first; i <= last; ++i) sample(i);  // what the rule reads about s
    if (const auto next = edge_crossing(along, s, s, 0.0)) s = next->s_px;
  }
  return -s;
}

double fillet_recession_px(double wedge_rad, double radius_px, double sigma_px) {
  return radius_px * (1 / std::sin(wedge_rad / 2) - 1) + sigma_px * sigma_px / (2 * radius_px);
}

double corner_reach_px(double wedge_rad, double sigma_px) {
  // Clean where the other edge lies 3σ from the point and 2σ from its level samples 3 px
  // deep; past 90° the other edge turns away, so only the 3σ counts.
  if (wedge_rad >= std::numbers::pi / 2) return 3 * sigma_px;
  return std::max(3 * sigma_px, (2 * sigma_px + 3 * std::cos(wedge_rad)) / std::sin(wedge_rad));
}

}  // namespace scara::compiler::vision
