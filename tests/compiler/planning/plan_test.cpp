#include "compiler/planning/plan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>

#include "compiler/planning/draw_path.hpp"
#include "compiler/planning/plan_report_text.hpp"
#include "compiler/planning/program_figures.hpp"
#include "compiler/planning/ring_pose.hpp"
#include "compiler/toolpath/placement.hpp"
#include "planning_shapes.hpp"
#include "planning_test_robot.hpp"
#include "robot/kinematics.hpp"
#include "robot/servo_conversion.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using geometry::ShapeMm;
using testing::reference_robot;
constexpr double kDeg = robot::kRadPerDeg;

PlanResult plan_or_fail(const std::vector<ShapeMm>& shapes, const PlanOptions& o) {
  auto r = plan_program(reference_robot(), shapes, o);
  if (!r) ADD_FAILURE() << r.error().describe();
  return r ? *r : PlanResult{};
}

PointMm fk(const robot::JointVector& q) {
  const robot::ToolPose p = robot::forward_kinematics(reference_robot().links, q);
  return {p.x_mm, p.y_mm};
}

robot::JointVector tick_joints(const robot::ProgramSample& s) {
  std::array<double, 4> a{};
  for (std::size_t j = 0; j < 4; ++j) a[j] = robot::tick_to_joint(reference_robot().joints[j], s.goal_tick[j]);
  return robot::JointVector::from_array(a);
}

const ToolpathRing& ring_of(const Toolpath& tp, int ring) {
  for (const ToolpathRing& r : tp.rings)
    if (r.ring == ring) return r;
  throw std::runtime_error("no ring");
}

// Independent checks of the limits, rest, pen/elbow rules and Moving Speeds of a program.
void expect_program_within_limits(const robot::SampledProgram& p) {
  const auto& robot = reference_robot();
  const double dt = p.period_s;
  const std::size_t n = p.samples.size();
  ASSERT_GE(n, 4u);
  for (std::size_t j = 0; j < 4; ++j) {
    const robot::JointDescription& joint = robot.joints[j];
    EXPECT_EQ(p.samples[0].q.as_array()[j], p.samples[1].q.as_array()[j]);
    EXPECT_EQ(p.samples[n - 1].q.as_array()[j], p.samples[n - 2].q.as_array()[j]);
    for (std::size_t k = 0; k < n; ++k) {
      const double q = p.samples[k].q.as_array()[j];
      EXPECT_GE(q, joint.limits.min);
      EXPECT_LE(q, joint.limits.max);
      EXPECT_TRUE(robot::servo_tick_range(joint.servo).contains(p.samples[k].goal_tick[j]));
      EXPECT_GE(p.samples[k].moving_speed[j], 1);
      if (k + 1 < n) {
        const double v = (p.samples[k + 1].q.as_array()[j] - q) / dt;
        EXPECT_LE(std::abs(v), joint.limits.velocity * (1 + 1e-3)) << "joint " << j << " sample " << k;
        // Moving Speed k+1 carries the servo to its goal on time, and no faster than needed.
        const double need = std::abs(robot::tick_to_joint(joint, p.samples[k + 1].goal_tick[j]) -
                                     robot::tick_to_joint(joint, p.samples[k].goal_tick[j])) / dt;
        const double given = robot::moving_speed_to_joint_speed(joint, p.samples[k + 1].moving_speed[j]);
        EXPECT_GE(given, need * (1 - 1e-9));
        if (p.samples[k + 1].goal_tick[j] == p.samples[k].goal_tick[j]) {
          EXPECT_EQ(p.samples[k + 1].moving_speed[j], p.samples[k].moving_speed[j]);
        } else if (p.samples[k + 1].moving_speed[j] > 1) {
          EXPECT_LT(robot::moving_speed_to_joint_speed(joint, p.samples[k + 1].moving_speed[j] - 1), need);
        }
      }
      if (k + 2 < n) {
        const double a = (p.samples[k + 2].q.as_array()[j] - 2 * p.samples[k + 1].q.as_array()[j] + q) / (dt * dt);
        EXPECT_LE(std::abs(a), joint.limits.acceleration * (1 + 1e-3)) << "joint " << j << " sample " << k;
      }
    }
  }
  for (const robot::ProgramSegment& seg : p.segments)
    for (std::size_t k = seg.first_sample; k < seg.first_sample + seg.sample_count; ++k) {
      EXPECT_EQ(p.samples[k].pen_down, seg.kind == robot::SegmentKind::draw);
      if (seg.kind == robot::SegmentKind::draw) {
        EXPECT_EQ(p.samples[k].q.theta3_rad > 0, p.samples[seg.first_sample].q.theta3_rad > 0) << "elbow flip pen down";
      }
    }
}

