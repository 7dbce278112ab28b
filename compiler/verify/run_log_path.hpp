#pragma once
// scara-exec's run log (executor/README.md, --log) -> the tool path the servos reported.
//
// Each cycle reads one servo, in turn, so each joint has a reading every fourth cycle. Each
// joint is interpolated linearly in the log's time between its own readings (nothing is
// extrapolated: a cycle before a joint's first or after its last reading is left out); the
// tool point is FK of the interpolated joints. Pen down: the program's flag for the row's sample.
#include <string>
#include <string_view>
#include <vector>

#include "compiler/verify/path_error.hpp"
#include "robot/description.hpp"
#include "base/expected.hpp"
#include "robot/program.hpp"

namespace scara::compiler::verify {

struct LogFailure {
  enum class Kind {
    kMalformed,       //!< not a scara-exec log, or a malformed row
    kOtherProgram,    //!< the logged goals are not this program's
    kNothingMeasured, //!< no pen-down cycle with every joint read around it
  };
  Kind kind = Kind::kMalformed;
  std::string message;  //!< names the line
};

//! The measured pen-down path: one polyline per run of consecutive pen-down cycles.
struct LoggedPath {
  std::vector<PathMm> paths;
  std::size_t program_rows = 0;   //!< rows of the "program" phase
  std::size_t last_sample = 0;    //!< the last program sample the log reached
};

//! Parses the log text and checks every program row's goal ticks against the program's samples.
Expected<LoggedPath, LogFailure> logged_path(std::string_view csv_text, const std::string& source,
                                             const robot::RobotDescription& robot,
                                             const robot::SampledProgram& program);

}  // namespace scara::compiler::verify
