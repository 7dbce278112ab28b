// Camera mapping and arm geometry together: Levenberg-Marquardt with analytic Jacobians.
#include "compiler/calibration/arm_fit.hpp"

#include <Eigen/Dense>

#include <cmath>

#include "robot/servo_conversion.hpp"

namespace scara::compiler {
namespace {

constexpr int kHomographyParameters = 8;
constexpr int kParameters = kHomographyParameters + kArmParameterCount;
constexpr int kMaxIterations = 200;
// Below this ratio of the smallest to the largest eigenvalue of the correlation form of JᵀJ the
// photo does not separate the parameters.
constexpr double kSingular = 1e-12;

using Vector = Eigen::Matrix<double, kParameters, 1>;
using Matrix = Eigen::Matrix<double, kParameters, kParameters>;

struct Problem {
  const robot::RobotDescription& robot;
  const std::vector<ArmObservation>& obs;
  std::vector<Eigen::Vector2d> u;  // pixels through the normaliser
};

Eigen::Matrix3d homography_of(const Vector& x) {
  Eigen::Matrix3d h;
  h << x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), 1.0;
  return h;
}

// Residuals (2 per observation) and, when j is given, their Jacobian.
Eigen::VectorXd residuals(const Problem& p, const Vector& x, Eigen::MatrixXd* j) {
  const auto n = static_cast<Eigen::Index>(p.obs.size());
  Eigen::VectorXd r(2 * n);
  if (j) j->setZero(2 * n, kParameters);
  const Eigen::Matrix3d h = homography_of(x);
  const robot::Links& nominal = p.robot.links;
  const double l3 = x(kHomographyParameters + kL3), l4 = x(kHomographyParameters + kL4);
  const double d3 = x(kHomographyParameters + kZero3), d4 = x(kHomographyParameters + kZero4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d& s = p.u[static_cast<std::size_t>(i)];
    const robot::JointVector& q = p.obs[static_cast<std::size_t>(i)].q;
    const Eigen::Vector3d hq = h * Eigen::Vector3d(s.x(), s.y(), 1.0);
    const double w = hq.z();
    const Eigen::Vector2d f = hq.head<2>() / w;
    const double a2 = q.theta2_rad, a23 = a2 + q.theta3_rad + d3, a234 = a23 + q.theta4_rad + d4;
    const Eigen::Vector2d e2(std::cos(a2), std::sin(a2)), e23(std::cos(a23), std::sin(a23)), e234(std::cos(a234), std::sin(a234));
    const Eigen::Vector2d fk = Eigen::Vector2d(nominal.l1_mm, 0) + nominal.l2_mm * e2 + l3 * e23 + l4 * e234;
    r.segment<2>(2 * i) = f - fk;
    if (!j) continue;
    auto& jac = *j;
    jac.row(2 * i).head<8>() << s.x() / w, s.y() / w, 1 / w, 0, 0, 0, -f.x() * s.x() / w, -f.x() * s.y() / w;
    jac.row(2 * i + 1).head<8>() << 0, 0, 0, s.x() / w, s.y() / w, 1 / w, -f.y() * s.x() / w, -f.y() * s.y() / w;
    const Eigen::Vector2d perp23(-e23.y(), e23.x()), perp234(-e234.y(), e234.x());
    jac.block<2, 1>(2 * i, kHomographyParameters + kL3) = -e23;
    jac.block<2, 1>(2 * i, kHomographyParameters + kL4) = -e234;
    jac.block<2, 1>(2 * i, kHomographyParameters + kZero3) = -(l3 * perp23 + l4 * perp234);
    jac.block<2, 1>(2 * i, kHomographyParameters + kZero4) = -l4 * perp234;
  }
  return r;
}

}  // namespace

const char* arm_parameter_name(int parameter) {
  switch (parameter) {
    case kL3: return "l3_mm";
    case kL4: return "l4_mm";
    case kZero3: return "theta3 zero";
    case kZero4: return "theta4 zero";
  }
  return "?";
}

