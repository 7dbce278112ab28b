// Plane fits px -> mm: the paper's per-axis fit, least-squares affine, normalised DLT
// homography refined by Gauss-Newton on the mm residuals.
#include <Eigen/Dense>

#include <cmath>

#include "compiler/calibration/calibration.hpp"
#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using Matrix3 = Eigen::Matrix3d;

// Below this ratio of singular values of the centred pixel coordinates the points are
// treated as collinear (fit refused); below kNearCollinear a warning is printed.
constexpr double kCollinear = 1e-6;
constexpr double kNearCollinear = 0.05;

std::array<double, 9> to_array(const Matrix3& h) {
  std::array<double, 9> a{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[static_cast<std::size_t>(3 * r + c)] = h(r, c);
  return a;
}

// Ratio smallest/largest singular value of the centred pixel coordinates (0: collinear).
double spread_ratio(const std::vector<PointPair>& pairs) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pairs) mean += Eigen::Vector2d(p.p_img_px.x_px, p.p_img_px.y_px);
  mean /= static_cast<double>(pairs.size());
  Eigen::MatrixXd centred(pairs.size(), 2);
  for (std::size_t i = 0; i < pairs.size(); ++i)
    centred.row(static_cast<Eigen::Index>(i)) =
        (Eigen::Vector2d(pairs[i].p_img_px.x_px, pairs[i].p_img_px.y_px) - mean).transpose();
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  return s(0) > 0 ? s(1) / s(0) : 0.0;
}

// y = a·x + b by least squares (exact for two points).
Expected<std::pair<double, double>, FitFailure> line_fit(const std::vector<double>& x, const std::vector<double>& y,
                                                         const char* what) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double det = n * sxx - sx * sx;
  if (!(std::abs(det) > 1e-12 * std::max(1.0, n * sxx)))
    return Unexpected(FitFailure{std::string("paper model: all points have the same ") + what +
                                 ", so that axis cannot be fitted"});
  const double a = (n * sxy - sx * sy) / det;
  return std::pair{a, (sy - a * sx) / n};
}

Expected<Calibration, FitFailure> fit_paper(const std::vector<PointPair>& pairs) {
  Calibration c;
  c.model = PlaneModel::kPaper;
  PaperCoefficients k;
  if (pairs.size() == 4) {
    // Eq. 3a-3d: x from points 1 and 3, y from points 3 and 4.
    const auto& p1 = pairs[0];
    const auto& p3 = pairs[2];
    const auto& p4 = pairs[3];
    const double dy_px = p3.p_img_px.y_px - p1.p_img_px.y_px;
    const double dx_px = p4.p_img_px.x_px - p3.p_img_px.x_px;
    if (dy_px == 0) return Unexpected(FitFailure{"paper model: points 1 and 3 have the same py"});
    if (dx_px == 0) return Unexpected(FitFailure{"paper model: points 3 and 4 have the same px"});
    k.m = (p3.p_mm.x_mm - p1.p_mm.x_mm) / dy_px;
    k.n = p1.p_mm.x_mm - k.m * p1.p_img_px.y_px;
    k.k = (p4.p_mm.y_mm - p3.p_mm.y_mm) / dx_px;
    k.l = p3.p_mm.y_mm - k.k * p3.p_img_px.x_px;
  } else {
    std::vector<double> px, py, x, y;
    for (const auto& p : pairs) {
      px.push_back(p.p_img_px.x_px);
      py.push_back(p.p_img_px.y_px);
      x.push_back(p.p_mm.x_mm);
      y.push_back(p.p_mm.y_mm);
    }
    auto fx = line_fit(py, x, "py");
    if (!fx) return Unexpected(fx.error());
    auto fy = line_fit(px, y, "px");
    if (!fy) return Unexpected(fy.error());
    k.m = fx->first;
    k.n = fx->second;
    k.k = fy->first;
    k.l = fy->second;
  }
  c.paper = k;
  c.px_to_mm = {0, k.m, k.n, k.k, 0, k.l, 0, 0, 1};
  return c;
}

Expected<Calibration, FitFailure> fit_affine(const std::vector<PointPair>& pairs) {
  const auto n = static_cast<Eigen::Index>(pairs.size());
  Eigen::MatrixXd a(n, 3);
  Eigen::MatrixXd b(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = pairs[static_cast<std::size_t>(i)];
    a.row(i) << p.p_img_px.x_px, p.p_img_px.y_px, 1.0;
    b.row(i) << p.p_mm.x_mm, p.p_mm.y_mm;
  }
  const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(b);
  Calibration c;
  c.model = PlaneModel::kAffine;
  c.px_to_mm = {x(0, 0), x(1, 0), x(2, 0), x(0, 1), x(1, 1), x(2, 1), 0, 0, 1};
  return c;
}

