// How the vision stage's cost grows: with the photo's size (one scene of four parts rendered at
// 0.5x..3x the reference camera's px/mm), with the number of parts (1..16 copies of one part)
// and with the corners of one part (a bar with 2..32 square teeth, every corner 90°; stars of
// 4..32 tips, whose inner corners sharpen as tips are added). Scenes come from the synthetic-photo
// kit, so every row is checked against its truth: the stage must find every part. Prints
// markdown tables of the stage's CPU time on one thread (the fastest of RUNS, and the spread
// over them), the same stage without the edge refinement (mask and trace only), the model fits'
// evaluations, the cost per unit, and the fitted exponent k of cost ~ n^k. Asserts nothing.
// The tables are docs/vision-speed.md.
//   vision_growth_bench [RUNS] [size|parts|corners|stars]   (default 3 runs, every sweep)
#include <opencv2/core/utility.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

#include "compiler/vision/pipeline.hpp"
#include "geometry/ring_ops.hpp"
#include "shape_classes.hpp"
#include "synthetic_photo.hpp"
#include "tests/growth_exponent.hpp"

namespace {

using namespace scara;

// The photos' imaging: blur 0.8 px, noise 2, light -25 %, JPEG 92, colour (as the sample scenes).
testing::SyntheticScene scene_of(std::vector<geometry::ShapeMm> shapes, double scale) {
  testing::SyntheticScene scene;
  scene.shapes_mm = std::move(shapes);
  scene.mm_to_px = testing::reference_mm_to_px(6.0);
  for (std::size_t i = 0; i < 6; ++i) scene.mm_to_px[i] *= scale;  // the px rows; the same view
  scene.width_px = static_cast<int>(std::lround(1280 * scale));
  scene.height_px = static_cast<int>(std::lround(720 * scale));
  scene.object_level = 10;
  scene.blur_sigma_px = 0.8;
  scene.noise_sigma = 2;
  scene.lighting_falloff = 0.25;
  scene.jpeg_quality = 92;
  scene.colour = true;
  scene.seed = 7;
  return scene;
}

geometry::ShapeMm moved(geometry::ShapeMm shape, double dx_mm, double dy_mm) {
  auto move = [&](geometry::RingMm& ring) {
    for (auto& p : ring.points) p = {p.x_mm + dx_mm, p.y_mm + dy_mm};
  };
  move(shape.outer);
  for (auto& hole : shape.holes) move(hole);
  return shape;
}

const geometry::ShapeMm& part_class(const std::vector<testing::ShapeClass>& classes, const std::string& name) {
  for (const auto& c : classes)
    if (c.name == name) return c.shapes.front();
  std::fprintf(stderr, "no part class %s\n", name.c_str());
  std::exit(3);
}

// The shape classes are centred at (62, 165) mm; the reference view spans about x -270..120 mm
// (photo rows) and y -225..510 mm (photo columns). Part k goes to cell k of a grid of `pitch_mm`,
// `columns` cells along y.
geometry::ShapeMm on_grid(const geometry::ShapeMm& part, int k, int columns, double pitch_mm) {
  constexpr double kX0 = -220, kY0 = 40;  // the grid's first cell, mm
  return moved(part, kX0 + pitch_mm * (k / columns) - 62, kY0 + pitch_mm * (k % columns) - 165);
}

// A bar along y (photo columns) from y = -190 mm, 30 mm across, with `teeth` square teeth on its
// +x side.
geometry::ShapeMm toothed_bar(int teeth) {
  constexpr double kX0 = -150, kWidth = 30, kPitch = 16, kTooth = 8, kY0 = -190;
  const double x1 = kX0 + kWidth, y1 = kY0 + teeth * kPitch;
  geometry::RingMm ring{{{kX0, kY0}, {kX0, y1}, {x1, y1}}};
  for (int k = teeth - 1; k >= 0; --k) {
    const double top = kY0 + k * kPitch + 0.75 * kPitch, bottom = kY0 + k * kPitch + 0.25 * kPitch;
    ring.points.insert(ring.points.end(), {{x1, top}, {x1 + kTooth, top}, {x1 + kTooth, bottom}, {x1, bottom}});
  }
  ring.points.push_back({x1, kY0});
  if (geometry::signed_area_mm2(ring) < 0) ring = testing::reversed(std::move(ring));
  return {ring, {}};
}

struct Row {
  std::string label;
  int width_px = 0, height_px = 0;
  int parts = 0, corners = 0;
  double cpu_ms = 0, spread_pct = 0, mask_ms = 0;
  long long evaluations = 0;
  double megapixels() const { return width_px * static_cast<double>(height_px) / 1e6; }
};

double cpu_ms_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

// The stage's CPU time on one thread, the fastest of `runs`, with the spread (max / min - 1).
struct Timed {
  double fastest_ms = 1e300, slowest_ms = 0;
  compiler::OutlinesPx result;
};

Timed timed(const cv::Mat& photo, const compiler::Calibration& calibration, const compiler::VisionOptions& options,
            long runs, const std::string& label) {
  Timed t;
  for (long r = 0; r < runs; ++r) {
    const double start = cpu_ms_now();
    auto found = compiler::find_outlines(photo, calibration, std::nullopt, options);
    const double ms = cpu_ms_now() - start;
    if (!found) {
      std::fprintf(stderr, "%s: %s\n", label.c_str(), found.error().message.c_str());
      std::exit(4);
    }
    t.fastest_ms = std::min(t.fastest_ms, ms);
    t.slowest_ms = std::max(t.slowest_ms, ms);
    t.result = std::move(*found);
  }
  return t;
}

Row measure(const std::string& label, const testing::SyntheticScene& scene, int corners, long runs) {
  const cv::Mat photo = testing::render(scene);
  const compiler::Calibration calibration = testing::truth_calibration(scene);
  compiler::VisionOptions options;
  const Timed all = timed(photo, calibration, options, runs, label);
  compiler::VisionOptions mask_only = options;
  mask_only.refine_edges = false;
  const Timed mask = timed(photo, calibration, mask_only, runs, label);
  const auto parts = static_cast<int>(scene.shapes_mm.size());
  if (static_cast<int>(all.result.shapes_ideal_px.size()) != parts) {
    std::fprintf(stderr, "%s: found %zu parts of %d\n", label.c_str(), all.result.shapes_ideal_px.size(), parts);
    std::exit(5);
  }
  return {label,       scene.width_px, scene.height_px, parts, corners, all.fastest_ms,
          100 * (all.slowest_ms / all.fastest_ms - 1), mask.fastest_ms, all.result.report.fit_evaluations};
}

// "~ what^k over a..b; between neighbours: ..." of one column against another.
void print_growth(const char* cost, const char* what, const std::vector<Row>& rows, double (*x)(const Row&),
                  double (*y)(const Row&)) {
  std::vector<std::pair<double, double>> xy;
  for (const Row& r : rows)
    if (y(r) > 0) xy.emplace_back(x(r), y(r));
  if (xy.size() < 2) return;
  std::printf("- %s ~ %s^%.2f over %g..%g; between neighbours:", cost, what, scara::testing::growth_exponent(xy), xy.front().first,
              xy.back().first);
  for (std::size_t k = 1; k < xy.size(); ++k) std::printf(" %.2f", scara::testing::growth_exponent({xy[k - 1], xy[k]}));
  std::printf("\n");
}

void print_table(const char* title, const char* unit, const std::vector<Row>& rows, double (*units)(const Row&)) {
  std::printf("\n### %s\n\n", title);
  std::printf("| scene | photo | MP | parts | corners | fit evaluations | CPU ms | spread | mask and trace, ms | ms / %s |\n",
              unit);
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %s | %dx%d | %.2f | %d | %d | %.2fM | %.0f | %.0f %% | %.0f | %.1f |\n", r.label.c_str(), r.width_px,
                r.height_px, r.megapixels(), r.parts, r.corners, r.evaluations / 1e6, r.cpu_ms, r.spread_pct, r.mask_ms,
                r.cpu_ms / units(r));
  std::printf("\n");
}

