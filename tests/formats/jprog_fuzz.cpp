// libFuzzer target for the JPROG reader (clang only):
//   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSCARA_BUILD_COMPILER=OFF
//   ninja -C build-fuzz jprog_fuzz && build-fuzz/tests/formats/jprog_fuzz -max_total_time=60
// Property: the reader never crashes, and any text it accepts is canonical: written back it
// gives the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "formats/jprog.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto program = scara::formats::read_jprog(text);
  if (!program) return 0;
  const auto written = scara::formats::write_jprog(*program);
  if (!written || *written != text) std::abort();
  return 0;
}
