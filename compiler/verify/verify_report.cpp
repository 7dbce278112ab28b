#include "compiler/verify/verify_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/number_text.hpp"
#include "formats/svg.hpp"

namespace scara::compiler::verify {

using scara::concat;
using scara::format_fixed;
using formats::SvgPoint;

namespace {

std::string figures_json(const ErrorFigures& f, const std::string& indent) {
  return concat(indent, "\"points\": ", std::to_string(f.points), ",\n", indent, "\"length_mm\": ", format_fixed(f.length_mm, 4),
                ",\n", indent, "\"rms_mm\": ", format_fixed(f.rms_mm, 4), ",\n", indent, "\"p95_mm\": ", format_fixed(f.p95_mm, 4),
                ",\n", indent, "\"max_mm\": ", format_fixed(f.max_mm, 4), ",\n", indent,
                "\"covered_fraction\": ", format_fixed(f.covered_fraction, 4), ",\n", indent,
                "\"covered_wide_fraction\": ", format_fixed(f.covered_wide_fraction, 4), ",\n", indent,
                "\"ink_mm\": ", format_fixed(f.ink_mm, 4), ",\n", indent, "\"ink_rms_mm\": ", format_fixed(f.ink_rms_mm, 4),
                ",\n", indent, "\"ink_max_mm\": ", format_fixed(f.ink_max_mm, 4), ",\n", indent,
                "\"stray_mm\": ", format_fixed(f.stray_mm, 4));
}

// Green (no error) through yellow to red (scale and above).
std::string colour_for(double error, double scale) {
  const double t = std::clamp(error / scale, 0.0, 1.0);
  const int r = static_cast<int>(std::lround(t < 0.5 ? 44 + (230 - 44) * 2 * t : 230 - (230 - 214) * (2 * t - 1)));
  const int g = static_cast<int>(std::lround(t < 0.5 ? 160 + (190 - 160) * 2 * t : 190 - (190 - 39) * (2 * t - 1)));
  const int b = static_cast<int>(std::lround(t < 0.5 ? 44 - 20 * 2 * t : 24 + (40 - 24) * (2 * t - 1)));
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", r, g, b);
  return text;
}

}  // namespace

std::string figures_line(const ErrorFigures& f, double band_mm) {
  return concat("rms ", format_fixed(f.rms_mm, 3), " mm, p95 ", format_fixed(f.p95_mm, 3), " mm, max ", format_fixed(f.max_mm, 3),
                " mm; covered ", format_fixed(100 * f.covered_fraction, 1), " % within ", format_fixed(band_mm, 1), " mm, ",
                format_fixed(100 * f.covered_wide_fraction, 1), " % within ", format_fixed(kWideBandFactor * band_mm, 1),
                " mm; ink ", format_fixed(f.ink_mm, 1), " mm, ", format_fixed(f.ink_rms_mm, 3), " mm rms and ",
                format_fixed(f.ink_max_mm, 3), " mm max from the path; stray ", format_fixed(f.stray_mm, 1), " mm");
}

std::optional<std::string> verdict(const Measurement& m) {
  const ErrorFigures& f = m.total;
  const double wide_mm = kWideBandFactor * m.band_mm;
  std::vector<std::string> notes;
  if (f.covered_wide_fraction < 0.95)
    notes.push_back(concat(format_fixed(100 * (1 - f.covered_wide_fraction), 1), " % of the path has no ink within ",
                           format_fixed(wide_mm, 1), " mm: undrawn (a pen that lifted or ran dry, a stopped run); see the plot"));
  else if (f.covered_fraction < 0.95)
    notes.push_back(concat("the drawing is all there but lies off the path (its ink ", format_fixed(f.ink_rms_mm, 2),
                           " mm rms from it): the arm drew it displaced, not incompletely; with a printed-target calibration that is the "
                           "arm's geometry (scara-calib --fit-arm), with a marks calibration a camera moved since the marks photo"));
  if (f.stray_mm > 1.0)
    notes.push_back(concat(format_fixed(f.stray_mm, 1), " mm of ink lies farther than ", format_fixed(wide_mm, 1),
                           " mm from the path: stray marks, or a pen that did not lift"));
  if (notes.empty()) return std::nullopt;
  std::string text;
  for (const std::string& n : notes) text += concat(text.empty() ? "" : "\n", "note (check the drawing): ", n);
  return text;
}

std::string error_csv(const Measurement& m) {
  std::string out = "ring,s_mm,x_mm,y_mm,error_mm\n";
  for (const PointError& p : m.points)
    out += concat(std::to_string(p.ring), ",", format_fixed(p.s_mm, 4), ",", format_fixed(p.p_mm.x_mm, 4), ",",
                  format_fixed(p.p_mm.y_mm, 4), ",", format_fixed(p.error_mm, 4), "\n");
  return out;
}

std::string summary_json(const Measurement& m, const std::string& source) {
  std::string out = concat("{\n  \"source\": \"", source, "\",\n  \"sample_step_mm\": ", format_fixed(kSampleStepMm, 4),
                           ",\n  \"band_mm\": ", format_fixed(m.band_mm, 4),
                           ",\n  \"wide_band_mm\": ", format_fixed(kWideBandFactor * m.band_mm, 4), ",\n", figures_json(m.total, "  "),
                           ",\n  \"rings\": [");
  for (std::size_t i = 0; i < m.rings.size(); ++i)
    out += concat(i ? "," : "", "\n    {\n      \"ring\": ", std::to_string(m.rings[i].ring), ",\n",
                  figures_json(m.rings[i].figures, "      "), "\n    }");
  out += m.rings.empty() ? "]\n}\n" : "\n  ]\n}\n";
  return out;
}

std::string error_svg(const Measurement& m, const std::vector<PathMm>& drawn, const std::string& title,
                      const std::optional<PhotoBackdrop>& photo) {
  constexpr double kLeft = 60, kTop = 50, kPlotW = 440, kPlotH = 90, kGap = 40, kMapW = 560;
  const std::size_t rings = m.rings.size();
  const double scale = std::max(0.5, m.total.max_mm);
  const double y_max = std::max(0.1, m.total.max_mm) * 1.1;
  const double width = kLeft + kPlotW + 60 + kMapW + 20;
  const double plots_h = static_cast<double>(rings) * (kPlotH + kGap);
  const double map_h = 400;
  const double height = kTop + std::max(plots_h, map_h + 40) + 20;
  formats::SvgBuilder svg(width, height);
  svg.title(title);
  svg.text({kLeft, 22}, title, 14);
  svg.text({kLeft, 40}, figures_line(m.total, m.band_mm), 11, "#444444");
  // Error against arc length, one panel per ring.
  std::size_t first = 0;
  for (std::size_t r = 0; r < rings; ++r) {
    const double x0 = kLeft, y0 = kTop + static_cast<double>(r) * (kPlotH + kGap) + 14;
    const double s_max = std::max(kSampleStepMm, m.rings[r].figures.length_mm);
    auto at = [&](double s, double e) { return SvgPoint{x0 + s / s_max * kPlotW, y0 + kPlotH - e / y_max * kPlotH}; };
    svg.rect({x0, y0}, kPlotW, kPlotH, {"#888888", "none", 1, "", 1});
    std::vector<SvgPoint> line;
    for (std::size_t i = first; i < m.points.size() && m.points[i].ring == m.rings[r].ring; ++i, ++first)
      line.push_back(at(m.points[i].s_mm, m.points[i].error_mm));
    svg.polyline(line, {"#1f4e9c", "none", 1.2, "", 1});
    svg.text({x0, y0 - 4},
             concat("ring ", std::to_string(m.rings[r].ring), ": rms ", format_fixed(m.rings[r].figures.rms_mm, 3), " mm, max ",
                    format_fixed(m.rings[r].figures.max_mm, 3), " mm"),
             11);
    svg.text({x0 - 4, y0 + 10}, concat(format_fixed(y_max, 2), " mm"), 10, "#444444", "end");
    svg.text({x0 - 4, y0 + kPlotH}, "0", 10, "#444444", "end");
    svg.text({x0 + kPlotW, y0 + kPlotH + 12}, concat("s = ", format_fixed(s_max, 1), " mm"), 10, "#444444", "end");
  }
  // The path coloured by error, over the photo or in a mm frame that fits it.
  const double mx = kLeft + kPlotW + 60, my = kTop + 14;
  std::function<std::optional<SvgPoint>(geometry::PointMm)> place;
  if (photo) {
    // The photo zoomed onto the drawing (its box in px plus a margin), clipped to the panel.
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    for (const PointError& p : m.points)
      if (const auto px = photo->to_photo_px(p.p_mm)) {
        x0 = std::min(x0, px->x_mm), x1 = std::max(x1, px->x_mm), y0 = std::min(y0, px->y_mm), y1 = std::max(y1, px->y_mm);
      }
    constexpr double kMarginPx = 20;
    x0 -= kMarginPx, y0 -= kMarginPx, x1 += kMarginPx, y1 += kMarginPx;
    const double k = std::min(kMapW / (x1 - x0), map_h / (y1 - y0));
    svg.begin_clip({mx, my}, kMapW, map_h);
    svg.photo({mx - x0 * k, my - y0 * k}, k, photo->width_px, photo->height_px, photo->mime, photo->bytes);
    svg.end_clip();
    svg.rect({mx, my}, kMapW, map_h, {"#888888", "none", 1, "", 1});
    place = [&, k, x0, y0](geometry::PointMm p) -> std::optional<SvgPoint> {
      const auto px = photo->to_photo_px(p);
      if (!px) return std::nullopt;
      return SvgPoint{mx + (px->x_mm - x0) * k, my + (px->y_mm - y0) * k};
    };
  } else {
    double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
    auto grow = [&](geometry::PointMm p) {
      x0 = std::min(x0, p.x_mm), x1 = std::max(x1, p.x_mm), y0 = std::min(y0, p.y_mm), y1 = std::max(y1, p.y_mm);
    };
    for (const PointError& p : m.points) grow(p.p_mm);
    for (const PathMm& d : drawn)
      for (const auto& p : d.points) grow(p);
    const double k = std::min(kMapW / std::max(1e-9, x1 - x0), map_h / std::max(1e-9, y1 - y0));
    svg.rect({mx, my}, kMapW, map_h, {"#888888", "none", 1, "", 1});
    place = [=](geometry::PointMm p) -> std::optional<SvgPoint> {  // y up
      return SvgPoint{mx + (p.x_mm - x0) * k, my + map_h - (p.y_mm - y0) * k};
    };
  }
  for (const PathMm& d : drawn) {
    std::vector<SvgPoint> line;
    for (const auto& p : d.points)
      if (auto q = place(p)) line.push_back(*q);
    svg.polyline(line, {"#1f77b4", "none", 0.8, "", 0.8}, d.closed);
  }
  for (std::size_t i = 1; i < m.points.size(); ++i) {
    if (m.points[i].ring != m.points[i - 1].ring) continue;
    const auto a = place(m.points[i - 1].p_mm), b = place(m.points[i].p_mm);
    if (a && b) svg.line(*a, *b, {colour_for(m.points[i].error_mm, scale), "none", 2, "", 1});
  }
  svg.text({mx, my - 4}, concat("intended path coloured by error (red: ", format_fixed(scale, 2), " mm and more); drawn in blue"), 11);
  return svg.str();
}

}  // namespace scara::compiler::verify
