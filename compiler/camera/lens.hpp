#pragma once
// The camera's lens: a pinhole model with Brown-Conrady distortion and the sensor's tone curve.
#include <array>
#include <string>
#include <vector>

#include "compiler/camera/pixel_point.hpp"
#include "compiler/camera/tone_curve.hpp"

namespace scara::compiler {

//! A pinhole camera with Brown-Conrady distortion (OpenCV's 5-coefficient model).
struct CameraModel {
  int image_width_px = 0;   //!< width of the calibrated images, px
  int image_height_px = 0;  //!< height of the calibrated images, px
  double fx_px = 0;         //!< focal length along x, px
  double fy_px = 0;         //!< focal length along y, px
  double cx_px = 0;         //!< principal point x, px
  double cy_px = 0;         //!< principal point y, px
  std::array<double, 5> distortion{};  //!< k1, k2, p1, p2, k3 (dimensionless)
  double rms_px = 0;        //!< reprojection rms of the chessboard fit, px
  int image_count = 0;      //!< number of chessboard views used
  ToneCurve tone;           //!< how the sensor's linear light was encoded (camera file `tone`, sRGB when absent)
};

//! Canonical text and SHA-256 hex of a camera model (for program headers).
std::string canonical_text(const CameraModel& camera);
std::string fingerprint(const CameraModel& camera);

//! Removes lens distortion: maps distorted pixels to the pixels an ideal pinhole camera
//! with the same intrinsics would see (so the plane mapping stays in pixel units).
std::vector<PointPx> undistort(const CameraModel& camera, const std::vector<PointPx>& points_px);
//! The inverse of undistort(): where the lens puts ideal pinhole pixels (Brown-Conrady forward).
std::vector<PointPx> distort(const CameraModel& camera, const std::vector<PointPx>& points_px);

}  // namespace scara::compiler
