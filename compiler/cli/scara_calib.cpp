// scara-calib: fits the pixel -> mm plane calibration from measured point pairs, from marks the
// arm drew or a printed target, or the lens model from chessboard photos (see scara_calib.hpp).
#include "compiler/cli/scara_calib.hpp"

#include <glob.h>

#include <boost/program_options.hpp>

#include <cstdio>
#include <ostream>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/calibration/calibration.hpp"
#include "compiler/calibration/fit_report_text.hpp"
#include "compiler/cli/scara_calib_marks.hpp"
#include "compiler/cli/scara_calib_options.hpp"
#include "compiler/cli/scara_calib_target.hpp"
#include "formats/atomic_file.hpp"
#include "base/number_text.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"

namespace po = boost::program_options;
namespace scara::compiler {
namespace {

using scara::format_fixed;

std::string fixed(double v, int decimals) { return format_fixed(v, decimals); }

int write_output(std::ostream& err, const std::string& path, const std::string& text) {
  if (auto error = formats::write_file_atomically(path, text)) return calib_failure(err, kExitOutput, *error);
  return kExitOk;
}

//! Refuses an output that would overwrite one of the inputs.
bool collides(std::ostream& err, const std::vector<std::string>& inputs, const std::string& output) {
  const auto collision = formats::output_collision(inputs, {output});
  if (collision) err << "scara-calib: " << *collision << "\n";
  return collision.has_value();
}

std::vector<std::string> expand(const std::string& patterns) {
  std::vector<std::string> paths;
  std::istringstream in(patterns);
  std::string pattern;
  while (in >> pattern) {
    glob_t g{};
    if (::glob(pattern.c_str(), 0, nullptr, &g) == 0) {
      for (std::size_t i = 0; i < g.gl_pathc; ++i) paths.emplace_back(g.gl_pathv[i]);
    } else {
      paths.push_back(pattern);  // reported as unreadable by the calibration
    }
    ::globfree(&g);
  }
  return paths;
}

int run_points(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  std::vector<std::string> inputs{vm["points"].as<std::string>()};
  if (vm.count("camera")) inputs.push_back(vm["camera"].as<std::string>());
  if (collides(err, inputs, vm["output"].as<std::string>())) return kExitUsage;
  auto pairs = read_point_pairs_csv(vm["points"].as<std::string>());
  if (!pairs) return calib_failure(err, kExitBadInput, pairs.error());
  if (vm.count("camera")) {
    auto camera = load_camera(vm["camera"].as<std::string>());
    if (!camera) return calib_failure(err, kExitBadInput, camera.error());
    std::vector<PointPx> px;
    for (const auto& p : *pairs) px.push_back(p.p_img_px);
    const auto ideal = undistort(*camera, px);
    for (std::size_t i = 0; i < pairs->size(); ++i) (*pairs)[i].p_img_px = ideal[i];
  }
  PlaneModel model = default_model(static_cast<int>(pairs->size()));
  if (vm.count("model")) {
    const auto m = plane_model_from_string(vm["model"].as<std::string>());
    if (!m) return calib_failure(err, kExitUsage, "--model must be paper, affine or homography");
    model = *m;
  }
  auto report = fit(*pairs, model);
  if (!report) return calib_failure(err, kExitBadInput, report.error().message);
  out << fit_report_text(*report, *pairs);
  for (const auto& w : report->warnings) err << "scara-calib: warning: " << w << "\n";
  return write_output(err, vm["output"].as<std::string>(), calibration_yaml(report->calibration));
}

int run_chessboard(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  ChessboardSpec spec;
  const std::string pattern = vm["pattern"].as<std::string>();
  char x = 0;
  std::istringstream in(pattern);
  if (!(in >> spec.columns >> x >> spec.rows) || x != 'x' || !in.eof() || spec.columns < 2 || spec.rows < 2 ||
      spec.columns > kMaxChessboardSide || spec.rows > kMaxChessboardSide) {
    err << "scara-calib: --pattern must be COLUMNSxROWS of 2 to " << kMaxChessboardSide
              << " inner corners, e.g. 9x6\n";
    return kExitUsage;
  }
  if (!vm.count("square-mm")) return calib_failure(err, kExitUsage, "--chessboard needs --square-mm");
  spec.square_mm = vm["square-mm"].as<double>();
  if (!(spec.square_mm > 0 && spec.square_mm <= 1000))
    return calib_failure(err, kExitUsage, "--square-mm must be in (0, 1000]");
  const auto paths = expand(vm["chessboard"].as<std::string>());
  if (collides(err, paths, vm["output"].as<std::string>())) return kExitUsage;
  auto report = calibrate_chessboard(paths, spec);
  if (!report) return calib_failure(err, kExitBadInput, report.error());
  for (const auto& s : report->skipped_images) err << "scara-calib: warning: " << s << "\n";
  const CameraModel& m = report->camera;
  out << "camera from " << m.image_count << " views, " << m.image_width_px << "x" << m.image_height_px
            << " px: fx " << fixed(m.fx_px, 2) << " fy " << fixed(m.fy_px, 2) << " cx " << fixed(m.cx_px, 2) << " cy "
            << fixed(m.cy_px, 2) << "\nreprojection rms " << fixed(m.rms_px, 4) << " px\n"
            << report->tone_note << "\n";
  return write_output(err, vm["output"].as<std::string>(), camera_yaml(m));
}

}  // namespace

namespace cli {

int run_scara_calib(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  if (auto problem = unusable_argument(argc, argv)) {  // before every command: the parser would hang on it
    err << "scara-calib: " << *problem << "\n";
    return kExitUsage;
  }
  if (argc >= 2 && std::string(argv[1]) == "marks")
    return run_marks_command(argc - 1, argv + 1, out, err);
  if (argc >= 2 && std::string(argv[1]) == "target")
    return run_target_command(argc - 1, argv + 1, out, err);
  po::options_description options(
      "scara-calib: pixel -> mm calibration\n"
      "  scara-calib --points PAIRS.csv [--model paper|affine|homography] [--camera CAMERA.yaml] -o CALIB.yaml\n"
      "  scara-calib --chessboard 'IMAGES' --pattern 9x6 --square-mm S -o CAMERA.yaml\n"
      "  scara-calib marks --robot R.yaml [--grid 5x4] [--pitch-mm 25] [--center X,Y] [--mark-mm 12] -o MARKS.jprog\n"
      "  scara-calib --marks-photo PHOTO --marks MARKS.jprog [--camera CAMERA.yaml] [--model affine|homography]\n"
      "              [--calib OLD.yaml] -o CALIB.yaml\n"
      "  scara-calib --marks-photo PHOTO --marks MARKS.jprog --fit-arm --robot R.yaml --robot-out R2.yaml [--camera CAMERA.yaml]\n"
      "              -o CALIB.yaml\n"
      "  scara-calib target --pattern circles:7x5|chessboard:9x6 --pitch-mm 20 -o TARGET.svg\n"
      "  scara-calib --target PHOTO --pattern circles:7x5 --pitch-mm 20 --target-origin X,Y,ROT_DEG [--camera CAMERA.yaml]\n"
      "              [--model affine|homography] -o CALIB.yaml\n"
      "Options");
  options.add_options()("help,h", "show this help")(
      "points", po::value<std::string>(), "CSV of measured pairs, header px,py,x_mm,y_mm")(
      "model", po::value<std::string>(),
      "paper (x_mm = m*py + n, y_mm = k*px + l), affine or homography; default: homography with >= 6 points, "
      "affine with 3-5, paper with 2")("camera", po::value<std::string>(),
                                       "CAMERA.yaml: undistort the pixels before fitting")(
      "chessboard", po::value<std::string>(), "chessboard photos (glob patterns, space separated)")(
      "marks-photo", po::value<std::string>(), "photo of the marks drawn by a marks program")(
      "marks", po::value<std::string>(), "the marks program that drew them (its header lists the marks)")(
      "calib", po::value<std::string>(), "a rough calibration: match the marks by it instead of by the grid")(
      "fit-arm", "with --marks-photo of marks drawn --elbows both: fit the arm's link lengths and joint zeros with the mapping")(
      "robot", po::value<std::string>(), "--fit-arm: the description the marks were drawn with")(
      "robot-out", po::value<std::string>(), "--fit-arm: the fitted description (written atomically)")(
      "target", po::value<std::string>(), "photo of a printed target (scara-calib target) lying flat")(
      "pitch-mm", po::value<double>(), "the target's pitch, mm")(
      "target-origin", po::value<std::string>(), "X_MM,Y_MM,ROT_DEG: robot position of the target's point 0,0 and its +x angle")(
      "pattern", po::value<std::string>()->default_value("9x6"),
      "chessboard: inner corners COLUMNSxROWS; target: circles:CxR or chessboard:CxR")(
      "square-mm", po::value<double>(), "side of one chessboard square, mm")(
      "output,o", po::value<std::string>(), "output YAML (written atomically)");
  po::variables_map vm;
  if (auto done = parse_calib_command_line(out, err, argc, argv, options, vm,
                                           "\nExit codes: 0 ok, 2 usage, 3 bad input, degenerate fit or marks not matched, 4 no "
                                           "stroke in the marks photo, 7 output not written. scara-calib marks --help: the marks "
                                           "program.\n"))
    return *done;
  if (vm.count("points") + vm.count("chessboard") + vm.count("marks-photo") + vm.count("target") != 1) {
    err << "scara-calib: give exactly one of --points, --chessboard, --marks-photo or --target, or the command marks "
                 "or target (see --help)\n";
    return kExitUsage;
  }
  if (!vm.count("output")) return calib_failure(err, kExitUsage, "-o OUTPUT.yaml is required");
  if (vm["output"].as<std::string>().empty()) return calib_failure(err, kExitUsage, "-o: an empty file name");
  std::vector<std::string> inputs;
  for (const char* key : {"marks-photo", "marks", "target", "calib", "camera", "robot"})
    if (vm.count(key)) inputs.push_back(vm[key].as<std::string>());
  if (collides(err, inputs, vm["output"].as<std::string>())) return kExitUsage;
  if (vm.count("robot-out")) {
    inputs.push_back(vm["output"].as<std::string>());
    if (collides(err, inputs, vm["robot-out"].as<std::string>())) return kExitUsage;
  }
  if (vm.count("marks-photo")) return run_marks_photo(vm, out, err);
  if (vm.count("target")) return run_target_photo(vm, out, err);
  return vm.count("points") ? run_points(vm, out, err) : run_chessboard(vm, out, err);
}

}  // namespace cli
}  // namespace scara::compiler
