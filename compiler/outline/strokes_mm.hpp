#pragma once
// Strokes (compiler/vision/strokes/strokes.hpp, px) in robot mm: through the lens and the plane mapping.
#include <optional>
#include <vector>

#include "compiler/camera/lens.hpp"
#include "compiler/camera/plane_mapping.hpp"
#include "compiler/vision/strokes/strokes.hpp"
#include "geometry/polygon.hpp"

namespace scara::compiler {

//! A stroke in robot mm.
struct StrokeMm {
  std::vector<geometry::PointMm> points;
  std::vector<double> width_mm;
  bool closed = false;
};

//! Undistorts (when a camera is given) and maps every point through the calibration; widths
//! are scaled by the local size of a pixel across the stroke.
std::vector<StrokeMm> strokes_to_mm(const std::vector<StrokePx>& strokes, const Calibration& calibration,
                                    const std::optional<CameraModel>& camera);

}  // namespace scara::compiler
