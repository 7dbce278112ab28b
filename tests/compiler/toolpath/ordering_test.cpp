#include "compiler/toolpath/ordering.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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
  //! The same with the seams as the candidates' places.
  OrderingProblem problem_with_places() const {
    OrderingProblem p = problem();
    for (const auto& s : seams) {
      p.entry_place.emplace_back();
      for (const auto& [x, y] : s) p.entry_place.back().push_back({x, y});
    }
    p.exit_place = p.entry_place;
    return p;
  }
};

// 1..max_rings rings at random places in a 100 x 100 square, each with 1..max_candidates seams
// within 3 of it.
Cloud random_cloud(std::mt19937_64& rng, int max_rings, int max_candidates) {
  std::uniform_real_distribution<double> pos(0, 100), off(-3, 3);
  std::uniform_int_distribution<int> rings(1, max_rings), cands(1, max_candidates);
  Cloud c;
  for (int r = rings(rng); r > 0; --r) {
    const double x = pos(rng), y = pos(rng);
    std::vector<std::pair<double, double>> s;
    for (int k = cands(rng); k > 0; --k) s.push_back({x + off(rng), y + off(rng)});
    c.seams.push_back(s);
  }
  return c;
}

TEST(RingOrdering, NeverWorseThanTheInputOrderOnRandomInstances) {
  std::mt19937_64 rng(4242);
  for (int trial = 0; trial < 200; ++trial) {
    const Cloud c = random_cloud(rng, 25, 8);
    const int n = static_cast<int>(c.seams.size());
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

// cost_after for a Cloud: the distance, plus `penalty` for every ring drawn before the move whose
// first seam lies within `reach` of the straight move (a pen-up move that must rise over it).
double cost_over(const Cloud& c, double reach, double penalty, std::size_t a, std::size_t i, std::size_t b, std::size_t j,
                 const std::vector<bool>& drawn) {
  const auto [ax, ay] = c.seams[a][i];
  const auto [bx, by] = c.seams[b][j];
  double cost = std::hypot(bx - ax, by - ay);
  for (std::size_t r = 0; r < c.seams.size(); ++r) {
    if (!drawn[r] || r == a || r == b) continue;
    const auto [px, py] = c.seams[r][0];
    const double ex = bx - ax, ey = by - ay, len_sq = ex * ex + ey * ey;
    const double t = len_sq > 0 ? std::clamp(((px - ax) * ex + (py - ay) * ey) / len_sq, 0.0, 1.0) : 0.0;
    if (std::hypot(px - ax - t * ex, py - ay - t * ey) < reach) cost += penalty;
  }
  return cost;
}

// The summed cost_after of an order.
double cost_after_of(const OrderingProblem& p, const RingOrder& r) {
  double cost = 0;
  std::vector<bool> drawn(p.candidate_count.size(), false);
  for (std::size_t k = 0; k + 1 < r.order.size(); ++k) {
    drawn[r.order[k]] = true;
    cost += p.cost_after(r.order[k], r.seam[r.order[k]], r.order[k + 1], r.seam[r.order[k + 1]], drawn);
  }
  return cost;
}

TEST(RingOrdering, WithCostsThatDependOnWhatIsDrawnNeverWorseThanTheInputOrTheClearPaperOrder) {
  std::mt19937_64 rng(777);
  int better = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const Cloud c = random_cloud(rng, 20, 6);
    const int n = static_cast<int>(c.seams.size());
    const OrderingProblem clear_paper = c.problem();
    OrderingProblem p = clear_paper;
    p.cost_after = [&c](std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn) {
      return cost_over(c, 5.0, 30.0, a, i, b, j, drawn);
    };
    const RingOrder in = input_ring_order(p), out = optimize_ring_order(p);
    const RingOrder plain = optimize_ring_order(clear_paper);
    // The clear-paper order as the drawn-aware cost sees it.
    const double plain_cost = cost_after_of(p, plain);
    EXPECT_NEAR(cost_after_of(p, out), out.cost, 1e-9);
    EXPECT_LE(out.cost, in.cost + 1e-9);
    EXPECT_LE(out.cost, plain_cost + 1e-9);
    better += out.cost < plain_cost - 1e-9;
    std::vector<std::size_t> sorted = out.order;
    std::sort(sorted.begin(), sorted.end());
    for (int r = 0; r < n; ++r) EXPECT_EQ(sorted[static_cast<std::size_t>(r)], static_cast<std::size_t>(r));
  }
  EXPECT_GT(better, 10);  // the drawn-aware cost changes the order, not only the figure
}

// Rings at x = 0, 10, 20, ... (one seam each); a move between rings `pair` costs `penalty` more
// when ring `over` is drawn before it.
struct Penalty {
  std::size_t a, b, over;
};
OrderingProblem line_with_penalties(const Cloud& c, std::vector<Penalty> penalties) {
  OrderingProblem p = c.problem();
  p.cost_after = [&c, penalties](std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn) {
    double cost = c.problem().cost(a, i, b, j);
    for (const Penalty& q : penalties)
      if (((a == q.a && b == q.b) || (a == q.b && b == q.a)) && drawn[q.over]) cost += 100;
    return cost;
  };
  return p;
}

TEST(RingOrdering, ReversesAnOrderThatWouldPassOverADrawnRing) {
  Cloud c;
  for (double x : {0.0, 10.0, 20.0}) c.seams.push_back({{x, 0}});
  // By distance alone 0, 1, 2; but the move 1 -> 2 passes over ring 0.
  const RingOrder out = optimize_ring_order(line_with_penalties(c, {{1, 2, 0}}));
  EXPECT_NEAR(out.cost, 20.0, 1e-9);
  EXPECT_EQ(out.order, (std::vector<std::size_t>{2, 1, 0}));
}

TEST(RingOrdering, MovesARingWhenNeitherDirectionOfTheShortestOrderIsClear) {
  Cloud c;
  for (double x : {0.0, 10.0, 20.0, 30.0}) c.seams.push_back({{x, 0}});
  // 0, 1, 2, 3 and its reversal each pay once; the best clear orders (1, 2, 3, 0 or 2, 1, 0, 3) cost 50.
  const RingOrder out = optimize_ring_order(line_with_penalties(c, {{2, 3, 0}, {0, 1, 3}}));
  EXPECT_NEAR(out.cost, 50.0, 1e-9);
}

// Up to kNearRings + 1 rings the candidate lists hold every ring: the same order, seams and
// cost as without places, with and without costs that depend on what is drawn.
TEST(RingOrdering, WithFewRingsThePlacesChangeNothing) {
  std::mt19937_64 rng(99);
  for (int trial = 0; trial < 100; ++trial) {
    const Cloud c = random_cloud(rng, static_cast<int>(kNearRings) + 1, 6);
    OrderingProblem without = c.problem(), with = c.problem_with_places();
    if (trial % 2) {
      const auto after = [&c](std::size_t a, std::size_t i, std::size_t b, std::size_t j, const std::vector<bool>& drawn) {
        return cost_over(c, 5.0, 30.0, a, i, b, j, drawn);
      };
      without.cost_after = with.cost_after = after;
    }
    const RingOrder a = optimize_ring_order(without), b = optimize_ring_order(with);
    EXPECT_EQ(a.order, b.order);
    EXPECT_EQ(a.seam, b.seam);
    EXPECT_EQ(a.cost, b.cost);
  }
}

// 200 rings: looking only at the nearest rings costs at most 2 % more than looking at all.
TEST(RingOrdering, WithManyRingsTheCandidateListsCostLittle) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 2; ++trial) {
    Cloud c = random_cloud(rng, 1, 4);
    while (c.seams.size() < 200) c.seams.push_back(random_cloud(rng, 1, 4).seams.front());
    const OrderingProblem with = c.problem_with_places();
    const RingOrder all = optimize_ring_order(c.problem()), near = optimize_ring_order(with);
    EXPECT_LE(near.cost, 1.02 * all.cost);
    EXPECT_LT(near.cost, input_ring_order(with).cost);
    std::vector<std::size_t> sorted = near.order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t r = 0; r < sorted.size(); ++r) EXPECT_EQ(sorted[r], r);
  }
}

}  // namespace
}  // namespace scara::compiler
