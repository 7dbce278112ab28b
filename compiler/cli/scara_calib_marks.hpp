#pragma once
// scara-calib's two mark modes: `scara-calib marks ...` writes the marks program,
// `scara-calib --marks-photo ...` fits the calibration from a photo of the drawn marks.
#include <boost/program_options/variables_map.hpp>

#include <array>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"

namespace scara::compiler {

//! `scara-calib marks --robot R.yaml [--grid NXxNY] [--pitch-mm P] [--center X,Y] [--mark-mm M] -o MARKS.jprog`
//! (argv[0] is "marks"). Returns the exit code.
int run_marks_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

//! `--marks-photo PHOTO --marks MARKS.jprog [--camera CAM.yaml] [--model M] [--calib OLD.yaml] -o CALIB.yaml`.
int run_marks_photo(const boost::program_options::variables_map& vm, std::ostream& out, std::ostream& err);

//! What a photo tells about its points beside their pixels.
struct PhotoPoints {
  int width_px = 0;                //!< the photo's size, recorded in CALIB.yaml
  int height_px = 0;
  std::vector<double> sigma_px;    //!< per point, per axis; empty: no noise model, the fit is not judged
  double area_margin_mm = 0;       //!< the recorded area: the points' box grown by this (half the pitch)
};

//! The box of the points' mm grown by `margin_mm`: x0, y0, x1, y1.
std::array<double, 4> covered_area(const std::vector<PointPair>& pairs, double margin_mm);

//! Fits the pairs, prints the report (labels name them) and its judgement against the photo's
//! noise, writes CALIB.yaml. Returns the exit code.
int fit_report_and_write(std::ostream& out, std::ostream& err, const std::vector<PointPair>& pairs, const std::vector<std::string>& labels, PlaneModel model,
                         const PhotoPoints& photo, const std::string& output_path);

//! The model of --model, homography when not given; nothing for paper or a bad name.
std::optional<PlaneModel> photo_model(const boost::program_options::variables_map& vm);

}  // namespace scara::compiler
