#include "compiler/toolpath/ordering.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "compiler/toolpath/ring_index.hpp"

namespace scara::compiler {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxTwoOptPasses = 1000;
constexpr int kMaxImproveRounds = 20;
constexpr std::size_t kGreedyStarts = 16;
// A ring moved by the refinement goes at most this many positions away.
constexpr std::size_t kMoveReach = 12;
// Smaller gains are rounding, not improvements.
constexpr double kMinGain = 1e-12;
// cost may exceed cost_after by rounding, up to far less than this.
constexpr double kLowerBoundSlack = 1e-9;

// cost, or cost_after (when the problem has it).
enum class Cost { clear_paper, after_drawn };

// Summed cost of the moves order[t] -> order[t + 1] for t in [first, last].
double moves_cost(const OrderingProblem& p, const std::vector<std::size_t>& order, const std::vector<std::size_t>& seam,
                  std::size_t first, std::size_t last, std::vector<bool>& drawn, Cost cost = Cost::after_drawn) {
  double c = 0;
  if (!p.cost_after || cost == Cost::clear_paper) {
    for (std::size_t t = first; t <= last; ++t) c += p.cost(order[t], seam[order[t]], order[t + 1], seam[order[t + 1]]);
    return c;
  }
  std::fill(drawn.begin(), drawn.end(), false);
  for (std::size_t t = 0; t < first; ++t) drawn[order[t]] = true;
  for (std::size_t t = first; t <= last; ++t) {
    drawn[order[t]] = true;
    c += p.cost_after(order[t], seam[order[t]], order[t + 1], seam[order[t + 1]], drawn);
  }
  return c;
}

double order_cost(const OrderingProblem& p, const std::vector<std::size_t>& order, const std::vector<std::size_t>& seam,
                  Cost cost = Cost::after_drawn) {
  std::vector<bool> drawn(p.candidate_count.size(), false);
  return order.size() < 2 ? 0.0 : moves_cost(p, order, seam, 0, order.size() - 2, drawn, cost);
}

// Best seams for a fixed order: shortest path through the layers of candidates.
void optimize_seams(const OrderingProblem& p, const std::vector<std::size_t>& order, std::vector<std::size_t>& seam,
                    Cost cost = Cost::clear_paper) {
  const std::size_t n = order.size();
  if (n < 2) return;
  std::vector<std::vector<double>> best(n);
  std::vector<std::vector<std::size_t>> from(n);
  std::vector<bool> drawn(p.candidate_count.size(), false);
  std::vector<std::pair<double, std::size_t>> lower;
  best[0].assign(p.candidate_count[order[0]], 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    const std::size_t a = order[k - 1], b = order[k];
    drawn[a] = true;
    best[k].assign(p.candidate_count[b], kInf);
    from[k].assign(p.candidate_count[b], 0);
    for (std::size_t j = 0; j < p.candidate_count[b]; ++j) {
      if (cost == Cost::clear_paper) {
        for (std::size_t i = 0; i < p.candidate_count[a]; ++i) {
          const double c = best[k - 1][i] + p.cost(a, i, b, j);
          if (c < best[k][j]) best[k][j] = c, from[k][j] = i;
        }
        continue;
      }
      // cost_after >= cost: candidates in the order of that lower bound, until it exceeds the
      // best found; the same choice as trying every one (ties: the lowest index).
      lower.clear();
      for (std::size_t i = 0; i < p.candidate_count[a]; ++i) lower.push_back({best[k - 1][i] + p.cost(a, i, b, j), i});
      std::sort(lower.begin(), lower.end());
      for (const auto& [bound, i] : lower) {
        if (bound > best[k][j] + kLowerBoundSlack) break;
        const double c = best[k - 1][i] + p.cost_after(a, i, b, j, drawn);
        if (c < best[k][j] || (c == best[k][j] && i < from[k][j])) best[k][j] = c, from[k][j] = i;
      }
    }
  }
  std::size_t j = static_cast<std::size_t>(std::min_element(best[n - 1].begin(), best[n - 1].end()) - best[n - 1].begin());
  for (std::size_t k = n; k-- > 0;) {
    seam[order[k]] = j;
    if (k > 0) j = from[k][j];
  }
}

// A segment end j for 2-opt, with the new moves' costs where the near lists give them (NaN
// where not): order[i - 1] -> order[j] and order[i] -> order[j + 1].
struct SegmentEnd {
  std::size_t j;
  double to_end;
  double from_start;
};

// The ends j > after of the segments order[i..j] whose reversal makes a new move to a near
// ring: order[j] near order[i - 1], or order[j + 1] near order[i]; by ascending j (every
// j > after when the lists hold every ring). near_cost[r][t]: the move from r to near[r][t].
void reversal_ends(const std::vector<std::vector<std::size_t>>& near, const std::vector<std::vector<double>>& near_cost,
                   const std::vector<std::size_t>& order, const std::vector<std::size_t>& position, std::size_t i,
                   std::size_t after, std::vector<SegmentEnd>& ends) {
  constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();
  ends.clear();
  if (i > 0)
    for (std::size_t t = 0; t < near[order[i - 1]].size(); ++t) {
      const std::size_t r = near[order[i - 1]][t];
      if (position[r] > after) ends.push_back({position[r], near_cost[order[i - 1]][t], kUnknown});
    }
  for (std::size_t t = 0; t < near[order[i]].size(); ++t) {
    const std::size_t r = near[order[i]][t];
    if (position[r] > after + 1) ends.push_back({position[r] - 1, kUnknown, near_cost[order[i]][t]});
  }
  std::sort(ends.begin(), ends.end(), [](const SegmentEnd& x, const SegmentEnd& y) { return x.j < y.j; });
  // One entry per j, with what both lists know.
  std::size_t kept = 0;
  for (std::size_t k = 0; k < ends.size(); ++k) {
    if (kept > 0 && ends[kept - 1].j == ends[k].j) {
      if (std::isnan(ends[kept - 1].to_end)) ends[kept - 1].to_end = ends[k].to_end;
      if (std::isnan(ends[kept - 1].from_start)) ends[kept - 1].from_start = ends[k].from_start;
    } else {
      ends[kept++] = ends[k];
    }
  }
  ends.resize(kept);
}

// Segment reversals while any shortens the path; seams held fixed. `near`: per ring, the rings
// a new move may go to.
bool two_opt(const OrderingProblem& p, const std::vector<std::vector<std::size_t>>& near, std::vector<std::size_t>& order,
             const std::vector<std::size_t>& seam) {
  const std::size_t n = order.size();
  auto c = [&](std::size_t x, std::size_t y) { return p.cost(order[x], seam[order[x]], order[y], seam[order[y]]); };
  std::vector<std::size_t> position(n);
  for (std::size_t k = 0; k < n; ++k) position[order[k]] = k;
  // The costs 2-opt asks for most, kept here: the moves to the near rings and along the order.
  std::vector<std::vector<double>> near_cost(n);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t b : near[r]) near_cost[r].push_back(p.cost(r, seam[r], b, seam[b]));
  std::vector<double> move(n - 1);  // move[k]: order[k] -> order[k + 1]
  for (std::size_t k = 0; k + 1 < n; ++k) move[k] = c(k, k + 1);
  std::vector<SegmentEnd> ends;
  bool improved_any = false;
  int passes = 0;
  // Bounded: with asymmetric costs (open paths) estimated gains could cycle.
  for (bool improved = true; improved && passes < kMaxTwoOptPasses; ++passes) {
    improved = false;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      reversal_ends(near, near_cost, order, position, i, i, ends);
      for (std::size_t e = 0; e < ends.size(); ++e) {
        const std::size_t j = ends[e].j;
        // Reverse order[i..j]; the path is open, so the ends have no outside neighbour.
        double before = 0, after = 0;
        if (i > 0) before += move[i - 1], after += std::isnan(ends[e].to_end) ? c(i - 1, j) : ends[e].to_end;
        if (j + 1 < n) before += move[j], after += std::isnan(ends[e].from_start) ? c(i, j + 1) : ends[e].from_start;
        if (after < before - kMinGain) {
          std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i), order.begin() + static_cast<std::ptrdiff_t>(j) + 1);
          for (std::size_t k = i; k <= j; ++k) position[order[k]] = k;
          for (std::size_t k = i > 0 ? i - 1 : 0; k <= std::min(j, n - 2); ++k) move[k] = c(k, k + 1);
          improved = improved_any = true;
          reversal_ends(near, near_cost, order, position, i, j, ends);  // order[i] changed
          e = static_cast<std::size_t>(-1);
        }
      }
    }
  }
  return improved_any;
}

