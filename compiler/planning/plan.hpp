#pragma once
// The planning stage: outlines in mm -> validated, sampled joint-space program.
//
//   outlines --(scale, placement, tool-radius offset)--> rings --(phi, elbow per ring)-->
//   --(order, seams)--> toolpath --(time-optimal parameterization; blended pen-up moves)--> trajectory
//   --(fixed-period sampling, tick quantization, Moving Speeds)--> SampledProgram
//   --(with --phi-tol: quantization-aware pen-down ticks, Moving Speeds again)-->
//   --(robot::check_program with the pen clearance + planner checks on the quantized ticks)--> PlanResult
//
// Pure function: no I/O, no clock; the same inputs give the same program.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "compiler/option_error.hpp"
#include "compiler/toolpath/toolpath.hpp"
#include "formats/program.hpp"
#include "geometry/polygon.hpp"
#include "robot/description.hpp"
#include "base/expected.hpp"
#include "robot/kinematics.hpp"
#include "robot/program.hpp"
#include "robot/program_check.hpp"
#include "robot/units.hpp"

namespace scara::compiler {

enum class PhiMode { constant, automatic };
enum class ElbowChoice { positive, negative, automatic };
enum class CornerMode { stop, blend };

//! A ring's tool orientation and elbow branch fixed by the caller.
struct FixedRingPose {
  double phi_rad = 0;
  robot::Elbow elbow = robot::Elbow::positive;
};

//! Every option that shapes a program. Text forms (CLI keys) in brackets.
struct PlanOptions {
  double feed_mm_s = 20.0;      //!< [feed] tool speed limit while drawing, mm/s; default 20
  //! [tol] allowed deviation from the outline, mm; default 0.1. Corner blends use at most half
  //! (the rest is left to simplification upstream); samples lie exactly on the blended path; the
  //! quantized ticks are checked against tol + the quantization floor.
  double tol_mm = 0.1;
  double period_s = 0.010;      //!< [period-ms] sample period, s; default 10 ms
  PhiMode phi_mode = PhiMode::automatic;  //!< [phi] "auto" (default) or a constant in degrees
  double phi_rad = 0.0;         //!< tool orientation when phi_mode is constant, rad; default 0
  ElbowChoice elbow = ElbowChoice::automatic;  //!< [elbow] pos | neg | auto (default)
  double place_dx_mm = 0.0;     //!< [place] translation x, mm; default 0
  double place_dy_mm = 0.0;     //!< [place] translation y, mm; default 0
  double place_rot_rad = 0.0;   //!< [place] rotation about the outlines' area centroid, rad (text: deg); default 0
  double scale = 1.0;           //!< [scale] uniform scale about the area centroid, > 0; default 1
  double tool_radius_mm = 0.0;  //!< [tool-radius] offset outward (outer) / inward (holes), mm; default 0 (a pen)
  //! [draw-z] d1 while drawing, mm; default robot pen.draw_z_mm, else d1 min + 25 % of its range.
  std::optional<double> draw_z_mm;
  //! [travel-z] d1 while travelling, mm; default robot pen.travel_z_mm, else draw z + min(3 mm, 25 % of the range).
  std::optional<double> travel_z_mm;
  //! [clearance-mm] height above draw z where the pen clears the paper, mm: pen-up moves travel
  //! from here and plunge to draw z only straight above a ring's start; default robot
  //! pen.clearance_mm, else min(1 mm, travel z - draw z).
  std::optional<double> clearance_mm;
  //! [low-travel] on (default): a pen-up move whose tool path stays farther than 1 mm (+ the tool
  //! radius; planning/over_drawn) from every ring drawn before it rises only as high as makes it shortest
  //! (clearance height and up), and the last lift stops at the clearance height; off: every
  //! pen-up move rises to travel z. Either way the pen is at travel z while over a drawn ring.
  bool low_travel = true;
  CornerMode corners = CornerMode::blend;  //!< [corners] stop | blend (default: arcs within tol)
  bool optimize_order = true;   //!< [order] on (default: shortest pen-up time, toolpath/ordering) | off (input order, first vertex)
  //! [phi-tol] orientation freedom per pen-down sample for the quantization-aware tick choice
  //! (planning/tick_choice), rad (text: deg); default 0.1 deg; 0 turns it off (every goal the
  //! nearest tick). A pen's orientation does not matter, and the choice halves the quantization error.
  double phi_tolerance_rad = robot::deg_to_rad(0.1);
  //! Per input ring (no text form; not in the header's options, the caller records them): phi
  //! and elbow fixed for that ring instead of --phi and --elbow. Empty or nothing: the options'.
  std::vector<std::optional<FixedRingPose>> ring_poses;
};

//! Sets one option from its text form (key without "--", e.g. "place", "10,20,30"; "phi", "auto").
//! Degrees and milliseconds in text become radians and seconds. Leaves options unchanged on error.
std::optional<OptionError> set_plan_option(PlanOptions& options, std::string_view key, std::string_view value);

//! Keys set_plan_option accepts, in canonical order.
std::vector<std::string> plan_option_keys();

//! The options as (key, canonical text) pairs in a fixed order, for the program header.
//! Unset pen heights print as the value the robot gives them. C locale, fixed decimals.
std::vector<std::pair<std::string, std::string>> canonical_plan_options(const PlanOptions& options,
                                                                       const robot::RobotDescription& robot);

//! Figures of one plan, for people (stderr or --report) and for the benchmarks.
struct PlanReport {
  //! The pen-up time as planned before sampling (first plunge, moves, last lift) in input order.
  double penup_time_input_order_s = 0;
  double penup_time_order_estimate_s = 0;  //!< the same after ordering
  double penup_time_s = 0;               //!< pen-up time of the program (summary penup_time_s)
  int lifts_input_order = 0;
  int lifts = 0;
  double quantization_error_max_mm = 0;  //!< FK of the goal ticks as written vs the planned point, mm
  double quantization_error_rms_mm = 0;  //!< same, rms over pen-down samples, mm
  double quantization_error_max_nearest_mm = 0;  //!< same with every goal the nearest tick (phi-tol 0), mm
  double quantization_error_rms_nearest_mm = 0;  //!< rms of that, mm
  double path_error_max_mm = 0;          //!< FK of the goal ticks vs the toolpath, over draw samples
  double path_error_rms_mm = 0;
  double limit_scale = 1;                //!< fraction of the joint limits the final plan used
};

struct PlanResult {
  robot::SampledProgram program;    //!< validated: robot::check_program and the path checks passed
  formats::ProgramSummary summary;  //!< for the program header
  Toolpath toolpath;                //!< drawn rings and travels, for --emit toolpath and previews
  PlanReport report;                //!< figures for people and benchmarks
};

//! Why no program was produced: where (ring, point, mm, sample), what and the limit.
struct PlanFailure {
  enum class Kind {
    bad_option,          //!< an option value is out of its domain
    bad_input,           //!< no rings, a ring with < 3 points, a non-finite coordinate
    unreachable,         //!< a toolpath point has no IK solution on the ring's phi and elbow
    unreachable_anywhere,//!< no phi and elbow reach a whole ring
    compensation,        //!< tool-radius compensation failed or is not available
    validation,          //!< the sampled program broke a limit (robot::check_program)
    path_error,          //!< FK of the quantized ticks is farther from the toolpath than tol + floor
  };
  Kind kind = Kind::bad_input;
  int ring = -1;                       //!< input ring number, -1 if none
  int point = -1;                      //!< index in the ring (or toolpath point), -1 if none
  double x_mm = 0;                     //!< where, base frame
  double y_mm = 0;
  std::optional<robot::IkFailure> ik;  //!< unreachable: the kinematic reason
  std::optional<robot::ProgramViolation> violation;  //!< validation: the violation
  std::string message;                 //!< the rest of the explanation

  //! One line: "ring 2, point 17 (151.200, 80.000) mm: theta3 = 152.1 deg is above its maximum 150 deg".
  std::string describe() const;
};

//! Plans, samples, quantizes and validates the program drawing `shapes` with `robot`.
Expected<PlanResult, PlanFailure> plan_program(const robot::RobotDescription& robot,
                                               const std::vector<geometry::ShapeMm>& shapes,
                                               const PlanOptions& options);

//! An open path (a single stroke of line art, >= 2 points): drawn once, from one end to the
//! other; the ordering picks which end is the start.
using OpenPathMm = std::vector<geometry::PointMm>;

//! The same with open paths too, numbered after the shapes' rings. With open paths, --place and
//! --scale turn about the mean of all points, and tool-radius compensation is refused.
Expected<PlanResult, PlanFailure> plan_program(const robot::RobotDescription& robot,
                                               const std::vector<geometry::ShapeMm>& shapes,
                                               const std::vector<OpenPathMm>& open_paths, const PlanOptions& options);

}  // namespace scara::compiler