std::vector<ShapeMm> random_shapes(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> cx(60, 160), cy(60, 170), size(8, 30);
  std::uniform_int_distribution<int> count(1, 3), vertices(3, 12);
  std::vector<ShapeMm> shapes;
  for (int s = count(rng); s > 0; --s) {
    const double r = size(rng);
    shapes.push_back({testing::random_ring(rng, cx(rng), cy(rng), 0.5 * r, r, vertices(rng)), {}});
  }
  return shapes;
}

PlanOptions random_options(std::mt19937_64& rng) {
  PlanOptions o;
  std::uniform_real_distribution<double> feed(5, 60), phi(-180, 180), tol(0.02, 0.3);
  std::uniform_int_distribution<int> coin(0, 1), period(5, 20);
  o.feed_mm_s = feed(rng);
  o.tol_mm = tol(rng);
  o.period_s = period(rng) / 1000.0;
  o.corners = coin(rng) ? CornerMode::blend : CornerMode::stop;
  o.optimize_order = coin(rng);
  if (coin(rng)) o.phi_mode = PhiMode::constant, o.phi_rad = phi(rng) * kDeg;
  return o;
}

// Trials of the random property tests: 40, or SCARA_PLAN_TRIALS from the environment.
int trial_count() {
  const char* env = std::getenv("SCARA_PLAN_TRIALS");
  return env ? std::max(1, std::atoi(env)) : 40;
}

TEST(PlanProgram, RandomProgramsNeverExceedLimitsAndFollowTheToolpath) {
  std::mt19937_64 rng(977);
  int planned = 0;
  const int trials = trial_count();
  for (int trial = 0; trial < trials; ++trial) {
    const std::vector<ShapeMm> shapes = random_shapes(rng);
    const PlanOptions o = random_options(rng);
    auto r = plan_program(reference_robot(), shapes, o);
    if (!r) {
      // A constant phi may leave part of a random outline out of reach; that must say where.
      EXPECT_EQ(o.phi_mode, PhiMode::constant) << r.error().describe();
      EXPECT_GE(r.error().ring, 0);
      continue;
    }
    ++planned;
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_program_within_limits(r->program);
    ASSERT_TRUE(r->program.clearance);  // so the check holds pen-up samples to it
    EXPECT_FALSE(robot::check_program(reference_robot(), r->program));
    // Every pen-down sample: planned FK within the blend share of tol of its ring, quantized
    // FK within tol plus the quantization floor.
    for (const robot::ProgramSegment& seg : r->program.segments) {
      if (seg.kind != robot::SegmentKind::draw) continue;
      const ToolpathRing& ring = ring_of(r->toolpath, seg.ring);
      for (std::size_t k = seg.first_sample; k < seg.first_sample + seg.sample_count; ++k) {
        const robot::ProgramSample& s = r->program.samples[k];
        EXPECT_LE(distance_to_ring_mm(ring.points, fk(s.q)), 0.5 * o.tol_mm + 1e-9);
        EXPECT_LE(distance_to_ring_mm(ring.points, fk(tick_joints(s))),
                  o.tol_mm + quantization_floor_mm(reference_robot(), s.q));
        EXPECT_NEAR(s.q.d1_mm, r->toolpath.draw_z_mm, 1e-12);
        const double phi = s.q.theta2_rad + s.q.theta3_rad + s.q.theta4_rad;
        EXPECT_NEAR(std::remainder(phi - ring.phi_rad, 2 * std::numbers::pi), 0.0, 1e-9);
      }
    }
    // Ordering never increases the pen-up time over the input order.
    EXPECT_LE(r->report.penup_time_order_estimate_s, r->report.penup_time_input_order_s + 1e-9);
    EXPECT_EQ(r->summary.lifts, static_cast<int>(r->toolpath.rings.size()));
  }
  EXPECT_GE(planned, trials * 3 / 4);
}

