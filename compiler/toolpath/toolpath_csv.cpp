#include "compiler/toolpath/toolpath_csv.hpp"

#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

void row(std::string& out, int order, int ring, const char* kind, std::size_t point, const geometry::PointMm& p,
         double z_mm, double phi_rad, robot::Elbow elbow) {
  out += std::to_string(order) + ',' + std::to_string(ring) + ',' + kind + ',' + std::to_string(point) + ',' +
         scara::format_fixed(p.x_mm, 4) + ',' + scara::format_fixed(p.y_mm, 4) + ',' + scara::format_fixed(z_mm, 4) + ',' +
         scara::format_fixed(robot::rad_to_deg(phi_rad), 4) + ',' + (elbow == robot::Elbow::positive ? "pos" : "neg") +
         '\n';
}

}  // namespace

std::string toolpath_csv(const Toolpath& toolpath) {
  std::string out = "order,ring,kind,point,x_mm,y_mm,z_mm,phi_deg,elbow\n";
  for (std::size_t r = 0; r < toolpath.rings.size(); ++r) {
    const ToolpathRing& ring = toolpath.rings[r];
    // A closed ring ends back at its seam; an open path at its other end.
    for (std::size_t i = 0; i < ring.points.size() + (ring.open ? 0 : 1) && !ring.points.empty(); ++i)
      row(out, ring.order, ring.ring, "draw", i, ring.points[i % ring.points.size()], toolpath.draw_z_mm, ring.phi_rad,
          ring.elbow);
    if (r < toolpath.travels.size()) {
      const ToolpathTravel& t = toolpath.travels[r];
      const ToolpathRing& next = toolpath.rings[r + 1];
      row(out, t.from_order, ring.ring, "travel", 0, t.from, t.peak_z_mm, ring.phi_rad, ring.elbow);
      row(out, t.to_order, next.ring, "travel", 1, t.to, t.peak_z_mm, next.phi_rad, next.elbow);
    }
  }
  return out;
}

}  // namespace scara::compiler
