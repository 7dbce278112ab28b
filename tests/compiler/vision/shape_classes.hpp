#pragma once
// Parts with known geometry for the accuracy bench and the property tests: stars with acute
// tips, gears, thin slots and spikes, fillets, rectangles and L-shapes.
#include <cstdint>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "geometry/polygon.hpp"
#include "synthetic_photo.hpp"

namespace scara::testing {

//! A star of `points` tips with tip angle tip_deg, outer radius r_mm (CCW).
geometry::RingMm star(double cx_mm, double cy_mm, double r_mm, int points, double tip_deg, double angle_rad = 0);

//! A rectangle whose corners have the given fillet radii (counter-clockwise from the
//! lower left; 0 = sharp), arcs sampled every 2° (CCW).
geometry::RingMm rounded_rectangle(double x0_mm, double y0_mm, double x1_mm, double y1_mm,
                                   const std::vector<double>& radii_mm);

//! A regular polygon of circumradius r_mm with one corner per entry of radii_mm, each that
//! fillet's radius (0 = sharp), the first corner on +x, arcs in 30 steps (CCW).
geometry::RingMm rounded_polygon(double cx_mm, double cy_mm, double r_mm, const std::vector<double>& radii_mm);

//! One class of part: a name and its shapes (about 60 mm across, centred in the reference
//! camera's view), rotated by angle_rad about the centre.
struct ShapeClass {
  std::string name;
  std::vector<geometry::ShapeMm> shapes;
};

//! Every class, rotated by angle_rad (the property tests and the bench vary it by seed).
std::vector<ShapeClass> shape_classes(double angle_rad);

//! A strongly distorting 1280x720 lens (k1 -0.25) for scenes rendered through it.
compiler::CameraModel wide_angle_lens();

//! The reference camera with a mild lens (k1 -0.12): 1280x720.
compiler::CameraModel reference_lens();

//! How a class's photo is taken.
struct Imaging {
  const char* name;
  double blur_sigma_px;
  double noise_sigma;
  double lighting_falloff;
  int jpeg_quality;
  double keystone_px;  //!< of the reference camera's mapping (reference_mm_to_px)
  bool lens;           //!< through wide_angle_lens()
};

//! The accuracy bench's three conditions (the tests use them with other seeds).
inline constexpr Imaging kMildImaging{"blur 0.7, noise 2, light -25%, JPEG 92", 0.7, 2, 0.25, 92, 6, false};
inline constexpr Imaging kTiltedLensImaging{"blur 1.0, noise 3, JPEG 85, tilt, lens", 1.0, 3, 0.25, 85, 40, true};
inline constexpr Imaging kHardImaging{"hard: blur 1.2, noise 5, light -40%, JPEG 75", 1.2, 5, 0.40, 75, 6, false};

//! The shapes as dark parts (grey level 10) in a colour photo taken so; the scene's lens is set
//! when the imaging has one.
SyntheticScene class_scene(std::vector<geometry::ShapeMm> shapes, const Imaging& imaging, int seed);

}  // namespace scara::testing
