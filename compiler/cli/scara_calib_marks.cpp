#include "compiler/cli/scara_calib_marks.hpp"


#include <boost/program_options.hpp>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "compiler/calibration/fit_judgement.hpp"
#include "compiler/cli/scara_calib_arm.hpp"
#include "compiler/calibration/fit_report_text.hpp"
#include "compiler/calibration/marks_cover.hpp"
#include "compiler/calibration/marks_detect.hpp"
#include "compiler/calibration/marks_match.hpp"
#include "compiler/cli/marks_program.hpp"
#include "compiler/cli/scara_calib_options.hpp"
#include "compiler/vision/photo/photo_file.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "base/number_text.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "robot/program_check.hpp"

namespace po = boost::program_options;

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;

bool parse_grid(const std::string& text, MarkGrid& g) {
  std::istringstream in(text);
  char x = 0;
  return static_cast<bool>(in >> g.count_x >> x >> g.count_y) && x == 'x' && in.eof();
}

bool parse_point(const std::string& text, geometry::PointMm& p) {
  std::istringstream in(text);
  char comma = 0;
  return static_cast<bool>(in >> p.x_mm >> comma >> p.y_mm) && comma == ',' && in.eof();
}

// The photo --cover lays the grid in: the calibration, and the lens it was fitted through.
Expected<CoverView, std::string> cover_view(const po::variables_map& vm) {
  auto calibration = load_calibration(vm["cover"].as<std::string>());
  if (!calibration) return Unexpected(calibration.error());
  CoverView view{*calibration, std::nullopt};
  if (vm.count("camera")) {
    auto camera = load_camera(vm["camera"].as<std::string>());
    if (!camera) return Unexpected(camera.error());
    view.camera = *camera;
  }
  return view;
}

}  // namespace

