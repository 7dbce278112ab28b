#include "compiler/planning/tick_choice.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "compiler/planning/plan.hpp"
#include "compiler/planning/plan_report_text.hpp"
#include "compiler/planning/sampling.hpp"
#include "planning_shapes.hpp"
#include "planning_test_robot.hpp"
#include "robot/kinematics.hpp"
#include "robot/program_check.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using geometry::ShapeMm;
using testing::reference_robot;
constexpr double kDeg = robot::kRadPerDeg;

PointMm fk(const robot::JointVector& q) {
  const robot::ToolPose p = robot::forward_kinematics(reference_robot().links, q);
  return {p.x_mm, p.y_mm};
}

robot::JointVector tick_joints(const std::array<std::int32_t, robot::kJointCount>& ticks) {
  std::array<double, robot::kJointCount> a{};
  for (std::size_t j = 0; j < robot::kJointCount; ++j) a[j] = robot::tick_to_joint(reference_robot().joints[j], ticks[j]);
  return robot::JointVector::from_array(a);
}

std::int64_t nearest_tick(std::size_t j, double q) { return robot::joint_to_tick(reference_robot().joints[j], q).tick; }
double exact_tick(std::size_t j, double q) { return robot::joint_to_tick(reference_robot().joints[j], q).exact_tick; }

double half_tick_phi() {
  double h = 0;
  for (std::size_t j = 1; j < robot::kJointCount; ++j) h += 0.5 * robot::joint_units_per_tick(reference_robot().joints[j]);
  return h;
}

// The outlines of the quantization figures: squares, a hole, a star, a circle, small rings.
std::vector<std::vector<ShapeMm>> synthetic_cases() {
  std::vector<std::vector<ShapeMm>> out;
  out.push_back({testing::square(110, 140, 40)});
  std::vector<ShapeMm> three{testing::square(100, 150, 40), testing::square(180, 60, 20), testing::square(40, 200, 15)};
  three[0].holes.push_back(testing::square_ring(100, 150, 10, false));
  out.push_back(three);
  std::mt19937_64 rng(7);
  out.push_back({{testing::random_ring(rng, 120, 140, 15, 30, 12), {}}});
  ShapeMm circle;
  for (int i = 0; i < 360; ++i) circle.outer.points.push_back({110 + 25 * std::cos(i * kDeg), 140 + 25 * std::sin(i * kDeg)});
  out.push_back({circle});
  std::vector<ShapeMm> many;
  for (int k = 0; k < 8; ++k) many.push_back({testing::random_ring(rng, 60 + 17.0 * (k % 4), 110 + 40.0 * (k / 4), 3, 7, 7), {}});
  out.push_back(many);
  return out;
}

// Every goal floor or ceiling of its planned tick (pen up and d1: nearest), phi within the
// window, tick velocity and Moving Speed as check_program and the sampling rule want them.
void expect_ticks_chosen_within_rules(const robot::SampledProgram& p, double phi_tol_rad) {
  const auto& robot = reference_robot();
  const double dt = p.period_s;
  for (std::size_t k = 0; k < p.samples.size(); ++k) {
    const robot::ProgramSample& s = p.samples[k];
    const auto q = s.q.as_array();
    for (std::size_t j = 0; j < robot::kJointCount; ++j) {
      const double e = exact_tick(j, q[j]);
      if (!s.pen_down || j == 0) {
        EXPECT_EQ(s.goal_tick[j], nearest_tick(j, q[j])) << "sample " << k << " joint " << j;
      } else {
        EXPECT_TRUE(s.goal_tick[j] == std::floor(e) || s.goal_tick[j] == std::ceil(e)) << "sample " << k << " joint " << j;
      }
      const robot::JointDescription& joint = robot.joints[j];
      const double value = robot::tick_to_joint(joint, s.goal_tick[j]);
      EXPECT_GE(value, joint.limits.min);
      EXPECT_LE(value, joint.limits.max);
      if (k == 0) continue;
      const std::int32_t before = p.samples[k - 1].goal_tick[j];
      const double tick_v = (value - robot::tick_to_joint(joint, before)) / dt;
      EXPECT_LE(std::abs(tick_v), joint.limits.velocity * (1 + 1e-3) + robot::joint_units_per_tick(joint) / dt)
          << "sample " << k << " joint " << j;
      const std::uint16_t speed =
          s.goal_tick[j] == before ? p.samples[k - 1].moving_speed[j] : moving_speed_for(joint, before, s.goal_tick[j], dt);
      EXPECT_EQ(s.moving_speed[j], speed) << "sample " << k << " joint " << j;
    }
    if (s.pen_down) {
      const auto a = tick_joints(s.goal_tick);
      const double phi_ticks = a.theta2_rad + a.theta3_rad + a.theta4_rad;
      EXPECT_LE(std::abs(phi_ticks - (q[1] + q[2] + q[3])), phi_tol_rad + half_tick_phi() + 1e-12) << "sample " << k;
    }
  }
}

