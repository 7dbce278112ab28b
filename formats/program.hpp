#pragma once
// A program as a file holds it: where it came from, how it was made, its summary, and the
// sampled joint-space body (robot/program.hpp).
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "robot/joints.hpp"
#include "robot/program.hpp"

namespace scara::formats {

struct ProgramSummary {
  double duration_s = 0;
  double drawn_length_mm = 0;
  double penup_length_mm = 0;
  double penup_time_s = 0;
  int lifts = 0;
  std::array<double, robot::kJointCount> peak_velocity_fraction{};      //!< of each joint's limit
  std::array<double, robot::kJointCount> peak_acceleration_fraction{};  //!< of each joint's limit
  double quantization_error_max_mm = 0;  //!< FK of the goal ticks against the intended point
  double quantization_error_rms_mm = 0;
  double reach_margin_mm = 0;            //!< smallest radial reach margin over the drawn path
};

struct ProgramHeader {
  std::string generator;                //!< e.g. "scara-cc 0.1.0"
  std::string photo_sha256;             //!< of the photo's bytes
  std::string robot_name;
  std::string robot_fingerprint;        //!< RobotDescription::fingerprint
  std::string calibration_model;        //!< paper, affine or homography
  std::string calibration_fingerprint;  //!< SHA-256 of the calibration's canonical form
  //! Every option that shaped the program, in a fixed order, values as canonical text.
  std::vector<std::pair<std::string, std::string>> options;
  std::vector<std::string> notes;       //!< free comment lines, e.g. how a golden file was made
  ProgramSummary summary;
};

struct Program {
  ProgramHeader header;
  robot::SampledProgram body;
};

}  // namespace scara::formats
