#include "compiler/planning/penup_costs.hpp"

#include <gtest/gtest.h>

#include <random>

#include "compiler/planning/trajectory.hpp"
#include "planning_shapes.hpp"
#include "planning_test_robot.hpp"

namespace scara::compiler {
namespace {

using robot::JointVector;

constexpr PenUpHeights kHeights{.draw_z_mm = 7.5, .clearance_z_mm = 8.5, .ceiling_z_mm = 10.5};

// Rings with 3, 2 and 4 candidates; the second is left elsewhere than it is entered (an open
// path), the third has a candidate out of reach.
std::vector<RingEnds> ring_ends() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  auto q = [&] { return JointVector{kHeights.draw_z_mm, angle(rng), 1.0 + angle(rng), angle(rng)}; };
  std::vector<RingEnds> ends(3);
  const std::size_t counts[] = {3, 2, 4};
  for (std::size_t r = 0; r < ends.size(); ++r)
    for (std::size_t c = 0; c < counts[r]; ++c) {
      ends[r].entry.push_back(q());
      ends[r].exit.push_back(r == 1 ? q() : ends[r].entry.back());
    }
  ends[2].entry[1] = ends[2].exit[1] = std::nullopt;
  return ends;
}

std::vector<DrawnLines> ring_lines() {
  std::vector<DrawnLines> lines;
  for (double x : {80.0, 120.0, 160.0}) lines.push_back(drawn_lines(testing::square_ring(x, 150, 10).points, false));
  return lines;
}

// The kept clear-paper times are the planned moves' durations, whatever the order of the
// queries, and the same again when asked twice; a move over no drawn ring costs the same.
void expect_kept_times_equal_planned_moves(bool to_ceiling) {
  const MotionLimits lim = scaled_limits(testing::reference_robot(), 1.0);
  const std::vector<RingEnds> ends = ring_ends();
  PenUpCosts costs(testing::reference_robot(), ends, ring_lines(), kHeights, to_ceiling, lim, 1.0);
  const std::vector<bool> none_drawn(ends.size(), false);
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t b = ends.size(); b-- > 0;)
      for (std::size_t a = 0; a < ends.size(); ++a)
        for (std::size_t i = 0; i < ends[a].exit.size(); ++i)
          for (std::size_t j = 0; j < ends[b].entry.size(); ++j) {
            SCOPED_TRACE(::testing::Message() << pass << ": " << a << '/' << i << " -> " << b << '/' << j);
            const auto& q0 = ends[a].exit[i];
            const auto& q1 = ends[b].entry[j];
            const double planned = q0 && q1 ? plan_penup_move(*q0, *q1, kHeights, std::nullopt, to_ceiling, lim).duration_s
                                            : kUnreachableMoveCost;
            EXPECT_EQ(costs.clear(a, i, b, j), planned);
            EXPECT_EQ(costs.after(a, i, b, j, none_drawn), planned);
          }
}

TEST(PenUpCosts, KeptClearTimesEqualThePlannedMoves) { expect_kept_times_equal_planned_moves(false); }
TEST(PenUpCosts, KeptClearTimesEqualThePlannedMovesToTheCeiling) { expect_kept_times_equal_planned_moves(true); }

// 2400 candidates (5.8 M pairs): the times kept for the pairs asked about, twice each, are the planned moves.
TEST(PenUpCosts, WithManyCandidatesTheTimesAreThePlannedMoves) {
  const MotionLimits lim = scaled_limits(testing::reference_robot(), 1.0);
  std::vector<RingEnds> ends;
  std::vector<DrawnLines> lines;
  while (ends.size() < 100) {
    for (const RingEnds& e : ring_ends()) ends.push_back(e);
    for (DrawnLines& l : ring_lines()) lines.push_back(std::move(l));
  }
  for (RingEnds& e : ends)
    while (e.entry.size() < 24) e.entry.push_back(e.entry.front()), e.exit.push_back(e.exit.front());
  PenUpCosts costs(testing::reference_robot(), ends, lines, kHeights, false, lim, 1.0);
  std::mt19937_64 rng(4);
  std::uniform_int_distribution<std::size_t> ring(0, ends.size() - 1), cand(0, 23);
  for (int k = 0; k < 200; ++k) {
    const std::size_t a = ring(rng), i = cand(rng), b = ring(rng), j = cand(rng);
    const auto& q0 = ends[a].exit[i];
    const auto& q1 = ends[b].entry[j];
    const double planned =
        q0 && q1 ? plan_penup_move(*q0, *q1, kHeights, std::nullopt, false, lim).duration_s : kUnreachableMoveCost;
    EXPECT_EQ(costs.clear(a, i, b, j), planned);
    EXPECT_EQ(costs.clear(a, i, b, j), planned);
  }
}

}  // namespace
}  // namespace scara::compiler