double cpu(const Row& r) { return r.cpu_ms; }
double refine(const Row& r) { return r.cpu_ms - r.mask_ms; }
double mask(const Row& r) { return r.mask_ms; }
double evaluations(const Row& r) { return static_cast<double>(r.evaluations); }
double megapixels(const Row& r) { return r.megapixels(); }
double parts(const Row& r) { return r.parts; }
double corners(const Row& r) { return r.corners; }

void print_growths(const char* what, const std::vector<Row>& rows, double (*x)(const Row&)) {
  print_growth("CPU", what, rows, x, cpu);
  print_growth("mask and trace", what, rows, x, mask);
  print_growth("the rest (edges, corners, checks)", what, rows, x, refine);
  print_growth("fit evaluations", what, rows, x, evaluations);
}

}  // namespace

int main(int argc, char** argv) {
  const long runs = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 3;
  const std::string only = argc > 2 ? argv[2] : "";
  if (runs < 1 || runs > 100 || argc > 3 || (only != "" && only != "size" && only != "parts" && only != "corners" && only != "stars")) {
    std::fprintf(stderr, "usage: vision_growth_bench [RUNS] [size|parts|corners|stars]   (RUNS 1-100)\n");
    return 2;
  }
  const auto sweep = [&](const char* name) { return only.empty() || only == name; };
  cv::setNumThreads(1);
  const auto classes = testing::shape_classes(0.37);
  std::printf("One thread; CPU ms = the stage's (find_outlines) process CPU time, the fastest of %ld runs; spread = "
              "slowest / fastest - 1; mask and trace = the same with refine_edges=false.\n",
              runs);

  // Photo size: four parts (acute star tips, fillets, sharp corners) in the same view, more px/mm.
  std::vector<geometry::ShapeMm> four;
  const char* kFour[] = {"star7-45", "fillets", "hexagon-fillets", "L-shape"};
  for (int k = 0; k < 4; ++k) four.push_back(on_grid(part_class(classes, kFour[k]), k, 2, 90));
  constexpr int kFourCorners = 7 * 2 + 4 + 6 + 6;
  std::vector<Row> by_size;
  for (double scale : {0.5, 0.75, 1.0, 1.5, 2.0, 3.0}) {
    if (!sweep("size")) break;
    char label[64];
    std::snprintf(label, sizeof label, "4 parts at %.2gx", scale);
    by_size.push_back(measure(label, scene_of(four, scale), kFourCorners, runs));
  }
  if (sweep("size")) {
    print_table("Photo size (the reference camera's 0.565 mm/px at 1x)", "MP", by_size, megapixels);
    print_growths("MP", by_size, megapixels);
  }

  // Parts: copies of the hexagon with one sharp corner and five fillets, on a 4-column grid.
  std::vector<Row> by_parts;
  const auto& hexagon = part_class(classes, "hexagon-fillets");
  for (int n : {1, 2, 4, 8, 16}) {
    if (!sweep("parts")) break;
    std::vector<geometry::ShapeMm> shapes;
    for (int k = 0; k < n; ++k) shapes.push_back(on_grid(hexagon, k, 4, 80));
    by_parts.push_back(measure(std::to_string(n) + " hexagon-fillets", scene_of(shapes, 1.0), 6 * n, runs));
  }
  if (sweep("parts")) {
    print_table("Parts (1280x720)", "part", by_parts, parts);
    print_growths("parts", by_parts, parts);
  }

  // Corners: a bar 30 mm wide with `teeth` square teeth (8 x 8 mm, one every 16 mm) on one side:
  // 4 teeth + 4 corners, all of 90°, the outline's length growing with them.
  std::vector<Row> by_corners;
  for (int teeth : {2, 4, 8, 16, 32}) {
    if (!sweep("corners")) break;
    by_corners.push_back(measure("bar with " + std::to_string(teeth) + " teeth", scene_of({toothed_bar(teeth)}, 1.0),
                                 4 * teeth + 4, runs));
  }
  if (sweep("corners")) {
    print_table("Corners (one bar with square teeth, 1280x720)", "corner", by_corners, corners);
    print_growths("corners", by_corners, corners);
  }

  // Stars of n tips at 45°, the radius growing with n so that every tip is as long: the inner
  // corners' opening (the ground's wedge) narrows from 135° (4 tips) to 56° (32).
  std::vector<Row> by_tips;
  for (int tips : {4, 8, 16, 32}) {
    if (!sweep("stars")) break;
    const double r_mm = 25.0 * tips / (2 * 3.14159265358979);
    const geometry::ShapeMm star{testing::star(-75, 140, std::max(r_mm, 16.0), tips, 45), {}};
    by_tips.push_back(measure("star of " + std::to_string(tips) + " tips", scene_of({star}, 1.0), 2 * tips, runs));
  }
  if (sweep("stars")) {
    print_table("Corners (one star of 45° tips, 1280x720)", "corner", by_tips, corners);
    print_growths("corners", by_tips, corners);
  }
  return 0;
}
