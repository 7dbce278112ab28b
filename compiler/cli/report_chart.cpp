#include "compiler/cli/report_chart.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "compiler/cli/plot_decimate.hpp"
#include "base/number_text.hpp"
#include "formats/svg.hpp"

namespace scara::compiler::cli {

using scara::concat;
using scara::format_fixed;
using formats::SvgData;
using formats::SvgPoint;
using formats::SvgStyle;

namespace {

constexpr double kWidth = 960, kPlotX = 72, kPlotW = 860, kPlotY = 30, kPlotH = 150, kLegendH = 44;
constexpr const char* kLimitColour = "#d62728";

//! A round step (1, 2 or 5 times a power of ten) giving about `count` ticks over range.
double tick_step(double range, int count) {
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

//! Decimals that show a tick step exactly.
int decimals_for(double step) { return std::clamp(static_cast<int>(-std::floor(std::log10(step))), 0, 6); }

struct Axes {
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  SvgPoint at(double x, double y) const {
    return {kPlotX + (x - x_min) / (x_max - x_min) * kPlotW, kPlotY + kPlotH - (y - y_min) / (y_max - y_min) * kPlotH};
  }
  std::vector<SvgData> data(const std::string& x_unit, const std::string& y_unit) const {
    const auto f = [](double v) { return format_fixed(v, 6); };
    return {{"px0", f(kPlotX)},
            {"px1", f(kPlotX + kPlotW)},
            {"x0", f(x_min)},
            {"x1", f(x_max)},
            {"py0", f(kPlotY + kPlotH)},
            {"py1", f(kPlotY)},
            {"y0", f(y_min)},
            {"y1", f(y_max)},
            {"xunit", x_unit},
            {"yunit", y_unit}};
  }
};

//! A range that holds every value, padded by 5 % (never empty).
std::pair<double, double> padded_range(double lo, double hi) {
  if (!(lo <= hi)) lo = 0, hi = 1;
  const double pad = std::max(1e-9, (hi - lo) * 0.05);
  return {lo - pad, hi + pad};
}

void frame_and_ticks(formats::SvgBuilder& svg, const Axes& axes, const std::string& title, const std::string& x_unit,
                     const std::string& y_unit, bool y_ticks) {
  svg.text({kPlotX, 18}, title, 13);
  svg.rect({kPlotX, kPlotY}, kPlotW, kPlotH, {"#999999", "none", 1, "", 1});
  const double xs = tick_step(axes.x_max - axes.x_min, 10);
  for (double x = std::ceil(axes.x_min / xs) * xs; x <= axes.x_max + 1e-12; x += xs) {
    const auto p = axes.at(x, axes.y_min);
    svg.line({p.x, kPlotY + kPlotH}, {p.x, kPlotY + kPlotH + 4}, {"#999999", "none", 1, "", 1});
    svg.text({p.x, kPlotY + kPlotH + 15}, format_fixed(x, decimals_for(xs)), 10, "#444444", "middle");
  }
  svg.text({kPlotX + kPlotW, kPlotY + kPlotH + 27}, x_unit, 10, "#444444", "end");
  if (!y_ticks) return;
  const double ys = tick_step(axes.y_max - axes.y_min, 5);
  for (double y = std::ceil(axes.y_min / ys) * ys; y <= axes.y_max + 1e-12; y += ys) {
    const auto p = axes.at(axes.x_min, y);
    svg.line({kPlotX - 4, p.y}, {kPlotX + kPlotW, p.y}, {"#eeeeee", "none", 1, "", 1});
    svg.text({kPlotX - 6, p.y + 3}, format_fixed(std::abs(y) < ys / 2 ? 0.0 : y, decimals_for(ys)), 10, "#444444",
             "end");
  }
  svg.text({kPlotX - 6, kPlotY - 6}, y_unit, 10, "#444444", "end");
}

void legend(formats::SvgBuilder& svg, double& x, const std::string& colour, const std::string& text, bool dashed) {
  const double y = kPlotY + kPlotH + 38;
  svg.line({x, y - 4}, {x + 16, y - 4}, {colour, "none", 2, dashed ? "5 3" : "", 1});
  svg.text({x + 20, y}, text, 11);
  x += 32 + 6.6 * static_cast<double>(text.size());
}

formats::SvgBuilder canvas(const std::string& id) {
  formats::SvgBuilder svg(kWidth, kPlotY + kPlotH + kLegendH);
  svg.set_id_prefix(concat(id, "-"));
  return svg;
}

std::string element(const formats::SvgBuilder& svg, const std::string& id, std::size_t series, std::size_t limits) {
  const std::vector<SvgData> data = {{"chart", id},
                                     {"series", std::to_string(series)},
                                     {"limits", std::to_string(limits)}};
  return svg.element("chart", data);
}

}  // namespace

std::string line_chart_svg(const LineChart& chart) {
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const auto& s : chart.series) {
    for (double x : s.x) x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x);
    for (double y : s.y) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
  for (const auto& l : chart.limits) y_lo = std::min(y_lo, l.value), y_hi = std::max(y_hi, l.value);
  if (!(x_lo < x_hi)) x_lo = 0, x_hi = std::max(1.0, x_hi);
  Axes axes;
  axes.x_min = x_lo, axes.x_max = x_hi;
  std::tie(axes.y_min, axes.y_max) = padded_range(y_lo, y_hi);