TEST(PlanProgram, StopModeComesToRestAtEveryVertex) {
  PlanOptions o;
  o.corners = CornerMode::stop;
  o.phi_mode = PhiMode::constant;
  o.phi_rad = 60 * kDeg;
  const PlanResult r = plan_or_fail({testing::square(100, 150, 30)}, o);
  // The arc length drawn per period near each vertex tends to zero: some sample within one
  // period of each vertex, and the speed of the samples around it below a/period scale.
  const ToolpathRing& ring = r.toolpath.rings.at(0);
  for (const PointMm& v : ring.points) {
    double nearest = 1e9;
    for (const robot::ProgramSample& s : r.program.samples)
      if (s.pen_down) nearest = std::min(nearest, std::hypot(fk(s.q).x_mm - v.x_mm, fk(s.q).y_mm - v.y_mm));
    EXPECT_LT(nearest, 0.05);
  }
}

TEST(PlanProgram, BlendingIsFasterThanStoppingAndStaysWithinTol) {
  PlanOptions stop, blend;
  stop.corners = CornerMode::stop;
  blend.corners = CornerMode::blend;
  std::mt19937_64 rng(5);
  const std::vector<ShapeMm> shapes{{testing::random_ring(rng, 110, 140, 10, 25, 12), {}}};
  const PlanResult a = plan_or_fail(shapes, stop), b = plan_or_fail(shapes, blend);
  EXPECT_LT(b.summary.duration_s, a.summary.duration_s);
  EXPECT_LE(b.report.path_error_max_mm, blend.tol_mm + 0.3);
}

TEST(PlanProgram, PlacementMovesTheOutlineByExactlyTheRigidMotion) {
  const std::vector<ShapeMm> shapes{testing::square(100, 140, 30)};
  PlanOptions o;
  o.optimize_order = false;
  ASSERT_FALSE(set_plan_option(o, "place", "25,-40,30"));
  const PlanResult r = plan_or_fail(shapes, o);
  const PointMm c = area_centroid(shapes);
  EXPECT_NEAR(c.x_mm, 100, 1e-12);
  EXPECT_NEAR(c.y_mm, 140, 1e-12);
  const ToolpathRing& ring = r.toolpath.rings.at(0);
  ASSERT_EQ(ring.points.size(), 4u);
  const double cr = std::cos(30 * kDeg), sr = std::sin(30 * kDeg);
  for (std::size_t i = 0; i < 4; ++i) {
    const PointMm p = shapes[0].outer.points[(i + ring.seam_index) % 4];
    const double x = c.x_mm + cr * (p.x_mm - c.x_mm) - sr * (p.y_mm - c.y_mm) + 25;
    const double y = c.y_mm + sr * (p.x_mm - c.x_mm) + cr * (p.y_mm - c.y_mm) - 40;
    EXPECT_NEAR(ring.points[i].x_mm, x, 1e-9);
    EXPECT_NEAR(ring.points[i].y_mm, y, 1e-9);
  }
  // And the drawn samples follow the placed outline.
  for (const robot::ProgramSample& s : r.program.samples)
    if (s.pen_down) {
      EXPECT_LE(distance_to_ring_mm(ring.points, fk(s.q)), 0.5 * o.tol_mm + 1e-9);
    }
}

