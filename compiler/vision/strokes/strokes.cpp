// The stroke finder. Centre of a stroke across it: the darkness centroid of the pixels across
// it, which a symmetric pen profile and a symmetric blur leave at the centre.
#include "compiler/vision/strokes/strokes.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "compiler/vision/mask/mask.hpp"
#include "compiler/vision/strokes/skeleton_graph.hpp"
#include "compiler/vision/strokes/stroke_assembly.hpp"

namespace scara::compiler {
namespace {

using vision::SkeletonChain;
using vision::SkeletonGraph;

using Vec = cv::Point2d;
double dot(Vec a, Vec b) { return a.dot(b); }
double norm(Vec a) { return std::hypot(a.x, a.y); }
Vec unit(Vec a) {
  const double n = norm(a);
  return n > 0 ? a * (1 / n) : Vec{};
}

constexpr double kFloorFraction = 0.1;  // darkness below this share of the peak is not the stroke
constexpr double kStep = 0.2;           // profile sampling step, px
constexpr double kBandPx = 1.5;         // half length of the band of pixels along the stroke, px

// Bilinear sample of a CV_32F image; 0 outside.
double sample(const cv::Mat& d, Vec p) {
  const int x0 = static_cast<int>(std::floor(p.x)), y0 = static_cast<int>(std::floor(p.y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= d.cols || y0 + 1 >= d.rows) return 0;
  const double fx = p.x - x0, fy = p.y - y0;
  const float* r0 = d.ptr<float>(y0);
  const float* r1 = d.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

struct Profile {
  double offset_px = 0;  // centre along the normal
  double peak = 0;       // darkness at the peak
  double area = 0;       // integral of the darkness across, grey levels x px
};

// The stroke's centre across it near p. The run of the darkness profile along the normal
// around the peak nearest p (down to 10 % of the peak) bounds it; the centre is the centroid
// of the pixels themselves in a short band along the stroke, weighted by their darkness above
// that floor, so that no interpolation shapes it. Nothing when no peak reaches min_peak.
std::optional<Profile> measure_across(const cv::Mat& darkness, Vec p, Vec tangent, double half_window_px, double min_peak) {
  const Vec normal{-tangent.y, tangent.x};
  const int n = static_cast<int>(std::ceil(half_window_px / kStep));
  std::vector<double> v(static_cast<std::size_t>(2 * n + 1));
  for (int i = -n; i <= n; ++i) v[static_cast<std::size_t>(i + n)] = sample(darkness, p + normal * (i * kStep));
  const int near = static_cast<int>(1.5 / kStep);
  std::size_t peak = static_cast<std::size_t>(n);
  for (int i = -near; i <= near; ++i)
    if (v[static_cast<std::size_t>(i + n)] > v[peak]) peak = static_cast<std::size_t>(i + n);
  if (v[peak] < min_peak) return std::nullopt;
  const double floor = kFloorFraction * v[peak];
  std::size_t lo = peak, hi = peak;
  while (lo > 0 && v[lo - 1] > floor) --lo;
  while (hi + 1 < v.size() && v[hi + 1] > floor) ++hi;
  double area = 0;
  for (std::size_t i = lo; i <= hi; ++i) area += v[i] * kStep;
  const double v_lo = (static_cast<double>(lo) - n) * kStep - kStep, v_hi = (static_cast<double>(hi) - n) * kStep + kStep;
  const int r = static_cast<int>(std::ceil(half_window_px + kBandPx)) + 1;
  const int x0 = static_cast<int>(std::lround(p.x)), y0 = static_cast<int>(std::lround(p.y));
  double weight = 0, moment = 0;
  for (int y = std::max(0, y0 - r); y <= std::min(darkness.rows - 1, y0 + r); ++y)
    for (int x = std::max(0, x0 - r); x <= std::min(darkness.cols - 1, x0 + r); ++x) {
      const Vec d = Vec{static_cast<double>(x), static_cast<double>(y)} - p;
      const double along = dot(d, tangent), across = dot(d, normal);
      if (std::abs(along) >= kBandPx || across < v_lo || across > v_hi) continue;
      const double w = (darkness.at<float>(y, x) - floor) * (1 - std::abs(along) / kBandPx);
      if (w <= 0) continue;
      weight += w;
      moment += w * across;
    }
  if (weight <= 0) return std::nullopt;
  return Profile{moment / weight, v[peak], area};
}

using vision::StrokePiece;

Vec tangent_at(const std::vector<Vec>& pts, std::size_t i, bool closed) {
  const std::size_t n = pts.size();
  constexpr std::size_t k = 3;
  if (closed) return unit(pts[(i + k) % n] - pts[(i + n - k % n) % n]);
  const std::size_t a = i >= k ? i - k : 0, b = std::min(n - 1, i + k);
  return unit(pts[b] - pts[a]);
}

double length_of(const std::vector<cv::Point>& pixels) {
  double l = 0;
  for (std::size_t i = 1; i < pixels.size(); ++i) l += cv::norm(pixels[i] - pixels[i - 1]);
  return l;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) { return parent[static_cast<std::size_t>(i)] == i ? i : parent[static_cast<std::size_t>(i)] = find(parent[static_cast<std::size_t>(i)]); }
  void join(int a, int b) { parent[static_cast<std::size_t>(find(a))] = find(b); }
};

// Contracts junction pairs joined by a short chain (a crossing thins to two close junctions)
// and removes short spurs (the skeleton's whiskers at blunt ends and corners).
void simplify_graph(SkeletonGraph& g, std::vector<Vec>& node_centre, const StrokeOptions& o) {
  const double merge_px = 0.5 * o.max_width_px + 2, spur_px = std::max(o.min_length_px, o.max_width_px);
  UnionFind uf(g.nodes.size());
  std::vector<SkeletonChain> kept;
  for (auto& c : g.chains) {
    const double len = length_of(c.pixels);
    if (c.node_a >= 0 && c.node_b >= 0 && c.node_a != c.node_b && len < merge_px) {
      uf.join(c.node_a, c.node_b);
      continue;
    }
    kept.push_back(std::move(c));
  }
  g.chains = std::move(kept);
  std::vector<std::vector<cv::Point>> merged(g.nodes.size());
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    auto& into = merged[static_cast<std::size_t>(uf.find(static_cast<int>(n)))];
    into.insert(into.end(), g.nodes[n].pixels.begin(), g.nodes[n].pixels.end());
  }
  node_centre.assign(g.nodes.size(), Vec{});
  for (std::size_t n = 0; n < g.nodes.size(); ++n) {
    const auto& px = merged[static_cast<std::size_t>(uf.find(static_cast<int>(n)))];
    Vec sum;
    for (const cv::Point& p : px) sum = sum + Vec{static_cast<double>(p.x), static_cast<double>(p.y)};
    node_centre[n] = sum * (1.0 / static_cast<double>(px.size()));
  }
  for (auto& c : g.chains) {
    if (c.node_a >= 0) c.node_a = uf.find(c.node_a);
    if (c.node_b >= 0) c.node_b = uf.find(c.node_b);
  }
  // Spurs: one free end, the other at a junction with at least two other branches.
  std::map<int, int> degree;
  for (const auto& c : g.chains) {
    if (c.node_a >= 0) ++degree[c.node_a];
    if (c.node_b >= 0) ++degree[c.node_b];
  }
  std::erase_if(g.chains, [&](const SkeletonChain& c) {
    const double len = length_of(c.pixels);
    const int node = c.node_a >= 0 ? c.node_a : c.node_b;
    // A branch reaches from the junction's centre, however many pixels the junction holds
    // (counted from its edge, a knot's junction would make a short arm of a cross a spur).
    const auto reach = [&] {
      const cv::Point root = c.node_a >= 0 ? c.pixels.front() : c.pixels.back();
      return len + norm(Vec(root) - node_centre[static_cast<std::size_t>(node)]);
    };
    const bool spur = (c.node_a < 0) != (c.node_b < 0) && degree[node] >= 3 && reach() < spur_px;
    return spur || (c.node_a < 0 && c.node_b < 0 && !c.closed && len + 1 < o.min_length_px);
  });
}

// Moves every chain point to the centre of the stroke across it, twice (the second time
// across the refined direction). Points near a junction are left out: their profile holds
// the other branches.
StrokePiece refine_chain(const SkeletonChain& c, const std::vector<Vec>& node_centre, const cv::Mat& darkness,
                   const StrokeOptions& o, double ink) {
  StrokePiece piece{{}, {}, c.node_a, c.node_b, c.closed};
  const double keep_out = std::max(2.5, 0.5 * o.max_width_px + 1);
  for (const cv::Point& p : c.pixels) {
    const Vec v{static_cast<double>(p.x), static_cast<double>(p.y)};
    bool near_node = false;
    for (int n : {c.node_a, c.node_b})
      if (n >= 0 && norm(v - node_centre[static_cast<std::size_t>(n)]) < keep_out) near_node = true;
    if (!near_node) piece.points.push_back(v);
  }
  const double half_window = 0.5 * o.max_width_px + 2;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Vec> moved;
    std::vector<double> width;
    for (std::size_t i = 0; i < piece.points.size(); ++i) {
      const Vec t = tangent_at(piece.points, i, piece.closed);
      const Vec normal{-t.y, t.x};
      const auto profile = measure_across(darkness, piece.points[i], t, half_window, 0.5 * o.min_contrast);
      if (!profile) continue;
      moved.push_back(piece.points[i] + normal * profile->offset_px);
      width.push_back(profile->area / ink);
    }
    piece.points = std::move(moved);
    piece.width = std::move(width);
    if (piece.points.size() < 2) break;
  }
  return piece;
}

// Extends a free end along the stroke to where the darkness falls to half the core's: the
// ink's end (a round pen's centre stopped about half a width before it).
Vec extend_end(const cv::Mat& darkness, Vec end, Vec outward, double limit_px) {
  const double core = sample(darkness, end);
  Vec p = end;
  double reach = limit_px;
  for (double s = kStep; s <= limit_px; s += kStep) {
    const Vec q = end + outward * s;
    const double here = sample(darkness, q);
    if (here < 0.5 * core) {
      const double before = sample(darkness, p);
      const double f = before > here ? (before - 0.5 * core) / (before - here) : 0;
      reach = s - kStep + f * kStep;
      break;
    }
    p = q;
  }
  return end + outward * reach;
}

Unexpected<StrokeFailure> fail(std::string message) { return Unexpected(StrokeFailure{std::move(message)}); }

}  // namespace

