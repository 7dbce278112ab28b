#pragma once
// The tone curve measured on chessboard photos (internal to the calibration stage).
//
// Black and white squares are the same size by construction, and the saddle corners that
// findChessboardCorners locates do not move with the tone curve. Read in the right tone, the
// blurred photo's half level between each square's plateau and its neighbours' lies on the
// true edges: the dark share of the black squares' quadrilaterals (1 minus what the blur and
// the tone take off) and of the white squares' (what they add) sum to 1. Read with too low a
// gamma, the dark parts shrink and the sum falls below 1; too high, it rises. The sum grows
// with the gamma, so one bisection finds it.
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <optional>
#include <vector>

namespace scara::compiler {

//! One view's squares: the encoded grey photo and its inner corners (findChessboardCorners'
//! order, `columns` per row).
struct ChessboardView {
  cv::Mat grey;  //!< CV_8U as decoded
  std::vector<cv::Point2f> corners;
  int columns = 0;
};

//! The gamma (1-4) that balances the views' black and white squares, or nothing when the
//! photos cannot tell (too sharp: the balance moves by under 0.004 between gamma 1 and 4).
std::optional<double> chessboard_gamma(const std::vector<ChessboardView>& views);

}  // namespace scara::compiler
