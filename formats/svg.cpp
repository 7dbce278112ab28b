#include "formats/svg.hpp"

#include "base/number_text.hpp"

namespace scara::formats {

namespace {

std::string num(double v) { return format_fixed(v, 3); }

std::string style_attributes(const SvgStyle& s) {
  std::string out = concat(" stroke=\"", xml_escape(s.stroke), "\" fill=\"", xml_escape(s.fill), "\"");
  if (s.stroke != "none") out += concat(" stroke-width=\"", num(s.stroke_width), "\"");
  if (!s.dash.empty()) out += concat(" stroke-dasharray=\"", xml_escape(s.dash), "\"");
  if (s.opacity != 1) out += concat(" opacity=\"", num(s.opacity), "\"");
  return out;
}

std::string class_attribute(std::string_view css_class) {
  return css_class.empty() ? "" : concat(" class=\"", xml_escape(css_class), "\"");
}

std::string data_attributes(std::span<const SvgData> data) {
  std::string out;
  for (const auto& d : data) out += concat(" data-", xml_escape(d.name), "=\"", xml_escape(d.value), "\"");
  return out;
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(std::string_view bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += kAlphabet[v >> 6 & 63];
    out += kAlphabet[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0);
    out += kAlphabet[v >> 18 & 63];
    out += kAlphabet[v >> 12 & 63];
    out += two ? kAlphabet[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

SvgBuilder::SvgBuilder(double width, double height, std::string_view background) : width_(width), height_(height) {
  if (background != "none") rect({0, 0}, width, height, {"none", std::string(background), 1, "", 1});
}

void SvgBuilder::line(SvgPoint a, SvgPoint b, const SvgStyle& style, std::string_view css_class) {
  body_ += concat("<line x1=\"", num(a.x), "\" y1=\"", num(a.y), "\" x2=\"", num(b.x), "\" y2=\"", num(b.y), "\"",
                  style_attributes(style), class_attribute(css_class), "/>\n");
}

void SvgBuilder::polyline(std::span<const SvgPoint> points, const SvgStyle& style, bool closed) {
  if (points.empty()) return;
  body_ += closed ? "<polygon points=\"" : "<polyline points=\"";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i > 0) body_ += ' ';
    body_ += concat(num(points[i].x), ",", num(points[i].y));
  }
  body_ += concat("\"", style_attributes(style), " stroke-linejoin=\"round\"/>\n");
}

void SvgBuilder::circle(SvgPoint centre, double radius, const SvgStyle& style, std::string_view css_class) {
  body_ += concat("<circle cx=\"", num(centre.x), "\" cy=\"", num(centre.y), "\" r=\"", num(radius), "\"",
                  style_attributes(style), class_attribute(css_class), "/>\n");
}

void SvgBuilder::rect(SvgPoint corner, double width, double height, const SvgStyle& style) {
  body_ += concat("<rect x=\"", num(corner.x), "\" y=\"", num(corner.y), "\" width=\"", num(width), "\" height=\"",
                  num(height), "\"", style_attributes(style), "/>\n");
}

void SvgBuilder::text(SvgPoint at, std::string_view content, double size, std::string_view colour,
                      std::string_view anchor) {
  body_ += concat("<text x=\"", num(at.x), "\" y=\"", num(at.y), "\" font-family=\"sans-serif\" font-size=\"",
                  num(size), "\" fill=\"", xml_escape(colour), "\" text-anchor=\"", xml_escape(anchor), "\">",
                  xml_escape(content), "</text>\n");
}

void SvgBuilder::image(SvgPoint corner, double width, double height, std::string_view mime, std::string_view bytes) {
  body_ += concat("<image x=\"", num(corner.x), "\" y=\"", num(corner.y), "\" width=\"", num(width), "\" height=\"",
                  num(height), "\" preserveAspectRatio=\"none\" href=\"data:", xml_escape(mime), ";base64,",
                  base64(bytes), "\"/>\n");
}

void SvgBuilder::photo(SvgPoint pixel0_centre, double px_size, int width_px, int height_px, std::string_view mime,
                       std::string_view bytes) {
  image({pixel0_centre.x - 0.5 * px_size, pixel0_centre.y - 0.5 * px_size}, width_px * px_size, height_px * px_size, mime,
        bytes);
}

void SvgBuilder::begin_clip(SvgPoint corner, double width, double height) {
  const std::string id = concat(id_prefix_, "clip", std::to_string(++clip_count_));
  body_ += concat("<clipPath id=\"", id, "\"><rect x=\"", num(corner.x), "\" y=\"", num(corner.y), "\" width=\"", num(width),
                  "\" height=\"", num(height), "\"/></clipPath>\n<g clip-path=\"url(#", id, ")\">\n");
}

void SvgBuilder::end_clip() { body_ += "</g>\n"; }

void SvgBuilder::begin_group(std::string_view css_class, std::span<const SvgData> data) {
  body_ += concat("<g class=\"", xml_escape(css_class), "\"", data_attributes(data), ">\n");
}

void SvgBuilder::end_group() { body_ += "</g>\n"; }

void SvgBuilder::title(std::string_view content) { body_ += concat("<title>", xml_escape(content), "</title>\n"); }

std::string SvgBuilder::str() const {
  return concat("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", element());
}

std::string SvgBuilder::element(std::string_view css_class, std::span<const SvgData> data) const {
  return concat("<svg xmlns=\"http://www.w3.org/2000/svg\"", class_attribute(css_class), data_attributes(data), " width=\"",
                num(width_), unit_, "\" height=\"", num(height_), unit_, "\" viewBox=\"0 0 ", num(width_), " ", num(height_),
                "\">\n", body_, "</svg>\n");
}

}  // namespace scara::formats
