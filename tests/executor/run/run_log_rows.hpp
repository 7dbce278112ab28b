#pragma once
// The run log's rows as the pty tests read them back, and what every run's rows must show.
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "formats/program.hpp"
#include "robot/joints.hpp"

namespace scara::executor::testing {

struct LogRow {
  std::string phase;
  std::size_t sample = 0;
  double lateness_us = 0;
  std::array<std::string, robot::kJointCount> goal, present;
  double following_error = 0;
};

inline std::vector<LogRow> read_log(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("phase,sample,t_s,lateness_us", 0), 0u) << path << ": " << line;
  std::vector<LogRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (line.ends_with(',')) f.emplace_back();
    LogRow r;
    r.phase = f.at(0);
    r.sample = std::stoul(f.at(1));
    r.lateness_us = std::stod(f.at(3));
    for (std::size_t k = 0; k < robot::kJointCount; ++k) {
      r.goal[k] = f.at(4 + k);
      r.present[k] = f.at(8 + k);
    }
    r.following_error = f.at(12).empty() ? 0 : std::stod(f.at(12));
    rows.push_back(r);
  }
  return rows;
}

// The timeline never ran faster than planned: the program's rows go through the samples in
// order from the first, each sent once or more, none skipped, each row's goals its sample's own.
// The last sample sent, none when no program row was logged.
inline std::optional<std::size_t> samples_in_order(const formats::Program& program, const std::vector<LogRow>& rows) {
  std::optional<std::size_t> last;
  for (const LogRow& r : rows) {
    if (r.phase != "program") continue;
    if (r.sample >= program.body.samples.size()) {
      ADD_FAILURE() << "sample " << r.sample << " is not in the program";
      return last;
    }
    EXPECT_TRUE(last ? r.sample == *last || r.sample == *last + 1 : r.sample == 0) << "sample " << r.sample << " after " << (last ? std::to_string(*last) : "none");
    for (std::size_t k = 0; k < robot::kJointCount; ++k)
      EXPECT_EQ(r.goal[k], std::to_string(program.body.samples[r.sample].goal_tick[k])) << "sample " << r.sample;
    last = r.sample;
  }
  return last;
}

// The same for a run that went to the end: its last row is the program's last sample.
inline void expect_samples_in_order(const formats::Program& program, const std::vector<LogRow>& rows) {
  EXPECT_EQ(samples_in_order(program, rows), program.body.samples.size() - 1);
}

}  // namespace scara::executor::testing
