#include "compiler/cli/preview.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "compiler/vision/photo/photo_file.hpp"
#include "base/number_text.hpp"
#include "formats/svg.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler::cli {

using scara::concat;
using formats::SvgPoint;

namespace {

constexpr const char* kOuterColour = "#2ca02c";
constexpr const char* kHoleColour = "#ff7f0e";
constexpr const char* kDrawColour = "#1f4ed8";
constexpr const char* kTravelColour = "#d62728";

//! Where things go on the canvas: the photo at its size on the left, the robot panel on the right.
struct Layout {
  double photo_w = 0, photo_h = 0;
  double panel_x = 0, panel_size = 0;
  double cx_mm = 0, cy_mm = 0, px_per_mm = 1;  //!< robot panel: centre and scale
  double axis2_x_mm = 0;
  robot::ReachAnnulus annulus;

  double width() const { return panel_x + panel_size; }
  double height() const { return std::max(photo_h, panel_size); }
  SvgPoint robot_px(double x_mm, double y_mm) const {
    return {panel_x + panel_size / 2 + (x_mm - cx_mm) * px_per_mm, panel_size / 2 - (y_mm - cy_mm) * px_per_mm};
  }
};

Layout make_layout(const PreviewInput& in) {
  Layout l;
  l.photo_w = in.photo->cols;
  l.photo_h = in.photo->rows;
  l.panel_size = std::max(400.0, l.photo_h);
  l.panel_x = l.photo_w;
  l.annulus = robot::tool_reach_annulus(in.robot->links);
  l.axis2_x_mm = in.robot->links.l1_mm;
  // Zoom on the parts (with a margin) so that they are legible; the reach circles show as arcs
  // where they come near. Without parts, the whole annulus.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  const auto include = [&](const geometry::PointMm& p) {
    x0 = std::min(x0, p.x_mm), x1 = std::max(x1, p.x_mm), y0 = std::min(y0, p.y_mm), y1 = std::max(y1, p.y_mm);
  };
  for (const auto& shape : in.contours->shapes_mm) {
    for (const auto& p : shape.outer.points) include(p);
    for (const auto& hole : shape.holes)
      for (const auto& p : hole.points) include(p);
  }
  for (const auto& path : in.contours->open_paths_mm)
    for (const auto& p : path) include(p);
  if (in.toolpath)
    for (const auto& ring : in.toolpath->rings)
      for (const auto& p : ring.points) include(p);
  if (x0 > x1) {
    include({l.axis2_x_mm - l.annulus.outer_mm, -l.annulus.outer_mm});
    include({l.axis2_x_mm + l.annulus.outer_mm, l.annulus.outer_mm});
  }
  const double margin = std::max(25.0, 0.15 * std::max(x1 - x0, y1 - y0));
  l.cx_mm = (x0 + x1) / 2;
  l.cy_mm = (y0 + y1) / 2;
  l.px_per_mm = 0.9 * l.panel_size / std::max({x1 - x0 + 2 * margin, y1 - y0 + 2 * margin, 1.0});
  return l;
}

std::vector<SvgPoint> ring_px(const RingPx& ring) {
  std::vector<SvgPoint> out;
  for (const auto& p : ring.points) out.push_back({p.x_px, p.y_px});
  return out;
}

std::vector<SvgPoint> ring_robot(const Layout& l, const std::vector<geometry::PointMm>& points) {
  std::vector<SvgPoint> out;
  for (const auto& p : points) out.push_back(l.robot_px(p.x_mm, p.y_mm));
  return out;
}

