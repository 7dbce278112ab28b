#pragma once
// Making a calibration (section 2.2 of the paper in docs/paper.md, improved): the plane mapping
// fitted to point pairs, the lens model from chessboards, and their files (CALIB.yaml,
// CAMERA.yaml). The mapping and the lens themselves are compiler/camera's.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compiler/camera/lens.hpp"
#include "compiler/camera/plane_mapping.hpp"
#include "geometry/polygon.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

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