// Quantization error (max, rms) of a program's pen-down goals against FK of the planned joints.
std::pair<double, double> quantization_error(const robot::SampledProgram& p, bool nearest) {
  double max = 0, sq = 0;
  std::size_t n = 0;
  for (const robot::ProgramSample& s : p.samples) {
    if (!s.pen_down) continue;
    std::array<std::int32_t, robot::kJointCount> t = s.goal_tick;
    if (nearest)
      for (std::size_t j = 0; j < robot::kJointCount; ++j) t[j] = static_cast<std::int32_t>(nearest_tick(j, s.q.as_array()[j]));
    const PointMm a = fk(s.q), b = fk(tick_joints(t));
    const double e = std::hypot(a.x_mm - b.x_mm, a.y_mm - b.y_mm);
    max = std::max(max, e);
    sq += e * e;
    ++n;
  }
  return {max, n ? std::sqrt(sq / static_cast<double>(n)) : 0.0};
}

TEST(TickChoice, PhiTolZeroKeepsNearestTicksAndTheSamplingRule) {
  PlanOptions off;
  off.phi_tolerance_rad = 0;
  for (const auto& shapes : synthetic_cases()) {
    auto r = plan_program(reference_robot(), shapes, off);
    ASSERT_TRUE(r) << r.error().describe();
    for (std::size_t k = 0; k < r->program.samples.size(); ++k)
      for (std::size_t j = 0; j < robot::kJointCount; ++j)
        ASSERT_EQ(r->program.samples[k].goal_tick[j], nearest_tick(j, r->program.samples[k].q.as_array()[j]));
    expect_ticks_chosen_within_rules(r->program, 0.0);
    EXPECT_EQ(r->report.quantization_error_max_mm, r->report.quantization_error_max_nearest_mm);
    EXPECT_EQ(r->report.quantization_error_rms_mm, r->report.quantization_error_rms_nearest_mm);
  }
}

TEST(TickChoice, PhiTolOnlyMovesPenDownTicksAndNeverIncreasesTheQuantizationError) {
  for (const double tol_deg : {0.25, 0.5, 1.0}) {
    int case_index = 0;
    for (const auto& shapes : synthetic_cases()) {
      SCOPED_TRACE("phi-tol " + std::to_string(tol_deg) + " case " + std::to_string(case_index++));
      PlanOptions o;
      o.phi_tolerance_rad = 0;
      auto off = plan_program(reference_robot(), shapes, o);
      o.phi_tolerance_rad = tol_deg * kDeg;
      auto on = plan_program(reference_robot(), shapes, o);
      ASSERT_TRUE(off) << off.error().describe();
      ASSERT_TRUE(on) << on.error().describe();
      EXPECT_FALSE(robot::check_program(reference_robot(), on->program));
      expect_ticks_chosen_within_rules(on->program, o.phi_tolerance_rad);
      // The planned joints are the same; only goals (and so Moving Speeds) may differ.
      ASSERT_EQ(on->program.samples.size(), off->program.samples.size());
      std::size_t moved = 0;
      for (std::size_t k = 0; k < on->program.samples.size(); ++k) {
        EXPECT_EQ(on->program.samples[k].q.as_array(), off->program.samples[k].q.as_array());
        moved += on->program.samples[k].goal_tick != off->program.samples[k].goal_tick;
      }
      EXPECT_GT(moved, 0u);
      // Per sample no worse than nearest rounding, so max and rms are not either.
      const auto [with_max, with_rms] = quantization_error(on->program, false);
      const auto [without_max, without_rms] = quantization_error(on->program, true);
      EXPECT_LE(with_max, without_max);
      EXPECT_LE(with_rms, without_rms);
      EXPECT_NEAR(on->report.quantization_error_max_mm, with_max, 1e-12);
      EXPECT_NEAR(on->report.quantization_error_rms_mm, with_rms, 1e-12);
      EXPECT_NEAR(on->report.quantization_error_max_nearest_mm, without_max, 1e-12);
      EXPECT_NEAR(on->report.quantization_error_rms_nearest_mm, without_rms, 1e-12);
      EXPECT_EQ(on->report.quantization_error_max_nearest_mm, off->report.quantization_error_max_mm);
      EXPECT_EQ(on->report.quantization_error_rms_nearest_mm, off->report.quantization_error_rms_mm);
      EXPECT_NE(plan_report_text(*on, o).find("quantization_error_nearest_mm"), std::string::npos);
    }
  }
}

