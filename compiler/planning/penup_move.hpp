#pragma once
// A blended pen-up move between two rings: d1 and the revolute joints move at once, each on its
// own time-optimal rest-to-rest profile, so lift, travel and plunge overlap.
//
//   d1:        draw z --(rest to rest, up)--> peak --(hold)--> peak --(mirror, down)--> draw z
//   θ2..θ4:    at rest while d1 is below the clearance height, then the joint-space line of the
//              travel (a trapezoid in its parameter, tightest joint), at rest again before d1
//              falls below the clearance height.
// The revolute joints start when the rising d1 passes the clearance height and stop when the
// falling d1 reaches it, so the pen is below the clearance only straight above the two points.
// The peak is the lowest height in [clearance, ceiling] that makes the move shortest (d1 need
// not stop at the clearance when the travel is long enough to rise a little higher and come
// back, at most to where it passes the clearance at full speed); when the tool path passes over a ring drawn before it, d1 is at the ceiling
// (travel-z), at rest, while the tool is over it.
// Each joint keeps its own velocity and acceleration limits; the d1 profile and the revolute
// line never share a constraint, so the move is time-optimal for this structure.
#include <optional>

#include "compiler/planning/time_optimal.hpp"
#include "robot/joints.hpp"
#include "robot/program.hpp"

namespace scara::compiler {

struct PenUpHeights {
  double draw_z_mm = 0;
  double clearance_z_mm = 0;  //!< the pen clears the paper at and above this d1
  double ceiling_z_mm = 0;    //!< highest d1 of a pen-up move (travel-z)
};

//! Part of the travel line (parameter 0..1) where the tool passes over a drawn ring.
struct OverDrawn {
  double first = 0;
  double last = 0;
};

struct PenUpMove {
  robot::JointVector q0;    //!< at draw z, where the ring left ends
  robot::JointVector q1;    //!< at draw z, where the ring entered starts
  LineProfile xy;           //!< the revolute joints' line from q0 to q1
  LineProfile up;           //!< d1 from draw z to the peak, rest to rest (the way down mirrors it)
  double draw_z_mm = 0;
  double peak_z_mm = 0;
  double xy_start_s = 0;    //!< when the revolute joints start
  double duration_s = 0;     //!< may be lengthened: d1 then holds the peak longer

  //! Joints at local time t (clamped to [0, duration]); the ends exactly.
  robot::JointVector joints_at(double t) const;
  //! lift before the revolute joints start, travel while they move, plunge after.
  robot::SegmentKind phase_at(double t) const;
};

//! d1's peak of the shortest move over clear paper whose revolute joints travel for travel_s:
//! the lowest in [clearance, ceiling] at which no higher peak is shorter (closed form).
double clear_peak_z_mm(double travel_s, const PenUpHeights& heights, const MotionLimits& limits);

//! The shortest move of the structure above. `over_drawn`: d1 at the ceiling while the line
//! parameter is within it; `to_ceiling`: the peak is the ceiling even over clear paper.
PenUpMove plan_penup_move(const robot::JointVector& q0, const robot::JointVector& q1, const PenUpHeights& heights,
                          const std::optional<OverDrawn>& over_drawn, bool to_ceiling, const MotionLimits& limits);

}  // namespace scara::compiler
