#include "compiler/toolpath/ordering.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace scara::compiler {
namespace {

// Rings as clusters of seam candidates in the plane, cost = distance.
struct Cloud {
  std::vector<std::vector<std::pair<double, double>>> seams;
  OrderingProblem problem() const {
    OrderingProblem p;
    for (const auto& s : seams) p.candidate_count.push_back(s.size());
    p.cost = [this](std::size_t a, std::size_t i, std::size_t b, std::size_t j) {
      return std::hypot(seams[a][i].first - seams[b][j].first, seams[a][i].second - seams[b][j].second);
    };
    return p;
  }
};

TEST(RingOrdering, NeverWorseThanTheInputOrderOnRandomInstances) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> pos(0, 100), off(-3, 3);
  std::uniform_int_distribution<int> rings(1, 25), cands(1, 8);
  for (int trial = 0; trial < 200; ++trial) {
    Cloud c;
    const int n = rings(rng);
    for (int r = 0; r < n; ++r) {
      const double x = pos(rng), y = pos(rng);
      std::vector<std::pair<double, double>> s;
      for (int k = cands(rng); k > 0; --k) s.push_back({x + off(rng), y + off(rng)});
      c.seams.push_back(s);
    }
    const OrderingProblem p = c.problem();
    const RingOrder in = input_ring_order(p), out = optimize_ring_order(p);
    EXPECT_LE(out.cost, in.cost + 1e-9);
    // A permutation, and the reported cost is the cost of the path it describes.
    std::vector<std::size_t> sorted = out.order;
    std::sort(sorted.begin(), sorted.end());
    for (int r = 0; r < n; ++r) EXPECT_EQ(sorted[static_cast<std::size_t>(r)], static_cast<std::size_t>(r));
    double cost = 0;
    for (std::size_t k = 0; k + 1 < out.order.size(); ++k)
      cost += p.cost(out.order[k], out.seam[out.order[k]], out.order[k + 1], out.seam[out.order[k + 1]]);
    EXPECT_NEAR(cost, out.cost, 1e-9);
  }
}

TEST(RingOrdering, FindsTheObviousLineOrder) {
  // Rings on a line given in scrambled order: the best open path visits them left to right.
  Cloud c;
  for (double x : {5.0, 1.0, 4.0, 0.0, 2.0, 3.0}) c.seams.push_back({{x * 10, 0}});
  const RingOrder out = optimize_ring_order(c.problem());
  EXPECT_NEAR(out.cost, 50.0, 1e-9);
  EXPECT_NEAR(input_ring_order(c.problem()).cost, 40 + 30 + 40 + 20 + 10, 1e-9);
}

TEST(RingOrdering, ChoosesTheSeamNearestTheNeighbour) {
  Cloud c;
  c.seams.push_back({{0, 0}});
  c.seams.push_back({{50, 0}, {10, 0}, {30, 0}});
  const RingOrder out = optimize_ring_order(c.problem());
  EXPECT_EQ(out.seam[1], 1u);
  EXPECT_NEAR(out.cost, 10.0, 1e-12);
}

}  // namespace
}  // namespace scara::compiler
