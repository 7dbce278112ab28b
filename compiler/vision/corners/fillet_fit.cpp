// The fillet fit (see fillet_fit.hpp).
//
// In the wedge's frame (vertex at the origin, bisector along +x, half opening h) a fillet of
// radius R has its centre at d = R / sin h and touches the edges at x_t = R cos²h / sin h; its
// cap is {x < x_t, |y| < x tan h, outside the circle}. Blurred with a Gaussian of σ, the cap's
// share at (x, y) is ∫ φσ(u - x) c(u) du with c(u) the Gaussian's weight across the cap at depth
// u (exact: Φ differences between the circle's and the wedge's half-widths), taken by
// Gauss-Legendre over [0, d - R] (no circle yet) and over the circle's part as u = d - R cos θ,
// which keeps the integrand smooth where the circle's half-width starts as a square root. Each
// piece takes nodes by its depth in σ (kNodesPerSigma), so a cap many σ deep is integrated as
// closely as a small one.
#include "compiler/vision/corners/fillet_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "compiler/vision/shared/gauss_legendre.hpp"
#include "compiler/vision/shared/normal_cdf.hpp"
#include "compiler/vision/corners/wedge_fit.hpp"
#include "compiler/vision/shared/work_budget.hpp"

namespace scara::compiler::vision {
namespace {

constexpr double kMinContrast = 8;  // grey levels, as the wedge fit's (wedge_fit.hpp)
constexpr double kRadiusStep = 0.25;
// The interval's half width in standard errors: a part has tens of corners, and at 2 one sharp
// corner in 40 would read as a fillet; at 3, one in 700.
constexpr double kStandardErrors = 3;

constexpr int kMoves = 5;  // the vertex (x, y), σ, the two edges' angles
constexpr int kUnknowns = 2 + kMoves;
using Basis = Eigen::Matrix<double, kUnknowns, 1>;

struct Pixel {
  int column, row;                      // in the photo
  double x, y, level;                   // wedge frame, grey level
  double wedge;                         // the sharp wedge's share
  std::array<double, kMoves> moved{};  // its derivatives in the moves
};

// The cap's share at each pixel for one radius.
using Caps = std::vector<double>;

// Each node of a cap's share costs about as much as kCapNodeCost evaluations of a thin bar's
// level (an exponential and two or four Φ against the bar's 7 Φ): the unit of the work budget.
constexpr double kCapNodeCost = 0.6;

Caps cap_shares(const std::vector<Pixel>& pixels, double opening, double sigma, double radius, std::int64_t& cost) {
  const BlurredFilletCap cap(opening, radius, sigma);
  cost += static_cast<std::int64_t>(std::ceil(kCapNodeCost * cap.nodes())) * static_cast<std::int64_t>(pixels.size());
  Caps caps;
  caps.reserve(pixels.size());
  for (const Pixel& p : pixels) caps.push_back(cap.share(p.x, p.y));
  return caps;
}

// The model's terms at a pixel: 1 (for B), the filleted wedge's share (for A - B) and the sharp
// wedge's derivatives in the moves.
Basis model_basis(const Pixel& p, double cap) {
  Basis basis;
  basis[0] = 1;
  basis[1] = p.wedge - cap;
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

Solved least_squares(const std::vector<Pixel>& pixels, const Caps& caps) {
  Eigen::Matrix<double, kUnknowns, kUnknowns> normal = Eigen::Matrix<double, kUnknowns, kUnknowns>::Zero();
  Basis right = Basis::Zero();
  double sii = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Pixel& p = pixels[i];
    const Basis basis = model_basis(p, caps[i]);
    normal += basis * basis.transpose();
    right += basis * p.level;
    sii += p.level * p.level;
  }
  Solved out;
  out.solution = normal.ldlt().solve(right);
  out.ssr = std::max(0.0, sii - out.solution.dot(right));
  return out;
}

// How much the residuals' correlation between nearby pixels (the blur's and JPEG's doing)
// inflates the variance of the cap's estimate against independent pixels:
// g'ᵀ Γ g' / (γ(0) g'ᵀ g'), with g' the model's change with the radius less what the other terms
// explain, and Γ the residuals' autocovariance γ at offsets of up to kLagPx in either axis,
// Bartlett-weighted (a spatial HAC estimate: Conley, J. Econometrics 92, 1999). The change's own
// extent weighs the correlation: a cap a few px across is blind to the slow drifts that a
// first-order model makes the whole window's.
constexpr int kLagPx = 2;

// The caps at the fit's radius R and at max(0, R - kRadiusStep) and R + kRadiusStep.
double cap_variance_inflation(const std::vector<Pixel>& pixels, const Caps& caps, const Caps& narrower, const Caps& wider,
                              const Basis& solution) {
  const std::size_t n = pixels.size();
  std::vector<double> residual(n), change(n);
  Eigen::Matrix<double, kUnknowns, kUnknowns> normal = Eigen::Matrix<double, kUnknowns, kUnknowns>::Zero();
  Basis projected = Basis::Zero();
  int left = pixels.front().column, top = pixels.front().row, right = left, bottom = top;
  std::vector<Basis> bases(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pixel& p = pixels[i];
    const Basis& basis = bases[i] = model_basis(p, caps[i]);
    residual[i] = p.level - basis.dot(solution);
    change[i] = narrower[i] - wider[i];
    normal += basis * basis.transpose();
    projected += basis * change[i];
    left = std::min(left, p.column), right = std::max(right, p.column);
    top = std::min(top, p.row), bottom = std::max(bottom, p.row);
  }
  const Basis explained = normal.ldlt().solve(projected);
  double change_square = 0;
  for (std::size_t i = 0; i < n; ++i) {
    change[i] -= bases[i].dot(explained);
    change_square += change[i] * change[i];
  }
  const int width = right - left + 1;
  std::vector<int> at(static_cast<std::size_t>(width * (bottom - top + 1)), -1);
  for (std::size_t i = 0; i < n; ++i)
    at[static_cast<std::size_t>((pixels[i].row - top) * width + (pixels[i].column - left))] = static_cast<int>(i);
  // Over the pairs at offset (dx, dy): the residuals' mean product, and the change's sum of products.
  auto pairs = [&](int dx, int dy) {
    double residuals = 0, changes = 0;
    int count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int x = pixels[i].column + dx - left, y = pixels[i].row + dy - top;
      if (x < 0 || x >= width || y < 0 || y > bottom - top) continue;
      const int j = at[static_cast<std::size_t>(y * width + x)];
      if (j < 0) continue;
      residuals += residual[i] * residual[static_cast<std::size_t>(j)];
      changes += change[i] * change[static_cast<std::size_t>(j)];
      ++count;
    }
    return std::pair{count > 0 ? residuals / count : 0.0, changes};
  };
  const double variance = pairs(0, 0).first;
  if (variance <= 0 || change_square <= 0) return 1;
  double covariance = 0;
  for (int dy = -kLagPx; dy <= kLagPx; ++dy)
    for (int dx = -kLagPx; dx <= kLagPx; ++dx) {
      const auto [gamma, products] = pairs(dx, dy);
      covariance += (1 - std::abs(dx) / (kLagPx + 1.0)) * (1 - std::abs(dy) / (kLagPx + 1.0)) * gamma * products;
    }
  // Never below independent pixels' (the weighted sum of estimated covariances need not be).
  return std::max(1.0, covariance / (variance * change_square));
}

// The residual sum of squares at the grid's radii (k steps of kRadiusStep), each solved when
// first asked for: the minimum comes from a scan every px and the steps around its best, the
// interval's ends from the scan and the steps before its first radius beyond them, so a profile
// needs about 17 of the 49 radii. A second dip farther than 1 px from the scan's best would be
// missed.
class Profile {
  static constexpr std::size_t kCoarse = static_cast<std::size_t>(1 / kRadiusStep);  // the scan's step

