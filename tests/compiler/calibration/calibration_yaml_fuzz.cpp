// libFuzzer target for the plane calibration reader (build: tests/CMakeLists.txt).
// Property: never a crash or an exception; an accepted calibration is written and read back
// with the same fingerprint.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "compiler/calibration/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scara::compiler;
  const auto c = parse_calibration_yaml(std::string(reinterpret_cast<const char*>(data), size));
  if (!c) return 0;
  const auto back = parse_calibration_yaml(calibration_yaml(*c));
  if (!back || fingerprint(*back) != fingerprint(*c)) std::abort();
  return 0;
}
