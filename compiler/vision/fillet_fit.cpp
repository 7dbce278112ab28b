// The fillet fit (see fillet_fit.hpp).
//
// In the wedge's frame (vertex at the origin, bisector along +x, half opening h) a fillet of
// radius R has its centre at d = R / sin h and touches the edges at x_t = R cos²h / sin h; its
// cap is {x < x_t, |y| < x tan h, outside the circle}. Blurred with a Gaussian of σ, the cap's
// share at (x, y) is ∫ φσ(u - x) c(u) du with c(u) the Gaussian's weight across the cap at depth
// u (exact: Φ differences between the circle's and the wedge's half-widths), taken by Simpson's
// rule over [0, d - R] (no circle yet) and over the circle's part as u = d - R cos θ, which keeps
// the integrand smooth where the circle's half-width starts as a square root.
#include "compiler/vision/fillet_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Dense>

#include "compiler/vision/normal_cdf.hpp"
#include "compiler/vision/wedge_fit.hpp"

namespace scara::compiler::vision {
namespace {

constexpr int kIntervals = 12;      // Simpson's rule, per piece
constexpr double kMinContrast = 8;  // grey levels, as the wedge fit's (wedge_fit.hpp)
constexpr double kRadiusStep = 0.25;

template <class F>
double simpson(F f, double a, double b) {
  if (b <= a) return 0;
  const double h = (b - a) / kIntervals;
  double sum = f(a) + f(b);
  for (int i = 1; i < kIntervals; ++i) sum += (i % 2 ? 4 : 2) * f(a + i * h);
  return sum * h / 3;
}

constexpr int kMoves = 5;  // the vertex (x, y), σ, the two edges' angles
constexpr int kUnknowns = 2 + kMoves;
using Basis = Eigen::Matrix<double, kUnknowns, 1>;

struct Pixel {
  int column, row;                      // in the photo
  double x, y, level;                   // wedge frame, grey level
  double wedge;                         // the sharp wedge's share
  std::array<double, kMoves> moved{};  // its derivatives in the moves
};

// The model's terms at a pixel: 1 (for B), the filleted wedge's share (for A - B) and the sharp
// wedge's derivatives in the moves.
Basis model_basis(const Pixel& p, double opening, double sigma, double radius) {
  Basis basis;
  basis[0] = 1;
  basis[1] = p.wedge - blurred_fillet_cap_share(opening, radius, sigma, p.x, p.y);
  for (int k = 0; k < kMoves; ++k) basis[2 + k] = p.moved[static_cast<std::size_t>(k)];
  return basis;
}

// The residual sum of squares of B + (A - B)(wedge - cap(R)) with the wedge moved, linearised in
// the moves (the lines' own errors, a few hundredths of a px or a fraction of a degree, and the
// ring's median σ against the corner's would read as a fillet at wide openings): A, B and the
// moves by linear least squares.
struct Solved {
  double ssr = 0;
  Basis solution = Basis::Zero();  // B, A - B, (A - B) times each move
};

Solved least_squares(const std::vector<Pixel>& pixels, double opening, double sigma, double radius) {
  Eigen::Matrix<double, kUnknowns, kUnknowns> normal = Eigen::Matrix<double, kUnknowns, kUnknowns>::Zero();
  Basis right = Basis::Zero();
  double sii = 0;
  for (const Pixel& p : pixels) {
    const Basis basis = model_basis(p, opening, sigma, radius);
    normal += basis * basis.transpose();
    right += basis * p.level;
    sii += p.level * p.level;
  }
  Solved out;
  out.solution = normal.ldlt().solve(right);
  out.ssr = std::max(0.0, sii - out.solution.dot(right));
  return out;
}

// How much the residuals' correlation between neighbouring pixels (the blur's and JPEG's doing)
// inflates the variance of what a least-squares fit of smooth shapes estimates, against
// independent pixels: (1 + ρx)/(1 - ρx) · (1 + ρy)/(1 - ρy) with ρ each axis's lag-one correlation
// (the effective sample size of a first-order autoregressive noise).
double correlation_inflation(const std::vector<Pixel>& pixels, double opening, double sigma, double radius,
                             const Basis& solution) {
  std::vector<double> residual(pixels.size());
  int left = pixels.front().column, top = pixels.front().row, right = left, bottom = top;
  for (const Pixel& p : pixels) {
    left = std::min(left, p.column), right = std::max(right, p.column);
    top = std::min(top, p.row), bottom = std::max(bottom, p.row);
  }
  const int width = right - left + 1;
  std::vector<int> at(static_cast<std::size_t>(width * (bottom - top + 1)), -1);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Pixel& p = pixels[i];
    residual[i] = p.level - model_basis(p, opening, sigma, radius).dot(solution);
    at[static_cast<std::size_t>((p.row - top) * width + (p.column - left))] = static_cast<int>(i);
  }
  auto lag_one = [&](int dx, int dy) {
    double product = 0, square = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const int x = pixels[i].column + dx - left, y = pixels[i].row + dy - top;
      if (x >= width || y > bottom - top) continue;
      const int j = at[static_cast<std::size_t>(y * width + x)];
      if (j < 0) continue;
      product += residual[i] * residual[static_cast<std::size_t>(j)];
      square += 0.5 * (residual[i] * residual[i] + residual[static_cast<std::size_t>(j)] * residual[static_cast<std::size_t>(j)]);
    }
    return square > 0 ? std::clamp(product / square, 0.0, 0.9) : 0.0;
  };
  const double rx = lag_one(1, 0), ry = lag_one(0, 1);
  return (1 + rx) / (1 - rx) * (1 + ry) / (1 - ry);
}

