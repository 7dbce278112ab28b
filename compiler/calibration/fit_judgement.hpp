#pragma once
// Is a fit as good as the photo allows? The residual its measurement noise alone would leave,
// beside the one measured, and what a fit far above it most likely means.
//
// Noise model: each point's pixel has an independent error of standard deviation sigma_px along
// each image axis (for a mark, estimated from the photo: marks_detect.hpp, centre_sigma_px),
// mapped to mm by the fitted mapping's local scale. A least-squares fit of P parameters to N
// points leaves E[sum of squared residuals] = (2N - P) / (2N) * sum of the points' 2-D variances,
// so the expected rms residual is sqrt((2N - P) / (2N) * mean(2 sigma_mm²)).
#include <optional>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"

namespace scara::compiler {

//! A measured rms this many times the expected one is "far above" it. At 3 the chance that noise
//! alone gets there is nil for 10 or more points (the rms of the residuals then varies by ~20 %).
inline constexpr double kFarAboveExpected = 3.0;

struct FitJudgement {
  double expected_rms_mm = 0;  //!< from the noise model
  double measured_rms_mm = 0;
  bool far_above = false;      //!< measured > kFarAboveExpected × expected
};

//! The expected rms residual of a fit of `parameter_count` parameters to points whose pixels have
//! the per-axis uncertainties sigma_px (one per point), mapped to mm at each pixel by `mapping`.
double expected_rms_mm(const Calibration& mapping, const std::vector<PointPx>& pixels, const std::vector<double>& sigma_px,
                       int parameter_count);

FitJudgement judge_fit(double measured_rms_mm, double expected_rms_mm);

//! Degrees of freedom a plane model fits: paper 4, affine 6, homography 8.
int parameter_count(PlaneModel model);

//! The line scara-calib prints: "rms 0.031 mm measured, 0.027 mm expected from the photo's noise".
std::string judgement_line(const FitJudgement& judgement);

//! The warning for a fit far above its noise, naming the likely causes; `arm_fitted`: the arm's
//! geometry was fitted too, so it is no longer the first suspect. Nothing when the fit is fine.
std::optional<std::string> judgement_warning(const FitJudgement& judgement, bool arm_fitted);

}  // namespace scara::compiler
