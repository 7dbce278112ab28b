// The blurred-wedge fit (see wedge_fit.hpp).
//
// A wedge of opening β with its vertex at the origin and its bisector along +x covers
// {x > 0, |y| < x tan(β/2)}; blurred with a Gaussian of σ its share at (x, y) is
//   ∫ φσ(u - x) (Φ((u tan(β/2) - y)/σ) + Φ((u tan(β/2) + y)/σ) - 1) du   over u > 0
// (the Gaussian's integral across the wedge is exact at each u), here by 24-point
// Gauss-Legendre over u within 6σ of x. A pixel's grey level is B + (A - B) share, the pixel's
// box folded into σ. The parameters: the vertex, the two edges' angles, σ, A and B.
#include "compiler/vision/corners/wedge_fit.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>
#include <vector>

#include "compiler/vision/shared/gauss_legendre.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"

namespace scara::compiler::vision {
namespace {

constexpr int kNodes = 24;
constexpr double kMinContrast = 8;  // grey levels, as the refinement's edges (subpixel_edges.hpp)

constexpr std::size_t kParams = 7;  // vx, vy, angle of edge a, angle of edge b, σ, A, B
using Params = Eigen::Matrix<double, kParams, 1>;

struct Pixel {
  double x, y, level;
};

// Share of the wedge of parameters p seen at pixel (x, y).
double share_at(const Params& p, double x, double y) {
  const double opening = p[3] - p[2];
  const double bisector = p[2] + opening / 2;
  const double c = std::cos(bisector), s = std::sin(bisector);
  const double dx = x - p[0], dy = y - p[1];
  return blurred_wedge_share(opening, p[4], dx * c + dy * s, -dx * s + dy * c);
}

double angle_between(double a, double b) { return std::abs(std::remainder(a - b, 2 * std::numbers::pi)); }

// The photo's levels minus the wedge's at the pixels, for Eigen's Levenberg-Marquardt; σ and
// the opening kept within what is still a blurred wedge.
struct Residuals : Eigen::DenseFunctor<double> {
  const std::vector<Pixel>& pixels;
  explicit Residuals(const std::vector<Pixel>& px)
      : Eigen::DenseFunctor<double>(static_cast<int>(kParams), static_cast<int>(px.size())), pixels(px) {}
  static Params kept_a_wedge(Params p) {
    p[4] = std::clamp(p[4], 0.3, 4.0);
    p[3] = std::clamp(p[3], p[2] + 0.02, p[2] + std::numbers::pi - 0.02);
    return p;
  }
  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& r) const {
    const Params q = kept_a_wedge(x);
    const std::vector<double>& share = shares(q);
    for (std::size_t i = 0; i < pixels.size(); ++i)
      r[static_cast<Eigen::Index>(i)] = pixels[i].level - (q[6] + (q[5] - q[6]) * share[i]);
    return 0;
  }
  // The wedge's shares at the pixels for q, kept for the last q: the solver asks for the
  // Jacobian where it last evaluated the residuals, and both need them.
  const std::vector<double>& shares(const Params& q) const {
    if (shares_for_ && std::memcmp(shares_for_->data(), q.data(), sizeof(double) * kParams) == 0) return shares_;
    shares_.resize(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) shares_[i] = share_at(q, pixels[i].x, pixels[i].y);
    shares_for_ = q;
    return shares_;
  }
  mutable std::optional<Params> shares_for_;
  mutable std::vector<double> shares_;
  // The share's slopes in the vertex, the angles and σ (blurred_wedge_share_slopes, turned from
  // the wedge's frame to the photo's); the levels enter linearly.
  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& jacobian) const {
    const Params q = kept_a_wedge(x);
    const std::vector<double>& shares_at_q = shares(q);
    const double opening = q[3] - q[2], bisector = q[2] + opening / 2, c = std::cos(bisector), s = std::sin(bisector);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      const double dx = pixels[i].x - q[0], dy = pixels[i].y - q[1];
      const WedgeShareSlopes slopes = blurred_wedge_share_slopes(opening, q[4], dx * c + dy * s, -dx * s + dy * c);
      const double contrast = -(q[5] - q[6]);
      jacobian(k, 0) = contrast * (slopes.vertex_x * c - slopes.vertex_y * s);
      jacobian(k, 1) = contrast * (slopes.vertex_x * s + slopes.vertex_y * c);
      jacobian(k, 2) = contrast * slopes.first_edge;
      jacobian(k, 3) = contrast * slopes.second_edge;
      jacobian(k, 4) = contrast * slopes.sigma;
      jacobian(k, 5) = -shares_at_q[i];
      jacobian(k, 6) = shares_at_q[i] - 1;
    }
    return 0;
  }
};