  auto svg = canvas(chart.id);
  frame_and_ticks(svg, axes, chart.title, chart.x_unit, chart.y_unit, true);
  svg.begin_group("plot", axes.data(chart.x_unit, chart.y_unit));
  svg.begin_clip({kPlotX, kPlotY}, kPlotW, kPlotH);
  svg.begin_group("zoom");
  for (const auto& span : chart.shaded)
    svg.rect(axes.at(span.x0, axes.y_max), (span.x1 - span.x0) / (x_hi - x_lo) * kPlotW, kPlotH,
             {"none", "#e6efff", 1, "", 1});
  if (axes.y_min < 0 && axes.y_max > 0) svg.line(axes.at(x_lo, 0), axes.at(x_hi, 0), {"#bbbbbb", "none", 1, "", 1});
  for (const auto& l : chart.limits)
    svg.line(axes.at(x_lo, l.value), axes.at(x_hi, l.value), {kLimitColour, "none", 1.2, "6 3", 1}, "limit");
  struct Peak {
    SvgPoint at;
    std::string text;
  };
  std::vector<Peak> peaks;
  for (const auto& s : chart.series) {
    svg.begin_group("series", std::vector<SvgData>{{"label", s.label}});
    std::vector<SvgPoint> points;
    for (std::size_t i : min_max_per_column(s.x, s.y, x_lo, x_hi, static_cast<int>(kPlotW)))
      points.push_back(axes.at(s.x[i], s.y[i]));
    svg.polyline(points, {s.colour, "none", 1.3, "", 1});
    svg.end_group();
    peaks.push_back({});  // one per series; text empty when not marked
    if (s.mark_peak && !s.y.empty()) {
      std::size_t k = 0;
      for (std::size_t i = 1; i < s.y.size(); ++i)
        if (std::abs(s.y[i]) > std::abs(s.y[k])) k = i;
      peaks.back() = {axes.at(s.x[k], s.y[k]), concat("peak ", format_fixed(s.y[k], 3), " ", chart.y_unit, " at ",
                                                      format_fixed(s.x[k], 2), " ", chart.x_unit)};
    }
  }
  for (const auto& p : peaks)
    if (!p.text.empty()) svg.circle(p.at, 4, {"#000000", "none", 1.5, "", 1}, "peak");
  svg.end_group();
  svg.end_clip();
  svg.end_group();
  for (const auto& l : chart.limits) {
    const auto p = axes.at(x_hi, l.value);
    svg.text({p.x - 4, p.y - 3}, l.label, 10, kLimitColour, "end");
  }
  double x = kPlotX;
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    std::string text = chart.series[i].label;
    if (!peaks[i].text.empty()) text += concat(" (", peaks[i].text, ")");
    legend(svg, x, chart.series[i].colour, text, false);
  }
  if (!chart.limits.empty()) legend(svg, x, kLimitColour, "limit", true);
  if (!chart.shaded_label.empty()) legend(svg, x, "#c5d6f5", chart.shaded_label, false);
  return element(svg, chart.id, chart.series.size(), chart.limits.size());
}

