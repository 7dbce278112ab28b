#pragma once
// Which rings of an ordering problem lie near a ring, or near where a ring is left: the boxes
// round each ring's seam candidates in an R-tree (Boost.Geometry), nearest by box distance.
// Without candidate positions every ring is near every other (the ordering then looks at all).
#include <cstddef>
#include <memory>
#include <vector>

#include "compiler/toolpath/ordering.hpp"

namespace scara::compiler {

class RingIndex {
 public:
  //! Every ring of `problem`.
  explicit RingIndex(const OrderingProblem& problem);
  RingIndex(const RingIndex& other);
  RingIndex& operator=(const RingIndex&) = delete;
  ~RingIndex();

  //! Takes `ring` out of the index.
  void remove(std::size_t ring);
  //! Up to `count` rings of the index nearest where ring `ring` is left at candidate `candidate`
  //! (every ring of the index without positions), by ascending index.
  std::vector<std::size_t> nearest_to_exit(std::size_t ring, std::size_t candidate, std::size_t count) const;
  //! Up to `count` rings of the index nearest ring `ring`'s box, `ring` left out, by ascending index.
  std::vector<std::size_t> nearest_to_ring(std::size_t ring, std::size_t count) const;

 private:
  struct Tree;
  const OrderingProblem& problem_;
  std::vector<bool> present_;
  std::unique_ptr<Tree> tree_;  // none without positions
};

}  // namespace scara::compiler
