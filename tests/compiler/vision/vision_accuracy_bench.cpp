// Accuracy benchmark of the vision stage: outline error in mm against the true geometry of
// synthetic photos at the paper's scale (~0.565 mm/px), both directions (outline -> truth
// and truth -> outline), for several imaging conditions and modes. Prints a table.
// First the part classes of shape_classes.hpp (stars with acute tips, gears, thin slots and
// spikes, fillets, rectangles, L-shapes) over seeds (each seed a rotation and a noise
// pattern), tilts and blur levels, per class and mode; then the two sample scenes.
// Then the real photo samples/photos/pca_test1.jpg (six nominally identical parts): no
// truth, so it prints the spread of area and perimeter across the six parts and the
// distance between the outlines of two threshold modes. The output is markdown
// (docs/vision-accuracy.md is this output).
//   vision_accuracy_bench [SEEDS [--classes [NAME]]]   (default 5 seeds per condition; --classes: the class
//   table only, NAME: only that class)
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "compiler/calibration/calibration.hpp"
#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"

using namespace scara;

namespace {

struct Condition {
  const char* name;
  double blur_sigma_px;
  double noise_sigma;
  double lighting_falloff;
  int jpeg_quality;
  bool colour;
};

struct Mode {
  const char* name;
  const char* threshold;
  compiler::OutlineMode outline;
  double simplify_mm;
};

// One row per class, condition and threshold mode: the worst case over the seeds and the
// rms over all of them, both directions.
void class_table(int seeds, const std::string& only) {
  const testing::Imaging conditions[] = {testing::kMildImaging, testing::kTiltedLensImaging, testing::kHardImaging};
  const char* modes[] = {"auto", "paper"};
  std::printf("## Part classes\n\n%d seeds per row (rotation 0.37 rad × seed); default threshold %s;"
              " o→t = outline to truth, t→o = truth to outline, mm\n\n",
              seeds, compiler::threshold_name(compiler::VisionOptions{}.threshold));
  std::printf("| class | condition | mode | o→t rms | o→t max | t→o rms | t→o max | worst seed | missed-feature reports |\n"
              "|---|---|---|---:|---:|---:|---:|---:|---:|\n");
  const auto names = testing::shape_classes(0);
  for (std::size_t c = 0; c < names.size(); ++c)
    for (const testing::Imaging& cond : conditions)
      for (const char* mode : modes) {
        if (!only.empty() && names[c].name != only) continue;
        double ot_rms2 = 0, ot_max = 0, to_rms2 = 0, to_max = 0;
        int worst_seed = 1;
        int runs = 0, reported = 0;
        std::string failure;
        for (int seed = 1; seed <= seeds; ++seed) {
          const testing::SyntheticScene scene = testing::class_scene(testing::shape_classes(0.37 * seed)[c].shapes, cond, seed);
          const compiler::VisionOptions options = *compiler::parse_threshold(mode, compiler::VisionOptions{});
          auto result = compiler::extract_outlines(testing::render(scene), testing::truth_calibration(scene), scene.lens,
                                                   options);
          if (!result) {
            failure = result.error().message;
            break;
          }
          const auto ot = geometry::boundary_distance(result->shapes_mm, scene.shapes_mm, 0.05);
          const auto to = geometry::boundary_distance(scene.shapes_mm, result->shapes_mm, 0.05);
          const auto& notes = result->report.checks;
          reported += std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
            return n.find("not followed by the outline") != std::string::npos;
          });
          ot_rms2 += ot.rms_mm * ot.rms_mm;
          to_rms2 += to.rms_mm * to.rms_mm;
          if (std::max(ot.max_mm, to.max_mm) > std::max(ot_max, to_max)) worst_seed = seed;
          ot_max = std::max(ot_max, ot.max_mm);
          to_max = std::max(to_max, to.max_mm);
          ++runs;
        }
        if (!failure.empty()) {
          std::printf("| %s | %s | %s | FAILED: %s | | | | | |\n", names[c].name.c_str(), cond.name, mode, failure.c_str());
          continue;
        }
        std::printf("| %s | %s | %s | %.3f | %.3f | %.3f | %.3f | %d | %d |\n", names[c].name.c_str(), cond.name, mode,
                    std::sqrt(ot_rms2 / runs), ot_max, std::sqrt(to_rms2 / runs), to_max, worst_seed, reported);
      }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  char* end = nullptr;
  const long seeds_arg = argc > 1 ? std::strtol(argv[1], &end, 10) : 5;
  const bool classes_only = argc > 2 && std::string(argv[2]) == "--classes";
  if ((argc > 1 && (*end != '\0' || seeds_arg < 1 || seeds_arg > 1000)) || (argc > 2 && !classes_only) || argc > 4) {
    std::fprintf(stderr, "usage: vision_accuracy_bench [SEEDS [--classes [NAME]]]   (SEEDS 1-1000)\n");
    return 64;
  }
  const int seeds = static_cast<int>(seeds_arg);
  const std::string only = classes_only && argc > 3 ? argv[3] : "";
  const auto known = testing::shape_classes(0);
  if (!only.empty() && std::none_of(known.begin(), known.end(), [&](const auto& k) { return k.name == only; })) {
    std::fprintf(stderr, "vision_accuracy_bench: no class named %s\n", only.c_str());
    return 64;
  }
  class_table(seeds, only);
  if (classes_only) return 0;
  const Condition conditions[] = {
      {"ideal (no blur, no noise)", 0.0, 0.0, 0.0, 0, false},
      {"blur 0.8 px", 0.8, 0.0, 0.0, 0, false},
      {"blur 0.8, noise 3, light -25%, JPEG 90, colour", 0.8, 3.0, 0.25, 90, true},
      {"blur 1.2, noise 5, light -40%, JPEG 75, colour", 1.2, 5.0, 0.40, 75, true},
  };
  const Mode modes[] = {
      {"paper HLS, sub-pixel, simplify 0.05", "paper", compiler::OutlineMode::kSubpixel, 0.05},
      {"auto, sub-pixel, simplify 0.05", "auto", compiler::OutlineMode::kSubpixel, 0.05},
      {"auto, sub-pixel, no simplify", "auto", compiler::OutlineMode::kSubpixel, 0.0},
      {"auto, pixel-centre trace (no refinement)", "auto", compiler::OutlineMode::kSubpixel, -1},
      {"auto, Harris corners", "auto", compiler::OutlineMode::kHarris, 0.05},
  };
  struct SceneDef {
    const char* name;
    std::vector<geometry::ShapeMm> shapes;
  };
  const SceneDef scenes[] = {{"part-with-hole", testing::part_with_hole_mm()},
                             {"several-objects", testing::several_objects_mm()}};
  std::printf("## The sample scenes\n\nscale: reference camera, %s; %d seeds per row; distances sampled every 0.05 mm\n\n",
              "about 0.565 mm/px with a 6 px keystone", seeds);
  std::printf("| scene | condition | mode | o→t rms | o→t max | t→o rms | t→o max |\n|---|---|---|---:|---:|---:|---:|\n");
  for (const SceneDef& scene_def : scenes) {
    for (const Condition& cond : conditions) {
      for (const Mode& mode : modes) {
        if (mode.outline == compiler::OutlineMode::kHarris && std::string(scene_def.name) != "part-with-hole") continue;
        double ot_rms2 = 0, ot_max = 0, to_rms2 = 0, to_max = 0;
        int runs = 0, reported = 0;
        std::string failure;
        for (int seed = 1; seed <= seeds; ++seed) {
          testing::SyntheticScene scene;
          scene.shapes_mm = scene_def.shapes;
          scene.mm_to_px = testing::reference_mm_to_px();
          scene.blur_sigma_px = cond.blur_sigma_px;
          scene.noise_sigma = cond.noise_sigma;
          scene.lighting_falloff = cond.lighting_falloff;
          scene.jpeg_quality = cond.jpeg_quality;
          scene.colour = cond.colour;
          scene.seed = static_cast<std::uint64_t>(seed);
          const cv::Mat photo = testing::render(scene);
          auto options = compiler::parse_threshold(mode.threshold, compiler::VisionOptions{});
          options->outline = mode.outline;
          options->simplify_tolerance_mm = mode.simplify_mm < 0 ? 0 : mode.simplify_mm;
          if (mode.simplify_mm < 0) options->refine_edges = false;
          auto result = compiler::extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, *options);
          if (!result) {
            failure = result.error().message;
            break;
          }
          const auto ot = geometry::boundary_distance(result->shapes_mm, scene.shapes_mm, 0.05);
          const auto to = geometry::boundary_distance(scene.shapes_mm, result->shapes_mm, 0.05);
          const auto& notes = result->report.checks;
          reported += std::any_of(notes.begin(), notes.end(), [](const std::string& n) {
            return n.find("not followed by the outline") != std::string::npos;
          });
          ot_rms2 += ot.rms_mm * ot.rms_mm;
          to_rms2 += to.rms_mm * to.rms_mm;
          ot_max = std::max(ot_max, ot.max_mm);
          to_max = std::max(to_max, to.max_mm);
          ++runs;
        }
        if (!failure.empty()) {
          std::printf("| %s | %s | %s | FAILED: %s | | | |\n", scene_def.name, cond.name, mode.name, failure.c_str());
          continue;
        }
        std::printf("| %s | %s | %s | %.3f | %.3f | %.3f | %.3f |\n", scene_def.name, cond.name, mode.name,
                    std::sqrt(ot_rms2 / runs), ot_max, std::sqrt(to_rms2 / runs), to_max);
      }
    }
  }
  // Real photo.
  const cv::Mat photo = cv::imread(std::string(SCARA_SAMPLES_DIR) + "/photos/pca_test1.jpg", cv::IMREAD_COLOR);
  auto calibration = compiler::load_calibration(std::string(SCARA_SAMPLES_DIR) + "/calib/pca_test1.yaml");
  if (photo.empty() || !calibration) {
    std::printf("pca_test1: sample missing\n");
    return 1;
  }
  auto outlines = [&](const char* threshold) {
    return compiler::extract_outlines(photo, *calibration, std::nullopt,
                                      *compiler::parse_threshold(threshold, compiler::VisionOptions{}));
  };
  auto a = outlines("auto");
  auto b = outlines("otsu");
  if (!a || !b) {
    std::printf("pca_test1: FAILED\n");
    return 1;
  }
  double sum = 0, sum2 = 0, psum = 0, psum2 = 0;
  for (const auto& shape : a->shapes_mm) {
    const double area = geometry::area_mm2(shape), perimeter = geometry::perimeter_mm(shape.outer);
    sum += area;
    sum2 += area * area;
    psum += perimeter;
    psum2 += perimeter * perimeter;
  }
  const double n = static_cast<double>(a->shapes_mm.size());
  const double mean = sum / n, pmean = psum / n;
  const double sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  const double psd = std::sqrt(std::max(0.0, psum2 / n - pmean * pmean));
  const auto ab = geometry::boundary_distance(a->shapes_mm, b->shapes_mm, 0.05);
  std::printf("\n## A real photo\n\n- pca_test1.jpg (real, 0.23 mm/px): %zu parts; area %.1f mm² ± %.1f (sd), perimeter %.2f mm ± %.2f;"
              " equivalent edge spread sd(area)/perimeter = %.3f mm\n",
              a->shapes_mm.size(), mean, sd, pmean, psd, sd / pmean);
  std::printf("- pca_test1.jpg: auto vs otsu outlines: rms %.3f mm, max %.3f mm\n", ab.rms_mm, ab.max_mm);
  return 0;
}
