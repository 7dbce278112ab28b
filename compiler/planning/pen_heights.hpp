#pragma once
// The d1 values for drawing and travelling: options first, then the robot's pen block, then defaults.
#include "compiler/planning/penup_move.hpp"
#include "compiler/planning/plan.hpp"

namespace scara::compiler {

struct PenHeightsMm {
  double draw_z_mm = 0;
  double travel_z_mm = 0;
  double clearance_mm = 0;  //!< above draw z
  //! d1 where the pen clears the paper: draw z + clearance, to the 6 decimals the program file holds.
  double clearance_z_mm() const;
};

//! Defaults: robot.pen if present, else draw = d1 min + 25 % of the d1 range and
//! travel = draw + min(3 mm, 25 % of the range); clearance: robot pen.clearance_mm, else
//! min(1 mm, travel - draw). Not checked against the limits here.
PenHeightsMm resolve_pen_heights(const PlanOptions& options, const robot::RobotDescription& robot);

//! The heights of the pen-up moves: draw z, the clearance (aimed a hair above the stated one,
//! never above travel z) and travel z as the ceiling.
PenUpHeights penup_move_heights(const PenHeightsMm& pen);

}  // namespace scara::compiler
