#include "compiler/outline/rings_csv.hpp"

#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

void append_ring(std::string& out, std::size_t index, const char* role, const geometry::RingMm& ring) {
  for (const geometry::PointMm& p : ring.points) {
    out += std::to_string(index);
    out += ',';
    out += role;
    out += ',';
    out += scara::format_fixed(p.x_mm, 4);
    out += ',';
    out += scara::format_fixed(p.y_mm, 4);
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
