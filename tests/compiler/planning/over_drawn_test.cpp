#include "compiler/planning/over_drawn.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "compiler/planning/draw_path.hpp"
#include "planning_test_robot.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler {
namespace {

using geometry::PointMm;
using testing::reference_robot;

PointMm tool_at(const robot::JointVector& q0, const robot::JointVector& q1, double s) {
  auto a = q0.as_array();
  const auto b = q1.as_array();
  for (std::size_t j = 1; j < 4; ++j) a[j] += s * (b[j] - a[j]);
  const robot::ToolPose p = robot::forward_kinematics(reference_robot().links, robot::JointVector::from_array(a));
  return {p.x_mm, p.y_mm};
}

// A random polygon round (cx, cy): a few long edges or many short ones.
std::vector<PointMm> random_ring(std::mt19937_64& rng, double cx, double cy) {
  std::uniform_int_distribution<int> count(3, 60);
  std::uniform_real_distribution<double> radius(3, 30);
  const int n = count(rng);
  std::vector<PointMm> ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n, r = radius(rng);
    ring.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

// Against a dense brute-force scan of the same path (every edge of every ring, 20000 samples):
// where the path comes well within the margin of a ring after leaving the ring it starts on, the
// ring is reported there; a reported ring is near the path somewhere in its part.
TEST(OverDrawn, TheCrossingsAgreeWithABruteForceScan) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> x(40, 180), y(60, 220);
  constexpr double kMargin = 1.0, kSlack = 0.2;
  constexpr int kDense = 20000;
  int crossings = 0;
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<std::vector<PointMm>> rings;
    std::vector<DrawnLines> lines;
    for (int r = 0; r < 6; ++r) {
      rings.push_back(random_ring(rng, x(rng), y(rng)));
      lines.push_back(drawn_lines(rings.back(), r == 5));  // the last one open
    }
    const auto ik = [&](PointMm p) {
      return robot::inverse_kinematics(reference_robot(), {p.x_mm, p.y_mm, 10.5, 1.5}, robot::Elbow::positive);
    };
    const auto q0 = ik(rings[0][0]), q1 = ik(rings[1][0]);
    if (!q0 || !q1) continue;
    const std::vector<RingCrossing> found = travel_crossings(reference_robot(), *q0, *q1, DrawnRings(lines), 0, 1, kMargin);
    const auto part_of = [&](std::size_t r) -> const OverDrawn* {
      for (const RingCrossing& c : found)
        if (c.ring == r) return &c.part;
      return nullptr;
    };
    crossings += static_cast<int>(found.size());
    bool departed = false;
    std::vector<bool> seen_near(rings.size(), false);
    for (int i = 0; i <= kDense; ++i) {
      const double s = static_cast<double>(i) / kDense;
      const PointMm p = tool_at(*q0, *q1, s);
      const auto distance = [&](std::size_t r) {
        return r == 5 ? distance_to_open_path_mm(rings[r], p) : distance_to_ring_mm(rings[r], p);
      };
      departed = departed || distance(0) > kMargin + kSlack;
      for (std::size_t r = 0; r < rings.size(); ++r) {
        if (r == 1) continue;  // the ring entered is not drawn yet
        const double d = distance(r);
        if (const OverDrawn* part = part_of(r); part && s >= part->first && s <= part->last && d <= kMargin + kSlack)
          seen_near[r] = true;
        if (!departed || d > kMargin - kSlack) continue;
        const OverDrawn* part = part_of(r);
        ASSERT_NE(part, nullptr) << "trial " << trial << " ring " << r << " s " << s;
        EXPECT_GE(s, part->first) << "trial " << trial << " ring " << r;
        EXPECT_LE(s, part->last) << "trial " << trial << " ring " << r;
      }
    }
    for (const RingCrossing& c : found) EXPECT_TRUE(seen_near[c.ring]) << "trial " << trial << " ring " << c.ring;
  }
  EXPECT_GT(crossings, 10);  // the instances do cross rings
}

// The R-tree finds every ring whose box comes within the reach of a point (against a scan of
// the boxes), and none farther than the reach and its rounding allowance.
TEST(OverDrawn, TheRingsNearAPointAreThoseWhoseBoxIsWithinReach) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> x(40, 180), y(60, 220), reach(0, 15);
  std::vector<DrawnLines> lines;
  for (int r = 0; r < 200; ++r) lines.push_back(drawn_lines(random_ring(rng, x(rng), y(rng)), r % 7 == 0));
  const DrawnRings rings(lines);
  for (int k = 0; k < 300; ++k) {
    const PointMm p{x(rng), y(rng)};
    const double d = reach(rng);
    std::vector<std::size_t> expected, loose;
    for (std::size_t r = 0; r < lines.size(); ++r) {
      const DrawnLines& l = lines[r];
      const auto within = [&](double m) {
        return l.min_x - m <= p.x_mm && l.max_x + m >= p.x_mm && l.min_y - m <= p.y_mm && l.max_y + m >= p.y_mm;
      };
      if (within(d)) expected.push_back(r);
      if (within(d + 1e-6)) loose.push_back(r);
    }
    const std::vector<std::size_t> found = rings.boxes_near(p, d);
    EXPECT_TRUE(std::includes(found.begin(), found.end(), expected.begin(), expected.end()));
    EXPECT_TRUE(std::includes(loose.begin(), loose.end(), found.begin(), found.end()));
  }
}

}  // namespace
}  // namespace scara::compiler