// The wedge: its vertex (photo px), its first edge's angle, its opening and its blur.
struct Wedge {
  double vx, vy, angle_a, opening, sigma;
};

// The pixels within `window` of the wedge's vertex and `band` of an edge, in its frame, with the
// sharp wedge's share and its derivatives in the moves.
std::vector<Pixel> window_pixels(const cv::Mat& grey, const Wedge& w, double window, double band) {
  const double bisector = w.angle_a + w.opening / 2, cb = std::cos(bisector), sb = std::sin(bisector);
  // The share at image offset (dx, dy) from the vertex of the wedge moved by m.
  const auto share = [&](double dx, double dy, const std::array<double, kMoves>& m) {
    const double a = w.angle_a + m[3], b = w.angle_a + w.opening + m[4], bi = (a + b) / 2;
    const double ex = dx - m[0], ey = dy - m[1];
    return blurred_wedge_share(b - a, w.sigma + m[2], ex * std::cos(bi) + ey * std::sin(bi),
                               -ex * std::sin(bi) + ey * std::cos(bi));
  };
  static constexpr std::array<double, kMoves> kSteps{0.05, 0.05, 0.05, 0.005, 0.005};
  std::vector<Pixel> pixels;
  for (const GreyPixel& g : wedge_window(grey, {w.vx, w.vy}, w.angle_a, w.angle_a + w.opening, window, band)) {
    const double dx = g.column - w.vx, dy = g.row - w.vy;
    const double u = dx * cb + dy * sb, v = -dx * sb + dy * cb;
    Pixel p{g.column, g.row, u, v, g.level, blurred_wedge_share(w.opening, w.sigma, u, v), {}};
    for (std::size_t k = 0; k < kMoves; ++k) {
      std::array<double, kMoves> plus{}, minus{};
      plus[k] = kSteps[k];
      minus[k] = -kSteps[k];
      p.moved[k] = (share(dx, dy, plus) - share(dx, dy, minus)) / (2 * kSteps[k]);
    }
    pixels.push_back(p);
  }
  return pixels;
}

double contrast(const std::vector<Pixel>& pixels) {
  double sm = 0, smm = 0, si = 0, sim = 0;
  for (const Pixel& p : pixels) {
    sm += p.wedge;
    smm += p.wedge * p.wedge;
    si += p.level;
    sim += p.level * p.wedge;
  }
  const double n = static_cast<double>(pixels.size()), det = n * smm - sm * sm;
  return det > 0 ? (n * sim - sm * si) / det : 0;
}

}  // namespace

double blurred_fillet_cap_share(double wedge_rad, double radius_px, double sigma_px, double x_px, double y_px) {
  if (radius_px <= 0) return 0;
  const double h = wedge_rad / 2, s = std::sin(h), c = std::cos(h), slope = std::tan(h);
  const double centre = radius_px / s, apex = centre - radius_px, tangent_x = radius_px * c * c / s;
  const double reach = 6 * sigma_px;
  if (x_px < -reach || x_px > tangent_x + reach || std::abs(y_px) > radius_px * c + reach) return 0;
  auto weight = [&](double u) {
    const double z = (u - x_px) / sigma_px;
    return std::exp(-0.5 * z * z);
  };
  auto across = [&](double u, double disk) {
    const double w = u * slope;
    return normal_cdf((w - y_px) / sigma_px) - normal_cdf((disk - y_px) / sigma_px) +
           normal_cdf((-disk - y_px) / sigma_px) - normal_cdf((-w - y_px) / sigma_px);
  };
  const double open = simpson([&](double u) { return weight(u) * across(u, 0); }, 0, apex);
  const double arc = simpson(
      [&](double theta) {
        const double u = centre - radius_px * std::cos(theta), disk = radius_px * std::sin(theta);
        return weight(u) * across(u, disk) * disk;
      },
      0, std::numbers::pi / 2 - h);
  return (open + arc) / (sigma_px * std::sqrt(2 * std::numbers::pi));
}