// Similarity that moves the points' centroid to 0 and their mean distance to √2 (Hartley).
Matrix3 normaliser(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double spread = 0;
  for (const auto& p : points) spread += (p - mean).norm();
  spread /= static_cast<double>(points.size());
  const double s = spread > 0 ? std::sqrt(2.0) / spread : 1.0;
  Matrix3 t;
  t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  return t;
}

Eigen::Vector2d apply(const Matrix3& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return q.head<2>() / q.z();
}

Expected<Calibration, FitFailure> fit_homography(const std::vector<PointPair>& pairs) {
  std::vector<Eigen::Vector2d> src, dst;
  for (const auto& p : pairs) {
    src.emplace_back(p.p_img_px.x_px, p.p_img_px.y_px);
    dst.emplace_back(p.p_mm.x_mm, p.p_mm.y_mm);
  }
  const Matrix3 ts = normaliser(src);
  const Matrix3 td = normaliser(dst);
  const auto n = static_cast<Eigen::Index>(pairs.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 9);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d s = apply(ts, src[static_cast<std::size_t>(i)]);
    const Eigen::Vector2d d = apply(td, dst[static_cast<std::size_t>(i)]);
    a.row(2 * i) << -s.x(), -s.y(), -1, 0, 0, 0, d.x() * s.x(), d.x() * s.y(), d.x();
    a.row(2 * i + 1) << 0, 0, 0, -s.x(), -s.y(), -1, d.y() * s.x(), d.y() * s.y(), d.y();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  // 8 constraints must be independent: the 8th singular value (index 7) must not vanish.
  if (sv.size() >= 8 && sv(7) < 1e-9 * sv(0))
    return Unexpected(FitFailure{"homography: the points do not fix a projective map (three or more collinear?)"});
  const Eigen::VectorXd v = svd.matrixV().col(8);
  Matrix3 hn;
  hn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  Matrix3 h = td.inverse() * hn * ts;
  h /= h(2, 2);

  // Gauss-Newton on the 8 parameters (h22 = 1), minimising the mm residuals.
  for (int iteration = 0; iteration < 20; ++iteration) {
    Eigen::MatrixXd j(2 * n, 8);
    Eigen::VectorXd r(2 * n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector2d& s = src[static_cast<std::size_t>(i)];
      const Eigen::Vector3d q = h * Eigen::Vector3d(s.x(), s.y(), 1.0);
      const double w = q.z();
      const Eigen::Vector2d f = q.head<2>() / w;
      r.segment<2>(2 * i) = f - dst[static_cast<std::size_t>(i)];
      j.row(2 * i) << s.x() / w, s.y() / w, 1 / w, 0, 0, 0, -f.x() * s.x() / w, -f.x() * s.y() / w;
      j.row(2 * i + 1) << 0, 0, 0, s.x() / w, s.y() / w, 1 / w, -f.y() * s.x() / w, -f.y() * s.y() / w;
    }
    const Eigen::VectorXd step = j.colPivHouseholderQr().solve(-r);
    if (!step.allFinite()) break;
    for (int k = 0; k < 8; ++k) h(k / 3, k % 3) += step(k);
    if (step.norm() < 1e-15 * (1 + h.norm())) break;
  }
  double sign = 0;
  for (const auto& s : src) {
    const double w = (h * Eigen::Vector3d(s.x(), s.y(), 1.0)).z();
    if (sign == 0) sign = w;
    if (w * sign <= 0) return Unexpected(FitFailure{"homography: the points straddle the horizon of the fit"});
  }
  if (!h.allFinite()) return Unexpected(FitFailure{"homography: the fit did not converge"});
  Calibration c;
  c.model = PlaneModel::kHomography;
  c.px_to_mm = to_array(h);
  return c;
}

Expected<Calibration, FitFailure> fit_model(const std::vector<PointPair>& pairs, PlaneModel model) {
  switch (model) {
    case PlaneModel::kPaper: return fit_paper(pairs);
    case PlaneModel::kAffine: return fit_affine(pairs);
    case PlaneModel::kHomography: return fit_homography(pairs);
  }
  return Unexpected(FitFailure{"unknown model"});
}

Residual residual_at(const Calibration& c, const PointPair& p) {
  const geometry::PointMm f = px_to_mm(c, p.p_img_px);
  Residual r;
  r.dx_mm = f.x_mm - p.p_mm.x_mm;
  r.dy_mm = f.y_mm - p.p_mm.y_mm;
  r.norm_mm = std::hypot(r.dx_mm, r.dy_mm);
  return r;
}

}  // namespace

int minimum_points(PlaneModel model) {
  switch (model) {
    case PlaneModel::kPaper: return 2;
    case PlaneModel::kAffine: return 3;
    case PlaneModel::kHomography: return 4;
  }
  return 0;
}

PlaneModel default_model(int point_count) {
  if (point_count >= 6) return PlaneModel::kHomography;
  if (point_count >= 3) return PlaneModel::kAffine;
  return PlaneModel::kPaper;
}

