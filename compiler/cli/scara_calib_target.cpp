#include "compiler/cli/scara_calib_target.hpp"


#include <boost/program_options.hpp>

#include <iostream>
#include <sstream>

#include "compiler/cli/scara_calib_marks.hpp"
#include "compiler/cli/scara_calib_options.hpp"
#include "compiler/calibration/target_detect.hpp"
#include "compiler/vision/photo/photo_file.hpp"
#include "formats/atomic_file.hpp"
#include "base/number_text.hpp"
#include "base/exit_codes.hpp"
#include "robot/units.hpp"

namespace po = boost::program_options;

namespace scara::compiler {
namespace {

constexpr const char* kPatternHelp = "--pattern must be circles:CxR or chessboard:CxR (inner corners), C and R 3..50 and different";

}  // namespace

int run_target_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  po::options_description options(
      "scara-calib target: a printable calibration target (SVG at true size)\n"
      "  scara-calib target --pattern circles:7x5|chessboard:9x6 --pitch-mm 20 -o TARGET.svg\nOptions");
  options.add_options()("help,h", "show this help")("pattern", po::value<std::string>()->default_value("circles:7x5"),
                                                    "circles:CxR or chessboard:CxR (inner corners)")(
      "pitch-mm", po::value<double>()->default_value(20), "distance between neighbouring points, mm")(
      "output,o", po::value<std::string>(), "the SVG (written atomically)");
  po::variables_map vm;
  if (auto done = parse_calib_command_line(out, err, argc, argv, options, vm, "\nExit codes: 0 ok, 2 usage, 7 output not written.\n"))
    return *done;
  if (!vm.count("output")) return calib_failure(err, kExitUsage, "target: -o TARGET.svg is required");
  const auto spec = parse_target_pattern(vm["pattern"].as<std::string>(), vm["pitch-mm"].as<double>());
  if (!spec) return calib_failure(err, kExitUsage, kPatternHelp);
  if (auto problem = formats::write_file_atomically(vm["output"].as<std::string>(), target_svg(*spec)))
    return calib_failure(err, kExitOutput, *problem);
  return kExitOk;
}

int run_target_photo(const po::variables_map& vm, std::ostream& out, std::ostream& err) {
  if (!vm.count("pitch-mm")) return calib_failure(err, kExitUsage, "--target needs --pitch-mm");
  const auto spec = parse_target_pattern(vm["pattern"].as<std::string>(), vm["pitch-mm"].as<double>());
  if (!spec) return calib_failure(err, kExitUsage, kPatternHelp);
  if (!vm.count("target-origin")) return calib_failure(err, kExitUsage, "--target needs --target-origin X_MM,Y_MM,ROT_DEG");
  TargetPlacement place;
  {
    std::istringstream in(vm["target-origin"].as<std::string>());
    char c1 = 0, c2 = 0;
    double rot_deg = 0;
    if (!(in >> place.origin_mm.x_mm >> c1 >> place.origin_mm.y_mm >> c2 >> rot_deg) || c1 != ',' || c2 != ',' || !in.eof())
      return calib_failure(err, kExitUsage, "--target-origin must be X_MM,Y_MM,ROT_DEG");
    place.rot_rad = robot::deg_to_rad(rot_deg);
  }
  const auto model = photo_model(vm);
  if (!model) return calib_failure(err, kExitUsage, "--model must be affine or homography with a photo");
  std::optional<CameraModel> camera;
  if (vm.count("camera")) {
    auto c = load_camera(vm["camera"].as<std::string>());
    if (!c) return calib_failure(err, kExitBadInput, c.error());
    camera = *c;
  }
  const std::string path = vm["target"].as<std::string>();
  auto loaded = load_photo(path, true);
  if (!loaded) return calib_failure(err, kExitBadInput, loaded.error());
  const cv::Mat photo = std::move(*loaded);
  auto points = find_target(photo, *spec, camera);
  if (!points) return calib_failure(err, kExitNothingFound, scara::concat(path, ": ", points.error()));
  std::vector<PointPair> pairs;
  std::vector<std::string> labels;
  for (const TargetPoint& p : *points) {
    pairs.push_back({p.p_img_px, target_point_mm(*spec, place, p.c, p.r)});
    labels.push_back(scara::concat(std::to_string(p.c), ",", std::to_string(p.r)));
  }
  return fit_report_and_write(out, err, pairs, labels, *model, PhotoPoints{photo.cols, photo.rows, {}, 0.5 * spec->pitch_mm}, vm["output"].as<std::string>());
}

}  // namespace scara::compiler
