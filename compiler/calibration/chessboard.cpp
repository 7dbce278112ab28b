// Lens calibration from chessboard photos (OpenCV findChessboardCorners, cornerSubPix,
// calibrateCamera; Zhang, "A flexible new technique for camera calibration", 2000).
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/chessboard_tone.hpp"
#include "compiler/vision/photo/photo_file.hpp"

namespace scara::compiler {

Expected<ChessboardReport, std::string> calibrate_chessboard(const std::vector<std::string>& image_paths,
                                                              const ChessboardSpec& spec) {
  if (spec.columns < 2 || spec.rows < 2) return Unexpected(std::string("the pattern needs at least 2x2 inner corners"));
  if (spec.columns > kMaxChessboardSide || spec.rows > kMaxChessboardSide)
    return Unexpected("the pattern has at most " + std::to_string(kMaxChessboardSide) + " inner corners a side");
  if (!(spec.square_mm > 0 && spec.square_mm <= 1000)) return Unexpected(std::string("the square size must be in (0, 1000] mm"));
  const cv::Size pattern(spec.columns, spec.rows);
  std::vector<cv::Point3f> board;
  for (int r = 0; r < spec.rows; ++r)
    for (int c = 0; c < spec.columns; ++c)
      board.emplace_back(static_cast<float>(c * spec.square_mm), static_cast<float>(r * spec.square_mm), 0.0f);

  ChessboardReport report;
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<ChessboardView> views;
  cv::Size size;
  for (const std::string& path : image_paths) {
    auto loaded = load_photo(path, true);
    if (!loaded) return Unexpected(loaded.error());
    const cv::Mat grey = std::move(*loaded);
    if (size.empty()) size = grey.size();
    if (grey.size() != size)
      return Unexpected(path + ": size " + std::to_string(grey.cols) + "x" + std::to_string(grey.rows) +
                        " differs from the first image's " + std::to_string(size.width) + "x" +
                        std::to_string(size.height));
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(grey, pattern, corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
      report.skipped_images.push_back(path + ": no " + std::to_string(spec.columns) + "x" +
                                      std::to_string(spec.rows) + " board found");
      continue;
    }
    cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
    image_points.push_back(corners);
    views.push_back({grey, corners, spec.columns});
    object_points.push_back(board);
    report.used_images.push_back(path);
  }
  if (image_points.size() < 3)
    return Unexpected("the board was found in " + std::to_string(image_points.size()) +
                      " images; at least 3 views are needed");
  cv::Mat k, d;
  std::vector<cv::Mat> rvecs, tvecs;
  const double rms = cv::calibrateCamera(object_points, image_points, size, k, d, rvecs, tvecs);
  CameraModel& m = report.camera;
  m.image_width_px = size.width;
  m.image_height_px = size.height;
  m.fx_px = k.at<double>(0, 0);
  m.fy_px = k.at<double>(1, 1);
  m.cx_px = k.at<double>(0, 2);
  m.cy_px = k.at<double>(1, 2);
  for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i) m.distortion[static_cast<std::size_t>(i)] = d.at<double>(i);
  m.rms_px = rms;
  m.image_count = static_cast<int>(image_points.size());
  if (const auto gamma = chessboard_gamma(views)) {
    m.tone = ToneCurve{ToneCurve::Kind::kGamma, std::round(*gamma * 100) / 100};
    report.tone_note = "tone measured on the squares: " + tone_text(m.tone);
  } else {
    report.tone_note = "tone not measurable (the photos are too sharp for the squares to show it): srgb assumed";
  }
  return report;
}

}  // namespace scara::compiler