int run_marks_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  const MarkGrid defaults;
  po::options_description options(
      "scara-calib marks: a program drawing a grid of crosses for calibration from a photo\n"
      "  scara-calib marks --robot R.yaml [--grid 5x4] [--pitch-mm 25] [--center 60,165] [--mark-mm 12]\n"
      "                    [--skip-unreachable] [--elbows one|both] -o MARKS.jprog\n"
      "  scara-calib marks --robot R.yaml --cover CALIB.yaml [--camera CAM.yaml] [--mark-mm 12] [--elbows one|both] -o MARKS.jprog\n"
      "Options");
  options.add_options()("help,h", "show this help")("robot", po::value<std::string>(), "robot description YAML")(
      "grid", po::value<std::string>()->default_value("5x4"), "marks along robot x by marks along robot y")(
      "pitch-mm", po::value<double>()->default_value(defaults.pitch_mm), "distance between neighbouring marks, mm")(
      "center", po::value<std::string>()->default_value("60,165"), "centre of the grid X_MM,Y_MM (robot base frame)")(
      "mark-mm", po::value<double>()->default_value(defaults.mark_mm),
      "+x arm of a cross, mm (+y arm 3/4, -x and -y arms 1/2 of it)")(
      "skip-unreachable", "leave out (and list) the marks the arm cannot reach instead of failing")(
      "cover", po::value<std::string>(),
      "lay about 24 marks over all the arm reaches in the photo of this calibration (grid, pitch and centre chosen, "
      "marks out of reach or out of the photo left out)")(
      "camera", po::value<std::string>(), "with --cover: the lens the calibration's photo was undistorted with")(
      "elbows", po::value<std::string>()->default_value("one"),
      "one: every mark as the planner chooses; both: a checkerboard of the two elbows, odd rows with the wrist turned "
      "(for --fit-arm)")(
      "output,o", po::value<std::string>(), "the marks program (JPROG, written atomically)");
  po::variables_map vm;
  if (auto done = parse_calib_command_line(out, err, 
          argc, argv, options, vm, "\nExit codes: 0 ok, 2 usage, 3 bad input, 5 a mark out of reach, 6 validation, 7 output not written.\n"))
    return *done;
  if (!vm.count("robot")) return calib_failure(err, kExitUsage, "marks: --robot R.yaml is required");
  if (!vm.count("output")) return calib_failure(err, kExitUsage, "marks: -o MARKS.jprog is required");
  MarkGrid grid;
  if (!parse_grid(vm["grid"].as<std::string>(), grid)) return calib_failure(err, kExitUsage, "--grid must be NXxNY, e.g. 5x4");
  if (!parse_point(vm["center"].as<std::string>(), grid.centre_mm)) return calib_failure(err, kExitUsage, "--center must be X_MM,Y_MM");
  grid.pitch_mm = vm["pitch-mm"].as<double>();
  grid.mark_mm = vm["mark-mm"].as<double>();
  const std::string elbows = vm["elbows"].as<std::string>();
  if (elbows != "one" && elbows != "both") return calib_failure(err, kExitUsage, "--elbows must be one or both");
  grid.both_elbows = elbows == "both";
  const bool cover = vm.count("cover") > 0;
  for (const char* chosen : {"grid", "pitch-mm", "center", "skip-unreachable"})
    if (cover && vm.count(chosen) && !vm[chosen].defaulted())
      return calib_failure(err, kExitUsage, concat("--cover chooses the grid and leaves out what the arm cannot reach: no --", chosen));
  if (!cover && vm.count("camera")) return calib_failure(err, kExitUsage, "marks: --camera goes with --cover");
  std::vector<std::string> inputs{vm["robot"].as<std::string>()};
  for (const char* input : {"cover", "camera"})
    if (vm.count(input)) inputs.push_back(vm[input].as<std::string>());
  if (auto collision = formats::output_collision(inputs, {vm["output"].as<std::string>()})) return calib_failure(err, kExitUsage, *collision);
  if (auto problem = grid_problem(grid)) return calib_failure(err, kExitUsage, *problem);
  auto robot = robot::load_robot_description(vm["robot"].as<std::string>());
  if (!robot) return calib_failure(err, kExitBadInput, robot.error().describe());
  std::vector<LeftOutMark> not_drawn;
  if (cover) {
    auto view = cover_view(vm);
    if (!view) return calib_failure(err, kExitBadInput, view.error());
    auto layout = cover_layout(*robot, *view, grid);
    if (!layout) return calib_failure(err, kExitBadInput, concat(vm["cover"].as<std::string>(), ": ", layout.error()));
    grid = layout->grid;
    not_drawn = std::move(layout->left_out);
    const auto& b = layout->reach_box_mm;
    out << "cover: the arm reaches x " << format_fixed(b[0], 0) << ".." << format_fixed(b[2], 0) << ", y " << format_fixed(b[1], 0) << ".."
        << format_fixed(b[3], 0) << " mm in the photo; a " << grid.count_x << "x" << grid.count_y << " grid at pitch "
        << format_fixed(grid.pitch_mm, 1) << " mm centred at " << format_fixed(grid.centre_mm.x_mm, 1) << ","
        << format_fixed(grid.centre_mm.y_mm, 1) << "\n";
  }
  auto made = marks_program(*robot, grid, cover || vm.count("skip-unreachable") > 0, marks_plan_options(), not_drawn);
  if (!made) return calib_failure(err, made.error().exit_code, made.error().message);
  auto text = formats::write_jprog(made->program);
  if (!text) return calib_failure(err, kExitInternal, text.error().describe());
  // What is checked is what the executor will read.
  const auto read_back = formats::read_jprog(*text, "<written program>");
  if (!read_back) return calib_failure(err, kExitInternal, read_back.error().describe());
  if (const auto violation = robot::check_program(*robot, read_back->body))
    return calib_failure(err, kExitValidation, concat("the written program fails validation: ", violation->describe()));
  if (auto problem = formats::write_file_atomically(vm["output"].as<std::string>(), *text)) return calib_failure(err, kExitOutput, *problem);
  for (const std::string& why : made->left_out) out << "left out: " << why << "\n";
  out << made->marks.marks.size() - made->left_out.size() << " marks, duration " << format_fixed(made->program.header.summary.duration_s, 1)
            << " s, quantization error max " << format_fixed(made->program.header.summary.quantization_error_max_mm, 3) << " mm\n";
  return kExitOk;
}