 public:
  Profile(const std::vector<Pixel>& pixels, double opening, double sigma, std::size_t size, std::int64_t& cost)
      : pixels_(pixels), opening_(opening), sigma_(sigma), cost_(cost), caps_(size + 1), solved_(size) {}

  std::size_t size() const { return solved_.size(); }

  // The caps at radius k steps, k up to size() (one step beyond the grid).
  const Caps& caps(std::size_t k) {
    if (!caps_[k]) caps_[k] = cap_shares(pixels_, opening_, sigma_, static_cast<double>(k) * kRadiusStep, cost_);
    return *caps_[k];
  }

  const Solved& at(std::size_t k) {
    if (!solved_[k]) solved_[k] = least_squares(pixels_, caps(k));
    return *solved_[k];
  }

  // The first radius beyond `from` (upwards, or downwards) whose residual is above `level`: the
  // scan's radii first (solved already), then the steps between the first of them above the
  // level and the one before. Like the minimum, the profile is taken to be resolved by the scan's
  // 1 px: no bump above the level between two scanned radii under it.
  std::optional<std::size_t> first_above(std::size_t from, bool upwards, double level) {
    std::vector<std::size_t> scanned;  // beyond `from`, in the walk's order
    for (std::size_t k : scan())
      if (upwards ? k > from : k < from) scanned.push_back(k);
    if (!upwards) std::reverse(scanned.begin(), scanned.end());
    std::size_t before = from;
    for (std::size_t k : scanned) {
      if (at(k).ssr > level) {
        for (std::size_t step = upwards ? before + 1 : before - 1; step != k; upwards ? ++step : --step)
          if (at(step).ssr > level) return step;
        return k;
      }
      before = k;
    }
    return std::nullopt;
  }

