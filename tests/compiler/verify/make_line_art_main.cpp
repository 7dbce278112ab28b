// Writes the line-art sample photo for the centerline compile mode:
//   scara-make-line-art SAMPLES_DIR   ->  SAMPLES_DIR/photos/line-art.jpg (1280x720, JPEG quality 92)
// Pen strokes 0.8 mm wide seen by the reference camera (samples/calib/reference-camera.yaml): a
// wave, a crossing, a tee, a circle and a zigzag, blurred in linear light and encoded as sRGB.
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <string>

#include "after_photo.hpp"
#include "base/exit_codes.hpp"

int main(int argc, char** argv) {
  using namespace scara::testing;
  if (argc != 2) {
    std::fprintf(stderr, "usage: scara-make-line-art SAMPLES_DIR\n");
    return scara::kExitUsage;
  }
  SyntheticScene scene = line_art_scene();
  scene.tone = scara::compiler::ToneCurve{};  // sRGB, as a webcam encodes
  const std::string path = std::string(argv[1]) + "/photos/line-art.jpg";
  if (!cv::imwrite(path, render(scene), {cv::IMWRITE_JPEG_QUALITY, 92})) {
    std::fprintf(stderr, "scara-make-line-art: cannot write %s\n", path.c_str());
    return scara::kExitOutput;
  }
  return scara::kExitOk;
}
