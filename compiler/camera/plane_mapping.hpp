#pragma once
// The plane mapping from undistorted pixels to robot millimetres: the only place where pixels
// become millimetres (its fit and its file are compiler/calibration's).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compiler/camera/pixel_point.hpp"
#include "geometry/polygon.hpp"

namespace scara::compiler {

//! The largest robot coordinate a mapping may give, mm: beyond it a point is a typing error.
inline constexpr double kMaxAbsMm = 1e5;

//! How the plane mapping was fitted.
enum class PlaneModel {
  kPaper,       //!< per-axis first-order fit with the axis swap: x_mm = m·y_px + n, y_mm = k·x_px + l
  kAffine,      //!< 6-parameter least-squares affine map
  kHomography,  //!< 8-parameter projective map (normalised DLT, then Gauss-Newton in mm)
};

//! "paper", "affine" or "homography".
const char* to_string(PlaneModel model);
//! Parses "paper", "affine" or "homography".
std::optional<PlaneModel> plane_model_from_string(const std::string& text);

//! The paper model's four coefficients (eq. 1-2).
struct PaperCoefficients {
  double m = 0;  //!< mm per px: x_mm = m·y_px + n
  double n = 0;  //!< mm
  double k = 0;  //!< mm per px: y_mm = k·x_px + l
  double l = 0;  //!< mm
};

//! A fitted plane mapping from undistorted pixels to robot base-frame millimetres.
struct Calibration {
  PlaneModel model = PlaneModel::kAffine;  //!< how px_to_mm was fitted
  //! Row-major 3×3 matrix: [x_mm·w, y_mm·w, w]ᵀ = px_to_mm · [x_px, y_px, 1]ᵀ.
  std::array<double, 9> px_to_mm{1, 0, 0, 0, 1, 0, 0, 0, 1};
  double rms_mm = 0;           //!< rms residual at the calibration points, mm
  double max_mm = 0;           //!< largest residual at the calibration points, mm
  int point_count = 0;         //!< number of calibration points used
  std::optional<double> loo_rms_mm;  //!< leave-one-out rms error, mm (when the points allow it)
  std::optional<double> loo_max_mm;  //!< leave-one-out max error, mm
  std::optional<PaperCoefficients> paper;  //!< set exactly when model == kPaper
  //! Size of the photo the points came from (marks and target calibrations): a photo of another
  //! size is another camera set-up, refused. Unknown for hand-measured points.
  std::optional<int> image_width_px;
  std::optional<int> image_height_px;
  //! The area the points cover, robot mm: x0, y0, x1, y1 (their box grown by half the marks' or
  //! target's pitch). Beyond it the mapping extrapolates. Unknown for hand-measured points.
  std::optional<std::array<double, 4>> area_mm;
};

//! Canonical text of a calibration (fixed key order, shortest round-trip numbers).
std::string canonical_text(const Calibration& calibration);
//! SHA-256 hex of canonical_text(): names the calibration in program headers.
std::string fingerprint(const Calibration& calibration);

//! Maps one undistorted pixel to mm (no check of the projective sign; see maps_forward()).
geometry::PointMm px_to_mm(const Calibration& calibration, PointPx p_img_px);
//! Whether a px_to_mm matrix maps the plane onto a line or a point (a calibration file with it
//! is refused, and so is a fit that gives it).
bool is_singular(const std::array<double, 9>& px_to_mm);
//! Maps a ring of undistorted pixels to mm (orientation unchanged, may be reversed in mm).
geometry::RingMm px_to_mm(const Calibration& calibration, const RingPx& ring_px);
//! Maps undistorted pixels to mm; nothing when a point lies behind the horizon or maps beyond
//! kMaxAbsMm (next to the horizon: as unusable as behind it).
std::optional<geometry::RingMm> px_to_mm_in_reach(const Calibration& calibration, const std::vector<PointPx>& points_px);
//! The inverse mapping mm -> undistorted px; nothing when the matrix is singular.
std::optional<PointPx> mm_to_px(const Calibration& calibration, geometry::PointMm p_mm);
//! True when the point lies on the camera's side of the homography's horizon (w > 0).
bool maps_forward(const Calibration& calibration, PointPx p_img_px);

//! Why the calibration is unusable for a photo of this size: a pixel of it (a 9x9 grid,
//! corners included, of those in front of the horizon) maps to a non-finite millimetre or one
//! beyond kMaxAbsMm. Nothing when it is usable.
std::optional<std::string> mapping_problem(const Calibration& calibration, int width_px, int height_px);

//! Why a photo of this size cannot go through the calibration: it records another image size
//! (the camera was changed or moved, or the photo was scaled). Nothing when it can.
std::optional<std::string> photo_size_problem(const Calibration& calibration, int width_px, int height_px);

//! How far p lies outside the calibration's area, mm (0 inside it or when the area is unknown).
double distance_outside_area_mm(const Calibration& calibration, geometry::PointMm p);

}  // namespace scara::compiler