template <class Phi>
double wedge_share(double wedge_rad, double sigma_px, double x_px, double y_px, Phi phi) {
  const double hi = x_px + 6 * sigma_px;
  if (hi <= 0) return 0;
  const double lo = std::max(0.0, x_px - 6 * sigma_px);
  const double slope = std::tan(wedge_rad / 2);
  if (std::abs(y_px) - hi * slope > 6 * sigma_px) return 0;
  static const GaussLegendre& q = gauss_legendre(kNodes);
  const double half = (hi - lo) / 2, mid = (hi + lo) / 2;
  double sum = 0;
  for (int i = 0; i < kNodes; ++i) {
    const double u = mid + half * q.x[static_cast<std::size_t>(i)];
    const double z = (u - x_px) / sigma_px;
    const double across = phi((u * slope - y_px) / sigma_px) + phi((u * slope + y_px) / sigma_px) - 1;
    sum += q.w[static_cast<std::size_t>(i)] * std::exp(-0.5 * z * z) * across;
  }
  return sum * half / (sigma_px * std::sqrt(2 * std::numbers::pi));
}

}  // namespace

double blurred_wedge_share(double wedge_rad, double sigma_px, double x_px, double y_px, NormalCdf cdf) {
  if (cdf == NormalCdf::kTable)
    return wedge_share(wedge_rad, sigma_px, x_px, y_px, [](double z) { return fast_normal_cdf(z); });
  return wedge_share(wedge_rad, sigma_px, x_px, y_px, [](double z) { return normal_cdf(z); });
}

// A moving boundary changes a blurred region's share by the blur's weight along it times the
// boundary's outward speed (Reynolds' transport theorem). Along an edge's ray from the vertex,
// at t along it and n across, the weight's integral is φ(n/σ) Φ(t/σ) / σ and its first moment
// φ(n/σ) (φ(t/σ) + t/σ Φ(t/σ)); a turning edge moves r dα at r from the vertex, a moving vertex
// moves both edges, and more blur acts as σ ∇² (the heat equation in σ²/2).
WedgeShareSlopes blurred_wedge_share_slopes(double wedge_rad, double sigma_px, double x_px, double y_px) {
  const double h = wedge_rad / 2, c = std::cos(h), s = std::sin(h);
  const auto density = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi); };
  // Edge a along (c, -s), the wedge on its counter-clockwise side; edge b along (c, s), on its clockwise side.
  const double ta = (x_px * c - y_px * s) / sigma_px, na = (x_px * s + y_px * c) / sigma_px;
  const double tb = (x_px * c + y_px * s) / sigma_px, nb = (-x_px * s + y_px * c) / sigma_px;
  const double da = density(na), db = density(nb), pa = fast_normal_cdf(ta), pb = fast_normal_cdf(tb);
  const double fa = da * pa / sigma_px, fb = db * pb / sigma_px;  // the weight along each edge's ray
  WedgeShareSlopes out;
  // The outward normals: -(s, c) on edge a, (-s, c) on edge b.
  out.vertex_x = -s * fa - s * fb;
  out.vertex_y = -c * fa + c * fb;
  out.sigma = -na * fa + nb * fb;
  out.first_edge = -da * (density(ta) + ta * pa);
  out.second_edge = db * (density(tb) + tb * pb);
  return out;
}

std::optional<WedgeAngles> wedge_angles(const CornerRays& corner) {
  double angle_a = std::atan2(corner.a_dy, corner.a_dx), angle_b = std::atan2(corner.b_dy, corner.b_dx);
  double opening = std::remainder(angle_b - angle_a, 2 * std::numbers::pi);
  if (opening < 0) {
    std::swap(angle_a, angle_b);
    opening = -opening;
  }
  if (opening < 0.05 || opening > std::numbers::pi - 0.05) return std::nullopt;
  return WedgeAngles{angle_a, opening};
}

