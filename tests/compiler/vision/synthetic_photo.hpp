#pragma once
// Synthetic photos with known truth, for tests, the accuracy benchmark and sample photos:
// dark shapes with holes and sharp corners, rendered with exact area coverage through a
// known mm -> px homography (perspective), then lighting, blur, noise and JPEG.
#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/vision/corners/wedge_fit.hpp"
#include "geometry/polygon.hpp"

namespace scara::testing {

//! A pen stroke: every point within width_mm / 2 of the polyline (robot mm) is ink.
struct PenStrokeMm {
  std::vector<geometry::PointMm> points;
  bool closed = false;
  double width_mm = 0.8;
};

struct SyntheticScene {
  std::vector<geometry::ShapeMm> shapes_mm;  //!< the truth, robot mm
  std::vector<PenStrokeMm> pen_strokes_mm;   //!< drawn lines, robot mm (ink at object_level)
  int stroke_samples_per_px = 8;             //!< pen strokes: coverage samples per pixel along each axis
  int width_px = 1280;                       //!< image width, px
  int height_px = 720;                       //!< image height, px
  std::array<double, 9> mm_to_px{};          //!< row-major homography robot mm -> image px
  double ground_level = 200;                 //!< grey level of the ground (before lighting), as the photo encodes it
  double object_level = 20;                  //!< grey level of the parts, as the photo encodes it
  //! The camera's tone curve: lighting and blur act on linear light, then this encodes it (as a
  //! webcam does); nothing: the photo is linear light itself.
  std::optional<compiler::ToneCurve> tone;
  double lighting_falloff = 0.0;             //!< fractional darkening from the left edge to the right, plus vignette
  double blur_sigma_px = 0.0;                //!< Gaussian optical blur, px
  double noise_sigma = 0.0;                  //!< Gaussian sensor noise, grey levels
  int jpeg_quality = 0;                      //!< 0: none; else JPEG round trip at this quality
  bool colour = false;                       //!< BGR output with a slight warm tint, else grey
  std::uint64_t seed = 1;                    //!< noise seed
  int rows_per_px = 16;                      //!< coverage sub-rows per pixel row (x coverage is exact)
  //! Lens distortion applied after mm_to_px (which then gives undistorted pixels); edges are
  //! subdivided every 1 px so that they bend as a real lens bends them.
  std::optional<compiler::CameraModel> lens;
};

//! Applies the Brown-Conrady model of the camera to an undistorted pixel.
cv::Point2d distort(const compiler::CameraModel& camera, cv::Point2d undistorted_px);

//! Where the scene puts a point of the table: through its homography, then its lens if it has
//! one, photo px.
compiler::PointPx photo_px(const SyntheticScene& scene, const geometry::PointMm& p);

//! The corner at vertex v between its edges towards a and b, px.
compiler::vision::CornerRays corner_between(compiler::PointPx v, compiler::PointPx a, compiler::PointPx b);

//! The homography mm -> px of the reference camera: the paper's axis-swapped mapping
//! (x_px ≈ (y_mm + 232.9)/0.585, y_px ≈ (x_mm + 277.8)/0.564, about 0.565 mm/px) with a
//! keystone of `keystone_px` across the workspace (0: affine).
std::array<double, 9> reference_mm_to_px(double keystone_px = 6.0);

//! The true calibration px -> mm of a scene (inverse of mm_to_px, homography model).
compiler::Calibration truth_calibration(const SyntheticScene& scene);

//! Renders the scene (8-bit grey, or BGR when colour is set).
cv::Mat render(const SyntheticScene& scene);

//! A drawn 8-bit picture (grey or BGR) blurred with σ blur_px, plus Gaussian noise of σ
//! noise_sigma grey levels (seeded), saturated to 8 bits: for tests that draw with OpenCV.
cv::Mat blurred_with_noise(const cv::Mat& drawn, double blur_px, double noise_sigma, std::uint64_t seed);

//! A regular polygon (CCW) of `sides` vertices with circumradius r_mm, first vertex at angle_rad.
geometry::RingMm regular_polygon(double cx_mm, double cy_mm, double r_mm, int sides, double angle_rad = 0);
//! An axis-aligned rectangle (CCW).
geometry::RingMm rectangle(double x0_mm, double y0_mm, double x1_mm, double y1_mm);
//! The same ring reversed (CCW <-> CW).
geometry::RingMm reversed(geometry::RingMm ring);

//! Scene (a): one polygonal part with sharp and acute corners and a square hole.
std::vector<geometry::ShapeMm> part_with_hole_mm();
//! Scene (b): several objects (triangle, annulus, concave star, plate with two holes).
std::vector<geometry::ShapeMm> several_objects_mm();

}  // namespace scara::testing