int run_marks_photo(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  if (!vm.count("marks")) return calib_failure(err, kExitUsage, "--marks-photo needs --marks MARKS.jprog");
  if (vm.count("fit-arm") && (!vm.count("robot") || !vm.count("robot-out")))
    return calib_failure(err, kExitUsage, "--fit-arm needs --robot R.yaml (the description the marks were drawn with) and --robot-out R2.yaml");
  if (!vm.count("fit-arm") && (vm.count("robot") || vm.count("robot-out")))
    return calib_failure(err, kExitUsage, "--robot and --robot-out go with --fit-arm");
  if (vm.count("fit-arm") && vm.count("model")) return calib_failure(err, kExitUsage, "--fit-arm fits a homography with the arm: no --model");
  auto program = formats::load_jprog(vm["marks"].as<std::string>());
  if (!program) return calib_failure(err, kExitBadInput, program.error().describe());
  auto marks = marks_from_options(program->header.options);
  if (!marks) return calib_failure(err, kExitBadInput, concat(vm["marks"].as<std::string>(), ": ", marks.error()));
  std::optional<CameraModel> camera;
  if (vm.count("camera")) {
    auto c = load_camera(vm["camera"].as<std::string>());
    if (!c) return calib_failure(err, kExitBadInput, c.error());
    camera = *c;
  }
  const auto model_given = photo_model(vm);
  if (!model_given) return calib_failure(err, kExitUsage, "--model must be affine or homography with a photo");
  const PlaneModel model = *model_given;
  const std::string photo_path = vm["marks-photo"].as<std::string>();
  auto loaded = load_photo(photo_path, true);
  if (!loaded) return calib_failure(err, kExitBadInput, loaded.error());
  const cv::Mat photo = std::move(*loaded);
  if (camera && (photo.cols != camera->image_width_px || photo.rows != camera->image_height_px))
    return calib_failure(err, kExitBadInput, concat(photo_path, ": the photo is ", std::to_string(photo.cols), "x", std::to_string(photo.rows),
                                      " px, the camera model is for ", std::to_string(camera->image_width_px), "x",
                                      std::to_string(camera->image_height_px)));
  auto finding = find_crosses(photo, camera);
  if (!finding) return calib_failure(err, kExitNothingFound, concat(photo_path, ": ", finding.error()));
  const auto at = [](PointPx p) { return concat("(", format_fixed(p.x_px, 1), ", ", format_fixed(p.y_px, 1), ") px"); };
  for (const RejectedBlot& r : finding->rejected) out << "left out: a blot at " << at(r.photo_px) << ": " << r.why << "\n";
  Expected<MarkMatch, std::string> match = Unexpected(std::string());
  if (vm.count("calib")) {
    auto prior = load_calibration(vm["calib"].as<std::string>());
    if (!prior) return calib_failure(err, kExitBadInput, prior.error());
    match = match_by_prior(finding->crosses, *marks, *prior);
  } else {
    match = match_by_grid(finding->crosses, *marks);
  }
  if (!match) return calib_failure(err, kExitBadInput, concat(photo_path, ": ", match.error()));
  for (const RejectedBlot& r : match->left_out) out << "left out: a cross at " << at(r.photo_px) << ": " << r.why << "\n";
  for (std::size_t k : match->missing)
    out << "missing: mark " << mark_name(marks->marks[k].i, marks->marks[k].j) << " was not found\n";
  const int needed = minimum_points(model) + 2;
  if (static_cast<int>(match->pairs.size()) < needed)
    return calib_failure(err, kExitBadInput, concat(photo_path, ": ", std::to_string(match->pairs.size()),
                                      " marks found, ", to_string(model), " needs at least ", std::to_string(needed),
                                      " (its minimum and two to check it)"));
  std::vector<PointPair> pairs;
  std::vector<std::string> labels;
  PhotoPoints points{photo.cols, photo.rows, {}, 0.5 * marks->grid.pitch_mm};
  for (auto [c, k] : match->pairs) {
    pairs.push_back({finding->crosses[c].centre_px, marks->marks[k].commanded_mm});
    labels.push_back(mark_name(marks->marks[k].i, marks->marks[k].j));
    points.sigma_px.push_back(finding->crosses[c].centre_sigma_px);
  }
  if (vm.count("fit-arm")) {
    std::vector<MatchedMark> matched;
    for (auto [c, k] : match->pairs) matched.push_back({finding->crosses[c].centre_px, &marks->marks[k]});
    return fit_arm_report_and_write(out, err, matched, *marks, program->header, points, vm["robot"].as<std::string>(), vm["robot-out"].as<std::string>(),
                                    concat("photo ", photo_path, ", marks program ", vm["marks"].as<std::string>()),
                                    vm["output"].as<std::string>());
  }
  return fit_report_and_write(out, err, pairs, labels, model, points, vm["output"].as<std::string>());
}