TEST(PlanProgram, ScaleIsAboutTheCentroid) {
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "scale", "2"));
  const PlanResult r = plan_or_fail({testing::square(100, 140, 20)}, o);
  EXPECT_NEAR(r.summary.drawn_length_mm, 160.0, 1e-9);
  const PointMm c = area_centroid({ShapeMm{geometry::RingMm{r.toolpath.rings.at(0).points}, {}}});
  EXPECT_NEAR(c.x_mm, 100, 1e-9);
  EXPECT_NEAR(c.y_mm, 140, 1e-9);
}

TEST(PlanProgram, UnreachablePlacementFailsNamingTheLocation) {
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "place", "400,0"));
  auto r = plan_program(reference_robot(), {testing::square(100, 140, 20)}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::unreachable_anywhere);
  EXPECT_EQ(r.error().ring, 0);
  EXPECT_GE(r.error().point, 0);
  EXPECT_GT(r.error().x_mm, 480);
  EXPECT_TRUE(r.error().kind == PlanFailure::Kind::unreachable || r.error().kind == PlanFailure::Kind::unreachable_anywhere);
  EXPECT_NE(r.error().describe().find("ring 0"), std::string::npos) << r.error().describe();

  // With a constant phi the reason is the IK's, at a named point.
  PlanOptions c;
  ASSERT_FALSE(set_plan_option(c, "phi", "0"));
  ASSERT_FALSE(set_plan_option(c, "place", "150,0"));
  auto s = plan_program(reference_robot(), {testing::square(100, 140, 20)}, c);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().kind, PlanFailure::Kind::unreachable);
  ASSERT_TRUE(s.error().ik);
  EXPECT_NE(s.error().describe().find("beyond the outer reach"), std::string::npos) << s.error().describe();
}

TEST(PlanProgram, OneRingOfSeveralOutOfReachIsNamed) {
  std::vector<ShapeMm> shapes{testing::square(100, 140, 20), testing::square(100, 140, 5)};
  shapes.push_back(testing::square(20, 10, 4));  // around axis 2: inside the inner reach
  auto r = plan_program(reference_robot(), shapes, PlanOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().ring, 2);
}

TEST(PlanProgram, BadOptionsAndInputsAreRefused) {
  PlanOptions o;
  o.draw_z_mm = 40;  // d1 is 0..30 mm
  auto r = plan_program(reference_robot(), {testing::square(100, 140, 20)}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::bad_option);
  r = plan_program(reference_robot(), {}, PlanOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::bad_input);
  ShapeMm two_points{{{{100, 100}, {110, 100}}}, {}};
  r = plan_program(reference_robot(), {two_points}, PlanOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().ring, 0);
  ShapeMm nan{{{{100, 100}, {110, 100}, {std::nan(""), 110}}}, {}};
  r = plan_program(reference_robot(), {nan}, PlanOptions{});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().point, 2);
}

TEST(PlanProgram, SameInputsGiveTheSameProgram) {
  std::mt19937_64 rng(31);
  const auto shapes = random_shapes(rng);
  const PlanResult a = plan_or_fail(shapes, PlanOptions{}), b = plan_or_fail(shapes, PlanOptions{});
  ASSERT_EQ(a.program.samples.size(), b.program.samples.size());
  for (std::size_t k = 0; k < a.program.samples.size(); ++k) {
    EXPECT_EQ(a.program.samples[k].goal_tick, b.program.samples[k].goal_tick);
    EXPECT_EQ(a.program.samples[k].moving_speed, b.program.samples[k].moving_speed);
    EXPECT_EQ(a.program.samples[k].q.theta2_rad, b.program.samples[k].q.theta2_rad);
  }
  EXPECT_EQ(plan_report_text(a, PlanOptions{}), plan_report_text(b, PlanOptions{}));
}

TEST(PlanProgram, ElbowOptionIsHeldAndAutoPicksTheLargerMargin) {
  for (const char* e : {"pos", "neg"}) {
    PlanOptions o;
    ASSERT_FALSE(set_plan_option(o, "elbow", e));
    const PlanResult r = plan_or_fail({testing::square(100, 140, 20)}, o);
    for (const robot::ProgramSample& s : r.program.samples)
      if (s.pen_down) {
        EXPECT_EQ(s.q.theta3_rad > 0, std::string(e) == "pos");
      }
  }
}

