#include "compiler/calibration/fit_judgement.hpp"

#include <cmath>

#include "base/number_text.hpp"

namespace scara::compiler {

using scara::format_fixed;

double expected_rms_mm(const Calibration& mapping, const std::vector<PointPx>& pixels, const std::vector<double>& sigma_px,
                       int parameter_count) {
  const std::size_t n = pixels.size();
  if (n == 0 || sigma_px.size() != n || static_cast<int>(2 * n) <= parameter_count) return 0;
  double sum_variance_mm2 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    // Local scale: the square root of the mapping's Jacobian determinant (mm² per px²), by differences.
    const PointPx p = pixels[k];
    constexpr double kStepPx = 1.0;
    const geometry::PointMm a = px_to_mm(mapping, {p.x_px - kStepPx, p.y_px}), b = px_to_mm(mapping, {p.x_px + kStepPx, p.y_px});
    const geometry::PointMm c = px_to_mm(mapping, {p.x_px, p.y_px - kStepPx}), d = px_to_mm(mapping, {p.x_px, p.y_px + kStepPx});
    const double jxx = (b.x_mm - a.x_mm) / (2 * kStepPx), jyx = (b.y_mm - a.y_mm) / (2 * kStepPx);
    const double jxy = (d.x_mm - c.x_mm) / (2 * kStepPx), jyy = (d.y_mm - c.y_mm) / (2 * kStepPx);
    const double mm_per_px2 = std::abs(jxx * jyy - jxy * jyx);
    sum_variance_mm2 += 2 * sigma_px[k] * sigma_px[k] * mm_per_px2;
  }
  const double dof_share = (2.0 * static_cast<double>(n) - parameter_count) / (2.0 * static_cast<double>(n));
  return std::sqrt(dof_share * sum_variance_mm2 / static_cast<double>(n));
}

FitJudgement judge_fit(double measured_rms_mm, double expected) {
  FitJudgement j;
  j.expected_rms_mm = expected;
  j.measured_rms_mm = measured_rms_mm;
  j.far_above = expected > 0 && measured_rms_mm > kFarAboveExpected * expected;
  return j;
}

int parameter_count(PlaneModel model) {
  switch (model) {
    case PlaneModel::kPaper: return 4;
    case PlaneModel::kAffine: return 6;
    case PlaneModel::kHomography: return 8;
  }
  return 0;
}

std::string judgement_line(const FitJudgement& j) {
  return "rms " + format_fixed(j.measured_rms_mm, 3) + " mm measured, " + format_fixed(j.expected_rms_mm, 3) +
         " mm expected from the photo's noise (" + format_fixed(j.expected_rms_mm > 0 ? j.measured_rms_mm / j.expected_rms_mm : 0, 1) +
         " times)";
}

std::optional<std::string> judgement_warning(const FitJudgement& j, bool arm_fitted) {
  if (!j.far_above) return std::nullopt;
  std::string out = "the fit's rms " + format_fixed(j.measured_rms_mm, 3) + " mm is " +
                    format_fixed(j.measured_rms_mm / j.expected_rms_mm, 1) + " times the " + format_fixed(j.expected_rms_mm, 3) +
                    " mm that the photo's noise explains: the marks are not where ";
  if (!arm_fitted)
    return out + "one plane mapping puts them. Likely causes, most likely first: the arm's own geometry (a link length or a "
                 "joint zero off: draw the marks with scara-calib marks --elbows both and fit the arm with --fit-arm --robot R.yaml "
                 "--robot-out R2.yaml); the camera or the paper moved while the marks were drawn or photographed; a bad photo "
                 "(blur, glare, a smudged or doubled mark: look at the largest residuals above)";
  return out + "the fitted arm and mapping put them. Likely causes: the camera or the paper moved while the marks were drawn or "
               "photographed; a bad photo (blur, glare, a smudged or doubled mark: look at the largest residuals above); an arm "
               "that is not rigid (backlash, a loose link), which no fit of lengths and zeros absorbs";
}

}  // namespace scara::compiler