std::array<double, 4> covered_area(const std::vector<PointPair>& pairs, double margin_mm) {
  std::array<double, 4> a{pairs.front().p_mm.x_mm, pairs.front().p_mm.y_mm, pairs.front().p_mm.x_mm, pairs.front().p_mm.y_mm};
  for (const PointPair& p : pairs) {
    a[0] = std::min(a[0], p.p_mm.x_mm);
    a[1] = std::min(a[1], p.p_mm.y_mm);
    a[2] = std::max(a[2], p.p_mm.x_mm);
    a[3] = std::max(a[3], p.p_mm.y_mm);
  }
  return {a[0] - margin_mm, a[1] - margin_mm, a[2] + margin_mm, a[3] + margin_mm};
}

std::optional<PlaneModel> photo_model(const po::variables_map& vm) {
  if (!vm.count("model")) return PlaneModel::kHomography;
  const auto m = plane_model_from_string(vm["model"].as<std::string>());
  if (!m || *m == PlaneModel::kPaper) return std::nullopt;
  return m;
}

int fit_report_and_write(std::ostream& out, std::ostream& err, const std::vector<PointPair>& pairs, const std::vector<std::string>& labels, PlaneModel model,
                         const PhotoPoints& photo, const std::string& output_path) {
  auto report = fit(pairs, model);
  if (!report) return calib_failure(err, kExitBadInput, report.error().message);
  report->calibration.image_width_px = photo.width_px;
  report->calibration.image_height_px = photo.height_px;
  report->calibration.area_mm = covered_area(pairs, photo.area_margin_mm);
  out << fit_report_text(*report, pairs, labels);
  for (const auto& w : report->warnings) err << "scara-calib: warning: " << w << "\n";
  if (!photo.sigma_px.empty()) {
    std::vector<PointPx> pixels;
    for (const auto& p : pairs) pixels.push_back(p.p_img_px);
    const FitJudgement judgement =
        judge_fit(report->calibration.rms_mm, expected_rms_mm(report->calibration, pixels, photo.sigma_px, parameter_count(model)));
    out << judgement_line(judgement) << "\n";
    if (auto warning = judgement_warning(judgement, false)) err << "scara-calib: warning: " << *warning << "\n";
  }
  if (auto problem = formats::write_file_atomically(output_path, calibration_yaml(report->calibration)))
    return calib_failure(err, kExitOutput, *problem);
  return kExitOk;
}

}  // namespace scara::compiler