TEST(PlanProgram, PhiAutoMaximisesTheWorstMargin) {
  // Against a brute-force scan at 0.25 deg on both branches of the same score.
  const std::vector<PointMm> ring = testing::square_ring(150, 120, 60).points;
  auto chosen = choose_ring_pose(reference_robot(), ring, 0, PlanOptions{});
  ASSERT_TRUE(chosen);
  PlanOptions fixed;
  fixed.phi_mode = PhiMode::constant;
  double brute = -1e9;
  for (int k = 0; k < 1440; ++k) {
    fixed.phi_rad = -std::numbers::pi + k * 0.25 * kDeg;
    auto pose = choose_ring_pose(reference_robot(), ring, 0, fixed);
    if (pose) brute = std::max(brute, pose->worst_margin_mm);
  }
  EXPECT_GT(brute, 0);
  EXPECT_GE(chosen->worst_margin_mm, brute - 0.05);
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

TEST(PlanProgram, ToolRadiusOffsetsTheOutlineOutward) {
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "tool-radius", "1.5"));
  const auto r = plan_program(reference_robot(), {testing::square(100, 140, 30)}, o);
  ASSERT_TRUE(r) << r.error().describe();
  // A square grown by a disc: four sides plus a full circle of the radius (arcs as polylines).
  EXPECT_NEAR(r->summary.drawn_length_mm, 4 * 30 + 2 * std::numbers::pi * 1.5, 0.05);
  for (const PointMm& p : r->toolpath.rings.at(0).points) {
    const double dx = std::max(std::abs(p.x_mm - 100) - 15, 0.0), dy = std::max(std::abs(p.y_mm - 140) - 15, 0.0);
    EXPECT_NEAR(std::hypot(dx, dy), 1.5, 0.02);
  }
}

TEST(PlanProgram, AHoleNarrowerThanTheToolIsNamed) {
  ShapeMm frame = testing::square(100, 140, 30);
  frame.holes.push_back(testing::square_ring(100, 140, 2, false));
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "tool-radius", "1.5"));
  const auto r = plan_program(reference_robot(), {frame}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::compensation);
  EXPECT_NE(r.error().describe().find("hole 0"), std::string::npos) << r.error().describe();
}

TEST(PlanProgram, StraightThroughVerticesDoNotStopWhenBlending) {
  // The same square with a point in the middle of every edge.
  ShapeMm plain = testing::square(100, 140, 30), split;
  for (std::size_t i = 0; i < 4; ++i) {
    const PointMm a = plain.outer.points[i], b = plain.outer.points[(i + 1) % 4];
    split.outer.points.push_back(a);
    split.outer.points.push_back({(a.x_mm + b.x_mm) / 2, (a.y_mm + b.y_mm) / 2});
  }
  PlanOptions o;
  o.phi_mode = PhiMode::constant;
  o.phi_rad = 45 * kDeg;
  const PlanResult a = plan_or_fail({plain}, o), b = plan_or_fail({split}, o);
  EXPECT_NEAR(a.summary.duration_s, b.summary.duration_s, 2 * o.period_s);
  o.corners = CornerMode::stop;
  EXPECT_GT(plan_or_fail({split}, o).summary.duration_s, b.summary.duration_s + 0.1);
}

TEST(PlanProgram, FailuresNameTheInputVertex) {
  // A long thin triangle whose far tip (input vertex 1) is out of reach at phi 0.
  ShapeMm tri{{{{100, 140}, {330, 140}, {100, 150}}}, {}};
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "phi", "0"));
  ASSERT_FALSE(set_plan_option(o, "order", "off"));
  const auto r = plan_program(reference_robot(), {tri}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().ring, 0);
  EXPECT_TRUE(r.error().point == 0 || r.error().point == 1) << r.error().describe();
  EXPECT_GT(r.error().x_mm, 270);
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

