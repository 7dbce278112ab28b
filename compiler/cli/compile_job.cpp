#include "compiler/cli/compile_job.hpp"

#include <chrono>

#include "compiler/cli/failure_exit_codes.hpp"
#include "compiler/cli/preview.hpp"
#include "compiler/generator.hpp"
#include "compiler/planning/plan_report_text.hpp"
#include "compiler/toolpath/toolpath_csv.hpp"
#include "compiler/vision/photo/photo_file.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "compiler/outline/rings_csv.hpp"
#include "formats/jprog.hpp"
#include "base/number_text.hpp"
#include "base/exit_codes.hpp"
#include "robot/program_check.hpp"
#include "base/sha256.hpp"

namespace scara::compiler::cli {

using scara::concat;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

CompileOutcome failed(CompileOutcome outcome, int code, std::string message) {
  outcome.exit_code = code;
  outcome.error = std::move(message);
  outcome.output.clear();
  outcome.svg_preview.clear();
  outcome.png_preview.clear();
  return outcome;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> header_options(const CompileSettings& settings) {
  std::vector<std::pair<std::string, std::string>> options;
  options.push_back({"camera_fingerprint", settings.camera ? fingerprint(*settings.camera) : "none"});
  options.push_back({"tone", tone_text(settings.tone)});
  for (const auto& [key, value] : vision_options_text(settings.vision)) options.push_back({concat("vision.", key), value});
  for (const auto& [key, value] : canonical_plan_options(settings.plan, settings.robot))
    options.push_back({concat("plan.", key), value});
  return options;
}

CompileOutcome compile_photo(const std::string& photo_path, const CompileSettings& settings) {
  CompileOutcome outcome;
  auto start = Clock::now();
  const auto bytes = read_photo_bytes(photo_path);
  if (!bytes) return failed(std::move(outcome), kExitBadInput, bytes.error());
  auto decoded = decode_photo(*bytes, photo_path);
  if (!decoded) return failed(std::move(outcome), kExitBadInput, decoded.error());
  const cv::Mat photo = std::move(*decoded);
  if (const auto orientation = exif_orientation(*bytes); orientation && *orientation != 1)
    outcome.checks.push_back(concat("EXIF orientation ", std::to_string(*orientation),
                                      " ignored: the calibration maps the sensor's pixels, as stored"));
  outcome.timings.read_ms = ms_since(start);

  start = Clock::now();
  auto contours = extract_outlines(linear_photo(photo, settings.tone), settings.calibration, settings.camera, settings.vision);
  outcome.timings.vision_ms = ms_since(start);
  if (!contours)
    return failed(std::move(outcome), exit_code(contours.error()), concat(photo_path, ": ", contours.error().describe()));
  outcome.notes = contours->report.notes;
  outcome.checks.insert(outcome.checks.end(), contours->report.checks.begin(), contours->report.checks.end());

  PreviewInput preview{&photo, bytes->size() < 64 * 1024 * 1024 ? &*bytes : nullptr, &*contours, nullptr, &settings.robot};
  const auto make_previews = [&]() {
    const auto t = Clock::now();
    if (settings.want_svg_preview) outcome.svg_preview = preview_svg(preview);
    if (settings.want_png_preview) outcome.png_preview = preview_png(preview);
    outcome.timings.preview_ms = ms_since(t);
  };
  if (settings.emit == EmitStage::contours) {
    if (!contours->open_paths_mm.empty())
      return failed(std::move(outcome), kExitUsage,
                    concat(photo_path, ": --emit contours writes closed rings only, and the centerline mode found ",
                           std::to_string(contours->open_paths_mm.size()),
                           " open strokes; use --emit toolpath"));
    outcome.output = rings_csv(contours->shapes_mm);
    make_previews();
    return outcome;
  }

  start = Clock::now();
  auto plan = plan_program(settings.robot, contours->shapes_mm, contours->open_paths_mm, settings.plan);
  outcome.timings.plan_ms = ms_since(start);
  if (!plan) return failed(std::move(outcome), exit_code(plan.error()), concat(photo_path, ": ", plan.error().describe()));
  outcome.plan_report = plan_report_text(*plan, settings.plan);
  preview.toolpath = &plan->toolpath;
  if (settings.emit == EmitStage::toolpath) {
    outcome.output = toolpath_csv(plan->toolpath);
    make_previews();
    return outcome;
  }

  start = Clock::now();
  formats::Program program;
  auto& h = program.header;
  h.generator = generator_name();
  h.photo_sha256 = sha256_hex(*bytes);
  h.robot_name = settings.robot.name;
  h.robot_fingerprint = settings.robot.fingerprint;
  h.calibration_model = to_string(settings.calibration.model);
  h.calibration_fingerprint = fingerprint(settings.calibration);
  h.options = header_options(settings);
  h.notes = settings.notes;
  h.summary = plan->summary;
  program.body = std::move(plan->program);
  auto text = formats::write_jprog(program);
  if (!text) return failed(std::move(outcome), kExitInternal, concat(photo_path, ": ", text.error().message));
  // What is checked is what the executor will read: the program parsed back from its text.
  const auto read_back = formats::read_jprog(*text, "<written program>");
  if (!read_back) return failed(std::move(outcome), kExitInternal, read_back.error().describe());
  if (const auto violation = robot::check_program(settings.robot, read_back->body))
    return failed(std::move(outcome), kExitValidation, concat(photo_path, ": the written program fails validation: ", violation->describe()));
  outcome.output = std::move(*text);
  outcome.timings.write_ms = ms_since(start);
  make_previews();
  return outcome;
}

}  // namespace scara::compiler::cli