  std::size_t minimum() {
    std::size_t best = 0;
    const auto consider = [&](std::size_t k) {
      if (at(k).ssr < at(best).ssr) best = k;
    };
    for (std::size_t k : scan()) consider(k);
    const std::size_t coarse = best;
    for (std::size_t k = coarse > kCoarse ? coarse - kCoarse + 1 : 0; k < std::min(size(), coarse + kCoarse); ++k) consider(k);
    return best;
  }

 private:
  // The scan's radii: every px, and the grid's last.
  std::vector<std::size_t> scan() const {
    std::vector<std::size_t> radii;
    for (std::size_t k = 0; k < size(); k += kCoarse) radii.push_back(k);
    if (radii.back() != size() - 1) radii.push_back(size() - 1);
    return radii;
  }

  const std::vector<Pixel>& pixels_;
  double opening_, sigma_;
  std::int64_t& cost_;
  std::vector<std::optional<Caps>> caps_;
  std::vector<std::optional<Solved>> solved_;
};

// The wedge: its vertex (photo px), its first edge's angle, its opening and its blur.
struct Wedge {
  double vx, vy, angle_a, opening, sigma;
};

// The pixels within `window` of the wedge's vertex and `band` of an edge, in its frame, with the
// sharp wedge's share and its derivatives in the moves.
std::vector<Pixel> window_pixels(const cv::Mat& grey, const Wedge& w, double window, double band) {
  const double bisector = w.angle_a + w.opening / 2, cb = std::cos(bisector), sb = std::sin(bisector);
  std::vector<Pixel> pixels;
  for (const GreyPixel& g : wedge_window(grey, {w.vx, w.vy}, w.angle_a, w.angle_a + w.opening, window, band)) {
    const double dx = g.column - w.vx, dy = g.row - w.vy;
    const double u = dx * cb + dy * sb, v = -dx * sb + dy * cb;
    const WedgeShareSlopes slopes = blurred_wedge_share_slopes(w.opening, w.sigma, u, v);
    // The vertex's moves are the photo's x and y, the slopes' the wedge frame's.
    pixels.push_back({g.column, g.row, u, v, g.level, blurred_wedge_share(w.opening, w.sigma, u, v, NormalCdf::kTable),
                      {slopes.vertex_x * cb - slopes.vertex_y * sb, slopes.vertex_x * sb + slopes.vertex_y * cb, slopes.sigma,
                       slopes.first_edge, slopes.second_edge}});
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

// Nodes per σ of a piece's depth, and at least: the cap's share within 3e-5 of the integral up
// to 12 px radii at σ 0.5 px (corners_test.cpp).
constexpr double kNodesPerSigma = 1.3;
constexpr int kMinNodes = 4;
// A node this many σ from the pixel's depth weighs under e^-18 of the nearest, as the reach: left out.
constexpr double kFarSigmas = 6;

int nodes_for(double depth_px, double sigma_px) {
  const double wanted = std::ceil(kNodesPerSigma * depth_px / sigma_px) + kMinNodes;
  return static_cast<int>(std::clamp(wanted, double{kMinNodes}, double{GaussLegendre::kMaxNodes}));
}

}  // namespace

BlurredFilletCap::BlurredFilletCap(double wedge_rad, double radius_px, double sigma_px) : sigma_(sigma_px) {
  if (radius_px <= 0) return;
  const double h = wedge_rad / 2, s = std::sin(h), c = std::cos(h), slope = std::tan(h);
  const double centre = radius_px / s, apex = centre - radius_px;
  cap_ = true;
  tangent_x_ = radius_px * c * c / s;
  half_chord_ = radius_px * c;
  const double to_share = 1 / (sigma_px * std::sqrt(2 * std::numbers::pi));  // the Gaussian's normalisation
  if (apex > 0) {
    const GaussLegendre& rule = gauss_legendre(nodes_for(apex, sigma_px));
    const double half = apex / 2;
    for (int i = 0; i < rule.nodes; ++i) {
      const double u = half + half * rule.x[static_cast<std::size_t>(i)];
      open_.push_back({u / sigma_px, u * slope / sigma_px, 0, half * rule.w[static_cast<std::size_t>(i)] * to_share});
    }
  }
  // Along the arc by θ from the apex: du = R sin θ dθ, at most R cos h.
  const double end = std::numbers::pi / 2 - h;
  if (end > 0) {
    const GaussLegendre& rule = gauss_legendre(nodes_for(end * half_chord_, sigma_px));
    const double half = end / 2;
    for (int i = 0; i < rule.nodes; ++i) {
      const double theta = half + half * rule.x[static_cast<std::size_t>(i)];
      const double u = centre - radius_px * std::cos(theta), disk = radius_px * std::sin(theta);
      arc_.push_back({u / sigma_px, u * slope / sigma_px, disk / sigma_px, half * rule.w[static_cast<std::size_t>(i)] * disk * to_share});
    }
  }
}

double BlurredFilletCap::share(double x_px, double y_px) const {
  const double reach = 6 * sigma_;
  if (!cap_ || x_px < -reach || x_px > tangent_x_ + reach || std::abs(y_px) > half_chord_ + reach) return 0;
  const double x = x_px / sigma_, y = y_px / sigma_;  // the nodes are in σ too
  double sum = 0;
  for (const Node& n : open_) {
    const double z = n.u - x;
    if (std::abs(z) > kFarSigmas) continue;
    sum += n.weight * std::exp(-0.5 * z * z) * (fast_normal_cdf(n.w - y) - fast_normal_cdf(-n.w - y));
  }
  for (const Node& n : arc_) {
    const double z = n.u - x;
    if (std::abs(z) > kFarSigmas) continue;
    sum += n.weight * std::exp(-0.5 * z * z) *
           (fast_normal_cdf(n.w - y) - fast_normal_cdf(n.disk - y) + fast_normal_cdf(-n.disk - y) - fast_normal_cdf(-n.w - y));
  }
  return sum;
}

namespace {

// The fit (fit_fillet), adding the work it did to cost.
std::optional<FilletFit> fit_fillet_once(const cv::Mat& grey, const FilletSeed& seed, std::int64_t& cost) {
  const auto angles = wedge_angles(seed.corner);
  if (!angles) return std::nullopt;
  const double opening = angles->opening_rad;
  Wedge wedge{seed.corner.vertex_px.x_px, seed.corner.vertex_px.y_px, angles->first_rad, opening, seed.sigma_px};
  const double band = 3 * seed.sigma_px + 1.5;
  // The window: within the clear stretch, and no farther than the tangent points of a fillet of
  // half the largest radius searched, plus the band (larger ones are told from the cap's start).
  const double window = std::min(seed.clear_px, 0.5 * seed.max_radius_px / std::tan(opening / 2) + 3 * seed.sigma_px + band);
  const int steps = std::max(1, static_cast<int>(std::floor(seed.max_radius_px / kRadiusStep)));
  std::vector<Pixel> pixels;
  std::optional<Profile> grid;
  std::size_t best = 0;
  // Twice: the second time about the wedge moved as the first fit's linearised moves say (the
  // lines' errors on the hard photo, up to a tenth of a px, are beyond the linearisation's reach).
  for (int pass = 0; pass < 2; ++pass) {
    pixels = window_pixels(grey, wedge, window, band);
    if (pixels.size() < 20 || std::abs(contrast(pixels)) < kMinContrast) return std::nullopt;
    grid.emplace(pixels, wedge.opening, wedge.sigma, static_cast<std::size_t>(steps) + 1, cost);
    best = grid->minimum();
    if (pass == 1) break;
    const Solved& at = grid->at(best);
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
  Solved at_fit = grid->at(best);
  std::optional<Caps> off_grid;  // the caps at the parabola's radius, when it fits better
  if (best > 0 && best + 1 < grid->size()) {  // the parabola through the grid's minimum and its neighbours
    const double a = grid->at(best - 1).ssr, b = grid->at(best).ssr, c = grid->at(best + 1).ssr;
    const double curvature = a - 2 * b + c;
    if (curvature > 0) {
      const double radius = fit.radius_px + 0.5 * kRadiusStep * (a - c) / curvature;
      Caps caps = cap_shares(pixels, wedge.opening, wedge.sigma, radius, cost);
      const Solved at = least_squares(pixels, caps);
      if (at.ssr < at_fit.ssr) {
        fit.radius_px = radius;
        at_fit = at;
        off_grid = std::move(caps);
      }
    }
  }
  const double ssr_min = at_fit.ssr;
  const auto caps_at = [&](double radius) { return cap_shares(pixels, wedge.opening, wedge.sigma, radius, cost); };
  const double inflation =
      off_grid ? cap_variance_inflation(pixels, *off_grid, caps_at(std::max(0.0, fit.radius_px - kRadiusStep)),
                                        caps_at(fit.radius_px + kRadiusStep), at_fit.solution)
               : cap_variance_inflation(pixels, grid->caps(best), grid->caps(best > 0 ? best - 1 : 0), grid->caps(best + 1),
                                        at_fit.solution);
  const double variance = inflation * ssr_min / static_cast<double>(pixels.size() - kUnknowns - 1);
  const double within = ssr_min + kStandardErrors * kStandardErrors * variance;
  // The profile's interval: where the residual crosses the fit's plus kStandardErrors²
  // variances, between the grid's radius k beyond it and its neighbour towards the minimum;
  // where that neighbour is beyond it too (a narrow profile whose minimum lies between them), on
  // the parabola through the minimum and k.
  const auto crossing = [&](std::size_t k, std::size_t inner) {
    const double at_k = static_cast<double>(k) * kRadiusStep, ssr_k = grid->at(k).ssr;
    if (grid->at(inner).ssr <= within)
      return at_k + (static_cast<double>(inner) - static_cast<double>(k)) * kRadiusStep * (ssr_k - within) /
                        (ssr_k - grid->at(inner).ssr);
    return fit.radius_px + (at_k - fit.radius_px) * std::sqrt((within - ssr_min) / (ssr_k - ssr_min));
  };
  fit.radius_low_px = 0;
  if (const auto k = grid->first_above(best, false, within)) fit.radius_low_px = crossing(*k, *k + 1);
  fit.searched_to_px = static_cast<double>(steps) * kRadiusStep;
  fit.radius_high_px = fit.searched_to_px;
  if (const auto k = grid->first_above(best, true, within)) fit.radius_high_px = crossing(*k, *k - 1);
  fit.radius_low_px = std::min(fit.radius_low_px, fit.radius_px);
  fit.radius_high_px = std::max(fit.radius_high_px, fit.radius_px);
  return fit;
}

}  // namespace

std::optional<FilletFit> fit_fillet(const cv::Mat& grey, const FilletSeed& seed, WorkBudget* budget) {
  if (budget && !budget->available()) return std::nullopt;
  std::int64_t cost = 0;
  const auto fit = fit_fillet_once(grey, seed, cost);
  if (budget) budget->spend(cost);
  return fit;
}

}  // namespace scara::compiler::vision
