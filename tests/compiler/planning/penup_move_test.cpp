#include "compiler/planning/penup_move.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compiler/planning/trajectory.hpp"
#include "planning_test_robot.hpp"

namespace scara::compiler {
namespace {

using robot::JointVector;

constexpr PenUpHeights kHeights{.draw_z_mm = 7.5, .clearance_z_mm = 8.5, .ceiling_z_mm = 10.5};

MotionLimits limits() { return scaled_limits(testing::reference_robot(), 1.0); }

bool revolute_at(const JointVector& q, const JointVector& at) {
  return q.theta2_rad == at.theta2_rad && q.theta3_rad == at.theta3_rad && q.theta4_rad == at.theta4_rad;
}

// Samples the move at 1 ms: every joint within its velocity and acceleration limits (finite
// differences, 1e-6 relative), d1 within [draw, ceiling], and the revolute joints at rest at
// either end whenever d1 is below the clearance.
void expect_valid(const PenUpMove& m, const MotionLimits& lim) {
  constexpr double dt = 1e-3;
  const int n = static_cast<int>(std::ceil(m.duration_s / dt));
  std::vector<JointVector> q;
  for (int i = -2; i <= n + 2; ++i) q.push_back(m.joints_at(i * dt));
  EXPECT_EQ(m.joints_at(0).as_array(), m.q0.as_array());
  EXPECT_EQ(m.joints_at(m.duration_s).as_array(), m.q1.as_array());
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_GE(q[i].d1_mm, kHeights.draw_z_mm - 1e-12);
    EXPECT_LE(q[i].d1_mm, kHeights.ceiling_z_mm + 1e-12);
    if (q[i].d1_mm < kHeights.clearance_z_mm - 1e-9) {
      EXPECT_TRUE(revolute_at(q[i], m.q0) || revolute_at(q[i], m.q1)) << i;
    }
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      if (i + 1 < q.size()) {
        EXPECT_LE(std::abs(q[i + 1].as_array()[j] - q[i].as_array()[j]) / dt, lim.velocity[j] * (1 + 1e-6)) << j;
      }
      if (i + 2 < q.size()) {
        EXPECT_LE(std::abs(q[i + 2].as_array()[j] - 2 * q[i + 1].as_array()[j] + q[i].as_array()[j]) / (dt * dt),
                  lim.acceleration[j] * (1 + 1e-6))
            << j;
      }
    }
  }
}

TEST(PenUpMove, RandomMovesKeepTheLimitsAndTheClearanceAndBeatTheSequentialMove) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-0.8, 0.8);
  const MotionLimits lim = limits();
  for (int trial = 0; trial < 40; ++trial) {
    SCOPED_TRACE(trial);
    const double scale = trial < 10 ? 0.02 : 1.0;  // some short travels, where d1 dominates
    const JointVector q0{7.5, angle(rng), 1.0 + angle(rng), angle(rng)};
    const JointVector q1{7.5, q0.theta2_rad + scale * angle(rng), q0.theta3_rad + scale * angle(rng),
                         q0.theta4_rad + scale * angle(rng)};
    const PenUpMove clear = plan_penup_move(q0, q1, kHeights, std::nullopt, false, lim);
    const PenUpMove high = plan_penup_move(q0, q1, kHeights, std::nullopt, true, lim);
    expect_valid(clear, lim);
    expect_valid(high, lim);
    EXPECT_EQ(high.peak_z_mm, kHeights.ceiling_z_mm);
    EXPECT_LE(clear.duration_s, high.duration_s + 1e-12);
    // Lift to travel z, travel, plunge, one after another (the planner before blending).
    const JointVector up0{10.5, q0.theta2_rad, q0.theta3_rad, q0.theta4_rad}, up1{10.5, q1.theta2_rad, q1.theta3_rad, q1.theta4_rad};
    const double sequential = 2 * joint_line_motion(robot::SegmentKind::lift, 0, q0, up0, lim).duration_s +
                              joint_line_motion(robot::SegmentKind::travel, -1, up0, up1, lim).duration_s;
    EXPECT_LT(high.duration_s, sequential);
    // No peak in [clearance, ceiling] gives a shorter clear move, and every lower peak a longer one.
    const auto at_peak = [&](double peak) {
      return plan_penup_move(q0, q1, {kHeights.draw_z_mm, kHeights.clearance_z_mm, peak}, std::nullopt, true, lim).duration_s;
    };
    for (double peak = kHeights.clearance_z_mm; peak <= kHeights.ceiling_z_mm; peak += 0.01) {
      EXPECT_LE(clear.duration_s, at_peak(peak) + 1e-9) << peak;
      if (peak < clear.peak_z_mm - 1e-3) {
        EXPECT_GT(at_peak(peak), clear.duration_s + 1e-9) << peak;
      }
    }
    EXPECT_NEAR(at_peak(clear.peak_z_mm), clear.duration_s, 1e-12);
  }
}

TEST(PenUpMove, OverADrawnRingDIsAtTheCeiling) {
  const MotionLimits lim = limits();
  const JointVector q0{7.5, 0.2, 1.4, -0.3}, q1{7.5, 0.9, 0.8, -0.1};
  const OverDrawn over{0.1, 0.2};  // early: the revolute joints must wait for d1
  const PenUpMove m = plan_penup_move(q0, q1, kHeights, over, false, lim);
  expect_valid(m, lim);
  const PenUpMove clear = plan_penup_move(q0, q1, kHeights, std::nullopt, false, lim);
  EXPECT_GT(m.xy_start_s, clear.xy_start_s);
  int inside = 0;
  for (double t = 0; t <= m.duration_s; t += 1e-3) {
    const JointVector q = m.joints_at(t);
    const double s = (q.theta2_rad - q0.theta2_rad) / (q1.theta2_rad - q0.theta2_rad);
    if (s < over.first || s > over.last) continue;
    ++inside;
    EXPECT_NEAR(q.d1_mm, kHeights.ceiling_z_mm, 1e-12) << t;
  }
  EXPECT_GT(inside, 10);
  EXPECT_EQ(m.phase_at(0), robot::SegmentKind::lift);
  EXPECT_EQ(m.phase_at(m.xy_start_s + 0.5 * m.xy.duration_s()), robot::SegmentKind::travel);
  EXPECT_EQ(m.phase_at(m.duration_s), robot::SegmentKind::plunge);
}

TEST(LineProfile, TimeAtIsTheInverseOfPositionAt) {
  const MotionLimits lim = limits();
  for (const JointArray dq : {JointArray{0, 0.05, 0, 0}, JointArray{0, 2.0, -1.0, 0.5}, JointArray{3, 0, 0, 0}}) {
    const LineProfile p = line_profile(dq, lim);
    for (double t = 0; t <= p.duration_s(); t += p.duration_s() / 97) EXPECT_NEAR(p.t_at(p.s_at(t)), t, 1e-9);
  }
  EXPECT_EQ(line_profile({0, 0, 0, 0}, lim).t_at(0.5), 0.0);
}

}  // namespace
}  // namespace scara::compiler
