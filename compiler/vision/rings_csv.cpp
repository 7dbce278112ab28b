#include "compiler/vision/rings_csv.hpp"

#include <charconv>

namespace scara::compiler {
namespace {

void append_fixed(std::string& out, double v) {
  char buffer[64];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, 4);
  std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
  if (text == "-0.0000") text = "0.0000";
  out += text;
}

void append_ring(std::string& out, std::size_t index, const char* role, const geometry::RingMm& ring) {
  for (const geometry::PointMm& p : ring.points) {
    out += std::to_string(index);
    out += ',';
    out += role;
    out += ',';
    append_fixed(out, p.x_mm);
    out += ',';
    append_fixed(out, p.y_mm);
    out += '\n';
  }
}

}  // namespace

std::string rings_csv(const std::vector<geometry::ShapeMm>& shapes) {
  std::string out = "ring,role,x_mm,y_mm\n";
  std::size_t index = 0;
  for (const geometry::ShapeMm& shape : shapes) {
    append_ring(out, index++, "outer", shape.outer);
    for (const geometry::RingMm& hole : shape.holes) append_ring(out, index++, "hole", hole);
  }
  return out;
}

}  // namespace scara::compiler
