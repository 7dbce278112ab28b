#include "compiler/calibration/fit_report_text.hpp"

#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using scara::format_fixed;
using scara::right_aligned;

// A table cell: the value with `decimals` places, right-aligned in `width` columns.
std::string cell(double v, int decimals, std::size_t width) { return right_aligned(format_fixed(v, decimals), width); }

}  // namespace

std::string fit_report_text(const FitReport& report, const std::vector<PointPair>& pairs,
                            const std::vector<std::string>& labels) {
  const Calibration& c = report.calibration;
  std::string out = "model " + std::string(to_string(c.model)) + ", " + std::to_string(c.point_count) + " points\n";
  if (c.paper)
    out += "m = " + format_fixed(c.paper->m, 6) + "  n = " + format_fixed(c.paper->n, 4) + "  k = " + format_fixed(c.paper->k, 6) +
           "  l = " + format_fixed(c.paper->l, 4) + "\n";
  out += labels.empty() ? "point" : " mark";
  out += "        px        py    x_mm    y_mm   dx_mm   dy_mm  resid_mm  loo_mm\n";
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto& p = pairs[i];
    const auto& r = report.residuals[i];
    const auto& loo = report.leave_one_out_mm[i];
    const std::string label = i < labels.size() ? labels[i] : std::to_string(i + 1);
    out += scara::concat(right_aligned(label, 5), " ", cell(p.p_img_px.x_px, 2, 9), " ", cell(p.p_img_px.y_px, 2, 9), " ",
                           cell(p.p_mm.x_mm, 2, 7), " ", cell(p.p_mm.y_mm, 2, 7), " ", cell(r.dx_mm, 3, 7), " ",
                           cell(r.dy_mm, 3, 7), " ", cell(r.norm_mm, 3, 9), " ",
                           right_aligned(loo ? format_fixed(*loo, 3) : "n/a", 7), "\n");
  }
  out += "rms " + format_fixed(c.rms_mm, 3) + " mm, max " + format_fixed(c.max_mm, 3) + " mm";
  if (c.loo_rms_mm) out += "; leave-one-out rms " + format_fixed(*c.loo_rms_mm, 3) + " mm, max " + format_fixed(*c.loo_max_mm, 3) + " mm";
  out += "\n";
  return out;
}

}  // namespace scara::compiler
