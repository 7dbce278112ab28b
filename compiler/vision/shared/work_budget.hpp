#pragma once
// The work one photo's model fits may do (internal), in model evaluations (one pixel's level
// under the thin-bar model; a fillet's cap counts as the evaluations it costs as much as), shared by the threads of its vision stage. A fit starts while any is
// left and takes what it did after, so the budget is exhausted exactly when the work the photo
// asks for exceeds it, whatever order the threads did it in.
#include <atomic>
#include <cstdint>

namespace scara::compiler::vision {

class WorkBudget {
 public:
  explicit WorkBudget(std::int64_t evaluations) : limit_(evaluations), left_(evaluations) {}
  WorkBudget(const WorkBudget&) = delete;
  WorkBudget& operator=(const WorkBudget&) = delete;

  //! Whether a fit may start.
  bool available() const { return left_.load(std::memory_order_relaxed) >= 0; }
  //! Takes what a fit did.
  void spend(std::int64_t evaluations) { left_.fetch_sub(evaluations, std::memory_order_relaxed); }
  //! Whether the fits asked for more than the budget (some were then not done).
  bool exhausted() const { return left_.load(std::memory_order_relaxed) < 0; }
  //! What the fits took.
  std::int64_t spent() const { return limit_ - left_.load(std::memory_order_relaxed); }

 private:
  std::int64_t limit_;
  std::atomic<std::int64_t> left_;
};

}  // namespace scara::compiler::vision
