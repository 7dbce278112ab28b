#include "compiler/cli/scara_calib_arm.hpp"

#include <cmath>
#include <iostream>

#include "compiler/calibration/arm_fit.hpp"
#include "compiler/calibration/fit_judgement.hpp"
#include "compiler/cli/scara_calib_options.hpp"
#include "formats/atomic_file.hpp"
#include "base/number_text.hpp"
#include "robot/description_write.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "robot/kinematics.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;
using scara::right_aligned;

std::string cell(double v, int decimals, std::size_t width) { return right_aligned(format_fixed(v, decimals), width); }

// A fitted parameter in its display unit: mm, or degrees for a zero's joint offset.
double shown(int parameter, double v) { return parameter == kL3 || parameter == kL4 ? v : robot::rad_to_deg(v); }
const char* unit(int parameter) { return parameter == kL3 || parameter == kL4 ? "mm" : "deg"; }

}  // namespace

int fit_arm_report_and_write(std::ostream& out, std::ostream& err, const std::vector<MatchedMark>& marks, const MarkSet& set, const formats::ProgramHeader& header,
                             const PhotoPoints& photo, const std::string& robot_path, const std::string& robot_out_path,
                             const std::string& provenance, const std::string& output_path) {
  if (!set.grid.both_elbows)
    return calib_failure(err, kExitBadInput, "--fit-arm: the marks program draws every mark as the planner chose: a photo of it cannot "
                                        "tell the arm's geometry from the camera's mapping (make it with scara-calib marks --elbows both)");
  auto robot = robot::load_robot_description(robot_path);
  if (!robot) return calib_failure(err, kExitBadInput, robot.error().describe());
  if (robot->fingerprint != header.robot_fingerprint)
    return calib_failure(err, kExitBadInput, concat("--fit-arm: the marks program was made for robot '", header.robot_name,
                                               "' (another fingerprint), not for ", robot_path,
                                               ": fit the description the marks were drawn with"));
  std::vector<ArmObservation> observations;
  std::vector<robot::Elbow> elbows;
  for (const MatchedMark& m : marks) {
    const robot::ToolPose pose{m.mark->commanded_mm.x_mm, m.mark->commanded_mm.y_mm, robot->joint(robot::JointId::d1).limits.min,
                               m.mark->phi_rad.value_or(0)};
    auto q = robot::inverse_kinematics(*robot, pose, m.mark->elbow);
    if (!q)
      return calib_failure(err, kExitBadInput, concat("mark ", mark_name(m.mark->i, m.mark->j), ": its recorded pose has no joint solution: ",
                                                 q.error().describe()));
    observations.push_back({m.p_img_px, *q, m.mark->commanded_mm});
    elbows.push_back(m.mark->elbow);
  }
  auto fitted = fit_arm(*robot, observations, elbows);
  if (!fitted) return calib_failure(err, kExitBadInput, concat("--fit-arm: ", fitted.error()));
  fitted->calibration.image_width_px = photo.width_px;
  fitted->calibration.image_height_px = photo.height_px;
  std::vector<PointPair> pairs;
  for (const MatchedMark& m : marks) pairs.push_back({m.p_img_px, m.mark->commanded_mm});
  fitted->calibration.area_mm = covered_area(pairs, photo.area_margin_mm);

  std::string report = concat("model homography and the arm, ", std::to_string(marks.size()), " marks\n");
  report += " mark elbow        px        py    x_mm    y_mm   dx_mm   dy_mm  resid_mm\n";
  for (std::size_t k = 0; k < marks.size(); ++k) {
    const Mark& m = *marks[k].mark;
    const geometry::PointMm& e = fitted->residual_mm[k];
    report += concat(right_aligned(mark_name(m.i, m.j), 5), " ", right_aligned(m.elbow == robot::Elbow::positive ? "pos" : "neg", 5), " ",
                  cell(marks[k].p_img_px.x_px, 2, 9), " ", cell(marks[k].p_img_px.y_px, 2, 9), " ", cell(m.commanded_mm.x_mm, 2, 7),
                  " ", cell(m.commanded_mm.y_mm, 2, 7), " ", cell(e.x_mm, 3, 7), " ", cell(e.y_mm, 3, 7), " ",
                  cell(std::hypot(e.x_mm, e.y_mm), 3, 9), "\n");
  }
  const Calibration& c = fitted->calibration;
  report += concat("rms ", format_fixed(c.rms_mm, 3), " mm, max ", format_fixed(c.max_mm, 3), " mm\n");
  std::vector<PointPx> pixels;
  for (const MatchedMark& m : marks) pixels.push_back(m.p_img_px);
  const FitJudgement judgement =
      judge_fit(c.rms_mm, photo.sigma_px.empty() ? 0 : expected_rms_mm(c, pixels, photo.sigma_px, 8 + kArmParameterCount));
  if (judgement.expected_rms_mm > 0) report += judgement_line(judgement) + "\n";
  const robot::Links& nominal = robot->links;
  const double nominal_value[kArmParameterCount] = {nominal.l3_mm, nominal.l4_mm, 0, 0};
  std::string comment = concat("Fitted by scara-calib --fit-arm (", provenance, ")\nfrom ", robot_path, " (fingerprint ",
                               robot->fingerprint.substr(0, 16), "...): the same description with these values fitted\n");
  for (int k = 0; k < kArmParameterCount; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const std::string line =
        k < kZero3 ? concat(arm_parameter_name(k), " ", format_fixed(fitted->value[i], 4), " +- ", format_fixed(fitted->standard_error[i], 4),
                            " mm (was ", format_fixed(nominal_value[k], 4), ")")
                   : concat(arm_parameter_name(k), " offset ", format_fixed(shown(k, fitted->value[i]), 4), " +- ",
                            format_fixed(shown(k, fitted->standard_error[i]), 4), " ", unit(k), ": zero_tick ",
                            format_fixed(fitted->zero_tick[k == kZero3 ? 2 : 3], 3), " (was ",
                            format_fixed(robot->joints[k == kZero3 ? 2 : 3].servo.zero_tick, 3), ")");
    report += line + "\n";
    comment += line + "\n";
  }
  const double pen_turn = fitted->value[kZero4];
  const std::string pen = concat("the pen: ", format_fixed(fitted->value[kL4] * std::cos(pen_turn), 4), " mm along link 4, ",
                                 format_fixed(fitted->value[kL4] * std::sin(pen_turn), 4),
                                 " mm to its left (l4 and theta4's zero together; a pen off the link's line turns theta4's zero)");
  report += pen + "\n";
  comment += pen + "\n";
  const std::string unseen =
      "kept as given (a photo cannot see them; the camera mapping takes them): l2_mm sets the overall scale, l1_mm the base's "
      "place, theta2's zero_tick the base's rotation";
  report += unseen + "\n";
  comment += unseen + "\n";
  comment += concat("fit rms ", format_fixed(c.rms_mm, 4), " mm over ", std::to_string(marks.size()), " marks",
                    judgement.expected_rms_mm > 0 ? concat(", ", format_fixed(judgement.expected_rms_mm, 4), " mm expected from the photo's noise")
                                                  : std::string(),
                    "\nstandard errors from the fit's residuals; use this file with the calibration written beside it");
  out << report;
  if (auto warning = judgement_warning(judgement, true)) err << "scara-calib: warning: " << *warning << "\n";

  const std::string text = robot::description_yaml(*robot, fitted->links, fitted->zero_tick, comment);
  auto check = robot::parse_robot_description(text, robot_out_path);
  if (!check)
    return calib_failure(err, kExitBadInput, concat("--fit-arm: the fitted description is not a valid one: ", check.error().describe()));
  if (auto problem = formats::write_file_atomically(robot_out_path, text)) return calib_failure(err, kExitOutput, *problem);
  if (auto problem = formats::write_file_atomically(output_path, calibration_yaml(c))) return calib_failure(err, kExitOutput, *problem);
  return kExitOk;
}

}  // namespace scara::compiler
