#pragma once
// The run's record: one CSV row per cycle, written and flushed as it happens so an abort loses
// nothing, and the summary (following error per joint and at the tool, lateness percentiles).
#include <array>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "executor/run/streamer.hpp"
#include "robot/description.hpp"

namespace scara::executor {

//! Percentiles by nearest rank of a set of values (µs).
struct LatenessStats {
  double p50_us = 0;
  double p99_us = 0;
  double max_us = 0;
};
LatenessStats lateness_stats(std::vector<double> values_us);

struct RunSummary {
  std::size_t cycles = 0;
  std::array<double, 4> max_following_error{};     //!< native units: mm for d1, rad otherwise
  std::array<double, 4> max_following_error_tool_mm{};  //!< tool-point displacement that error causes
  std::array<double, 4> following_error_limit{};    //!< the description's, native units
  std::array<std::size_t, 4> max_following_error_sample{};  //!< where each max was read
  std::array<bool, 4> max_following_error_pen_down{};
  LatenessStats lateness;
  std::size_t late_cycles = 0;                      //!< cycles that woke more than one period late
  std::size_t max_bus_bytes = 0;                    //!< per cycle
  double mean_bus_bytes = 0;
};

//! One line per joint and one for lateness, degrees for revolute joints; a joint whose max
//! following error is over half its limit says so, with the sample and the pen's state.
std::string format_summary(const RunSummary& summary);

//! One line: the host stalls and bus silences ridden through ("stalls: none" without any); then
//! a line for the catch-up holds and one for the resume ramps, if any.
std::string format_stalls(const StallStats& stalls);

//! The --log file. Opened before the bus, so an unwritable path is refused first, but emptied
//! only when the run starts: a refused run leaves an existing log as it was, and removes one it
//! created.
class RunLogFile {
 public:
  RunLogFile() = default;
  RunLogFile(const RunLogFile&) = delete;
  RunLogFile& operator=(const RunLogFile&) = delete;
  ~RunLogFile();
  //! Why path cannot be written, or nothing (then get() is the open file, not yet emptied).
  std::optional<std::string> open(const std::string& path);
  //! Empties a regular file: the rows start. Why not, or nothing.
  std::optional<std::string> start();
  std::FILE* get() const { return file_; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  bool created_ = false;
  bool started_ = false;
};

class RunLog : public CycleObserver {
 public:
  //! csv may be null (summary only). Writes the header row.
  RunLog(const robot::RobotDescription& robot, std::FILE* csv, double period_s);
  //! The phase written in the rows that follow: "approach", "program" or "lift".
  void set_phase(std::string phase) { phase_ = std::move(phase); }
  void on_cycle(const CycleRecord& record) override;
  //! Only the "program" phase counts towards lateness and following error.
  RunSummary summary() const;
  //! Why the CSV stopped being written (e.g. a full disk), if it did: "row 412: No space left on device".
  const std::optional<std::string>& write_failure() const { return write_failure_; }

 private:
  //! Checks the row just written; after a failure no more rows are written.
  void check_written(std::size_t row);

  const robot::RobotDescription& robot_;
  std::FILE* csv_;
  std::size_t rows_ = 0;
  std::string row_;  //!< the row being written, reused
  std::optional<std::string> write_failure_;
  double period_s_;
  std::string phase_ = "program";
  std::vector<double> lateness_us_;
  RunSummary summary_;
  double bus_bytes_total_ = 0;
};

//! A bar with sample count, elapsed and remaining time on a terminal; plain lines otherwise.
class ProgressDisplay : public CycleObserver {
 public:
  //! label names a cycle's step off a terminal: "sample 120/437 ...", "approach step 12/80 ...".
  ProgressDisplay(std::FILE* out, bool terminal, std::size_t first_sample, std::size_t sample_count, double period_s,
                  std::string label = "sample");
  void on_cycle(const CycleRecord& record) override;
  //! Ends the bar's line.
  void finish();

 private:
  std::FILE* out_;
  bool terminal_;
  std::size_t first_, count_;
  double period_s_;
  std::string label_;
  std::size_t cycles_ = 0;
  bool failed_ = false;  //!< a write to out_ failed: no more output
};

//! Passes every cycle to several observers.
class CycleFanout : public CycleObserver {
 public:
  void add(CycleObserver* o) { observers_.push_back(o); }
  void on_cycle(const CycleRecord& record) override {
    for (CycleObserver* o : observers_) o->on_cycle(record);
  }

 private:
  std::vector<CycleObserver*> observers_;
};

}  // namespace scara::executor
