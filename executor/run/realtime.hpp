#pragma once
// Real-time scheduling for the streaming thread (and the simulator's): SCHED_FIFO while in
// scope, the previous policy restored after. Without the privilege it is a no-op that says so.
#include <cstdint>
#include <string>

namespace scara::executor {

//! CLOCK_MONOTONIC now, ns.
std::int64_t monotonic_ns();
//! Sleeps until an absolute CLOCK_MONOTONIC time in ns (resumes after a signal).
void sleep_until_ns(std::int64_t t_ns);

class RealtimeScope {
 public:
  //! priority 1..99 for SCHED_FIFO; 0 leaves the thread as it is.
  explicit RealtimeScope(int priority);
  ~RealtimeScope();
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;

  bool active() const { return active_; }
  //! Why it is not active (empty when it is, or when not asked).
  const std::string& note() const { return note_; }

 private:
  bool active_ = false;
  int old_policy_ = 0;
  int old_priority_ = 0;
  std::string note_;
};

}  // namespace scara::executor
