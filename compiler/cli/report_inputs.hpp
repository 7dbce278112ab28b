#pragma once
// The CSV inputs of the review report, read strictly (a bad line is an error naming it):
// scara-exec's --log (executor/README.md) and scara-verify's error along the path.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "robot/joints.hpp"
#include "robot/program.hpp"

namespace scara::compiler::cli {

//! A decimal number with any count of decimals ("12", "-0.5", "3.250"), through the one strict
//! parser (formats/number_text); printf's "-0.0…" reads as 0.
std::optional<double> parse_decimal(std::string_view text);

struct CsvError {
  std::string source;
  int line = 0;  //!< 1-based; 0 when not tied to a line
  std::string message;
  //! "run.csv:12: expected 14 fields, found 13"
  std::string describe() const;
};

//! One cycle of scara-exec's log.
struct RunLogRow {
  int line = 0;       //!< in the file, for messages
  std::string phase;  //!< approach, program or lift
  std::int64_t sample = 0;
  double t_s = 0;
  double lateness_us = 0;
  std::array<std::int64_t, robot::kJointCount> goal_tick{};
  std::array<std::optional<std::int64_t>, robot::kJointCount> present_tick;  //!< the servo read that cycle
  std::optional<double> following_error;                                     //!< mm or deg, of the servo read
  std::int64_t bus_bytes = 0;
};

//! The header row scara-exec writes.
inline constexpr std::string_view kRunLogHeader =
    "phase,sample,t_s,lateness_us,goal_d1,goal_theta2,goal_theta3,goal_theta4,"
    "present_d1,present_theta2,present_theta3,present_theta4,following_error,bus_bytes";

Expected<std::vector<RunLogRow>, CsvError> parse_run_log(std::string_view text, const std::string& source);

//! The first "program" row whose sample is not the program's (index past its end, or other goal
//! ticks): the log is of another program.
std::optional<CsvError> check_log_against_program(const std::vector<RunLogRow>& rows,
                                                  const robot::SampledProgram& program, const std::string& source);

//! One point of scara-verify's measurement: where along the path, and how far off.
struct VerifyRow {
  std::int64_t ring = 0;
  double s_mm = 0;
  double x_mm = 0;
  double y_mm = 0;
  double error_mm = 0;
};

inline constexpr std::string_view kVerifyHeader = "ring,s_mm,x_mm,y_mm,error_mm";

Expected<std::vector<VerifyRow>, CsvError> parse_verify_csv(std::string_view text, const std::string& source);

}  // namespace scara::compiler::cli