Expected<ArmFit, std::string> fit_arm(const robot::RobotDescription& robot, const std::vector<ArmObservation>& obs,
                                      const std::vector<robot::Elbow>& elbows) {
  const int n = static_cast<int>(obs.size());
  if (n < kParameters / 2 + 2)
    return Unexpected("the arm fit needs at least " + std::to_string(kParameters / 2 + 2) + " marks, got " + std::to_string(n));
  int positive = 0;
  for (robot::Elbow e : elbows) positive += e == robot::Elbow::positive;
  if (positive < 2 || n - positive < 2)
    return Unexpected(std::string("the marks were drawn with one elbow: a photo of them cannot tell the arm's geometry from the "
                                  "camera's mapping (draw them with scara-calib marks --elbows both)"));
  // The plain homography from the commanded points starts the fit.
  std::vector<PointPair> pairs;
  for (const ArmObservation& o : obs) pairs.push_back({o.p_img_px, o.commanded_mm});
  auto start = fit(pairs, PlaneModel::kHomography);
  if (!start) return Unexpected(start.error().message);

  // Pixels normalised (centroid 0, mean distance √2) so that the columns of J are comparable.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const ArmObservation& o : obs) mean += Eigen::Vector2d(o.p_img_px.x_px, o.p_img_px.y_px);
  mean /= n;
  double spread = 0;
  for (const ArmObservation& o : obs) spread += (Eigen::Vector2d(o.p_img_px.x_px, o.p_img_px.y_px) - mean).norm();
  const double scale = std::sqrt(2.0) * n / spread;
  Eigen::Matrix3d t;
  t << scale, 0, -scale * mean.x(), 0, scale, -scale * mean.y(), 0, 0, 1;
  Problem problem{robot, obs, {}};
  for (const ArmObservation& o : obs) {
    const Eigen::Vector3d v = t * Eigen::Vector3d(o.p_img_px.x_px, o.p_img_px.y_px, 1.0);
    problem.u.emplace_back(v.x(), v.y());
  }
  Eigen::Matrix3d h0;
  for (int k = 0; k < 9; ++k) h0(k / 3, k % 3) = start->calibration.px_to_mm[static_cast<std::size_t>(k)];
  Eigen::Matrix3d hn = h0 * t.inverse();
  hn /= hn(2, 2);
  Vector x;
  for (int k = 0; k < 8; ++k) x(k) = hn(k / 3, k % 3);
  x(kHomographyParameters + kL3) = robot.links.l3_mm;
  x(kHomographyParameters + kL4) = robot.links.l4_mm;
  x(kHomographyParameters + kZero3) = 0;
  x(kHomographyParameters + kZero4) = 0;

  Eigen::MatrixXd j;
  Eigen::VectorXd r = residuals(problem, x, &j);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  ArmFit out;
  for (out.iterations = 0; out.iterations < kMaxIterations; ++out.iterations) {
    const Matrix jtj = j.transpose() * j;
    const Vector g = j.transpose() * r;
    Matrix damped = jtj;
    damped.diagonal() += lambda * jtj.diagonal();
    const Vector step = damped.ldlt().solve(-g);
    if (!step.allFinite()) return Unexpected(std::string("the arm fit is singular: the photo does not separate the parameters"));
    const Vector trial = x + step;
    Eigen::MatrixXd trial_j;
    const Eigen::VectorXd trial_r = residuals(problem, trial, &trial_j);
    const double trial_cost = trial_r.squaredNorm();
    if (std::isfinite(trial_cost) && trial_cost <= cost) {
      const bool converged = cost - trial_cost <= 1e-14 * cost || step.norm() <= 1e-13 * (1 + x.norm());
      x = trial, r = trial_r, j = trial_j, cost = trial_cost;
      lambda = std::max(lambda / 10, 1e-12);
      if (converged) break;
    } else {
      lambda *= 10;
      if (lambda > 1e12) break;
    }
  }
  if (!x.allFinite() || !std::isfinite(cost)) return Unexpected(std::string("the arm fit did not converge"));

  // Standard errors: sigma² (JᵀJ)⁻¹ with sigma² the residuals' variance over the degrees of freedom.
  const Matrix jtj = j.transpose() * j;
  const Vector d = jtj.diagonal().cwiseSqrt().cwiseMax(1e-300).cwiseInverse();
  const Matrix correlation = d.asDiagonal() * jtj * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Matrix> eigen(correlation);
  if (!(eigen.eigenvalues()(0) > kSingular * eigen.eigenvalues()(kParameters - 1)))
    return Unexpected(std::string("the photo does not separate the arm's geometry from the camera's mapping (are the marks drawn "
                                  "with both elbows spread over the area?)"));
  const double sigma2 = cost / (2.0 * n - kParameters);
  const Matrix covariance = sigma2 * jtj.inverse();

  const Eigen::Matrix3d h = homography_of(x) * t;
  Calibration& c = out.calibration;
  c.model = PlaneModel::kHomography;
  for (int k = 0; k < 9; ++k) c.px_to_mm[static_cast<std::size_t>(k)] = h(k / 3, k % 3) / h(2, 2);
  c.point_count = n;
  double sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const geometry::PointMm e{r(2 * i), r(2 * i + 1)};
    out.residual_mm.push_back(e);
    const double norm = std::hypot(e.x_mm, e.y_mm);
    sum2 += norm * norm;
    c.max_mm = std::max(c.max_mm, norm);
  }
  c.rms_mm = std::sqrt(sum2 / n);
  for (int k = 0; k < kArmParameterCount; ++k) {
    out.value[static_cast<std::size_t>(k)] = x(kHomographyParameters + k);
    out.standard_error[static_cast<std::size_t>(k)] = std::sqrt(covariance(kHomographyParameters + k, kHomographyParameters + k));
  }
  out.links = robot.links;
  out.links.l3_mm = out.value[kL3];
  out.links.l4_mm = out.value[kL4];
  for (std::size_t k = 0; k < robot::kJointCount; ++k) out.zero_tick[k] = robot.joints[k].servo.zero_tick;
  const auto zero_of = [&](std::size_t joint, double offset_rad) {
    const robot::JointDescription& jd = robot.joints[joint];
    return jd.servo.zero_tick - jd.servo.sign * offset_rad / robot::joint_units_per_tick(jd);
  };
  out.zero_tick[2] = zero_of(2, out.value[kZero3]);
  out.zero_tick[3] = zero_of(3, out.value[kZero4]);
  return out;
}

}  // namespace scara::compiler
