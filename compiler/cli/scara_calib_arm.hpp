#pragma once
// scara-calib --marks-photo ... --fit-arm --robot R.yaml --robot-out R2.yaml: the camera's
// mapping and the arm's geometry from one photo of marks drawn with both elbows.
#include <ostream>
#include <string>
#include <vector>

#include "compiler/calibration/marks_layout.hpp"
#include "compiler/cli/scara_calib_marks.hpp"
#include "formats/program.hpp"

namespace scara::compiler {

//! One matched mark: its pixel (undistorted) and the mark it is.
struct MatchedMark {
  PointPx p_img_px;
  const Mark* mark = nullptr;
};

//! Fits, prints the report and the judgement, writes CALIB.yaml and the fitted description.
//! Returns the exit code.
int fit_arm_report_and_write(std::ostream& out, std::ostream& err, const std::vector<MatchedMark>& marks, const MarkSet& set, const formats::ProgramHeader& header,
                             const PhotoPoints& photo, const std::string& robot_path, const std::string& robot_out_path,
                             const std::string& provenance, const std::string& output_path);

}  // namespace scara::compiler