std::optional<std::string> stroke_options_problem(const StrokeOptions& o) {
  if (!(o.max_width_px >= 1 && o.max_width_px <= 64)) return "the widest stroke must be within 1..64 px";
  if (!(o.min_contrast > 0 && o.min_contrast <= 255)) return "the least stroke contrast must be within (0, 255] grey levels";
  if (!(o.min_length_px >= 0)) return "the shortest stroke must be >= 0 px";
  return std::nullopt;
}

Expected<StrokeResult, StrokeFailure> find_strokes(const cv::Mat& image, const StrokeOptions& o) {
  if (image.empty() || image.depth() != CV_8U) return fail("the image is empty or not 8-bit");
  if (auto problem = stroke_options_problem(o)) return fail("stroke options out of range: " + *problem);
  const cv::Mat grey = vision::to_grey(image);
  // The local background: a grey closing wider than any stroke removes the strokes.
  const int k = 2 * static_cast<int>(std::ceil(o.max_width_px)) + 3;
  cv::Mat background;
  cv::morphologyEx(grey, background, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  cv::Mat darkness;
  cv::subtract(background, grey, darkness, cv::noArray(), CV_32F);
  cv::Mat mask = darkness >= o.min_contrast;
  if (cv::countNonZero(mask) == 0)
    return fail("no stroke darker than its surroundings by " + std::to_string(static_cast<int>(o.min_contrast)) +
                         " grey levels");
  const cv::Mat skeleton = vision::thin(mask);
  SkeletonGraph graph = vision::trace_skeleton(skeleton);

  StrokeResult result;
  std::vector<float> core;
  for (const auto& c : graph.chains)
    for (const cv::Point& p : c.pixels) core.push_back(darkness.at<float>(p));
  if (core.empty()) return fail("the dark marks are too small to be strokes");
  std::sort(core.begin(), core.end());
  result.ink_contrast = core[core.size() * 9 / 10];

  std::vector<Vec> node_centre;
  simplify_graph(graph, node_centre, o);
  std::vector<StrokePiece> pieces;
  for (const auto& c : graph.chains) {
    StrokePiece p = refine_chain(c, node_centre, darkness, o, result.ink_contrast);
    if (p.points.size() >= 2) pieces.push_back(std::move(p));
  }
  // Free ends reach the stroke's real end (the skeleton stops about half a width short).
  for (StrokePiece& p : pieces) {
    if (p.closed) continue;
    const std::size_t n = p.points.size();
    if (p.node_a < 0) p.points.front() = extend_end(darkness, p.points.front(), tangent_at(p.points, 0, false) * -1, o.max_width_px);
    if (p.node_b < 0) p.points.back() = extend_end(darkness, p.points.back(), tangent_at(p.points, n - 1, false), o.max_width_px);
  }

  vision::assemble_strokes(pieces, node_centre, o.min_length_px, result);
  if (result.strokes.empty()) return fail("dark marks found, but none is a stroke of at least " + std::to_string(static_cast<int>(o.min_length_px)) + " px");
  return result;
}

}  // namespace scara::compiler
