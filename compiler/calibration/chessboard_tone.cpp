// The tone curve from chessboard squares (see chessboard_tone.hpp).
#include "compiler/calibration/chessboard_tone.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace scara::compiler {
namespace {

// One square: its encoded pixels (inside its quadrilateral), its inner pixels' median and its
// 4-neighbours.
struct Square {
  std::vector<std::uint8_t> pixels;
  std::vector<std::uint8_t> inner;  // within the middle half of the quadrilateral
  std::vector<int> neighbours;
  bool black = false;
};

bool inside(const std::array<cv::Point2f, 4>& q, cv::Point2f p) {
  bool positive = false, negative = false;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2f a = q[static_cast<std::size_t>(i)], b = q[static_cast<std::size_t>((i + 1) % 4)];
    const double c = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    positive = positive || c > 0;
    negative = negative || c < 0;
  }
  return !(positive && negative);
}

std::vector<Square> squares_of(const ChessboardView& view) {
  const int columns = view.columns, rows = static_cast<int>(view.corners.size()) / columns;
  std::vector<Square> squares;
  if (columns < 2 || rows < 2) return squares;
  const int sc = columns - 1, sr = rows - 1;
  squares.resize(static_cast<std::size_t>(sc * sr));
  for (int j = 0; j < sr; ++j)
    for (int i = 0; i < sc; ++i) {
      Square& s = squares[static_cast<std::size_t>(j * sc + i)];
      const auto corner = [&](int c, int r) { return view.corners[static_cast<std::size_t>(r * columns + c)]; };
      const std::array<cv::Point2f, 4> q{corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)};
      const cv::Point2f centre = (q[0] + q[1] + q[2] + q[3]) * 0.25f;
      std::array<cv::Point2f, 4> half;
      for (std::size_t k = 0; k < 4; ++k) half[k] = centre + (q[k] - centre) * 0.5f;
      const cv::Rect box = cv::boundingRect(std::vector<cv::Point2f>(q.begin(), q.end())) &
                           cv::Rect(0, 0, view.grey.cols, view.grey.rows);
      for (int y = box.y; y < box.y + box.height; ++y)
        for (int x = box.x; x < box.x + box.width; ++x) {
          const cv::Point2f p(static_cast<float>(x), static_cast<float>(y));
          if (!inside(q, p)) continue;
          const std::uint8_t v = view.grey.at<std::uint8_t>(y, x);
          s.pixels.push_back(v);
          if (inside(half, p)) s.inner.push_back(v);
        }
      if (i > 0) s.neighbours.push_back(j * sc + i - 1);
      if (i + 1 < sc) s.neighbours.push_back(j * sc + i + 1);
      if (j > 0) s.neighbours.push_back((j - 1) * sc + i);
      if (j + 1 < sr) s.neighbours.push_back((j + 1) * sc + i);
    }
  return squares;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The dark share of the black squares plus that of the white ones, with the photo read as gamma g.
double balance(const std::vector<std::vector<Square>>& views, double g) {
  std::array<double, 256> linear{};
  for (int v = 0; v < 256; ++v) linear[static_cast<std::size_t>(v)] = std::pow(v / 255.0, g);
  double black_sum = 0, white_sum = 0;
  int black = 0, white = 0;
  for (const auto& squares : views) {
    std::vector<double> plateau(squares.size());
    for (std::size_t s = 0; s < squares.size(); ++s) {
      std::vector<double> l;
      for (std::uint8_t v : squares[s].inner) l.push_back(linear[v]);
      plateau[s] = median(std::move(l));
    }
    for (std::size_t s = 0; s < squares.size(); ++s) {
      const Square& sq = squares[s];
      if (sq.pixels.empty() || sq.neighbours.empty()) continue;
      double others = 0;
      for (int n : sq.neighbours) others += plateau[static_cast<std::size_t>(n)];
      const double mid = (plateau[s] + others / static_cast<double>(sq.neighbours.size())) / 2;
      int dark = 0;
      for (std::uint8_t v : sq.pixels) dark += linear[v] < mid;
      const double share = static_cast<double>(dark) / static_cast<double>(sq.pixels.size());
      (sq.black ? black_sum : white_sum) += share;
      ++(sq.black ? black : white);
    }
  }
  if (black == 0 || white == 0) return 1;
  return black_sum / black + white_sum / white;
}

}  // namespace

std::optional<double> chessboard_gamma(const std::vector<ChessboardView>& views) {
  std::vector<std::vector<Square>> all;
  for (const ChessboardView& view : views) {
    std::vector<Square> squares = squares_of(view);
    if (squares.empty()) continue;
    // A square is black when its inner median is below the median of its neighbours' (the colours alternate).
    std::vector<double> inner(squares.size());
    for (std::size_t s = 0; s < squares.size(); ++s)
      inner[s] = median(std::vector<double>(squares[s].inner.begin(), squares[s].inner.end()));
    for (std::size_t s = 0; s < squares.size(); ++s) {
      std::vector<double> others;
      for (int n : squares[s].neighbours) others.push_back(inner[static_cast<std::size_t>(n)]);
      squares[s].black = inner[s] < median(std::move(others));
    }
    all.push_back(std::move(squares));
  }
  if (all.empty()) return std::nullopt;
  double lo = 1, hi = 4;
  const double at_lo = balance(all, lo) - 1, at_hi = balance(all, hi) - 1;
  if (at_hi - at_lo < 0.004) return std::nullopt;
  if (at_lo >= 0) return lo;
  if (at_hi <= 0) return hi;
  for (int i = 0; i < 30; ++i) {
    const double g = (lo + hi) / 2;
    (balance(all, g) < 1 ? lo : hi) = g;
  }
  return (lo + hi) / 2;
}

}  // namespace scara::compiler
