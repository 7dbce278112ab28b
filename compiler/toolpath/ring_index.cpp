#include "compiler/toolpath/ring_index.hpp"

#include <algorithm>
#include <iterator>
#include <utility>

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

namespace scara::compiler {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using Point = bg::model::point<double, 2, bg::cs::cartesian>;
using Box = bg::model::box<Point>;
using Entry = std::pair<Box, std::size_t>;

Point point_of(const Place& p) { return Point{p.x, p.y}; }

// The box round every place ring r is entered or left.
Box ring_box(const OrderingProblem& p, std::size_t r) {
  Box box;
  bg::assign_inverse(box);
  for (const auto* places : {&p.entry_place[r], &p.exit_place[r]})
    for (const Place& q : *places) bg::expand(box, point_of(q));
  return box;
}

std::vector<std::size_t> sorted_rings(const std::vector<Entry>& found) {
  std::vector<std::size_t> out;
  for (const Entry& e : found) out.push_back(e.second);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

struct RingIndex::Tree {
  std::vector<Box> boxes;
  bgi::rtree<Entry, bgi::rstar<16>> rtree;
};

RingIndex::RingIndex(const OrderingProblem& problem)
    : problem_(problem), present_(problem.candidate_count.size(), true) {
  if (problem.entry_place.empty()) return;
  tree_ = std::make_unique<Tree>();
  std::vector<Entry> entries;
  for (std::size_t r = 0; r < present_.size(); ++r) {
    tree_->boxes.push_back(ring_box(problem, r));
    entries.emplace_back(tree_->boxes.back(), r);
  }
  tree_->rtree = bgi::rtree<Entry, bgi::rstar<16>>(entries.begin(), entries.end());
}

RingIndex::RingIndex(const RingIndex& other)
    : problem_(other.problem_), present_(other.present_),
      tree_(other.tree_ ? std::make_unique<Tree>(*other.tree_) : nullptr) {}

RingIndex::~RingIndex() = default;

void RingIndex::remove(std::size_t ring) {
  if (!present_[ring]) return;
  present_[ring] = false;
  if (tree_) tree_->rtree.remove(Entry{tree_->boxes[ring], ring});
}

std::vector<std::size_t> RingIndex::nearest_to_exit(std::size_t ring, std::size_t candidate, std::size_t count) const {
  if (!tree_) {
    std::vector<std::size_t> out;
    for (std::size_t r = 0; r < present_.size(); ++r)
      if (present_[r]) out.push_back(r);
    return out;
  }
  std::vector<Entry> found;
  tree_->rtree.query(bgi::nearest(point_of(problem_.exit_place[ring][candidate]), static_cast<unsigned>(count)),
                     std::back_inserter(found));
  return sorted_rings(found);
}

std::vector<std::size_t> RingIndex::nearest_to_ring(std::size_t ring, std::size_t count) const {
  std::vector<std::size_t> out;
  if (!tree_) {
    for (std::size_t r = 0; r < present_.size(); ++r)
      if (present_[r] && r != ring) out.push_back(r);
    return out;
  }
  std::vector<Entry> found;
  tree_->rtree.query(bgi::nearest(tree_->boxes[ring], static_cast<unsigned>(count)) &&
                         bgi::satisfies([ring](const Entry& e) { return e.second != ring; }),
                     std::back_inserter(found));
  return sorted_rings(found);
}

}  // namespace scara::compiler
