#include "compiler/verify/scara_verify.hpp"

#include <boost/program_options.hpp>
#include <ostream>

#include "compiler/calibration/calibration.hpp"
#include "compiler/verify/path_error.hpp"
#include "compiler/verify/run_log_path.hpp"
#include "compiler/verify/verify_report.hpp"
#include "compiler/vision/photo/photo_file.hpp"
#include "compiler/outline/strokes_mm.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "base/number_text.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"
#include "base/option_placeholders.hpp"

namespace scara::compiler::verify {

namespace po = boost::program_options;
using scara::concat;
using scara::format_fixed;

namespace {

constexpr const char* kUsage =
    "usage: scara-verify PROG.jprog --robot R.yaml --calib C.yaml --photo AFTER.jpg [--camera CAM.yaml] [outputs]\n"
    "       scara-verify PROG.jprog --robot R.yaml --log RUN.csv [outputs]\n"
    "outputs: [--csv ERR.csv] [--plot ERR.svg] [--summary SUMMARY.json] [--max-error-mm E] [--band-mm B]\n";

constexpr const char* kExitCodes =
    "exit codes: 0 measured (and within --max-error-mm); 2 usage; 3 unreadable or malformed input, or a\n"
    "calibration/camera for another image; 4 no stroke in the photo, or none near the program's path;\n"
    "6 the program is edited, for another robot, or the log is another program's; 7 an output could not be\n"
    "written; 8 the max error is over --max-error-mm.\n";

struct Usage {
  std::string message;
};

int fail(std::ostream& err, int code, const std::string& message) {
  err << "scara-verify: " << message << "\n";
  return code;
}

struct Outputs {
  std::string csv, plot, summary;
};

// Every point of the intended path must land in the photo; a calibration for another image
// size (or camera) puts it elsewhere.
std::optional<std::string> path_outside_photo(const std::vector<IntendedRing>& rings, const Calibration& calibration,
                                              const std::optional<CameraModel>& camera, int width, int height) {
  for (const IntendedRing& r : rings)
    for (const geometry::PointMm& p : r.path.points) {
      auto px = mm_to_px(calibration, p);
      if (px && camera) px = distort(*camera, {*px}).front();
      if (!px || px->x_px < -0.5 || px->y_px < -0.5 || px->x_px > width - 0.5 || px->y_px > height - 0.5)
        return concat("ring ", std::to_string(r.ring), " point (", format_fixed(p.x_mm, 2), ", ", format_fixed(p.y_mm, 2),
                      ") mm maps to ", px ? concat("(", format_fixed(px->x_px, 1), ", ", format_fixed(px->y_px, 1), ") px") : "no pixel",
                      ", outside the ", std::to_string(width), "x", std::to_string(height),
                      " photo: the photo does not show the whole drawing, or the calibration was made for another image size or camera");
    }
  return std::nullopt;
}

StrokeOptions stroke_options(const po::variables_map& vm) {
  StrokeOptions so;
  so.max_width_px = vm["stroke-max-width-px"].as<double>();
  so.min_contrast = vm["stroke-min-contrast"].as<double>();
  return so;
}

}  // namespace

int run_scara_verify(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  po::options_description o("options");
  o.add_options()
      ("help,h", "this help")
      ("program", po::value<std::string>(), "the program that ran (JPROG)")
      ("robot", po::value<std::string>(), "robot description YAML (required)")
      ("calib", po::value<std::string>(), "plane calibration CALIB.yaml of the camera that took the photo")
      ("camera", po::value<std::string>(), "lens model CAMERA.yaml (default: none)")
      ("photo", po::value<std::string>(), "photo of the drawing after the run")
      ("log", po::value<std::string>(), "scara-exec --log RUN.csv of the run")
      ("csv", po::value<std::string>(), "write ring,s_mm,x_mm,y_mm,error_mm per intended point")
      ("plot", po::value<std::string>(), "write ERR.svg: error against arc length per ring, path coloured by error")
      ("summary", po::value<std::string>(), "write SUMMARY.json")
      ("max-error-mm", po::value<double>(), "exit 8 when the max error is over E mm")
      ("band-mm", po::value<double>()->default_value(kDefaultBandMm), "tolerance band: a point is covered with ink within it, mm")
      ("stroke-max-width-px", po::value<double>()->default_value(6), "widest pen stroke in the photo, px")
      ("stroke-min-contrast", po::value<double>()->default_value(20), "least darkness of a stroke below its surroundings, grey levels");
  po::positional_options_description positional;
  positional.add("program", 1);
  po::variables_map vm;
  if (auto problem = unusable_argument(argc, argv)) {  // the option parser would hang on it
    err << "scara-verify: " << *problem << "\n";
    return kExitUsage;
  }
  try {
    po::store(po::command_line_parser(argc, argv).options(o).positional(positional).run(), vm);
    po::notify(vm);
    if (vm.count("help")) {
      out << kUsage << "\n" << o << "\n" << kExitCodes;
      return kExitOk;
    }
    if (!vm.count("program")) throw Usage{"no program given"};
    if (!vm.count("robot")) throw Usage{"--robot R.yaml is required"};
    if (vm.count("photo") == vm.count("log")) throw Usage{"give exactly one of --photo AFTER.jpg or --log RUN.csv"};
    if (vm.count("photo") && !vm.count("calib")) throw Usage{"--photo needs --calib C.yaml (pixels become millimetres only through it)"};
    if (vm.count("log") && (vm.count("calib") || vm.count("camera"))) throw Usage{"--log takes no --calib or --camera"};
    if (vm.count("max-error-mm") && !(vm["max-error-mm"].as<double>() >= 0)) throw Usage{"--max-error-mm must be >= 0"};
    if (const double band = vm["band-mm"].as<double>(); !(band >= 0.05 && band <= 20))
      throw Usage{"--band-mm must be from 0.05 to 20 mm"};
    if (auto problem = stroke_options_problem(stroke_options(vm)))
      throw Usage{concat("--stroke-max-width-px ", format_fixed(vm["stroke-max-width-px"].as<double>(), 2),
                         ", --stroke-min-contrast ", format_fixed(vm["stroke-min-contrast"].as<double>(), 2), ": ", *problem)};
    std::vector<std::string> inputs, outputs;
    for (const char* key : {"program", "robot", "calib", "camera", "photo", "log"})
      if (vm.count(key)) inputs.push_back(vm[key].as<std::string>());
    for (const char* key : {"csv", "plot", "summary"})
      if (vm.count(key)) outputs.push_back(vm[key].as<std::string>());
    if (auto collision = formats::output_collision(inputs, outputs)) throw Usage{*collision};
  } catch (const po::error& e) {
    err << "scara-verify: " << e.what() << "\n" << kUsage;
    return kExitUsage;
  } catch (const Usage& u) {
    err << "scara-verify: " << u.message << "\n" << kUsage;
    return kExitUsage;
  }

  const std::string program_path = vm["program"].as<std::string>();
  const auto program = formats::load_jprog(program_path);
  if (!program)
    return fail(err, program.error().kind == formats::JprogError::Kind::integrity ? kExitValidation : kExitBadInput,
                program.error().describe());
  const auto robot = robot::load_robot_description(vm["robot"].as<std::string>());
  if (!robot) return fail(err, kExitBadInput, robot.error().describe());
  if (program->header.robot_fingerprint != robot->fingerprint)
    return fail(err, kExitValidation, concat(program_path, ": made for robot '", program->header.robot_name,
                                             "' (another fingerprint), not for ", vm["robot"].as<std::string>()));
  const auto intended = intended_path(*robot, program->body);

  std::vector<PathMm> drawn;
  std::optional<PhotoBackdrop> backdrop;
  std::string source;
  if (vm.count("photo")) {
    source = "photo";
    const std::string calib_path = vm["calib"].as<std::string>();
    const auto calibration = load_calibration(calib_path);
    if (!calibration) return fail(err, kExitBadInput, calibration.error());
    std::optional<CameraModel> camera;
    if (vm.count("camera")) {
      auto c = load_camera(vm["camera"].as<std::string>());
      if (!c) return fail(err, kExitBadInput, c.error());
      camera = std::move(*c);
    }
    const std::string photo_path = vm["photo"].as<std::string>();
    const auto bytes = read_photo_bytes(photo_path);
    if (!bytes) return fail(err, kExitBadInput, bytes.error());
    auto decoded = decode_photo(*bytes, photo_path, true);
    if (!decoded) return fail(err, kExitBadInput, decoded.error());
    const cv::Mat photo = std::move(*decoded);
    if (camera && (camera->image_width_px != photo.cols || camera->image_height_px != photo.rows))
      return fail(err, kExitBadInput, concat(photo_path, ": the photo is ", std::to_string(photo.cols), "x",
                                             std::to_string(photo.rows), " px but the camera model was calibrated at ",
                                             std::to_string(camera->image_width_px), "x",
                                             std::to_string(camera->image_height_px)));
    if (auto problem = photo_size_problem(*calibration, photo.cols, photo.rows))
      return fail(err, kExitBadInput, concat(photo_path, ": ", *problem));
    if (auto outside = path_outside_photo(intended, *calibration, camera, photo.cols, photo.rows))
      return fail(err, kExitBadInput, concat(photo_path, ": ", *outside));
    auto strokes = find_strokes(photo, stroke_options(vm));
    if (!strokes) return fail(err, kExitNothingFound, concat(photo_path, ": ", strokes.error().message));
    for (StrokeMm& s : strokes_to_mm(strokes->strokes, *calibration, camera)) drawn.push_back({std::move(s.points), s.closed});
    backdrop = PhotoBackdrop{photo_path.ends_with(".png") ? "image/png" : "image/jpeg", *bytes, photo.cols, photo.rows,
                             [calibration = *calibration, camera](geometry::PointMm p) -> std::optional<geometry::PointMm> {
                               auto px = mm_to_px(calibration, p);
                               if (!px) return std::nullopt;
                               if (camera) px = distort(*camera, {*px}).front();
                               return geometry::PointMm{px->x_px, px->y_px};
                             }};
  } else {
    source = "log";
    const std::string log_path = vm["log"].as<std::string>();
    const auto text = formats::read_file(log_path);
    if (!text) return fail(err, kExitBadInput, concat(log_path, ": cannot read the log"));
    auto logged = logged_path(*text, log_path, *robot, program->body);
    if (!logged) {
      const auto kind = logged.error().kind;
      return fail(err, kind == LogFailure::Kind::kOtherProgram ? kExitValidation
                       : kind == LogFailure::Kind::kNothingMeasured ? kExitNothingFound : kExitBadInput,
                  logged.error().message);
    }
    drawn = std::move(logged->paths);
  }

  const double band_mm = vm["band-mm"].as<double>();
  const auto m = measure(intended, drawn, band_mm);
  if (!m) return fail(err, kExitValidation, concat(program_path, ": the program draws nothing (no pen-down sample)"));
  if (m->total.covered_wide_fraction < 0.1)
    return fail(err, kExitNothingFound,
                concat("the ", source, "'s paths do not overlap the program's path: only ", format_fixed(100 * m->total.covered_wide_fraction, 1),
                       " % of it has one within ", format_fixed(kWideBandFactor * band_mm, 1), " mm (another drawing",
                       source == "photo" ? ", or another calibration?)" : "?)"));

  const std::vector<std::pair<std::string, std::string>> outputs = {
      {vm.count("csv") ? vm["csv"].as<std::string>() : "", error_csv(*m)},
      {vm.count("summary") ? vm["summary"].as<std::string>() : "", summary_json(*m, source)},
      {vm.count("plot") ? vm["plot"].as<std::string>() : "", vm.count("plot") ? error_svg(*m, drawn, concat("scara-verify ", program_path), backdrop) : ""}};
  for (const auto& [path, text] : outputs)
    if (!path.empty())
      if (auto e = formats::write_file_atomically(path, text)) return fail(err, kExitOutput, *e);

  out << "measured " << m->total.points << " points over " << format_fixed(m->total.length_mm, 1) << " mm (" << source
      << "): " << figures_line(m->total, band_mm) << "\n";
  for (const RingFigures& r : m->rings)
    out << "  ring " << r.ring << ": " << r.figures.points << " points, rms " << format_fixed(r.figures.rms_mm, 3) << " mm, max "
        << format_fixed(r.figures.max_mm, 3) << " mm, covered " << format_fixed(100 * r.figures.covered_fraction, 1) << " % / "
        << format_fixed(100 * r.figures.covered_wide_fraction, 1) << " %, ink " << format_fixed(r.figures.ink_rms_mm, 3)
        << " mm rms\n";
  if (const auto note = verdict(*m)) out << *note << "\n";
  if (vm.count("max-error-mm") && m->total.max_mm > vm["max-error-mm"].as<double>())
    return fail(err, kExitOverTolerance, concat("max error ", format_fixed(m->total.max_mm, 3), " mm is over --max-error-mm ",
                                                format_fixed(vm["max-error-mm"].as<double>(), 3)));
  return kExitOk;
}

}  // namespace scara::compiler::verify
