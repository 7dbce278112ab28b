#pragma once
// Where a grey-level profile across an edge crosses it (internal): the one rule that the
// edge refinement (subpixel_edges.cpp) applies to the photo and the corner model
// (corner_model.cpp) applies to an ideal blurred corner.
#include <optional>

namespace scara::compiler::vision {

//! Levels sampled along an edge normal, from inside (object) to outside: level[i] at
//! first_px + i * step_px.
struct EdgeProfile {
  const float* level = nullptr;
  int samples = 0;
  double first_px = 0;
  double step_px = 0.1;

  //! Mean level over [a_px, b_px] (clamped to the samples).
  double mean(double a_px, double b_px) const;
};

//! An edge found on a profile: its position and the contrast across it (outside - inside).
struct EdgeCrossing {
  double s_px = 0;
  double contrast = 0;
};

//! The edge near `centre_px`: levels 2-3 px either side of the centre, the half-level
//! crossing nearest to `expected_px` within ±2 px, then moved to where the profile's area
//! above and below the half level balances over ±1.5 px. Nothing when the levels differ by
//! less than min_contrast or the half level is not crossed.
std::optional<EdgeCrossing> edge_crossing(const EdgeProfile& profile, double centre_px, double expected_px,
                                          double min_contrast);

//! edge_crossing reads the profile within this of centre_px (its levels 3 px out, the balance's
//! ±1.5 px about a crossing kept within ±2 px), plus the sample rounding.
inline constexpr double kEdgeCrossingReachPx = 3.5;

}  // namespace scara::compiler::vision
