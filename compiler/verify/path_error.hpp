#pragma once
// What the arm drew against what the program meant: the intended pen-down path (FK of the
// program's samples, one polyline per draw segment) sampled every 0.5 mm, and at every sample
// the distance to the nearest drawn (or measured) path. Pure functions, no I/O.
#include <optional>
#include <string>
#include <vector>

#include "geometry/polygon.hpp"
#include "robot/description.hpp"
#include "base/expected.hpp"
#include "robot/program.hpp"

namespace scara::compiler::verify {

inline constexpr double kSampleStepMm = 0.5;  //!< spacing of the intended points
inline constexpr double kDefaultBandMm = 1.0;  //!< the tolerance band a point is covered within
inline constexpr double kWideBandFactor = 3.0;  //!< ink within this many bands is the path's, drawn off it

//! A polyline in robot mm (closed: the last point joins the first).
struct PathMm {
  std::vector<geometry::PointMm> points;
  bool closed = false;
};

//! One draw segment of the program: its FK polyline.
struct IntendedRing {
  int ring = 0;  //!< index of the draw segment in program order, from 0
  PathMm path;
};

//! FK of the planned joints of every pen-down sample, one polyline per draw segment.
std::vector<IntendedRing> intended_path(const robot::RobotDescription& robot, const robot::SampledProgram& program);

//! One intended point and its error.
struct PointError {
  int ring = 0;
  double s_mm = 0;  //!< arc length along the ring
  geometry::PointMm p_mm;
  double error_mm = 0;  //!< distance to the nearest drawn path
};

//! Two directions: from each intended point to the ink (is everything drawn, and within the
//! band?) and from the ink to the path (how far off is what was drawn?). A drawing complete but
//! moved reads covered_wide 1 with covered low and ink_rms high; a missing stretch lowers both.
struct ErrorFigures {
  int points = 0;
  double length_mm = 0;
  double rms_mm = 0;  //!< intended point -> nearest ink
  double p95_mm = 0;  //!< nearest-rank 95th percentile
  double max_mm = 0;
  double covered_fraction = 0;       //!< share of the points with ink within the band
  double covered_wide_fraction = 0;  //!< share with ink within kWideBandFactor bands
  double ink_mm = 0;                 //!< drawn length within kWideBandFactor bands of the path
  double ink_rms_mm = 0;             //!< that ink's distance to the path, length-weighted
  double ink_max_mm = 0;
  double stray_mm = 0;  //!< drawn length farther than kWideBandFactor bands from every ring
};

struct RingFigures {
  int ring = 0;
  ErrorFigures figures;  //!< ink_* and stray_mm: the drawn pieces nearest to this ring
};

struct Measurement {
  double band_mm = kDefaultBandMm;
  std::vector<PointError> points;  //!< ring by ring, s increasing
  ErrorFigures total;
  std::vector<RingFigures> rings;
};

//! Samples the intended rings every kSampleStepMm (both ends included) and measures each point's
//! distance to the drawn paths; the drawn paths, in 0.1 mm pieces, give the ink's figures. Nothing
//! when there is no drawn path or no intended point.
std::optional<Measurement> measure(const std::vector<IntendedRing>& intended, const std::vector<PathMm>& drawn,
                                   double band_mm = kDefaultBandMm);

}  // namespace scara::compiler::verify
