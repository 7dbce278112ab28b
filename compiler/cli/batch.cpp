#include "compiler/cli/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <opencv2/core/utility.hpp>
#include <thread>

#include "compiler/cli/failure_exit_codes.hpp"
#include "base/number_text.hpp"
#include "base/out_of_memory.hpp"
#include "base/exit_codes.hpp"

namespace scara::compiler::cli {

std::vector<CompileOutcome> compile_all(const std::vector<std::string>& photo_paths, const CompileSettings& settings,
                                        unsigned jobs) {
  std::vector<CompileOutcome> outcomes(photo_paths.size());
  if (jobs == 0) jobs = std::max(1u, std::thread::hardware_concurrency());
  jobs = std::min<unsigned>(jobs, static_cast<unsigned>(std::max<std::size_t>(1, photo_paths.size())));
  // Parallel across photos, not inside one: OpenCV's own worker threads would oversubscribe the cores.
  if (jobs > 1) cv::setNumThreads(1);
  std::atomic<std::size_t> next{0};
  const auto worker = [&]() {
    for (std::size_t i = next++; i < photo_paths.size(); i = next++) {
      try {
        outcomes[i] = compile_photo(photo_paths[i], settings);
      } catch (const std::exception& e) {
        outcomes[i] = CompileOutcome{};
        if (auto what = scara::out_of_memory(e, opencv_out_of_memory)) {
          outcomes[i].exit_code = kExitBadInput;
          outcomes[i].error = scara::concat(photo_paths[i], ": out of memory (", *what,
                                              "): the photo or the options ask for more than this machine has");
        } else {
          outcomes[i].exit_code = kExitInternal;
          outcomes[i].error = scara::concat(photo_paths[i], ": internal error: ", e.what());
        }
      }
    }
  };
  std::vector<std::thread> threads;
  try {
    for (unsigned t = 1; t < jobs; ++t) threads.emplace_back(worker);
  } catch (const std::system_error&) {
    // No thread left to start (a process limit): the ones started, and this one, do every photo.
  }
  worker();
  for (auto& t : threads) t.join();
  return outcomes;
}

}  // namespace scara::compiler::cli