std::vector<GreyPixel> wedge_window(const cv::Mat& grey, PointPx vertex_px, double angle_a_rad, double angle_b_rad,
                                    double window_px, double band_px) {
  auto distance_to_ray = [&](double x, double y, double angle) {
    const double dx = x - vertex_px.x_px, dy = y - vertex_px.y_px;
    const double along = dx * std::cos(angle) + dy * std::sin(angle);
    return along <= 0 ? std::hypot(dx, dy) : std::abs(-dx * std::sin(angle) + dy * std::cos(angle));
  };
  std::vector<GreyPixel> pixels;
  const int r = static_cast<int>(std::ceil(std::max(0.0, window_px)));
  const int cx = static_cast<int>(std::lround(vertex_px.x_px)), cy = static_cast<int>(std::lround(vertex_px.y_px));
  for (int y = cy - r; y <= cy + r; ++y) {
    if (y < 0 || y >= grey.rows) continue;
    const auto* row = grey.ptr<unsigned char>(y);
    for (int x = cx - r; x <= cx + r; ++x) {
      if (x < 0 || x >= grey.cols) continue;
      if (distance_px({static_cast<double>(x), static_cast<double>(y)}, vertex_px) > window_px) continue;
      if (std::min(distance_to_ray(x, y, angle_a_rad), distance_to_ray(x, y, angle_b_rad)) > band_px) continue;
      pixels.push_back({x, y, static_cast<double>(row[x])});
    }
  }
  return pixels;
}

std::optional<WedgeFit> fit_wedge(const cv::Mat& grey, const WedgeSeed& seed) {
  const auto angles = wedge_angles(seed.corner);
  if (!angles) return std::nullopt;
  const double angle_a = angles->first_rad, opening = angles->opening_rad;
  Params p;
  p << seed.corner.vertex_px.x_px, seed.corner.vertex_px.y_px, angle_a, angle_a + opening, seed.sigma_px, 0, 0;
  // The window: pixels within the reach of the vertex and within 3σ + 1.5 px of an edge.
  const double band = 3 * seed.sigma_px + 1.5;
  std::vector<Pixel> pixels;
  for (const GreyPixel& g : wedge_window(grey, seed.corner.vertex_px, p[2], p[3], seed.reach_px, band))
    pixels.push_back({static_cast<double>(g.column), static_cast<double>(g.row), g.level});
  if (pixels.size() < 20) return std::nullopt;
  // The levels: means of the pixels the seed puts well inside and well outside.
  double inside = 0, outside = 0;
  int n_in = 0, n_out = 0;
  for (const Pixel& px : pixels) {
    const double share = share_at(p, px.x, px.y);
    if (share > 0.9) inside += px.level, ++n_in;
    if (share < 0.1) outside += px.level, ++n_out;
  }
  if (n_in == 0 || n_out == 0) return std::nullopt;
  p[5] = inside / n_in;
  p[6] = outside / n_out;
  const std::size_t m = pixels.size();
  Residuals residuals(pixels);
  Eigen::VectorXd fitted = p;
  Eigen::LevenbergMarquardt<Residuals> solver(residuals);
  solver.setMaxfev(60 * static_cast<Eigen::Index>(kParams));
  const Eigen::LevenbergMarquardtSpace::Status status = solver.minimize(fitted);
  const bool converged = status == Eigen::LevenbergMarquardtSpace::RelativeReductionTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall ||
                         status == Eigen::LevenbergMarquardtSpace::CosinusTooSmall;
  p = Residuals::kept_a_wedge(fitted);
  Eigen::VectorXd residual(static_cast<Eigen::Index>(m));
  residuals(p, residual);
  const double cost = residual.squaredNorm();
  if (!converged || std::abs(p[5] - p[6]) < kMinContrast) return std::nullopt;
  WedgeFit fit;
  fit.vertex_px = {p[0], p[1]};
  fit.opening_rad = p[3] - p[2];
  fit.sigma_px = p[4];
  fit.inside_level = p[5];
  fit.outside_level = p[6];
  fit.rms_level = std::sqrt(cost / static_cast<double>(m));
  fit.pixels = static_cast<int>(m);
  constexpr double kTurn = 10 * std::numbers::pi / 180;
  if (angle_between(p[2], angle_a) > kTurn || angle_between(p[3], angle_a + opening) > kTurn) return std::nullopt;
  if (fit.sigma_px < seed.sigma_px / 2 || fit.sigma_px > 2 * seed.sigma_px + 0.5) return std::nullopt;
  if (distance_px({p[0], p[1]}, seed.corner.vertex_px) > 3 * seed.sigma_px) return std::nullopt;
  return fit;
}

}  // namespace scara::compiler::vision
