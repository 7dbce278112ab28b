// libFuzzer target for the camera model reader (build: tests/CMakeLists.txt).
// Property: never a crash or an exception; an accepted model is written and read back with the
// same fingerprint, and undistorting its principal point gives a finite pixel.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "compiler/calibration/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scara::compiler;
  const auto m = parse_camera_yaml(std::string(reinterpret_cast<const char*>(data), size));
  if (!m) return 0;
  const auto back = parse_camera_yaml(camera_yaml(*m));
  if (!back || fingerprint(*back) != fingerprint(*m)) std::abort();
  const auto centre = undistort(*m, {{m->cx_px, m->cy_px}});
  if (centre.size() != 1 || !std::isfinite(centre[0].x_px) || !std::isfinite(centre[0].y_px)) std::abort();
  return 0;
}