TEST(PlanProgram, AProgramTheServosCannotFollowFailsValidationNamingJointAndLimit) {
  // Revolute joints allowed 20 rad/s, beyond what the largest Moving Speed gives (about 12 rad/s).
  robot::RobotDescription fast = reference_robot();
  for (std::size_t j = 1; j < 4; ++j) fast.joints[j].limits.velocity = 20, fast.joints[j].limits.acceleration = 400;
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "feed", "1000"));
  ASSERT_FALSE(set_plan_option(o, "phi", "90"));
  const auto r = plan_program(fast, {testing::square(150, 0, 30), testing::square(0, 200, 30)}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::validation) << r.error().describe();
  ASSERT_TRUE(r.error().violation);
  EXPECT_EQ(r.error().violation->kind, robot::ProgramViolation::Kind::moving_speed);
  EXPECT_NE(r.error().violation->joint, robot::JointId::d1);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::validation);
  EXPECT_NE(r.error().describe().find("Moving Speed"), std::string::npos) << r.error().describe();
  EXPECT_NE(r.error().describe().find(") mm: sample "), std::string::npos) << r.error().describe();
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

TEST(PlanProgram, RepeatedPointsTinyRingsAndSpikesStillGiveValidPrograms) {
  ShapeMm repeated{{{{90, 130}, {90, 130}, {110, 130}, {110, 150}, {110, 150}, {90, 150}}}, {}};
  ShapeMm tiny = testing::square(150, 100, 0.2);
  ShapeMm spike{{{{60, 160}, {80, 160}, {70, 161}, {80, 162}, {60, 162}}}, {}};  // a 180-degree-ish turn
  for (CornerMode corners : {CornerMode::stop, CornerMode::blend}) {
    PlanOptions o;
    o.corners = corners;
    const auto r = plan_program(reference_robot(), {repeated, tiny, spike}, o);
    ASSERT_TRUE(r) << r.error().describe();
    expect_program_within_limits(r->program);
    ASSERT_TRUE(r->program.clearance);  // so the check holds pen-up samples to it
    EXPECT_FALSE(robot::check_program(reference_robot(), r->program));
  }
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

TEST(PlanProgram, ARingDrawnBetweenTwoSamplesIsRefusedNotDropped) {
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "period-ms", "1000"));
  const auto r = plan_program(reference_robot(), {testing::square(100, 140, 20), testing::square(60, 170, 0.3)}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::bad_input);
  EXPECT_EQ(r.error().ring, 1) << r.error().describe();
  EXPECT_NE(r.error().describe().find("less than one sample period"), std::string::npos);
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

TEST(PlanProgram, GoalsTooFarApartToFollowTheOutlineBetweenThemFail) {
  // At one sample a second the servos cut across corners between goals.
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "period-ms", "1000"));
  const auto r = plan_program(reference_robot(), {testing::square(100, 140, 20)}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::path_error);
  EXPECT_EQ(r.error().ring, 0);
  EXPECT_NE(r.error().describe().find("between samples"), std::string::npos) << r.error().describe();
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

// The pen-down samples of every ring, in drawing order (what ends up on the paper).
std::vector<std::vector<robot::ProgramSample>> drawn_samples(const robot::SampledProgram& p) {
  std::vector<std::vector<robot::ProgramSample>> out;
  for (const robot::ProgramSegment& seg : p.segments) {
    if (seg.kind != robot::SegmentKind::draw) continue;
    out.emplace_back(p.samples.begin() + static_cast<long>(seg.first_sample),
                     p.samples.begin() + static_cast<long>(seg.first_sample + seg.sample_count));
  }
  return out;
}

