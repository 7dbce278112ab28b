#pragma once
// Which found cross is which mark: by the grid's topology (neighbours one pitch apart along the
// bars, the robot's +x and +y read from the arms' lengths) or by a rough prior calibration.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/marks_detect.hpp"
#include "compiler/calibration/marks_layout.hpp"
#include "base/expected.hpp"

namespace scara::compiler {

struct MarkMatch {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  //!< (index in crosses, index in marks), by mark
  std::vector<std::size_t> missing;                       //!< marks with no cross
  std::vector<RejectedBlot> left_out;                     //!< crosses that are no mark
};

//! By topology. Fails (the message says why) when the arms do not tell x from y, two crosses
//! claim one grid place, or the crosses span more or fewer grid places than the program drew.
Expected<MarkMatch, std::string> match_by_grid(const std::vector<FoundCross>& crosses, const MarkSet& marks);

//! By a prior calibration (px -> mm of the undistorted crossings): the nearest mark within a
//! third of the pitch. Fails when two crosses claim one mark.
Expected<MarkMatch, std::string> match_by_prior(const std::vector<FoundCross>& crosses, const MarkSet& marks,
                                                const Calibration& prior);

}  // namespace scara::compiler
