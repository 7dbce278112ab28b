#include "compiler/planning/plan_order.hpp"

#include <algorithm>

#include "compiler/planning/over_drawn.hpp"
#include "compiler/planning/penup_costs.hpp"
#include "compiler/planning/ring_pose.hpp"
#include "compiler/toolpath/ordering.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using robot::JointVector;

// Seam candidates per ring (vertex 0, the input seam, always among them).
constexpr std::size_t kSeamCandidates = 24;

// Seam candidates: vertex 0 and up to kSeamCandidates - 1 more, evenly spread by index.
std::vector<std::size_t> seam_candidates(std::size_t n) {
  std::vector<std::size_t> c;
  const std::size_t count = std::min(n, kSeamCandidates);
  for (std::size_t k = 0; k < count; ++k) c.push_back(k * n / count);
  return c;
}

std::vector<PointMm> rotated(const std::vector<PointMm>& pts, std::size_t start) {
  std::vector<PointMm> out;
  out.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) out.push_back(pts[(start + i) % pts.size()]);
  return out;
}

struct RingPlan {
  RingPose pose;
  std::vector<std::size_t> candidates;  // an open path's are its two ends, and it is left at the other one
  RingEnds ends;                        // per candidate
};

// Pose, seam candidates and their joints (IK at travel z, as the program's seam joints, then d1
// at draw z) of every ring.
Expected<std::vector<RingPlan>, PlanFailure> plan_rings(const robot::RobotDescription& robot, const PlacedRings& placed,
                                                        const PenHeightsMm& pen, const PlanOptions& options) {
  std::vector<RingPlan> rings(placed.points.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const std::vector<PointMm>& points = placed.points[r];
    auto pose = choose_ring_pose(robot, points, static_cast<int>(r), options);
    if (!pose) return Unexpected(pose.error());
    rings[r].pose = *pose;
    const std::size_t n = points.size();
    rings[r].candidates = placed.open[r] ? std::vector<std::size_t>{0, n - 1} : seam_candidates(n);
    auto draw_q = [&](std::size_t c) -> std::optional<JointVector> {
      auto q = robot::inverse_kinematics(robot, {points[c].x_mm, points[c].y_mm, pen.travel_z_mm, pose->phi_rad}, pose->elbow);
      if (!q) return std::nullopt;
      q->d1_mm = pen.draw_z_mm;
      return *q;
    };
    for (std::size_t c : rings[r].candidates) {
      rings[r].ends.entry.push_back(draw_q(c));
      rings[r].ends.exit.push_back(placed.open[r] ? draw_q(n - 1 - c) : rings[r].ends.entry.back());
    }
  }
  return rings;
}

// The toolpath's rings in `order`, each from its seam (an open path from the end it is entered at).
std::vector<ToolpathRing> toolpath_rings(const PlacedRings& placed, const std::vector<RingPlan>& rings, const RingOrder& order) {
  std::vector<ToolpathRing> out;
  for (std::size_t k = 0; k < order.order.size(); ++k) {
    const std::size_t r = order.order[k];
    ToolpathRing ring;
    ring.ring = static_cast<int>(r);
    ring.order = static_cast<int>(k);
    ring.seam_index = rings[r].candidates[order.seam[r]];
    ring.open = placed.open[r];
    ring.reversed = ring.open && ring.seam_index != 0;
    ring.points = ring.open ? placed.points[r] : rotated(placed.points[r], ring.seam_index);
    if (ring.reversed) std::reverse(ring.points.begin(), ring.points.end());
    ring.phi_rad = rings[r].pose.phi_rad;
    ring.elbow = rings[r].pose.elbow;
    ring.margin_mm = rings[r].pose.worst_margin_mm;
    out.push_back(std::move(ring));
  }
  return out;
}

// Where each move of the order passes over rings drawn before it, from the crossings the
// ordering saw.
std::vector<std::optional<OverDrawn>> over_drawn_parts(PenUpCosts& costs, const RingOrder& order) {
  std::vector<std::optional<OverDrawn>> out;
  std::vector<bool> drawn(order.order.size(), false);
  for (std::size_t k = 0; k + 1 < order.order.size(); ++k) {
    const std::size_t a = order.order[k], b = order.order[k + 1];
    drawn[a] = true;
    out.push_back(over_drawn_part(costs.crossings(a, order.seam[a], b, order.seam[b]), drawn));
  }
  return out;
}

}  // namespace

Expected<OrderedRings, PlanFailure> order_rings(const robot::RobotDescription& robot, const PlacedRings& placed,
                                                const PenHeightsMm& pen, const PlanOptions& options,
                                                const MotionLimits& limits) {
  auto rings = plan_rings(robot, placed, pen, options);
  if (!rings) return Unexpected(rings.error());
  std::vector<RingEnds> ends;
  std::vector<DrawnLines> lines;
  for (std::size_t r = 0; r < rings->size(); ++r) {
    ends.push_back((*rings)[r].ends);
    lines.push_back(drawn_lines(placed.points[r], placed.open[r]));
  }
  PenUpCosts costs(robot, std::move(ends), std::move(lines), penup_move_heights(pen), !options.low_travel, limits,
                   kOverDrawnMarginMm + options.tool_radius_mm);
  OrderingProblem problem;
  // The places of the seam candidates: the arm's two links' angles over their speed limits
  // (s), which the pen-up time follows more closely than the distance on paper; an unreachable
  // candidate (its moves cost kUnreachableMoveCost) at its ring's first reachable one.
  for (const RingPlan& ring : *rings) {
    problem.candidate_count.push_back(ring.candidates.size());
    const auto place = [&](const std::optional<JointVector>& q) {
      return Place{q->theta2_rad / limits.velocity[static_cast<std::size_t>(robot::JointId::theta2)],
                   q->theta3_rad / limits.velocity[static_cast<std::size_t>(robot::JointId::theta3)]};
    };
    const auto reachable = std::find_if(ring.ends.entry.begin(), ring.ends.entry.end(), [](const auto& q) { return q.has_value(); });
    const Place fallback = reachable == ring.ends.entry.end() ? Place{} : place(*reachable);
    problem.entry_place.emplace_back();
    problem.exit_place.emplace_back();
    for (std::size_t k = 0; k < ring.candidates.size(); ++k) {
      problem.entry_place.back().push_back(ring.ends.entry[k] ? place(ring.ends.entry[k]) : fallback);
      problem.exit_place.back().push_back(ring.ends.exit[k] ? place(ring.ends.exit[k]) : fallback);
    }
  }
  problem.cost = [&](std::size_t a, std::size_t i, std::size_t b, std::size_t j) { return costs.clear(a, i, b, j); };
  problem.cost_after = [&](std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn) {
    return costs.after(a, i, b, j, drawn);
  };
  const RingOrder input = input_ring_order(problem);
  const RingOrder order = options.optimize_order ? optimize_ring_order(problem) : input;

  OrderedRings out;
  out.toolpath.draw_z_mm = pen.draw_z_mm;
  out.toolpath.travel_z_mm = pen.travel_z_mm;
  out.toolpath.rings = toolpath_rings(placed, *rings, order);
  out.over_drawn = over_drawn_parts(costs, order);
  out.input_order_penup_s = input.cost;
  out.penup_s = order.cost;
  return out;
}

}  // namespace scara::compiler
