#pragma once
// The pixel -> millimetre plane calibration and the camera lens model (section 2.2 of the
// paper in docs/paper.md, improved): the only place where pixels become millimetres.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compiler/calibration/pixel_point.hpp"
#include "compiler/calibration/tone_curve.hpp"
#include "geometry/polygon.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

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

// ---- Fitting ------------------------------------------------------------------------

//! One measured pair: a pixel and the robot position it corresponds to.
struct PointPair {
  PointPx p_img_px;         //!< undistorted pixel
  geometry::PointMm p_mm;   //!< robot base frame, mm
};

//! Why a fit failed.
struct FitFailure {
  std::string message;  //!< e.g. "affine needs at least 3 points, got 2"
};

//! Per-point residual of a fit.
struct Residual {
  double dx_mm = 0;  //!< fitted minus measured x, mm
  double dy_mm = 0;  //!< fitted minus measured y, mm
  double norm_mm = 0;  //!< Euclidean length, mm
};

//! A fit and everything scara-calib prints about it.
struct FitReport {
  Calibration calibration;
  std::vector<Residual> residuals;                 //!< one per input point, in input order
  std::vector<std::optional<double>> leave_one_out_mm;  //!< error at point i fitted without it
  std::vector<std::string> warnings;               //!< near-collinear points, too few for LOO, ...
};

//! Fewest points a model needs: paper 2, affine 3, homography 4.
int minimum_points(PlaneModel model);
//! The model scara-calib uses when none is given: homography from 6 points, affine from
//! 3, paper for 2 (so some points are left over to check the fit).
PlaneModel default_model(int point_count);

//! Fits the model. The paper model with exactly four points is solved as the paper does
//! (x from points 1 and 3, y from points 3 and 4, eq. 3a-3d); otherwise per-axis least
//! squares. Fails on too few points, (near-)collinear or coincident points, non-finite numbers.
Expected<FitReport, FitFailure> fit(const std::vector<PointPair>& pairs, PlaneModel model);

//! Limits no real calibration reaches (a few dozen points on a sensor of a few thousand pixels,
//! within the arm's reach): beyond them a point is a typing error and the fit (quadratic in the
//! point count, for leave-one-out) would only burn time.
inline constexpr int kMaxPointPairs = 1000;
inline constexpr double kMaxAbsPx = 1e6;
inline constexpr double kMaxAbsMm = 1e5;

//! Reads a CSV with the header `px,py,x_mm,y_mm` (extra spaces allowed, '#' comments).
//! Errors name the line and the column.
Expected<std::vector<PointPair>, std::string> read_point_pairs_csv(const std::string& path);
//! The same for text already read (`path` names it in messages).
Expected<std::vector<PointPair>, std::string> parse_point_pairs_csv(const std::string& csv_text, const std::string& path);

// ---- Files --------------------------------------------------------------------------

//! CALIB.yaml text (deterministic). The first line says which tool wrote it.
std::string calibration_yaml(const Calibration& calibration);
//! Parses CALIB.yaml text strictly: unknown, missing or repeated keys, wrong types and an
//! inconsistent paper matrix are errors naming the key and the line.
Expected<Calibration, std::string> parse_calibration_yaml(const std::string& text);
//! Reads and parses a CALIB.yaml file.
Expected<Calibration, std::string> load_calibration(const std::string& path);

//! CAMERA.yaml text (deterministic).
std::string camera_yaml(const CameraModel& camera);
//! Parses CAMERA.yaml text strictly (errors name the key and the line).
Expected<CameraModel, std::string> parse_camera_yaml(const std::string& text);
//! Reads and parses a CAMERA.yaml file.
Expected<CameraModel, std::string> load_camera(const std::string& path);

// ---- Chessboard lens calibration ----------------------------------------------------

//! The largest inner-corner count per side accepted (printed targets have a few dozen at most).
inline constexpr int kMaxChessboardSide = 100;

//! Inner-corner grid and square size of a chessboard target.
struct ChessboardSpec {
  int columns = 9;        //!< inner corners per row
  int rows = 6;           //!< inner corners per column
  double square_mm = 25;  //!< side of one square, mm
};

//! The camera model and what was used to get it.
struct ChessboardReport {
  CameraModel camera;
  std::vector<std::string> used_images;     //!< images where the board was found
  std::vector<std::string> skipped_images;  //!< images where it was not (with the reason)
  std::string tone_note;                     //!< the tone curve measured on the squares, or why not
};

//! Finds the board in every image (sub-pixel corners) and runs cv::calibrateCamera; the tone
//! curve comes from the balance of black and white squares (chessboard_tone.hpp).
//! Fails when an image cannot be read, the sizes differ, or fewer than 3 views show the board.
Expected<ChessboardReport, std::string> calibrate_chessboard(const std::vector<std::string>& image_paths,
                                                              const ChessboardSpec& spec);

}  // namespace scara::compiler
