#pragma once
// A small deterministic SVG writer: shapes in user units (1 unit = 1 px of the canvas), numbers
// with 3 decimals in the C locale, text XML-escaped, elements in the order they were added.
#include <span>
#include <string>
#include <string_view>

namespace scara::formats {

struct SvgPoint {
  double x = 0;
  double y = 0;
};

struct SvgStyle {
  std::string stroke = "none";  //!< colour, e.g. "#d62728", or "none"
  std::string fill = "none";
  double stroke_width = 1;      //!< user units
  std::string dash;             //!< stroke-dasharray, e.g. "4 2"; empty for solid
  double opacity = 1;           //!< 0..1
};

//! A data-* attribute: name without the "data-" prefix, value (escaped when written).
struct SvgData {
  std::string name;
  std::string value;
};

class SvgBuilder {
 public:
  //! A canvas of width x height user units with a white background unless `background` is "none".
  SvgBuilder(double width, double height, std::string_view background = "#ffffff");

  // css_class: a class attribute (for a page's script or tests), none when empty.
  void line(SvgPoint a, SvgPoint b, const SvgStyle& style, std::string_view css_class = "");
  void polyline(std::span<const SvgPoint> points, const SvgStyle& style, bool closed = false);
  void circle(SvgPoint centre, double radius, const SvgStyle& style, std::string_view css_class = "");
  void rect(SvgPoint corner, double width, double height, const SvgStyle& style);
  //! Text with its baseline starting at `at`; anchor is start, middle or end.
  void text(SvgPoint at, std::string_view content, double size, std::string_view colour = "#000000",
            std::string_view anchor = "start");
  //! An embedded raster image (data URI), e.g. mime "image/jpeg" with the file's bytes.
  void image(SvgPoint corner, double width, double height, std::string_view mime, std::string_view bytes);
  //! A photo of width_px x height_px placed so that pixel (i, j)'s centre lands at
  //! pixel0_centre + px_size * (i, j): the convention of every px point in the code (OpenCV's).
  void photo(SvgPoint pixel0_centre, double px_size, int width_px, int height_px, std::string_view mime,
             std::string_view bytes);
  //! Everything added until end_clip() is clipped to this rectangle (no nesting).
  void begin_clip(SvgPoint corner, double width, double height);
  void end_clip();
  //! Everything added until end_group() is in <g class="css_class" data-…="…"> (groups nest).
  void begin_group(std::string_view css_class, std::span<const SvgData> data = {});
  void end_group();
  //! Clip ids are "<prefix>clipN": several SVGs inlined in one HTML page need distinct prefixes.
  void set_id_prefix(std::string_view prefix) { id_prefix_ = prefix; }
  //! A <title> comment-like label for the document (shown by viewers).
  void title(std::string_view content);

  //! The document's width and height in a physical unit ("mm"): one user unit is then one of
  //! those, and the drawing prints at true size.
  void set_unit(std::string_view unit) { unit_ = unit; }

  //! The finished document.
  std::string str() const;
  //! The <svg> element alone, without the XML declaration, for inlining in HTML.
  std::string element(std::string_view css_class = "", std::span<const SvgData> data = {}) const;

 private:
  double width_;
  double height_;
  std::string body_;
  int clip_count_ = 0;
  std::string id_prefix_;
  std::string unit_;
};

//! Text with &, <, >, " escaped for XML.
std::string xml_escape(std::string_view text);
//! RFC 4648 base64 with padding.
std::string base64(std::string_view bytes);

}  // namespace scara::formats