RingOrder greedy_from(const OrderingProblem& p, const RingIndex& rings, std::size_t start) {
  const std::size_t n = p.candidate_count.size();
  RingOrder r;
  r.seam.assign(n, 0);
  RingIndex unused = rings;
  // The first ring's seam is the candidate nearest to its nearest neighbour; start at 0.
  std::size_t current = start, current_seam = 0;
  unused.remove(start);
  r.order.push_back(start);
  while (r.order.size() < n) {
    double best = kInf;
    std::size_t best_ring = 0, best_seam = 0;
    for (std::size_t b : unused.nearest_to_exit(current, current_seam, kNearRings))
      for (std::size_t j = 0; j < p.candidate_count[b]; ++j) {
        const double c = p.cost(current, current_seam, b, j);
        if (c < best) best = c, best_ring = b, best_seam = j;
      }
    unused.remove(best_ring);
    r.order.push_back(best_ring);
    r.seam[best_ring] = best_seam;
    current = best_ring;
    current_seam = best_seam;
  }
  return r;
}

void improve(const OrderingProblem& p, const std::vector<std::vector<std::size_t>>& near, RingOrder& r) {
  optimize_seams(p, r.order, r.seam);
  for (int round = 0; round < kMaxImproveRounds; ++round) {
    const bool changed = two_opt(p, near, r.order, r.seam);
    const std::vector<std::size_t> seams_before = r.seam;
    optimize_seams(p, r.order, r.seam);
    if (!changed && seams_before == r.seam) break;
  }
  r.cost = order_cost(p, r.order, r.seam, Cost::clear_paper);
}

