#pragma once
// scara-calib's printed-target modes: `scara-calib target ...` writes the printable SVG,
// `scara-calib --target PHOTO ...` fits the calibration from a photo of it lying at a known place.
#include <boost/program_options/variables_map.hpp>

#include <ostream>

namespace scara::compiler {

//! `scara-calib target --pattern circles:7x5|chessboard:9x6 --pitch-mm 20 -o TARGET.svg` (argv[0] is "target").
int run_target_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

//! `--target PHOTO --pattern KIND:CxR --pitch-mm P --target-origin X,Y,ROT_DEG [--camera] [--model] -o CALIB.yaml`.
int run_target_photo(const boost::program_options::variables_map& vm, std::ostream& out, std::ostream& err);

}  // namespace scara::compiler
