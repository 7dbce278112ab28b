#pragma once
// The toolpath: the drawn rings in drawing order (seam first) and the pen-up travels between
// them, in robot base-frame millimetres. Produced by compiler/planning, written by --emit toolpath.
#include <cstddef>
#include <vector>

#include "geometry/polygon.hpp"
#include "robot/joints.hpp"

namespace scara::compiler {

//! One closed ring (or open path) as it is drawn.
struct ToolpathRing {
  int ring = 0;   //!< input ring number: shapes in order, each outer ring then its holes, then open paths (0-based)
  int order = 0;  //!< position in the drawing order (0-based)
  //! Points in drawing order starting at the seam; closed (the last joins the first, not repeated)
  //! unless `open`: then from the start end to the other end.
  std::vector<geometry::PointMm> points;
  bool open = false;           //!< an open path (a single stroke): drawn once, from one end to the other
  std::size_t seam_index = 0;  //!< index in the input ring (after placement) of the seam point
  bool reversed = false;       //!< drawn against the input ring's direction
  double phi_rad = 0;          //!< tool orientation held while drawing this ring
  robot::Elbow elbow = robot::Elbow::positive;  //!< elbow branch held while drawing this ring
  double margin_mm = 0;        //!< the pose's worst margin (planning/ring_pose), mm
};

//! A pen-up move between two rings (or none before the first).
struct ToolpathTravel {
  int from_order = 0;      //!< drawing order of the ring left
  int to_order = 0;        //!< drawing order of the ring entered
  geometry::PointMm from;  //!< seam of the ring left, mm
  geometry::PointMm to;    //!< seam of the ring entered, mm
  double time_s = 0;       //!< planned time of the blended lift, joint-space travel and plunge, s
  double peak_z_mm = 0;    //!< highest d1 of the move
  bool over_drawn = false; //!< passes over a ring drawn before it (then at travel z there)
};

struct Toolpath {
  std::vector<ToolpathRing> rings;      //!< in drawing order
  std::vector<ToolpathTravel> travels;  //!< travels[i] joins rings[i] to rings[i + 1]
  double draw_z_mm = 0;                 //!< d1 while drawing
  double travel_z_mm = 0;               //!< d1 while travelling
};

}  // namespace scara::compiler