std::string mime_of(const std::string& bytes) {
  if (bytes.size() > 3 && bytes.compare(0, 3, "\xff\xd8\xff") == 0) return "image/jpeg";
  if (bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return "image/png";
  return "";
}

//! Everything drawn, in order, through one painter interface so SVG and PNG show the same.
struct Painter {
  virtual ~Painter() = default;
  virtual void poly(const std::vector<SvgPoint>& pts, const std::string& colour, double width, bool closed, bool dashed) = 0;
  virtual void disc(SvgPoint c, double r, const std::string& fill, const std::string& stroke) = 0;
  virtual void label(SvgPoint at, const std::string& text, double size, const std::string& colour) = 0;
  //! What is painted until end_panel() stays inside the rectangle.
  virtual void begin_panel(SvgPoint corner, double width, double height) = 0;
  virtual void end_panel() = 0;
};

void paint(const PreviewInput& in, const Layout& l, Painter& p) {
  // Photo side: detected outlines in pixels.
  int object = 0;
  for (const auto& shape : in.contours->shapes_px) {
    ++object;
    p.poly(ring_px(shape.outer), kOuterColour, 2, true, false);
    for (const auto& hole : shape.holes) p.poly(ring_px(hole), kHoleColour, 2, true, false);
    if (!shape.outer.points.empty()) {
      const auto top = *std::min_element(shape.outer.points.begin(), shape.outer.points.end(),
                                         [](const PointPx& a, const PointPx& b) { return a.y_px < b.y_px; });
      p.label({top.x_px, std::max(14.0, top.y_px - 6)}, concat("object ", std::to_string(object)), 14, kOuterColour);
    }
  }
  for (const auto& path : in.contours->open_paths_px) p.poly(ring_px({path}), kOuterColour, 2, false, false);
  // Robot side: the reach annulus about axis 2, the base and axis 2.
  p.begin_panel({l.panel_x, 0}, l.panel_size, l.panel_size);
  const auto axis2 = l.robot_px(l.axis2_x_mm, 0);
  p.disc(axis2, l.annulus.outer_mm * l.px_per_mm, "#eef3ee", "#8a9a8a");
  p.disc(axis2, l.annulus.inner_mm * l.px_per_mm, "#ffffff", "#8a9a8a");
  p.disc(l.robot_px(0, 0), 4, "#000000", "#000000");
  p.disc(axis2, 3, "#555555", "#555555");
  p.label({l.panel_x + 8, 18}, "robot base frame, x right, y up; grey circles: reach of the tool point about axis 2", 13,
          "#333333");
  const SvgPoint bar{l.panel_x + 10, l.panel_size - 30};
  p.poly({bar, {bar.x + 10 * l.px_per_mm, bar.y}}, "#000000", 2, false, false);
  p.label({bar.x + 10 * l.px_per_mm + 6, bar.y + 4}, "10 mm", 12, "#000000");
  if (!in.toolpath) {
    for (const auto& shape : in.contours->shapes_mm) {
      p.poly(ring_robot(l, shape.outer.points), kOuterColour, 1.5, true, false);
      for (const auto& hole : shape.holes) p.poly(ring_robot(l, hole.points), kHoleColour, 1.5, true, false);
    }
    for (const auto& path : in.contours->open_paths_mm) p.poly(ring_robot(l, path), kOuterColour, 1.5, false, false);
    p.end_panel();
    return;
  }
  for (const auto& travel : in.toolpath->travels)
    p.poly({l.robot_px(travel.from.x_mm, travel.from.y_mm), l.robot_px(travel.to.x_mm, travel.to.y_mm)}, kTravelColour, 1.5,
           false, true);
  for (const auto& ring : in.toolpath->rings) {
    p.poly(ring_robot(l, ring.points), kDrawColour, 1.5, !ring.open, false);
    if (ring.points.empty()) continue;
    const auto start = l.robot_px(ring.points.front().x_mm, ring.points.front().y_mm);
    p.disc(start, 4, kDrawColour, "#ffffff");
    p.label({start.x + 6, start.y - 6}, std::to_string(ring.order + 1), 14, "#000000");
  }
  p.label({l.panel_x + 8, l.panel_size - 10}, "blue: drawn (dot = start, number = order), red dashed: pen-up travel", 13,
          "#333333");
  p.end_panel();
}

struct SvgPainter : Painter {
  formats::SvgBuilder& svg;
  explicit SvgPainter(formats::SvgBuilder& s) : svg(s) {}
  void poly(const std::vector<SvgPoint>& pts, const std::string& colour, double width, bool closed, bool dashed) override {
    svg.polyline(pts, {colour, "none", width, dashed ? "6 4" : "", 1}, closed);
  }
  void disc(SvgPoint c, double r, const std::string& fill, const std::string& stroke) override {
    svg.circle(c, r, {stroke, fill, 1, "", 1});
  }
  void label(SvgPoint at, const std::string& text, double size, const std::string& colour) override {
    svg.text(at, text, size, colour);
  }
  void begin_panel(SvgPoint corner, double width, double height) override { svg.begin_clip(corner, width, height); }
  void end_panel() override { svg.end_clip(); }
};

cv::Scalar bgr(const std::string& hex) {
  const auto v = std::stoul(hex.substr(1), nullptr, 16);
  return {static_cast<double>(v & 0xff), static_cast<double>(v >> 8 & 0xff), static_cast<double>(v >> 16 & 0xff)};
}

struct CvPainter : Painter {
  cv::Mat whole;
  cv::Mat canvas;      //!< where painting goes: the whole canvas or a panel of it (which clips)
  SvgPoint offset;     //!< canvas origin in whole-canvas coordinates
  explicit CvPainter(cv::Mat& c) : whole(c), canvas(c) {}
  cv::Point pt(SvgPoint p) const {
    return {static_cast<int>(std::lround(p.x - offset.x)), static_cast<int>(std::lround(p.y - offset.y))};
  }
  void begin_panel(SvgPoint corner, double width, double height) override {
    const cv::Rect r(static_cast<int>(corner.x), static_cast<int>(corner.y), static_cast<int>(width), static_cast<int>(height));
    canvas = whole(r & cv::Rect(0, 0, whole.cols, whole.rows));
    offset = corner;
  }
  void end_panel() override {
    canvas = whole;
    offset = {};
  }
  void poly(const std::vector<SvgPoint>& pts, const std::string& colour, double width, bool closed, bool dashed) override {
    const int thickness = std::max(1, static_cast<int>(std::lround(width)));
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
      const SvgPoint a = pts[i], b = pts[(i + 1) % n];
      if (!dashed) {
        cv::line(canvas, pt(a), pt(b), bgr(colour), thickness, cv::LINE_AA);
        continue;
      }
      const double length = std::hypot(b.x - a.x, b.y - a.y);
      for (double s = 0; s < length; s += 10) {
        const double e = std::min(length, s + 6);
        cv::line(canvas, pt({a.x + (b.x - a.x) * s / length, a.y + (b.y - a.y) * s / length}),
                 pt({a.x + (b.x - a.x) * e / length, a.y + (b.y - a.y) * e / length}), bgr(colour), thickness, cv::LINE_AA);
      }
    }
  }
  void disc(SvgPoint c, double r, const std::string& fill, const std::string& stroke) override {
    const int radius = std::max(1, static_cast<int>(std::lround(r)));
    cv::circle(canvas, pt(c), radius, bgr(fill), cv::FILLED, cv::LINE_AA);
    cv::circle(canvas, pt(c), radius, bgr(stroke), 1, cv::LINE_AA);
  }
  void label(SvgPoint at, const std::string& text, double size, const std::string& colour) override {
    cv::putText(canvas, text, pt(at), cv::FONT_HERSHEY_SIMPLEX, size / 30.0, bgr(colour), 1, cv::LINE_AA);
  }
};

}  // namespace

std::string preview_svg(const PreviewInput& in) {
  const Layout l = make_layout(in);
  formats::SvgBuilder svg(l.width(), l.height());
  svg.title("scara-cc preview");
  std::string mime = in.photo_bytes ? mime_of(*in.photo_bytes) : "";
  if (!mime.empty()) {
    svg.photo({0, 0}, 1, in.photo->cols, in.photo->rows, mime, *in.photo_bytes);
  } else {
    svg.photo({0, 0}, 1, in.photo->cols, in.photo->rows, "image/png", encode_png(*in.photo));
  }
  SvgPainter painter(svg);
  paint(in, l, painter);
  return svg.str();
}

std::string preview_png(const PreviewInput& in) {
  const Layout l = make_layout(in);
  cv::Mat canvas(static_cast<int>(l.height()), static_cast<int>(l.width()), CV_8UC3, cv::Scalar(255, 255, 255));
  in.photo->copyTo(canvas(cv::Rect(0, 0, in.photo->cols, in.photo->rows)));
  CvPainter painter(canvas);
  paint(in, l, painter);
  return encode_png(canvas);
}

}  // namespace scara::compiler::cli
