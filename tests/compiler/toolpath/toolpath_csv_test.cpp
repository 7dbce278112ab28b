#include "compiler/toolpath/toolpath_csv.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace scara::compiler {
namespace {

TEST(ToolpathCsv, DrawRowsCloseTheRingAndTravelsJoinSeams) {
  Toolpath t;
  t.draw_z_mm = 7.5;
  t.travel_z_mm = 10.5;
  ToolpathRing a;
  a.ring = 1;
  a.order = 0;
  a.points = {{0, 0}, {1, 0}, {1, 1}};
  a.phi_rad = std::numbers::pi / 2;
  ToolpathRing b;
  b.ring = 0;
  b.order = 1;
  b.points = {{5, 5}, {6, 5}, {6, -6.25}};
  b.elbow = robot::Elbow::negative;
  t.rings = {a, b};
  t.travels = {{.from_order = 0, .to_order = 1, .from = {0, 0}, .to = {5, 5}, .time_s = 1, .peak_z_mm = 9.25}};
  const std::string expected =
      "order,ring,kind,point,x_mm,y_mm,z_mm,phi_deg,elbow\n"
      "0,1,draw,0,0.0000,0.0000,7.5000,90.0000,pos\n"
      "0,1,draw,1,1.0000,0.0000,7.5000,90.0000,pos\n"
      "0,1,draw,2,1.0000,1.0000,7.5000,90.0000,pos\n"
      "0,1,draw,3,0.0000,0.0000,7.5000,90.0000,pos\n"
      "0,1,travel,0,0.0000,0.0000,9.2500,90.0000,pos\n"
      "1,0,travel,1,5.0000,5.0000,9.2500,0.0000,neg\n"
      "1,0,draw,0,5.0000,5.0000,7.5000,0.0000,neg\n"
      "1,0,draw,1,6.0000,5.0000,7.5000,0.0000,neg\n"
      "1,0,draw,2,6.0000,-6.2500,7.5000,0.0000,neg\n"
      "1,0,draw,3,5.0000,5.0000,7.5000,0.0000,neg\n";
  EXPECT_EQ(toolpath_csv(t), expected);
}

}  // namespace
}  // namespace scara::compiler
