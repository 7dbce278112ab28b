// The marks program: crosses through the planner, commanded centres from the written ticks.
#include "compiler/cli/marks_program.hpp"

#include <cmath>

#include "compiler/calibration/line_fit.hpp"
#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/generator.hpp"
#include "compiler/planning/ring_pose.hpp"
#include "base/number_text.hpp"
#include "base/exit_codes.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "base/sha256.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

using scara::concat;

// A marks program comes from no photo and no calibration: the header's photo_sha256 is the
// SHA-256 of its mark lines, the calibration is "none" with an all-zero fingerprint.
const std::string kNoCalibrationFingerprint(64, '0');

MarksProgramFailure failed(std::string message, int code) { return {std::move(message), code}; }

geometry::PointMm tick_point(const robot::RobotDescription& robot, const robot::ProgramSample& s) {
  const auto joint = [&](std::size_t k) { return robot::tick_to_joint(robot.joints[k], s.goal_tick[k]); };
  const robot::JointVector q{joint(0), joint(1), joint(2), joint(3)};
  const robot::ToolPose pose = robot::forward_kinematics(robot.links, q);
  return {pose.x_mm, pose.y_mm};
}

std::string mark_place(const Mark& m) {
  return concat("mark ", mark_name(m.i, m.j), " (", scara::format_fixed(m.nominal_mm.x_mm, 3), ", ",
                scara::format_fixed(m.nominal_mm.y_mm, 3), ") mm");
}

// A planner failure on a mark's ring in the mark's own words: its grid place and the point of its
// cross, not the planner's ring and point numbers.
std::string mark_failure(const Mark& m, PlanFailure f) {
  const std::string at = concat(mark_place(m), ", its cross at (", scara::format_fixed(f.x_mm, 3), ", ",
                                scara::format_fixed(f.y_mm, 3), ") mm: ");
  f.ring = f.point = -1;
  return at + f.describe();
}

// The wrist turns tried on the marks that turn it, in order of preference: as far from the
// planner's own choice as the joint limits allow.
constexpr double kWristTurnsDeg[] = {90, -90, 75, -75, 60, -60, 45, -45, 30, -30};
// A mark's fixed pose must leave the cross this far (mm at the tool, ring_pose.hpp's score) from
// the reach and the joint limits, so that sampling and the tick choice keep within them.
constexpr double kPoseMarginMm = 5;

// phi rounded as the header writes it (6 decimals of a degree), so the program draws what it says.
double header_phi(double phi_rad) { return robot::deg_to_rad(std::round(robot::rad_to_deg(phi_rad) * 1e6) / 1e6); }

// With both elbows: the mark's elbow, and phi as the planner would choose it on that elbow, or
// turned from it on the marks that turn the wrist. Why not when no pose reaches the cross.
Expected<FixedRingPose, PlanFailure> mark_pose(const robot::RobotDescription& robot, const MarkGrid& grid, const Mark& m, int ring,
                                               const PlanOptions& options) {
  const std::vector<geometry::PointMm> ring_points = cross_ring(grid, m.nominal_mm);
  PlanOptions on_elbow = options;
  on_elbow.ring_poses.clear();
  on_elbow.phi_mode = PhiMode::automatic;
  on_elbow.elbow = mark_elbow(m.i, m.j) == robot::Elbow::positive ? ElbowChoice::positive : ElbowChoice::negative;
  auto chosen = choose_ring_pose(robot, ring_points, ring, on_elbow);
  if (!chosen) return Unexpected(chosen.error());
  if (chosen->worst_margin_mm < kPoseMarginMm) {
    PlanFailure f;
    f.kind = PlanFailure::Kind::unreachable;
    f.message = concat("the cross comes within ", scara::format_fixed(chosen->worst_margin_mm, 1), " mm of the arm's limits, under ",
                       scara::format_fixed(kPoseMarginMm, 0), " mm");
    return Unexpected(f);
  }
  if (!mark_turns_wrist(m.i, m.j)) return FixedRingPose{header_phi(chosen->phi_rad), chosen->elbow};
  on_elbow.phi_mode = PhiMode::constant;
  for (double turn_deg : kWristTurnsDeg) {
    on_elbow.phi_rad = header_phi(chosen->phi_rad + robot::deg_to_rad(turn_deg));
    const auto turned = choose_ring_pose(robot, ring_points, ring, on_elbow);
    if (turned && turned->worst_margin_mm >= kPoseMarginMm) return FixedRingPose{on_elbow.phi_rad, chosen->elbow};
  }
  return FixedRingPose{header_phi(chosen->phi_rad), chosen->elbow};  // drawn unturned: the other marks turn it
}

}  // namespace

PlanOptions marks_plan_options() {
  PlanOptions o;
  o.corners = CornerMode::stop;
  o.optimize_order = false;
  return o;
}

std::optional<geometry::PointMm> commanded_centre(const std::vector<geometry::PointMm>& drawn, geometry::PointMm c,
                                                  double mark_mm) {
  std::vector<Xy> path;
  for (const auto& p : drawn) path.push_back({p.x_mm, p.y_mm});
  const std::vector<double> w = arc_length_weights(path);
  const double centre_gap = mark_mm / 6;  // a third of the short arm
  std::vector<Xy> x_arm, y_arm;
  std::vector<double> x_w, y_w;
  for (std::size_t k = 0; k < path.size(); ++k) {
    const double dx = path[k][0] - c.x_mm, dy = path[k][1] - c.y_mm;
    if (std::max(std::abs(dx), std::abs(dy)) < centre_gap) continue;
    (std::abs(dy) < std::abs(dx) ? x_arm : y_arm).push_back(path[k]);
    (std::abs(dy) < std::abs(dx) ? x_w : y_w).push_back(w[k]);
  }
  const auto a = fit_line(x_arm, x_w), b = fit_line(y_arm, y_w);
  if (!a || !b) return std::nullopt;
  const auto p = crossing(*a, *b);
  if (!p) return std::nullopt;
  return geometry::PointMm{(*p)[0], (*p)[1]};
}

