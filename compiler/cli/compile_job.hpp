#pragma once
// One scara-cc compilation: photo -> outlines -> toolpath -> program, as values. No file is
// written here (the caller writes atomically); the photo is the only file read.
#include <optional>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/planning/plan.hpp"
#include "compiler/vision/pipeline.hpp"
#include "robot/description.hpp"

namespace scara::compiler::cli {

enum class EmitStage { contours, toolpath, program };

//! Everything shared by the photos of one scara-cc run.
struct CompileSettings {
  robot::RobotDescription robot;
  Calibration calibration;
  std::optional<CameraModel> camera;
  ToneCurve tone;  //!< the photos' tone curve: --tone, else the camera file's, else sRGB
  VisionOptions vision;
  PlanOptions plan;
  EmitStage emit = EmitStage::program;
  std::vector<std::string> notes;  //!< --note lines for the program header
  bool want_svg_preview = false;
  bool want_png_preview = false;
};

//! Wall time of each stage, ms (for --timings; never written into an output).
struct StageTimings {
  double read_ms = 0;     //!< read and decode the photo
  double vision_ms = 0;   //!< threshold, outlines, calibration
  double plan_ms = 0;     //!< toolpath, trajectory, sampling, validation
  double write_ms = 0;    //!< JPROG text, read-back and re-check
  double preview_ms = 0;  //!< SVG / PNG previews
};

struct CompileOutcome {
  int exit_code = 0;            //!< base/exit_codes.hpp; 0 when output is set
  std::string error;            //!< one line saying what failed and where
  std::string output;           //!< the emitted bytes (program, toolpath CSV or contours CSV)
  std::string svg_preview;      //!< when asked for
  std::string png_preview;      //!< when asked for (PNG bytes)
  std::vector<std::string> notes;   //!< what the stages did, for stderr: nothing to act on
  std::vector<std::string> checks;  //!< what to look at in the preview before running, for stderr
  std::string plan_report;      //!< PlanReport::text when planning ran
  StageTimings timings;
};

//! Compiles one photo file. Deterministic: the same photo bytes and settings give the same
//! output bytes, whichever thread runs it.
CompileOutcome compile_photo(const std::string& photo_path, const CompileSettings& settings);

//! The program header options: camera, vision and planning options in a fixed order.
std::vector<std::pair<std::string, std::string>> header_options(const CompileSettings& settings);

}  // namespace scara::compiler::cli