std::optional<FilletFit> fit_fillet(const cv::Mat& grey, const FilletSeed& seed) {
  const auto angles = wedge_angles(seed.corner);
  if (!angles) return std::nullopt;
  const double opening = angles->opening_rad;
  Wedge wedge{seed.corner.vertex_px.x_px, seed.corner.vertex_px.y_px, angles->first_rad, opening, seed.sigma_px};
  const double band = 3 * seed.sigma_px + 1.5;
  // The window: within the clear stretch, and no farther than the tangent points of a fillet of
  // half the largest radius searched, plus the band (larger ones are told from the cap's start).
  const double window = std::min(seed.clear_px, 0.5 * seed.max_radius_px / std::tan(opening / 2) + 3 * seed.sigma_px + band);
  const int steps = std::max(1, static_cast<int>(std::floor(seed.max_radius_px / kRadiusStep)));
  std::vector<Solved> grid(static_cast<std::size_t>(steps) + 1);
  std::vector<Pixel> pixels;
  std::size_t best = 0;
  // Twice: the second time about the wedge moved as the first fit's linearised moves say (the
  // lines' errors on the hard photo, up to a tenth of a px, are beyond the linearisation's reach).
  for (int pass = 0; pass < 2; ++pass) {
    pixels = window_pixels(grey, wedge, window, band);
    if (pixels.size() < 20 || std::abs(contrast(pixels)) < kMinContrast) return std::nullopt;
    best = 0;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      grid[k] = least_squares(pixels, wedge.opening, wedge.sigma, static_cast<double>(k) * kRadiusStep);
      if (grid[k].ssr < grid[best].ssr) best = k;
    }
    if (pass == 1) break;
    const Solved& at = grid[best];
    if (std::abs(at.solution[1]) < kMinContrast) return std::nullopt;
    std::array<double, kMoves> move{};
    for (std::size_t k = 0; k < kMoves; ++k) move[k] = at.solution[static_cast<Eigen::Index>(2 + k)] / at.solution[1];
    // Moves beyond a blurred edge's width are not a small correction of the seed: no fit.
    if (std::hypot(move[0], move[1]) > wedge.sigma || std::abs(move[2]) > wedge.sigma / 2 ||
        std::max(std::abs(move[3]), std::abs(move[4])) > 0.1)
      return std::nullopt;
    wedge = {wedge.vx + move[0], wedge.vy + move[1], wedge.angle_a + move[3], wedge.opening + move[4] - move[3],
             wedge.sigma + move[2]};
  }
  FilletFit fit;
  fit.radius_px = static_cast<double>(best) * kRadiusStep;
  Solved at_fit = grid[best];
  if (best > 0 && best + 1 < grid.size()) {  // the parabola through the grid's minimum and its neighbours
    const double a = grid[best - 1].ssr, b = grid[best].ssr, c = grid[best + 1].ssr;
    const double curvature = a - 2 * b + c;
    if (curvature > 0) {
      const double radius = fit.radius_px + 0.5 * kRadiusStep * (a - c) / curvature;
      const Solved at = least_squares(pixels, wedge.opening, wedge.sigma, radius);
      if (at.ssr < at_fit.ssr) {
        fit.radius_px = radius;
        at_fit = at;
      }
    }
  }
  const double ssr_min = at_fit.ssr;
  const double inflation = correlation_inflation(pixels, wedge.opening, wedge.sigma, fit.radius_px, at_fit.solution);
  const double variance = inflation * ssr_min / static_cast<double>(pixels.size() - kUnknowns - 1);
  const double within = ssr_min + 4 * variance;
  // The profile's interval: where the grid's residual crosses the fit's plus 4 variances.
  fit.radius_low_px = 0;
  for (std::size_t k = best; k-- > 0;)
    if (grid[k].ssr > within) {
      fit.radius_low_px = (static_cast<double>(k) + (grid[k].ssr - within) / (grid[k].ssr - grid[k + 1].ssr)) * kRadiusStep;
      break;
    }
  fit.searched_to_px = static_cast<double>(steps) * kRadiusStep;
  fit.radius_high_px = fit.searched_to_px;
  for (std::size_t k = best + 1; k < grid.size(); ++k)
    if (grid[k].ssr > within) {
      fit.radius_high_px = (static_cast<double>(k) - (grid[k].ssr - within) / (grid[k].ssr - grid[k - 1].ssr)) * kRadiusStep;
      break;
    }
  fit.radius_low_px = std::min(fit.radius_low_px, fit.radius_px);
  fit.radius_high_px = std::max(fit.radius_high_px, fit.radius_px);
  return fit;
}

}  // namespace scara::compiler::vision