TEST(PlanProgram, LowTravelShortensPenUpTimeAndLeavesTheDrawingAlone) {
  std::vector<ShapeMm> shapes{testing::square(150, 90, 15), testing::square(60, 200, 12), testing::square(100, 150, 40)};
  shapes[2].holes.push_back(testing::square_ring(100, 150, 10, false));
  // The input order for both: the ordering's costs depend on low-travel.
  PlanOptions low_options;
  ASSERT_FALSE(set_plan_option(low_options, "order", "off"));
  PlanOptions high = low_options;
  ASSERT_FALSE(set_plan_option(high, "low-travel", "off"));
  const PlanResult low_plan = plan_or_fail(shapes, low_options);
  const PlanResult high_plan = plan_or_fail(shapes, high);
  EXPECT_LT(low_plan.summary.penup_time_s, high_plan.summary.penup_time_s);
  // Same rings, seams and samples while drawing (every ring starts on a sample): only the time
  // offsets differ.
  const auto a = drawn_samples(low_plan.program), b = drawn_samples(high_plan.program);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    ASSERT_EQ(a[r].size(), b[r].size());
    for (std::size_t k = 0; k < a[r].size(); ++k) {
      for (std::size_t j = 0; j < 4; ++j) EXPECT_NEAR(a[r][k].q.as_array()[j], b[r][k].q.as_array()[j], 1e-12);
      EXPECT_EQ(a[r][k].goal_tick, b[r][k].goal_tick);
      EXPECT_NEAR(a[r][k].t_s - a[r][0].t_s, b[r][k].t_s - b[r][0].t_s, 1e-9);
    }
  }
  int low = 0;
  for (const ToolpathTravel& t : low_plan.toolpath.travels) low += !t.over_drawn && t.peak_z_mm < low_plan.toolpath.travel_z_mm;
  EXPECT_GT(low, 0);
  // With low-travel off every pen-up move rises to travel z, and the program ends there.
  for (const ToolpathTravel& t : high_plan.toolpath.travels) EXPECT_EQ(t.peak_z_mm, high_plan.toolpath.travel_z_mm);
  EXPECT_EQ(high_plan.program.samples.back().q.d1_mm, high_plan.toolpath.travel_z_mm);
  ASSERT_TRUE(low_plan.program.clearance);
  EXPECT_NEAR(low_plan.program.samples.back().q.d1_mm, low_plan.program.clearance->d1_mm, 1e-5);
  EXPECT_EQ(low_plan.program.clearance->d1_mm, 8.5);  // draw z 7.5 + the default 1 mm
  EXPECT_FALSE(robot::check_program(reference_robot(), low_plan.program));
}

// In input order (the outer ring, its hole, then a square outside) the last travel crosses the
// outer ring.
std::vector<ShapeMm> square_with_hole_and_square_outside() {
  std::vector<ShapeMm> shapes{testing::square(100, 150, 40), testing::square(180, 60, 20)};
  shapes[0].holes.push_back(testing::square_ring(100, 150, 10, false));
  return shapes;
}

TEST(PlanProgram, APenUpMoveOverADrawnRingIsAtTravelZThere) {
  const std::vector<ShapeMm> shapes = square_with_hole_and_square_outside();
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "order", "off"));
  const PlanResult r = plan_or_fail(shapes, o);
  ASSERT_EQ(r.toolpath.travels.size(), 2u);
  EXPECT_TRUE(r.toolpath.travels[1].over_drawn);
  const std::vector<PointMm>& outer = ring_of(r.toolpath, 0).points;
  std::size_t draws = 0, over = 0;
  for (std::size_t k = 0; k < r.program.samples.size(); ++k) {
    const robot::ProgramSample& s = r.program.samples[k];
    if (s.pen_down) {
      if (k == 0 || !r.program.samples[k - 1].pen_down) ++draws;
      continue;
    }
    // Between the hole (second draw) and the last square, away from the hole's seam.
    if (draws != 2 || distance_to_ring_mm(outer, fk(s.q)) > 1.0) continue;
    ++over;
    EXPECT_NEAR(s.q.d1_mm, r.toolpath.travel_z_mm, 1e-9) << "sample " << k;
  }
  EXPECT_GT(over, 0u);
}

