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

#include "compiler/vision/edges/edge_crossing.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"

namespace scara::compiler::vision {
namespace {

// Level of the blurred wedge along its bisector, 1 inside, 0 outside, at inward distance x0.
double level_inside(double wedge, double sigma, double x0) {
  const double slope = std::tan(wedge / 2);
  if (sigma <= 1e-6) return x0 > 0 ? 1.0 : 0.0;
  const double lo = std::max(0.0, x0 - 7 * sigma), hi = std::max(lo, x0 + 7 * sigma);
  constexpr int kSteps = 280;
  const double h = (hi - lo) / kSteps;
  if (h <= 0) return 0.0;
  double sum = 0;
  for (int i = 0; i <= kSteps; ++i) {  // Simpson's rule
    const double x = lo + i * h;
    const double u = (x - x0) / sigma;
    const double f = std::exp(-0.5 * u * u) / (sigma * std::sqrt(2 * std::numbers::pi)) *
                     (2 * normal_cdf(x * slope / sigma) - 1);
    sum += f * (i == 0 || i == kSteps ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * h / 3;
}

}  // namespace

double blurred_wedge_level(double wedge_rad, double sigma_px, double s_px) {
  return level_inside(wedge_rad, sigma_px, -s_px);
}

double sharp_corner_recession_px(double wedge_rad, double sigma_px) {
  // The profile outward along the bisector, ground = 1, object = 0 (the refinement's view),
  // sampled every 0.05 px from 12 px inside to 6 px outside: each sample where it is read (NaN
  // until then), as the whole profile costs 361 integrals.
  constexpr double kStep = 0.05, kFrom = -12, kTo = 6;
  constexpr int kSamples = static_cast<int>((kTo - kFrom) / kStep) + 1;
  float profile[kSamples];
  std::fill(profile, profile + kSamples, std::numeric_limits<float>::quiet_NaN());
  const auto sample = [&](int i) {
    if (std::isnan(profile[i]))
      profile[i] = static_cast<float>(1 - blurred_wedge_level(wedge_rad, sigma_px, kFrom + i * kStep));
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
