// The edge crossing rule (see edge_crossing.hpp).
//
// The half-level crossing of an interpolated profile moves with the edge's phase against the
// pixel grid: on a blur under ~1 px (σ 0.7: ±0.06 px along an edge 1.25° from a pixel axis)
// the interpolation cannot follow the sampled edge. The balance of areas does not: for a
// profile symmetric about its edge (a straight edge under a symmetric blur), the area above
// the half level within ±w of the edge equals the area below it, and a sum of samples of a
// smooth edge is accurate where single interpolated values are not (the partial-area idea of
// Trujillo-Pino et al., "Accurate subpixel edge location based on partial area effect",
// Image and Vision Computing 31, 2013). Errors in the contrast do not move the balance point.
#include "compiler/vision/edges/edge_crossing.hpp"

#include <algorithm>
#include <cmath>

namespace scara::compiler::vision {
namespace {

constexpr double kBalanceHalfWidthPx = 1.5;
constexpr int kBalanceSteps = 3;
static_assert(kEdgeCrossingReachPx >= 2 + kBalanceHalfWidthPx && kEdgeCrossingReachPx >= 3);

}  // namespace

double EdgeProfile::mean(double a_px, double b_px) const {
  auto index_of = [&](double s) {
    return std::clamp(static_cast<int>(std::lround((s - first_px) / step_px)), 0, samples - 1);
  };
  double sum = 0;
  int count = 0;
  for (int i = index_of(a_px); i <= index_of(b_px); ++i, ++count) sum += level[i];
  return count ? sum / count : 0.0;
}

std::optional<EdgeCrossing> edge_crossing(const EdgeProfile& p, double centre, double expected, double min_contrast) {
  const double inside = p.mean(centre - 3, centre - 2);
  const double outside = p.mean(centre + 2, centre + 3);
  const double contrast = outside - inside;
  if (std::abs(contrast) < min_contrast || contrast == 0) return std::nullopt;
  const double mid = (inside + outside) / 2;
  auto index_of = [&](double s) {
    return std::clamp(static_cast<int>(std::lround((s - p.first_px) / p.step_px)), 0, p.samples - 1);
  };
  auto position = [&](double i) { return p.first_px + i * p.step_px; };
  std::optional<double> best;
  for (int i = index_of(centre - 2); i < index_of(centre + 2); ++i) {
    const double a = p.level[i] - mid, b = p.level[i + 1] - mid;
    if ((a <= 0 && b > 0) || (a >= 0 && b < 0)) {
      const double s = position(i + a / (a - b));
      if (!best || std::abs(s - expected) < std::abs(*best - expected)) best = s;
    }
  }
  if (!best) return std::nullopt;
  // Balance the areas: the trapezoid integral of (level - mid) over [e - w, e + w], its ends
  // between samples included; d/de of that integral is the contrast.
  double e = *best;
  const double w = kBalanceHalfWidthPx;
  for (int step = 0; step < kBalanceSteps; ++step) {
    const int i0 = index_of(e - w), i1 = index_of(e + w);
    double area = 0;
    for (int i = i0; i < i1; ++i) area += 0.5 * (p.level[i] + p.level[i + 1]) - mid;
    area *= p.step_px;
    area += (position(i0) - (e - w)) * (p.level[i0] - mid);
    area -= (position(i1) - (e + w)) * (p.level[i1] - mid);
    e = std::clamp(e - area / contrast, centre - 2.0, centre + 2.0);
  }
  return EdgeCrossing{e, contrast};
}

}  // namespace scara::compiler::vision
