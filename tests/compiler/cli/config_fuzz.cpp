// libFuzzer target for scara-cc's --config reader (build: tests/CMakeLists.txt). The input's
// first byte picks options given on the command line beside the file (none, or ones a config
// line may repeat or contradict: --threshold, --vision threshold=, --outline, an empty --feed);
// the rest is the config file; no photo is given on the command line.
// Property: whatever the file holds, scara-cc ends with a documented code, never 70 (a bug).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "compiler/cli/scara_cc.hpp"
#include "base/exit_codes.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/scara-config-fuzz-" + std::to_string(::getpid()) + ".cfg";
  static const std::vector<std::vector<const char*>> extras{
      {}, {"--threshold", "otsu"}, {"--vision", "threshold=auto"}, {"--outline", "subpixel"}, {"--feed="}};
  const std::size_t pick = size > 0 ? data[0] % extras.size() : 0;
  if (size > 0) {
    ++data;
    --size;
  }
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  std::vector<const char*> argv{"scara-cc", "--config", path.c_str()};
  argv.insert(argv.end(), extras[pick].begin(), extras[pick].end());
  std::ostringstream out, err;
  const int code = scara::compiler::cli::run_scara_cc(static_cast<int>(argv.size()), argv.data(), out, err);
  if (code == scara::kExitInternal || code == scara::kExitOk) std::abort();
  return 0;
}