Expected<FitReport, FitFailure> fit(const std::vector<PointPair>& pairs, PlaneModel model) {
  const int count = static_cast<int>(pairs.size());
  if (count < minimum_points(model))
    return Unexpected(FitFailure{std::string(to_string(model)) + " needs at least " +
                                 std::to_string(minimum_points(model)) + " points, got " + std::to_string(count)});
  if (count > kMaxPointPairs)
    return Unexpected(FitFailure{std::to_string(count) + " points: at most " + std::to_string(kMaxPointPairs) + " are fitted"});
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    if (!std::isfinite(p.p_img_px.x_px) || !std::isfinite(p.p_img_px.y_px) || !std::isfinite(p.p_mm.x_mm) ||
        !std::isfinite(p.p_mm.y_mm))
      return Unexpected(FitFailure{"point " + std::to_string(i + 1) + " has a non-finite number"});
    if (std::abs(p.p_img_px.x_px) > kMaxAbsPx || std::abs(p.p_img_px.y_px) > kMaxAbsPx)
      return Unexpected(FitFailure{"point " + std::to_string(i + 1) + ": a pixel coordinate beyond " + scara::format_shortest(kMaxAbsPx) + " px"});
    if (std::abs(p.p_mm.x_mm) > kMaxAbsMm || std::abs(p.p_mm.y_mm) > kMaxAbsMm)
      return Unexpected(FitFailure{"point " + std::to_string(i + 1) + ": a coordinate beyond " + scara::format_shortest(kMaxAbsMm) + " mm"});
    for (std::size_t j = 0; j < i; ++j)
      if (pairs[j].p_img_px.x_px == p.p_img_px.x_px && pairs[j].p_img_px.y_px == p.p_img_px.y_px)
        return Unexpected(FitFailure{"points " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                                     " have the same pixel"});
  }
  FitReport report;
  if (model != PlaneModel::kPaper) {
    const double ratio = spread_ratio(pairs);
    if (ratio < kCollinear)
      return Unexpected(FitFailure{std::string(to_string(model)) +
                                   ": the points are collinear, the fit is degenerate"});
    if (ratio < kNearCollinear)
      report.warnings.push_back("the points are nearly collinear (spread ratio " + scara::format_fixed(ratio, 4) +
                                "): the fit is poorly conditioned across the line");
  }
  auto fitted = fit_model(pairs, model);
  if (!fitted) return Unexpected(fitted.error());
  report.calibration = *fitted;
  Calibration& c = report.calibration;
  c.point_count = count;
  double sum2 = 0;
  for (const auto& p : pairs) {
    const Residual r = residual_at(c, p);
    report.residuals.push_back(r);
    sum2 += r.norm_mm * r.norm_mm;
    c.max_mm = std::max(c.max_mm, r.norm_mm);
  }
  c.rms_mm = std::sqrt(sum2 / count);
  for (double h : c.px_to_mm)
    if (!std::isfinite(h)) return Unexpected(FitFailure{std::string(to_string(model)) + ": the fit is not finite"});
  if (is_singular(c.px_to_mm))
    return Unexpected(FitFailure{std::string(to_string(model)) +
                                 ": the fit is singular: the robot points lie on one line or at one point"});
  if (!std::isfinite(c.rms_mm)) return Unexpected(FitFailure{std::string(to_string(model)) + ": the residuals are not finite"});
  if (count == minimum_points(model) && model != PlaneModel::kPaper)
    report.warnings.push_back(std::to_string(count) + " points are exactly enough for " + to_string(model) +
                              ": residuals are zero by construction; add points to check the fit");

  // Leave-one-out: the error at each point when the fit does not see it.
  double loo_sum2 = 0;
  double loo_max = 0;
  int loo_count = 0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    std::vector<PointPair> rest;
    for (std::size_t j = 0; j < pairs.size(); ++j)
      if (j != i) rest.push_back(pairs[j]);
    std::optional<double> error;
    if (static_cast<int>(rest.size()) >= minimum_points(model) &&
        (model == PlaneModel::kPaper || spread_ratio(rest) >= kCollinear)) {
      // Without the point, the paper model falls back to least squares (not the 4-point rule).
      auto loo = model == PlaneModel::kPaper ? fit_paper(rest) : fit_model(rest, model);
      if (loo) error = residual_at(*loo, pairs[i]).norm_mm;
    }
    report.leave_one_out_mm.push_back(error);
    if (error) {
      loo_sum2 += *error * *error;
      loo_max = std::max(loo_max, *error);
      ++loo_count;
    }
  }
  if (loo_count == count) {
    c.loo_rms_mm = std::sqrt(loo_sum2 / count);
    c.loo_max_mm = loo_max;
  } else {
    report.warnings.push_back("leave-one-out needs at least " + std::to_string(minimum_points(model) + 1) +
                              " well-spread points for " + to_string(model) + "; not available for all points");
  }
  return report;
}

}  // namespace scara::compiler
