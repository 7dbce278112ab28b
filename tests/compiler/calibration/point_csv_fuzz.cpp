// libFuzzer target for the calibration point CSV reader (build: tests/CMakeLists.txt).
// Property: never a crash or an exception; accepted points are finite and within the limits,
// and fitting them either fails with a reason or gives a finite calibration.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "compiler/calibration/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace scara::compiler;
  const auto pairs = parse_point_pairs_csv(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  if (!pairs) return 0;
  if (pairs->size() > static_cast<std::size_t>(kMaxPointPairs)) std::abort();
  for (const auto& p : *pairs)
    if (!std::isfinite(p.p_img_px.x_px + p.p_img_px.y_px + p.p_mm.x_mm + p.p_mm.y_mm)) std::abort();
  if (pairs->size() < 2 || pairs->size() > 50) return 0;  // fits are quadratic in the count
  const auto report = fit(*pairs, default_model(static_cast<int>(pairs->size())));
  if (!report) return 0;
  for (double h : report->calibration.px_to_mm)
    if (!std::isfinite(h)) std::abort();
  if (!std::isfinite(report->calibration.rms_mm)) std::abort();
  return 0;
}