TEST(TickChoice, RandomProgramsWithPhiTolPassTheProgramCheck) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> cx(60, 160), cy(60, 170), size(8, 30), tol_deg(0.05, 3), feed(5, 60);
  std::uniform_int_distribution<int> vertices(3, 12), coin(0, 1), period(5, 20);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const double r = size(rng);
    const std::vector<ShapeMm> shapes{{testing::random_ring(rng, cx(rng), cy(rng), 0.5 * r, r, vertices(rng)), {}}};
    PlanOptions o;
    o.feed_mm_s = feed(rng);
    o.period_s = period(rng) / 1000.0;
    o.corners = coin(rng) ? CornerMode::blend : CornerMode::stop;
    o.phi_tolerance_rad = tol_deg(rng) * kDeg;
    auto plan = plan_program(reference_robot(), shapes, o);
    ASSERT_TRUE(plan) << plan.error().describe();
    EXPECT_FALSE(robot::check_program(reference_robot(), plan->program));
    expect_ticks_chosen_within_rules(plan->program, o.phi_tolerance_rad);
    EXPECT_LE(plan->report.quantization_error_max_mm, plan->report.quantization_error_max_nearest_mm);
    EXPECT_LE(plan->report.quantization_error_rms_mm, plan->report.quantization_error_rms_nearest_mm);
  }
}

// Joints moving at up to their velocity limit every period. The tick-velocity bound is
// B = v_max (1 + 1e-3) dt / tick + 1 ticks per period; a goal moved to the other neighbour is up
// to 1.5 ticks from the next sample's nearest tick beyond the planned step, so with frac(B) > 0.5
// a free floor/ceil choice breaks the bound (14.5 ms: B = 15.86 for theta2/3, 6.94 for theta4;
// 10 ms: 11.25 and 5.10, where it cannot). The lookahead must keep it.
TEST(TickChoice, LookaheadKeepsTheTickVelocityBoundAtFullSpeed) {
  const auto& robot = reference_robot();
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(-1, 1), tol_deg(0.5, 10);
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    robot::SampledProgram p;
    p.period_s = trial % 3 == 0 ? 0.010 : trial % 3 == 1 ? 0.0145 : 0.017;
    std::array<double, robot::kJointCount> q{10, 30 * kDeg, 60 * kDeg, -40 * kDeg};
    for (std::size_t k = 0; k < 400; ++k) {
      robot::ProgramSample s;
      s.t_s = static_cast<double>(k) * p.period_s;
      s.pen_down = k >= 2 && k + 2 < 400;
      if (s.pen_down)
        for (std::size_t j = 1; j < robot::kJointCount; ++j) {
          // Mostly at the limit, sometimes slower, in either direction.
          const double u = unit(rng);
          const double share = std::abs(u) > 0.3 ? 1.0 : std::abs(u);
          q[j] += (u < 0 ? -1 : 1) * share * robot.joints[j].limits.velocity * p.period_s;
        }
      s.q = robot::JointVector::from_array(q);
      for (std::size_t j = 0; j < robot::kJointCount; ++j) s.goal_tick[j] = static_cast<std::int32_t>(nearest_tick(j, q[j]));
      p.samples.push_back(s);
    }
    assign_moving_speeds(robot, p);
    const double tol = tol_deg(rng) * kDeg;
    const std::vector<robot::ProgramSample> nearest = p.samples;
    choose_draw_ticks(robot, p, tol);
    expect_ticks_chosen_within_rules(p, tol);
    std::size_t moved = 0;
    for (std::size_t k = 0; k < p.samples.size(); ++k) {
      moved += p.samples[k].goal_tick != nearest[k].goal_tick;
      if (!p.samples[k].pen_down) continue;
      const PointMm planned = fk(p.samples[k].q), with = fk(tick_joints(p.samples[k].goal_tick)),
                    without = fk(tick_joints(nearest[k].goal_tick));
      EXPECT_LE(std::hypot(with.x_mm - planned.x_mm, with.y_mm - planned.y_mm),
                std::hypot(without.x_mm - planned.x_mm, without.y_mm - planned.y_mm));
    }
    EXPECT_GT(moved, 0u);
  }
}

}  // namespace
}  // namespace scara::compiler