// Moves single rings (with their seams) to positions at most kMoveReach away while that lowers
// cost_after; true if any did.
bool move_rings(const OrderingProblem& p, RingOrder& r) {
  const std::size_t n = r.order.size();
  std::vector<bool> drawn(p.candidate_count.size(), false);
  const auto mark_drawn_before = [&](std::size_t first) {
    std::fill(drawn.begin(), drawn.end(), false);
    for (std::size_t t = 0; t < first; ++t) drawn[r.order[t]] = true;
  };
  // after[t]: cost_after of the order's move t (order[t] -> order[t + 1]).
  std::vector<double> after(n - 1);
  const auto price_moves = [&](std::size_t first, std::size_t last) {
    mark_drawn_before(first);
    for (std::size_t t = first; t <= last; ++t) {
      drawn[r.order[t]] = true;
      after[t] = p.cost_after(r.order[t], r.seam[r.order[t]], r.order[t + 1], r.seam[r.order[t + 1]], drawn);
    }
  };
  price_moves(0, n - 2);
  std::vector<std::size_t> trial;  // the order's positions first .. last + 1 after the relocation
  bool improved_any = false;
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t m = k > kMoveReach ? k - kMoveReach : 0; m < std::min(n, k + kMoveReach + 1); ++m) {
      if (m == k) continue;
      // Moves whose pair or drawn-before set the relocation changes.
      const std::size_t first = std::min(k, m) > 0 ? std::min(k, m) - 1 : 0, last = std::min(std::max(k, m), n - 2);
      trial.assign(r.order.begin() + static_cast<std::ptrdiff_t>(first), r.order.begin() + static_cast<std::ptrdiff_t>(last) + 2);
      const std::size_t ring = trial[k - first];
      trial.erase(trial.begin() + static_cast<std::ptrdiff_t>(k - first));
      trial.insert(trial.begin() + static_cast<std::ptrdiff_t>(m - first), ring);
      double now = 0, bound = 0, moved = 0;
      for (std::size_t t = first; t <= last; ++t) now += after[t];
      for (std::size_t t = 0; t + 1 < trial.size(); ++t) bound += p.cost(trial[t], r.seam[trial[t]], trial[t + 1], r.seam[trial[t + 1]]);
      // cost bounds cost_after from below: a move that cannot gain is not priced.
      if (bound >= now - kMinGain + kLowerBoundSlack) continue;
      mark_drawn_before(first);
      for (std::size_t t = 0; t + 1 < trial.size(); ++t) {
        drawn[trial[t]] = true;
        moved += p.cost_after(trial[t], r.seam[trial[t]], trial[t + 1], r.seam[trial[t + 1]], drawn);
      }
      if (now - moved > kMinGain) {
        std::copy(trial.begin(), trial.end(), r.order.begin() + static_cast<std::ptrdiff_t>(first));
        price_moves(first, last);
        improved_any = true;
      }
    }
  }
  return improved_any;
}