std::string timeline_svg(const std::string& id, const std::string& title, const std::string& x_unit,
                         const std::vector<BarRow>& rows, double x_max) {
  Axes axes;
  axes.x_max = std::max(x_max, 1e-9);
  axes.y_min = 0, axes.y_max = static_cast<double>(std::max<std::size_t>(rows.size(), 1));
  auto svg = canvas(id);
  frame_and_ticks(svg, axes, title, x_unit, "", false);
  const double row_h = kPlotH / axes.y_max;
  for (std::size_t r = 0; r < rows.size(); ++r)
    svg.text({kPlotX - 6, kPlotY + (static_cast<double>(r) + 0.5) * row_h + 4}, rows[r].label, 11, "#222222", "end");
  svg.begin_group("plot", axes.data(x_unit, ""));
  svg.begin_clip({kPlotX, kPlotY}, kPlotW, kPlotH);
  svg.begin_group("zoom");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    svg.begin_group("series", std::vector<SvgData>{{"label", rows[r].label}});
    const double top = kPlotY + static_cast<double>(r) * row_h + 2;
    for (const auto& bar : rows[r].bars) {
      const double x0 = axes.at(bar.x0, 0).x;
      const double w = std::max(0.5, axes.at(bar.x1, 0).x - x0);
      svg.rect({x0, top}, w, row_h - 4, {"none", rows[r].colour, 1, "", 1});
    }
    svg.end_group();
  }
  svg.end_group();
  svg.end_clip();
  svg.end_group();
  return element(svg, id, rows.size(), 0);
}

std::string histogram_svg(const Histogram& h) {
  Axes axes;
  axes.x_max = std::max(h.bin_width * static_cast<double>(h.counts.size()), 1e-9);
  double top = 1;
  for (double c : h.counts) top = std::max(top, c);
  axes.y_max = top * 1.05;
  auto svg = canvas(h.id);
  frame_and_ticks(svg, axes, h.title, h.x_unit, "count", true);
  svg.begin_group("plot", axes.data(h.x_unit, "count"));
  svg.begin_clip({kPlotX, kPlotY}, kPlotW, kPlotH);
  svg.begin_group("zoom");
  svg.begin_group("series", std::vector<SvgData>{{"label", "cycles"}});
  for (std::size_t k = 0; k < h.counts.size(); ++k) {
    if (h.counts[k] <= 0) continue;
    const auto corner = axes.at(h.bin_width * static_cast<double>(k), h.counts[k]);
    const double w = h.bin_width / axes.x_max * kPlotW;
    svg.rect(corner, std::max(0.5, w - 0.5), kPlotY + kPlotH - corner.y, {"none", "#1f4e9c", 1, "", 1});
  }
  svg.end_group();
  std::vector<ChartLimit> shown;
  for (const auto& l : h.limits)
    if (l.value <= axes.x_max) shown.push_back(l);
  for (const auto& l : shown)
    svg.line(axes.at(l.value, 0), axes.at(l.value, axes.y_max), {kLimitColour, "none", 1.2, "6 3", 1}, "limit");
  svg.end_group();
  svg.end_clip();
  svg.end_group();
  for (const auto& l : shown) svg.text({axes.at(l.value, 0).x - 4, kPlotY + 12}, l.label, 10, kLimitColour, "end");
  return element(svg, h.id, 1, shown.size());
}

}  // namespace scara::compiler::cli
