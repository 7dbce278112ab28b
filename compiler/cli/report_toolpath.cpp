#include "compiler/cli/report_toolpath.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/cli/plot_decimate.hpp"
#include "compiler/cli/program_diff.hpp"
#include "base/number_text.hpp"
#include "formats/svg.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;
using formats::SvgData;
using formats::SvgPoint;

namespace {

constexpr double kSize = 640, kLegendH = 40;
constexpr double kTolerancePx = 0.25;  //!< simplification: invisible at 1:1
constexpr std::size_t kMaxStartLabels = 60;
constexpr std::size_t kMaxOverlayPoints = 4000;

struct MapFrame {
  double cx_mm = 0, cy_mm = 0, px_per_mm = 1;
  SvgPoint at(double x_mm, double y_mm) const {
    return {kSize / 2 + (x_mm - cx_mm) * px_per_mm, kSize / 2 - (y_mm - cy_mm) * px_per_mm};
  }
  std::vector<SvgData> data() const {
    const auto f = [](double v) { return format_fixed(v, 6); };
    return {{"cx", f(cx_mm)}, {"cy", f(cy_mm)}, {"scale", f(px_per_mm)}, {"size", f(kSize)}};
  }
};

MapFrame fit(const std::vector<robot::ToolPose>& a, const std::vector<robot::ToolPose>& b) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto* list : {&a, &b})
    for (const auto& p : *list)
      x0 = std::min(x0, p.x_mm), x1 = std::max(x1, p.x_mm), y0 = std::min(y0, p.y_mm), y1 = std::max(y1, p.y_mm);
  if (x0 > x1) x0 = y0 = -1, x1 = y1 = 1;
  const double margin = std::max(10.0, 0.08 * std::max(x1 - x0, y1 - y0));
  return {(x0 + x1) / 2, (y0 + y1) / 2, kSize / std::max({x1 - x0 + 2 * margin, y1 - y0 + 2 * margin, 1.0})};
}

std::vector<SvgPoint> simplified(const std::vector<SvgPoint>& points) {
  std::vector<SvgPoint> out;
  for (std::size_t i : simplify_polyline(points, kTolerancePx)) out.push_back(points[i]);
  return out;
}

//! Returns how many circles it drew: the inner one only when the tool cannot reach axis 2.
std::size_t reach_circles(formats::SvgBuilder& svg, const MapFrame& f, const robot::RobotDescription& robot) {
  const auto annulus = robot::tool_reach_annulus(robot.links);
  const auto axis2 = f.at(robot.links.l1_mm, 0);
  std::size_t drawn = 0;
  for (double r : {annulus.outer_mm, annulus.inner_mm})
    if (r > 0) svg.circle(axis2, r * f.px_per_mm, {"#7a9a7a", "none", 1.2, "6 3", 1}, "limit"), ++drawn;
  svg.circle(f.at(0, 0), 4, {"#333333", "#ffffff", 1, "", 1});
  svg.circle(axis2, 3, {"#333333", "#333333", 1, "", 1});
  return drawn;
}

void map_legend(formats::SvgBuilder& svg, double& x, const std::string& colour, const std::string& text, bool dashed) {
  const double y = kSize + 24;
  svg.line({x, y - 4}, {x + 16, y - 4}, {colour, "none", 2, dashed ? "5 3" : "", 1});
  svg.text({x + 20, y}, text, 11);
  x += 32 + 6.6 * static_cast<double>(text.size());
}

std::string map_element(const formats::SvgBuilder& svg, const std::string& id, std::size_t series, std::size_t limits) {
  const std::vector<SvgData> data = {{"chart", id},
                                     {"series", std::to_string(series)},
                                     {"limits", std::to_string(limits)}};
  return svg.element("chart map", data);
}

//! Green (0) to red (1).
std::string deviation_colour(double fraction) {
  static const char* kRamp[] = {"#1a9850", "#91cf60", "#d9ef8b", "#fee08b", "#fc8d59", "#d73027"};
  const auto k = std::clamp(static_cast<int>(fraction * 6), 0, 5);
  return kRamp[k];
}

