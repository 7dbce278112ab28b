// Target geometry and its SVG.
#include "compiler/calibration/target_pattern.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "base/number_text.hpp"
#include "formats/svg.hpp"

namespace scara::compiler {
namespace {

constexpr double kCircleDiameter = 0.5;  // of the pitch
constexpr double kArmLength = 0.6;       // marker arms, of the pitch
constexpr double kArmWidth = 0.15;
constexpr double kMarginPitches = 1.0;   // white paper around everything

// Corner of the L: outside the circles, or outside the chessboard's border squares.
double marker_offset(const TargetSpec& s) { return (s.kind == TargetKind::circles ? 1.0 : 1.6) * s.pitch_mm; }

std::vector<Xy> rectangle(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

std::vector<Xy> marker(const TargetSpec& s) {
  const double o = -marker_offset(s), l = kArmLength * s.pitch_mm, w = kArmWidth * s.pitch_mm;
  return {{o, o}, {o + l, o}, {o + l, o + w}, {o + w, o + w}, {o + w, o + l}, {o, o + l}};
}

}  // namespace

std::optional<TargetSpec> parse_target_pattern(const std::string& text, double pitch_mm) {
  TargetSpec s;
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string kind = text.substr(0, colon);
  if (kind == "circles") s.kind = TargetKind::circles;
  else if (kind == "chessboard") s.kind = TargetKind::chessboard;
  else return std::nullopt;
  std::istringstream in(text.substr(colon + 1));
  char x = 0;
  if (!(in >> s.columns >> x >> s.rows) || x != 'x' || !in.eof()) return std::nullopt;
  if (s.columns < 3 || s.rows < 3 || s.columns > 50 || s.rows > 50 || s.columns == s.rows) return std::nullopt;
  if (!(pitch_mm > 0) || !std::isfinite(pitch_mm)) return std::nullopt;
  s.pitch_mm = pitch_mm;
  return s;
}

geometry::PointMm target_point_mm(const TargetSpec& s, const TargetPlacement& p, int c, int r) {
  const double x = c * s.pitch_mm, y = r * s.pitch_mm;
  const double cs = std::cos(p.rot_rad), sn = std::sin(p.rot_rad);
  return {p.origin_mm.x_mm + cs * x - sn * y, p.origin_mm.y_mm + sn * x + cs * y};
}

std::vector<std::vector<Xy>> target_dark_rings(const TargetSpec& s, int sides) {
  std::vector<std::vector<Xy>> out;
  const double p = s.pitch_mm;
  if (s.kind == TargetKind::circles) {
    const double radius = 0.5 * kCircleDiameter * p;
    for (int r = 0; r < s.rows; ++r)
      for (int c = 0; c < s.columns; ++c) {
        std::vector<Xy> ring;
        for (int k = 0; k < sides; ++k) {
          const double a = 2 * std::numbers::pi * k / sides;
          ring.push_back({c * p + radius * std::cos(a), r * p + radius * std::sin(a)});
        }
        out.push_back(std::move(ring));
      }
  } else {
    for (int j = -1; j < s.rows; ++j)
      for (int i = -1; i < s.columns; ++i)
        if ((i + j) % 2 == 0) out.push_back(rectangle(i * p, j * p, (i + 1) * p, (j + 1) * p));
  }
  out.push_back(marker(s));
  return out;
}

std::vector<Xy> marker_samples(const TargetSpec& s) {
  const double o = -marker_offset(s), w = kArmWidth * s.pitch_mm, l = kArmLength * s.pitch_mm;
  std::vector<Xy> out;
  for (double t : {0.25, 0.5, 0.75}) {
    out.push_back({o + w + t * (l - w), o + 0.5 * w});
    out.push_back({o + 0.5 * w, o + w + t * (l - w)});
  }
  out.push_back({o + 0.5 * w, o + 0.5 * w});
  return out;
}

std::string target_svg(const TargetSpec& s) {
  const double p = s.pitch_mm, margin = kMarginPitches * p;
  // Extent in target mm: from the marker's corner to the far points (plus the chessboard's border).
  const double x0 = -marker_offset(s) - margin, y0 = -marker_offset(s) - margin;
  const double extra = s.kind == TargetKind::circles ? 0.5 * kCircleDiameter * p : p;
  const double x1 = (s.columns - 1) * p + extra + margin, y1 = (s.rows - 1) * p + extra + margin + 0.5 * p;
  formats::SvgBuilder svg(x1 - x0, y1 - y0);
  svg.set_unit("mm");
  const std::string name = std::string(s.kind == TargetKind::circles ? "circles:" : "chessboard:") +
                           std::to_string(s.columns) + "x" + std::to_string(s.rows);
  svg.title("scara-calib target " + name + ", pitch " + scara::format_fixed(p, 3) + " mm");
  const auto page = [&](const Xy& q) { return formats::SvgPoint{q[0] - x0, y1 - q[1]}; };  // +y up the page
  formats::SvgStyle ink;
  ink.fill = "#000000";
  for (const auto& ring : target_dark_rings(s, 64)) {
    if (s.kind == TargetKind::circles && ring.size() == 64) {
      const Xy c{0.5 * (ring[0][0] + ring[32][0]), 0.5 * (ring[0][1] + ring[32][1])};
      svg.circle(page(c), 0.5 * kCircleDiameter * p, ink);
      continue;
    }
    std::vector<formats::SvgPoint> pts;
    for (const Xy& q : ring) pts.push_back(page(q));
    svg.polyline(pts, ink, true);
  }
  svg.text(page({x0 + 0.5 * margin, y1 - 0.6 * margin}),
           "scara-calib target " + name + ", pitch " + scara::format_fixed(p, 3) +
               " mm; print at 100 %; the L marks point (0, 0): +x along its long row", 0.18 * p);
  return svg.str();
}

}  // namespace scara::compiler