Expected<MarksProgram, MarksProgramFailure> marks_program(const robot::RobotDescription& robot, const MarkGrid& grid,
                                                         bool skip_unreachable, const PlanOptions& options,
                                                         const std::vector<LeftOutMark>& not_drawn) {
  if (auto problem = grid_problem(grid)) return Unexpected(failed(*problem, kExitUsage));
  MarksProgram out;
  out.marks.grid = grid;
  out.marks.marks = grid_marks(grid);
  for (const LeftOutMark& m : not_drawn) {
    out.marks.marks.at(m.index).drawn = false;
    out.left_out.push_back(m.why);
  }
  const std::vector<std::size_t> drawing_order = grid.both_elbows ? both_elbows_order(grid) : serpentine_order(grid);
  if (grid.both_elbows)
    for (std::size_t index : drawing_order) {
      Mark& m = out.marks.marks[index];
      if (!m.drawn) continue;
      auto pose = mark_pose(robot, grid, m, -1, options);  // no ring number: the message names the mark
      if (!pose) {
        const std::string why = concat(mark_place(m), ", drawn with the ", mark_elbow(m.i, m.j) == robot::Elbow::positive ? "positive" : "negative",
                                       " elbow: ", pose.error().describe());
        if (!skip_unreachable) return Unexpected(failed(why, cli::exit_code(pose.error())));
        m.drawn = false;
        out.left_out.push_back(why);
        continue;
      }
      m.elbow = pose->elbow;
      m.phi_rad = pose->phi_rad;
    }
  std::vector<std::size_t> order;
  std::optional<PlanResult> plan;
  while (!plan) {
    order.clear();
    std::vector<geometry::ShapeMm> shapes;
    PlanOptions ring_options = options;
    for (std::size_t index : drawing_order)
      if (out.marks.marks[index].drawn) {
        const Mark& m = out.marks.marks[index];
        order.push_back(index);
        shapes.push_back({{cross_ring(grid, m.nominal_mm)}, {}});
        if (grid.both_elbows) ring_options.ring_poses.push_back(FixedRingPose{*m.phi_rad, m.elbow});
      }
    if (order.empty()) return Unexpected(failed("the arm reaches none of the marks", kExitUnreachable));
    auto planned = plan_program(robot, shapes, ring_options);
    if (planned) {
      plan = std::move(*planned);
      break;
    }
    const PlanFailure& f = planned.error();
    // The ring number is the mark's place in the drawing order.
    const bool names_mark = f.ring >= 0 && static_cast<std::size_t>(f.ring) < order.size();
    const bool reach = f.kind == PlanFailure::Kind::unreachable || f.kind == PlanFailure::Kind::unreachable_anywhere;
    if (names_mark && reach && skip_unreachable) {
      Mark& m = out.marks.marks[order[static_cast<std::size_t>(f.ring)]];
      m.drawn = false;
      out.left_out.push_back(mark_failure(m, f));
      continue;
    }
    if (names_mark) return Unexpected(failed(mark_failure(out.marks.marks[order[static_cast<std::size_t>(f.ring)]], f), cli::exit_code(f)));
    return Unexpected(failed(f.describe(), cli::exit_code(f)));
  }
  // Commanded centres from the ticks as written.
  std::vector<std::vector<geometry::PointMm>> drawn(order.size());
  for (const robot::ProgramSegment& seg : plan->program.segments) {
    if (seg.kind != robot::SegmentKind::draw) continue;
    for (std::size_t s = seg.first_sample; s < seg.first_sample + seg.sample_count; ++s)
      if (plan->program.samples[s].pen_down)
        drawn[static_cast<std::size_t>(seg.ring)].push_back(tick_point(robot, plan->program.samples[s]));
  }
  for (std::size_t r = 0; r < order.size(); ++r) {
    Mark& m = out.marks.marks[order[r]];
    const auto c = commanded_centre(drawn[r], m.nominal_mm, grid.mark_mm);
    if (!c) return Unexpected(failed(concat(mark_place(m), ": too few pen-down samples on its arms to place its centre"), kExitInternal));
    m.commanded_mm = *c;
  }

  formats::ProgramHeader& h = out.program.header;
  h.generator = generator_name("scara-calib");
  h.robot_name = robot.name;
  h.robot_fingerprint = robot.fingerprint;
  h.calibration_model = "none";
  h.calibration_fingerprint = kNoCalibrationFingerprint;
  for (const auto& [key, value] : canonical_plan_options(options, robot)) h.options.push_back({concat("plan.", key), value});
  std::string mark_lines;
  for (const auto& kv : mark_options(out.marks)) {
    h.options.push_back(kv);
    mark_lines += concat(kv.first, " ", kv.second, "\n");
  }
  h.photo_sha256 = sha256_hex(mark_lines);
  h.notes.push_back(concat("calibration marks: ", std::to_string(grid.count_x), "x", std::to_string(grid.count_y),
                           " crosses (+x arm the longest, +y 3/4, -x and -y 1/2); draw them, photograph them, then scara-calib --marks-photo"));
  if (grid.both_elbows)
    h.notes.push_back("drawn with both elbows (a checkerboard) and two wrist orientations (odd rows turned): fit the arm with "
                      "scara-calib --marks-photo --fit-arm");
  h.summary = plan->summary;
  out.program.body = std::move(plan->program);
  out.report = std::move(plan->report);
  return out;
}

}  // namespace scara::compiler