// Seam programme and ring moves on cost_after until neither improves.
void refine_after_drawn(const OrderingProblem& p, RingOrder& r) {
  for (int round = 0; round < kMaxImproveRounds; ++round) {
    const std::vector<std::size_t> seams_before = r.seam;
    optimize_seams(p, r.order, r.seam, Cost::after_drawn);
    const bool moved = r.order.size() > 1 && move_rings(p, r);
    if (!moved && seams_before == r.seam) break;
  }
  r.cost = order_cost(p, r.order, r.seam);
}

RingOrder reversed(const OrderingProblem& p, RingOrder r) {
  std::reverse(r.order.begin(), r.order.end());
  optimize_seams(p, r.order, r.seam);  // an open path is now entered at its other end
  r.cost = order_cost(p, r.order, r.seam, Cost::clear_paper);
  return r;
}

// The orders' costs from cost_after, in the order of their clear-paper cost (a lower bound)
// until that exceeds the best found; the rest cannot be the best and get infinity.
void price_after_drawn(const OrderingProblem& p, std::vector<RingOrder>& orders, double best) {
  std::vector<std::size_t> by_bound(orders.size());
  for (std::size_t k = 0; k < orders.size(); ++k) by_bound[k] = k;
  std::stable_sort(by_bound.begin(), by_bound.end(),
                   [&](std::size_t a, std::size_t b) { return orders[a].cost < orders[b].cost; });
  std::vector<double> priced(orders.size(), kInf);
  for (std::size_t k : by_bound) {
    if (orders[k].cost > best + kLowerBoundSlack) break;
    priced[k] = order_cost(p, orders[k].order, orders[k].seam);
    best = std::min(best, priced[k]);
  }
  for (std::size_t k = 0; k < orders.size(); ++k) orders[k].cost = priced[k];
}

}  // namespace

RingOrder input_ring_order(const OrderingProblem& p) {
  RingOrder r;
  const std::size_t n = p.candidate_count.size();
  for (std::size_t i = 0; i < n; ++i) r.order.push_back(i);
  r.seam.assign(n, 0);
  r.cost = order_cost(p, r.order, r.seam);
  return r;
}

RingOrder optimize_ring_order(const OrderingProblem& p) {
  const RingOrder input = input_ring_order(p);
  const std::size_t n = input.order.size();
  if (n == 0) return input;
  const RingIndex rings(p);
  std::vector<std::vector<std::size_t>> near(n);
  for (std::size_t r = 0; r < n; ++r) near[r] = rings.nearest_to_ring(r, kNearRings);
  std::vector<RingOrder> found{input};
  improve(p, near, found.back());
  const std::size_t starts = std::min(n, kGreedyStarts);
  for (std::size_t s = 0; s < starts; ++s) {
    found.push_back(greedy_from(p, rings, s * n / starts));
    improve(p, near, found.back());
  }
  if (p.cost_after) {
    for (std::size_t k = 0, count = found.size(); k < count; ++k) found.push_back(reversed(p, found[k]));
    price_after_drawn(p, found, input.cost);
  }
  RingOrder best = input;
  for (const RingOrder& r : found)
    if (r.cost < best.cost - kMinGain) best = r;
  if (p.cost_after) {
    refine_after_drawn(p, best);
    if (!(best.cost < input.cost - kMinGain)) best = input;
  }
  return best;
}

}  // namespace scara::compiler
