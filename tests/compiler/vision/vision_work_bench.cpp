// The vision stage's work and time on the sample photos: the model fits' evaluations per pixel
// (against the budget a photo's size gives, pipeline.cpp) and the stage's time in-process,
// the fastest of RUNS, on one thread and on all (cv::getNumThreads()). Prints figures, asserts
// nothing. Whole-process times against the decode-threshold-trace floor:
// tests/compiler/cli/bench_scara_cc.sh. The table is markdown (docs/vision-speed.md).
//   vision_work_bench [RUNS]
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "compiler/calibration/calibration.hpp"
#include "compiler/vision/photo/photo_file.hpp"
#include "compiler/outline/outlines_mm.hpp"

namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

struct Sample {
  const char* photo;
  const char* calib;
  bool centerline;
};

constexpr Sample kSamplesToRun[] = {
    {"pca_test1.jpg", "pca_test1.yaml", false},        {"stuff.jpg", "pca_test1.yaml", false},
    {"smarties.png", "pca_test1.yaml", false},         {"several-objects.jpg", "reference-camera.yaml", false},
    {"part-with-hole.jpg", "reference-camera.yaml", false}, {"line-art.jpg", "reference-camera.yaml", true},
};

}  // namespace

int main(int argc, char** argv) {
  using namespace scara::compiler;
  const long runs = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 5;
  if (runs < 1 || runs > 1000) {
    std::fprintf(stderr, "usage: vision_work_bench [RUNS]   (RUNS 1-1000)\n");
    return 2;
  }
  const int all = cv::getNumThreads();
  std::printf("| photo | size | fit evaluations / px | 1 thread, ms | %d threads, ms |\n|---|---|---:|---:|---:|\n", all);
  for (const Sample& s : kSamplesToRun) {
    const auto loaded = load_photo(kSamples + "/photos/" + s.photo);
    const auto calibration = load_calibration(kSamples + "/calib/" + s.calib);
    if (!loaded || !calibration) {
      std::fprintf(stderr, "cannot read %s or %s\n", s.photo, s.calib);
      return 3;
    }
    const cv::Mat& photo = *loaded;
    VisionOptions options;
    if (s.centerline) options.outline = OutlineMode::kCenterline;
    long long evaluations = 0;
    double fastest[2] = {1e18, 1e18};
    for (int t = 0; t < 2; ++t) {
      cv::setNumThreads(t == 0 ? 1 : all);
      for (long r = 0; r < runs; ++r) {
        const auto start = std::chrono::steady_clock::now();
        const auto found = extract_outlines(photo, *calibration, std::nullopt, options);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (!found) {
          std::fprintf(stderr, "%s: %s\n", s.photo, found.error().message.c_str());
          return 4;
        }
        evaluations = found->report.fit_evaluations;
        fastest[t] = std::min(fastest[t], ms);
      }
    }
    cv::setNumThreads(all);
    const std::string size = std::to_string(photo.cols) + "x" + std::to_string(photo.rows);
    std::printf("| %s | %s | %.1f | %.0f | %.0f |\n", s.photo, size.c_str(),
                static_cast<double>(evaluations) / static_cast<double>(photo.total()), fastest[0], fastest[1]);
  }
  return 0;
}
