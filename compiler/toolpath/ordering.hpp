#pragma once
// Order of closed rings and the seam of each, minimising the summed cost of the moves between
// them (an open path: the program starts at the first seam and ends at the last).
//
// Contract: every ring has >= 1 seam candidate; candidate 0 is the input seam. cost(a, i, b, j)
// is the cost of moving from ring a's candidate i to ring b's candidate j, >= 0; symmetric for
// closed rings. An open path is left at the end opposite its candidate, which makes the cost
// asymmetric: 2-opt's gain is then an estimate, the seam programme and the comparison of
// orders stay exact.
// A move's cost may also depend on the rings drawn before it (cost_after; a pen-up move rises
// higher over a drawn ring): then orders are compared by it, and cost is its lower bound (the
// cost over clear paper).
// optimize_ring_order never returns a cost above input_ring_order's.
// Method: nearest-neighbour construction from several start rings, then alternating 2-opt on
// the order (segment reversal) and an exact dynamic programme over the seams of a fixed order
// (closed rings are left and entered at the same seam), until neither improves, all on cost.
// With cost_after: the best of those orders and their reversals by cost_after, then the seam
// programme on cost_after (still exact: a fixed order fixes what is drawn before each move)
// alternating with moving single rings to nearby positions, until neither improves. cost_after
// is asked only where cost, its lower bound, leaves the choice open (it may be expensive).
// Where the problem gives each candidate a place in a plane (entry_place, exit_place: costs
// grow with the distance between places), the construction and 2-opt look only at the rings
// nearest (kNearRings of them, by the boxes round their places), so their work no longer
// grows as N²; with at most kNearRings + 1 rings, or without places, at all of them (so
// with the same result).
// (Lin 1965 for 2-opt, Or 1976 for moving single rings; the seam programme is a shortest path
// through a layered graph.)
#include <cstddef>
#include <functional>
#include <vector>

namespace scara::compiler {

//! A seam candidate's place for finding near rings, in any unit the same for both axes.
struct Place {
  double x = 0;
  double y = 0;
};

//! With candidate places, the rings the construction and 2-opt look at from each ring.
inline constexpr std::size_t kNearRings = 16;

struct OrderingProblem {
  std::vector<std::size_t> candidate_count;  //!< seam candidates per ring
  std::function<double(std::size_t ring_a, std::size_t cand_a, std::size_t ring_b, std::size_t cand_b)> cost;
  //! Optional: the cost of the same move when drawn[r] marks the rings drawn before it (ring_a
  //! among them); >= cost.
  std::function<double(std::size_t ring_a, std::size_t cand_a, std::size_t ring_b, std::size_t cand_b,
                       const std::vector<bool>& drawn)>
      cost_after;
  //! Optional (both or neither): where each ring is entered and left per candidate.
  std::vector<std::vector<Place>> entry_place;
  std::vector<std::vector<Place>> exit_place;
};

struct RingOrder {
  std::vector<std::size_t> order;  //!< ring indices in drawing order
  std::vector<std::size_t> seam;   //!< chosen candidate per ring (indexed by ring, not by order)
  double cost = 0;                 //!< summed cost of the moves between consecutive rings (cost_after if given)
};

//! The input order with candidate 0 everywhere.
RingOrder input_ring_order(const OrderingProblem& problem);

//! The method above; the better of its order and the input order.
RingOrder optimize_ring_order(const OrderingProblem& problem);

}  // namespace scara::compiler
