// Writes a synthetic after-photo of a program for trying scara-verify and for its benchmark:
//   scara-make-after-photo PROG.jprog R.yaml OUT_DIR [DX_MM DY_MM]
// OUT_DIR/after.jpg (1280x720, pen 0.8 mm, the drawing offset by DX, DY), calib.yaml, camera.yaml.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "compiler/calibration/calibration.hpp"
#include "after_photo.hpp"
#include "formats/atomic_file.hpp"
#include "formats/jprog.hpp"
#include "robot/description_yaml.hpp"
#include "base/exit_codes.hpp"

int main(int argc, char** argv) {
  using namespace scara;
  if (argc != 4 && argc != 6) {
    std::fprintf(stderr, "usage: scara-make-after-photo PROG.jprog R.yaml OUT_DIR [DX_MM DY_MM]\n");
    return kExitUsage;
  }
  const auto program = formats::load_jprog(argv[1]);
  const auto robot = robot::load_robot_description(argv[2]);
  if (!program || !robot) {
    std::fprintf(stderr, "scara-make-after-photo: cannot read the program or the robot\n");
    return kExitBadInput;
  }
  testing::Deviation d;
  if (argc == 6) d.dx_mm = std::atof(argv[4]), d.dy_mm = std::atof(argv[5]);
  const auto photo = testing::render_after_photo(testing::drawn_path(*robot, program->body, d), 0.8);
  const std::string dir = argv[3];
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", photo.image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  for (const auto& [name, text] : {std::pair<std::string, std::string>{"after.jpg", std::string(jpeg.begin(), jpeg.end())},
                                   {"calib.yaml", compiler::calibration_yaml(photo.calibration)},
                                   {"camera.yaml", compiler::camera_yaml(photo.camera)}})
    if (auto e = formats::write_file_atomically(dir + "/" + name, text)) {
      std::fprintf(stderr, "scara-make-after-photo: %s\n", e->c_str());
      return kExitOutput;
    }
  return kExitOk;
}