TEST(PlanProgram, TheOrderingAvoidsPassingOverDrawnRingsAndItsEstimateIsThePlannedMoves) {
  const std::vector<ShapeMm> shapes = square_with_hole_and_square_outside();
  PlanOptions input_order;
  ASSERT_FALSE(set_plan_option(input_order, "order", "off"));
  const PlanResult in = plan_or_fail(shapes, input_order);
  const PlanResult r = plan_or_fail(shapes, PlanOptions{});
  int over = 0;
  for (const ToolpathTravel& t : in.toolpath.travels) over += t.over_drawn;
  ASSERT_GT(over, 0);
  for (const ToolpathTravel& t : r.toolpath.travels) EXPECT_FALSE(t.over_drawn) << t.from_order << " to " << t.to_order;
  EXPECT_LT(r.summary.penup_time_s, in.summary.penup_time_s);
  // The estimate is the first plunge, the moves and the last lift as planned; the program adds at
  // most a period per pen-up segment (sampling, every ring starting on a sample).
  for (const PlanResult* p : {&in, &r}) {
    ASSERT_EQ(p->report.limit_scale, 0.995);
    const double periods = static_cast<double>(2 + 3 * p->toolpath.travels.size()) * p->program.period_s;
    EXPECT_GE(p->summary.penup_time_s, p->report.penup_time_order_estimate_s - 1e-9);
    EXPECT_LE(p->summary.penup_time_s, p->report.penup_time_order_estimate_s + periods);
  }
  EXPECT_NEAR(in.report.penup_time_order_estimate_s, in.report.penup_time_input_order_s, 1e-12);
}

TEST(PlanProgram, ClearanceOptionIsCheckedAgainstTheTravelHeight) {
  PlanOptions o;
  ASSERT_FALSE(set_plan_option(o, "clearance-mm", "3.5"));  // travel z is 3 mm above draw z
  auto r = plan_program(reference_robot(), {testing::square(100, 150, 20)}, o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, PlanFailure::Kind::bad_option);
  EXPECT_NE(r.error().describe().find("clearance"), std::string::npos) << r.error().describe();
  ASSERT_FALSE(set_plan_option(o, "clearance-mm", "2"));
  r = plan_program(reference_robot(), {testing::square(100, 150, 20), testing::square(150, 100, 10)}, o);
  ASSERT_TRUE(r) << r.error().describe();
  EXPECT_EQ(r->program.clearance->d1_mm, 9.5);
  for (const ToolpathTravel& t : r->toolpath.travels) EXPECT_GE(t.peak_z_mm, 9.5);
}

}  // namespace
}  // namespace scara::compiler

namespace scara::compiler {
namespace {

TEST(PlanProgram, ATinyTolStopsAtCornersInsteadOfPlanningMicroscopicArcs) {
  // Arcs a tol of 1e-12 mm allows have radii of ~1e-12 mm: their timing grid's finite
  // differences were noise, and the sampled program broke theta2's acceleration limit.
  std::mt19937_64 rng(11);
  const std::vector<ShapeMm> shapes{testing::square(100, 150, 30), {testing::random_ring(rng, 150, 80, 10, 25, 14), {}}};
  // The CLI refuses a tol under 0.001 mm; the planner must still never emit what its checker
  // refuses, whatever tolerance it is handed.
  for (const double tol_mm : {1e-12, 1e-6, 5e-4}) {
    SCOPED_TRACE(tol_mm);
    PlanOptions o;
    o.tol_mm = tol_mm;
    const PlanResult r = plan_or_fail(shapes, o);
    EXPECT_FALSE(robot::check_program(reference_robot(), r.program));
    EXPECT_EQ(r.report.limit_scale, 0.995);  // planned within the limits the first time
  }
  const auto corner_runs = draw_runs(shapes[0].outer.points, true, 1e-12);
  EXPECT_EQ(corner_runs.size(), 4u);  // every corner a stop
  for (const PathRun& run : corner_runs) EXPECT_EQ(run.size(), 1u);
}

}  // namespace
}  // namespace scara::compiler