//! The line through points in runs of one colour class of value / worst each; a run also ends
//! before every index in breaks (the line is not drawn across).
void coloured_runs(formats::SvgBuilder& svg, const std::vector<SvgPoint>& points, const std::vector<double>& value,
                   double worst, const std::vector<bool>& breaks) {
  const std::size_t m = points.size();
  const auto colour_of = [&](std::size_t k) { return deviation_colour(worst > 0 ? value[k] / worst : 0); };
  const auto broken = [&](std::size_t k) { return k < breaks.size() && breaks[k]; };
  std::size_t start = 0;
  for (std::size_t k = 1; k <= m; ++k) {
    if (k < m && !broken(k) && colour_of(k) == colour_of(start)) continue;
    const std::size_t end = k < m && !broken(k) ? k + 1 : k;  // join the next run unless broken
    const std::vector<SvgPoint> run(points.begin() + static_cast<long>(start), points.begin() + static_cast<long>(end));
    svg.polyline(simplified(run), {colour_of(start), "none", 1.6, "", 1});
    start = k;
  }
}

void ramp_legend(formats::SvgBuilder& svg, double& x, const std::string& label, double worst) {
  svg.text({x, kSize + 24}, label, 11);
  x += 6.2 * static_cast<double>(label.size()) + 6;
  for (int k = 0; k < 6; ++k)
    map_legend(svg, x, deviation_colour(k / 6.0), format_fixed(worst * (k + 1) / 6, 3), false);
}

//! A map's canvas: the clipped plot area with the frame's data, and the zoomed group the
//! content goes into; close_map ends them and draws the frame.
formats::SvgBuilder open_map(const std::string& id_prefix, const MapFrame& f) {
  formats::SvgBuilder svg(kSize, kSize + kLegendH);
  svg.set_id_prefix(id_prefix);
  svg.begin_clip({0, 0}, kSize, kSize);
  svg.begin_group("plot", f.data());
  svg.begin_group("zoom");
  return svg;
}

void close_map(formats::SvgBuilder& svg) {
  svg.end_group();
  svg.end_group();
  svg.end_clip();
  svg.rect({0, 0}, kSize, kSize, {"#999999", "none", 1, "", 1});
}

//! The legend of a map of deviations: the grey reference line (when drawn), then the ramp.
void deviation_legend(formats::SvgBuilder& svg, const std::string& reference, const std::string& ramp, double worst) {
  double x = 8;
  if (!reference.empty()) map_legend(svg, x, "#888888", reference, false);
  ramp_legend(svg, x, ramp, worst);
}

}  // namespace

std::string toolpath_map_svg(const robot::SampledProgram& program, const ProgramSignals& signals,
                             const robot::RobotDescription& robot) {
  const MapFrame f = fit(signals.tool, {});
  formats::SvgBuilder svg = open_map("toolpath-", f);
  const std::size_t limits = reach_circles(svg, f, robot);
  const auto segment_points = [&](const robot::ProgramSegment& seg) {
    std::vector<SvgPoint> points;
    // Include the next segment's first sample, so that consecutive segments join.
    const std::size_t end = std::min(seg.first_sample + seg.sample_count + 1, signals.tool.size());
    for (std::size_t i = seg.first_sample; i < end; ++i)
      points.push_back(f.at(signals.tool[i].x_mm, signals.tool[i].y_mm));
    return simplified(points);
  };
  svg.begin_group("series", std::vector<SvgData>{{"label", "pen up"}});
  for (const auto& seg : program.segments)
    if (seg.kind != robot::SegmentKind::draw) svg.polyline(segment_points(seg), {"#e08a1e", "none", 1, "4 3", 1});
  svg.end_group();
  svg.begin_group("series", std::vector<SvgData>{{"label", "draw"}});
  for (const auto& seg : program.segments)
    if (seg.kind == robot::SegmentKind::draw) svg.polyline(segment_points(seg), {"#1f4e9c", "none", 1.4, "", 1});
  svg.end_group();
  svg.begin_group("starts");
  std::size_t order = 0;
  for (const auto& seg : program.segments) {
    if (seg.kind != robot::SegmentKind::draw || seg.first_sample >= signals.tool.size()) continue;
    const auto& p = signals.tool[seg.first_sample];
    svg.circle(f.at(p.x_mm, p.y_mm), 3, {"#000000", "#ffd400", 1, "", 1}, "start");
    if (++order <= kMaxStartLabels)
      svg.text({f.at(p.x_mm, p.y_mm).x + 5, f.at(p.x_mm, p.y_mm).y - 5}, std::to_string(order),
               10, "#000000");
  }
  svg.end_group();
  close_map(svg);
  double x = 8;
  map_legend(svg, x, "#1f4e9c", "draw", false);
  map_legend(svg, x, "#e08a1e", "pen up", true);
  map_legend(svg, x, "#7a9a7a", "reach about axis 2", true);
  svg.circle({x + 4, kSize + 20}, 3, {"#000000", "#ffd400", 1, "", 1});
  svg.text({x + 12, kSize + 24}, "draw starts, in drawing order", 11);
  return map_element(svg, "toolpath", 2, limits);
}

