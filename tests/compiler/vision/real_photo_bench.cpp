// Real photos and the tone curve, figures for docs/vision-accuracy.md:
// 1. samples/real-photos (printed dots and markers on desks, with clutter at the border), default
//    options: per photo and per set, the features found of the truth (centres.json) and the kept
//    rings that match no feature; a photo "exits 0 with a wrong result" when the stage succeeds
//    with under 95 % of its features.
// 2. Synthetic photos blurred in linear light and encoded with gamma 2.2 (as a webcam does):
//    the outline's mean offset (area difference over perimeter, + outward) and the largest
//    truth -> outline distance, read with the photo's tone (gamma 2.2) and, for comparison, as
//    if it were linear; linear photos read with --tone linear.
// 3. Printed squares of known size (12.70 mm, as Zhang's target) through gamma 2.2: side length
//    from the outline's area.
//   real_photo_bench [SEEDS]   (default 5 seeds per synthetic row)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "compiler/outline/outlines_mm.hpp"
#include "geometry/ring_ops.hpp"
#include "real_photos.hpp"
#include "synthetic_photo.hpp"

using namespace scara;

namespace {

const std::string kSamples = SCARA_SAMPLES_DIR;

void real_photo_table() {
  std::printf("real photos (samples/real-photos), default options; a feature is found when a kept ring's centroid lies within %.1f px of its centre\n",
              testing::kMatchPx);
  std::printf("%-56s %9s %9s %9s  %s\n", "photo", "features", "found", "unmatched", "result");
  struct Totals {
    int features = 0, found = 0, wrong = 0, photos = 0;
    double worst = 1;
  };
  std::map<std::string, Totals> sets;
  Totals all;
  for (const testing::RealPhoto& photo : testing::real_photos(kSamples)) {
    const auto score = testing::score_real_photo(kSamples, photo, compiler::VisionOptions{});
    const double share = score.features ? static_cast<double>(score.found) / score.features : 1;
    const bool wrong = score.succeeded && share < 0.95;
    std::printf("%-56s %9d %9d %9d  %s\n", photo.path.c_str(), score.features, score.found, score.unmatched_rings,
                score.succeeded ? (wrong ? "exit 0, WRONG" : "exit 0") : ("failed: " + score.failure).c_str());
    const std::string set = photo.path.substr(0, photo.path.find('/'));
    for (Totals* t : {&sets[set], &all}) {
      t->features += score.features;
      t->found += score.found;
      t->wrong += wrong;
      t->worst = std::min(t->worst, share);
      ++t->photos;
    }
  }
  for (const auto& [name, t] : sets)
    std::printf("set %-24s %3d photos: %d of %d features found (%.1f %%), worst photo %.1f %%, %d exit 0 with a wrong result\n",
                name.c_str(), t.photos, t.found, t.features, 100.0 * t.found / t.features, 100 * t.worst, t.wrong);
  std::printf("all sets                     %3d photos: %d of %d features found (%.1f %%), worst photo %.1f %%, %d exit 0 with a wrong result\n\n",
              all.photos, all.found, all.features, 100.0 * all.found / all.features, 100 * all.worst, all.wrong);
}

// Mean offset of an outline from its truth, mm (+ outward): area difference over the truth's perimeter.
double mean_offset_mm(const std::vector<geometry::ShapeMm>& found, const std::vector<geometry::ShapeMm>& truth) {
  double da = 0, perimeter = 0;
  for (const auto& s : found) da += geometry::area_mm2(s);
  for (const auto& s : truth) {
    da -= geometry::area_mm2(s);
    perimeter += geometry::perimeter_mm(s.outer);
    for (const auto& h : s.holes) perimeter += geometry::perimeter_mm(h);
  }
  return da / perimeter;
}

struct ToneCase {
  const char* name;
  std::optional<compiler::ToneCurve> rendered;  // the camera's
  compiler::ToneCurve read;                     // what the stage is told
};

void tone_table(int seeds) {
  const compiler::ToneCurve gamma22{compiler::ToneCurve::Kind::kGamma, 2.2};
  const compiler::ToneCurve linear{compiler::ToneCurve::Kind::kLinear, 1};
  const ToneCase cases[] = {{"gamma 2.2 photo, --tone 'gamma 2.2'", gamma22, gamma22},
                            {"gamma 2.2 photo, read as linear (--tone linear)", gamma22, linear},
                            {"sRGB photo, default tone (srgb)", compiler::ToneCurve{}, compiler::ToneCurve{}},
                            {"linear photo, --tone linear", std::nullopt, linear}};
  struct SceneDef {
    const char* name;
    std::vector<geometry::ShapeMm> shapes;
  };
  const SceneDef scenes[] = {{"part-with-hole", testing::part_with_hole_mm()},
                             {"several-objects", testing::several_objects_mm()},
                             {"squares 12.70", {{testing::rectangle(20, 140, 32.7, 152.7), {}},
                                                {testing::rectangle(60, 170, 72.7, 182.7), {}},
                                                {testing::rectangle(100, 120, 112.7, 132.7), {}}}}};
  std::printf("synthetic photos (reference camera, ~0.565 mm/px), blur 0.7 px in linear light, noise 2, colour, JPEG 92, %d seeds\n",
              seeds);
  std::printf("%-16s %-50s %12s %12s %14s\n", "scene", "tone", "mean offset", "t->o max", "square side");
  for (const SceneDef& scene_def : scenes) {
    const bool squares = std::string(scene_def.name).starts_with("squares");
    for (const ToneCase& tone_case : cases) {
      double offset = 0, worst_offset = 0, to_max = 0, side_error = 0;
      std::string failure;
      for (int seed = 1; seed <= seeds; ++seed) {
        testing::SyntheticScene scene;
        scene.shapes_mm = scene_def.shapes;
        scene.mm_to_px = testing::reference_mm_to_px();
        scene.object_level = 30;
        scene.blur_sigma_px = 0.7;
        scene.noise_sigma = 2;
        scene.colour = true;
        scene.jpeg_quality = 92;
        scene.tone = tone_case.rendered;
        scene.seed = static_cast<std::uint64_t>(seed);
        const cv::Mat photo = compiler::linear_photo(testing::render(scene), tone_case.read);
        auto result = compiler::extract_outlines(photo, testing::truth_calibration(scene), std::nullopt, compiler::VisionOptions{});
        if (!result) {
          failure = result.error().message;
          break;
        }
        const double o = mean_offset_mm(result->shapes_mm, scene.shapes_mm);
        offset += o / seeds;
        if (std::abs(o) > std::abs(worst_offset)) worst_offset = o;
        to_max = std::max(to_max, geometry::boundary_distance(scene.shapes_mm, result->shapes_mm, 0.05).max_mm);
        if (squares)
          for (const auto& s : result->shapes_mm)
            side_error = std::max(side_error, std::abs(std::sqrt(geometry::area_mm2(s)) - 12.7));
      }
      if (!failure.empty()) {
        std::printf("%-16s %-50s FAILED: %s\n", scene_def.name, tone_case.name, failure.c_str());
        continue;
      }
      char side[32] = "";
      if (squares) std::snprintf(side, sizeof side, "%.3f", side_error);
      std::printf("%-16s %-50s %+12.4f %12.3f %14s\n", scene_def.name, tone_case.name, worst_offset, to_max, side);
    }
  }
  std::printf("(mean offset: the seed's worst, mm; square side: the largest |side - 12.70 mm| over squares and seeds)\n");
}

}  // namespace

int main(int argc, char** argv) {
  char* end = nullptr;
  const long seeds = argc > 1 ? std::strtol(argv[1], &end, 10) : 5;
  if (argc > 2 || (argc > 1 && (*end != '\0' || seeds < 1 || seeds > 100))) {
    std::fprintf(stderr, "usage: real_photo_bench [SEEDS]   (SEEDS 1-100)\n");
    return 2;
  }
  real_photo_table();
  tone_table(static_cast<int>(seeds));
  return 0;
}
