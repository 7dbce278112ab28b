#include "compiler/toolpath/ring_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace scara::compiler {
namespace {

// n rings of 1..4 candidates within 3 of a random centre in a 100 x 100 square; an open ring
// (every third) is left elsewhere than it is entered.
OrderingProblem random_places(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> pos(0, 100), off(-3, 3);
  std::uniform_int_distribution<int> cands(1, 4);
  OrderingProblem p;
  for (int r = 0; r < n; ++r) {
    const double x = pos(rng), y = pos(rng);
    p.entry_place.emplace_back();
    p.exit_place.emplace_back();
    for (int k = cands(rng); k > 0; --k) {
      p.entry_place.back().push_back({x + off(rng), y + off(rng)});
      p.exit_place.back().push_back(r % 3 == 0 ? Place{x + off(rng), y + off(rng)} : p.entry_place.back().back());
    }
    p.candidate_count.push_back(p.entry_place.back().size());
  }
  return p;
}

struct Bounds {
  double min_x, min_y, max_x, max_y;
};
Bounds bounds(const OrderingProblem& p, std::size_t r) {
  Bounds b{1e300, 1e300, -1e300, -1e300};
  for (const auto* places : {&p.entry_place[r], &p.exit_place[r]})
    for (const Place& q : *places)
      b = {std::min(b.min_x, q.x), std::min(b.min_y, q.y), std::max(b.max_x, q.x), std::max(b.max_y, q.y)};
  return b;
}
double gap(double lo_a, double hi_a, double lo_b, double hi_b) { return std::max({0.0, lo_b - hi_a, lo_a - hi_b}); }
double box_distance(const Bounds& a, const Bounds& b) {
  return std::hypot(gap(a.min_x, a.max_x, b.min_x, b.max_x), gap(a.min_y, a.max_y, b.min_y, b.max_y));
}

// `found` holds `count` rings of `among` by ascending index, and none left out is nearer than
// the farthest of them.
void expect_nearest(const std::vector<std::size_t>& found, const std::vector<std::size_t>& among, std::size_t count,
                    const std::function<double(std::size_t)>& distance) {
  ASSERT_EQ(found.size(), std::min(count, among.size()));
  EXPECT_TRUE(std::is_sorted(found.begin(), found.end()));
  double farthest = 0;
  for (std::size_t r : found) {
    EXPECT_NE(std::find(among.begin(), among.end(), r), among.end());
    farthest = std::max(farthest, distance(r));
  }
  for (std::size_t r : among)
    if (std::find(found.begin(), found.end(), r) == found.end()) {
      EXPECT_GE(distance(r), farthest - 1e-12);
    }
}

TEST(RingIndex, TheNearestRingsToARingAreTheNearestBoxesWithoutItself) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 20; ++trial) {
    const OrderingProblem p = random_places(rng, 60);
    const RingIndex index(p);
    for (std::size_t r = 0; r < p.candidate_count.size(); ++r) {
      std::vector<std::size_t> others;
      for (std::size_t o = 0; o < p.candidate_count.size(); ++o)
        if (o != r) others.push_back(o);
      const auto distance = [&](std::size_t o) { return box_distance(bounds(p, r), bounds(p, o)); };
      expect_nearest(index.nearest_to_ring(r, 7), others, 7, distance);
    }
  }
}

TEST(RingIndex, TheNearestToWhereARingIsLeftLeaveOutTheRemovedRings) {
  std::mt19937_64 rng(32);
  const OrderingProblem p = random_places(rng, 80);
  RingIndex index(p);
  std::vector<std::size_t> present;
  for (std::size_t r = 0; r < p.candidate_count.size(); ++r) present.push_back(r);
  std::uniform_int_distribution<std::size_t> pick(0, p.candidate_count.size() - 1);
  while (present.size() > 3) {
    const std::size_t gone = present[pick(rng) % present.size()];
    index.remove(gone);
    present.erase(std::find(present.begin(), present.end(), gone));
    const std::size_t ring = pick(rng), candidate = pick(rng) % p.candidate_count[ring];
    const Place from = p.exit_place[ring][candidate];
    const auto distance = [&](std::size_t o) {
      const Bounds b = bounds(p, o);
      return std::hypot(gap(from.x, from.x, b.min_x, b.max_x), gap(from.y, from.y, b.min_y, b.max_y));
    };
    expect_nearest(index.nearest_to_exit(ring, candidate, 5), present, 5, distance);
  }
  // A copy keeps what the original had when it was made.
  const RingIndex copy = index;
  index.remove(present.front());
  EXPECT_EQ(copy.nearest_to_exit(0, 0, 10), present);
}

TEST(RingIndex, WithoutPlacesEveryRingIsNear) {
  OrderingProblem p;
  p.candidate_count = {1, 2, 1, 3};
  RingIndex index(p);
  EXPECT_EQ(index.nearest_to_ring(1, 2), (std::vector<std::size_t>{0, 2, 3}));
  index.remove(2);
  EXPECT_EQ(index.nearest_to_exit(1, 1, 1), (std::vector<std::size_t>{0, 1, 3}));
  EXPECT_EQ(index.nearest_to_ring(3, 1), (std::vector<std::size_t>{0, 1}));
}

}  // namespace
}  // namespace scara::compiler