std::string overlay_map_svg(const robot::SampledProgram& now, const robot::SampledProgram& old,
                            const robot::RobotDescription& robot) {
  const auto arc_now = joint_arc_length(now);
  const auto arc_old = joint_arc_length(old);
  const std::size_t m = std::clamp<std::size_t>(std::max(now.samples.size(), old.samples.size()), 2, kMaxOverlayPoints);
  std::vector<robot::ToolPose> a, b;
  std::vector<double> deviation;
  double worst = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double u = static_cast<double>(k) / static_cast<double>(m - 1);
    a.push_back(robot::forward_kinematics(robot.links, joints_at_arc_fraction(now, arc_now, u)));
    b.push_back(robot::forward_kinematics(robot.links, joints_at_arc_fraction(old, arc_old, u)));
    deviation.push_back(
        std::hypot(a.back().x_mm - b.back().x_mm, a.back().y_mm - b.back().y_mm, a.back().z_mm - b.back().z_mm));
    worst = std::max(worst, deviation.back());
  }
  const MapFrame f = fit(a, b);
  formats::SvgBuilder svg = open_map("overlay-", f);
  const std::size_t limits = reach_circles(svg, f, robot);
  std::vector<SvgPoint> old_points;
  for (const auto& p : b) old_points.push_back(f.at(p.x_mm, p.y_mm));
  svg.begin_group("series", std::vector<SvgData>{{"label", "old"}});
  svg.polyline(simplified(old_points), {"#888888", "none", 3, "", 0.6});
  svg.end_group();
  std::vector<SvgPoint> new_points;
  for (const auto& p : a) new_points.push_back(f.at(p.x_mm, p.y_mm));
  svg.begin_group("series", std::vector<SvgData>{{"label", "new"}});
  coloured_runs(svg, new_points, deviation, worst, {});
  svg.end_group();
  close_map(svg);
  deviation_legend(svg, "old (--against)", "new, deviation (mm) up to", worst);
  return map_element(svg, "overlay", 2, limits);
}

std::string verify_map_svg(const std::vector<VerifyRow>& rows, const robot::SampledProgram& program,
                           const ProgramSignals& signals) {
  std::vector<robot::ToolPose> measured;
  std::vector<double> error;
  std::vector<bool> breaks;
  double worst = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    measured.push_back({rows[i].x_mm, rows[i].y_mm, 0, 0});
    error.push_back(rows[i].error_mm);
    breaks.push_back(i > 0 && rows[i].ring != rows[i - 1].ring);
    worst = std::max(worst, rows[i].error_mm);
  }
  const MapFrame f = fit(measured, signals.tool);
  formats::SvgBuilder svg = open_map("verify-", f);
  std::size_t series = 1;
  if (!signals.tool.empty()) {
    svg.begin_group("series", std::vector<SvgData>{{"label", "planned drawing"}});
    for (const auto& seg : program.segments) {
      if (seg.kind != robot::SegmentKind::draw) continue;
      std::vector<SvgPoint> points;
      for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count && i < signals.tool.size(); ++i)
        points.push_back(f.at(signals.tool[i].x_mm, signals.tool[i].y_mm));
      svg.polyline(simplified(points), {"#888888", "none", 3, "", 0.5});
    }
    svg.end_group();
    ++series;
  }
  std::vector<SvgPoint> points;
  for (const auto& p : measured) points.push_back(f.at(p.x_mm, p.y_mm));
  svg.begin_group("series", std::vector<SvgData>{{"label", "measured"}});
  coloured_runs(svg, points, error, worst, breaks);
  svg.end_group();
  close_map(svg);
  deviation_legend(svg, series == 2 ? "planned drawing" : "", "error (mm) up to", worst);
  return map_element(svg, "verify-map", series, 0);
}

}  // namespace scara::compiler::cli
