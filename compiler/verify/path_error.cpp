#include "compiler/verify/path_error.hpp"

#include <algorithm>
#include <cmath>

#include "compiler/verify/segment_index.hpp"
#include "robot/kinematics.hpp"

namespace scara::compiler::verify {
namespace {

std::vector<SegmentMm> segments_of(const PathMm& path) {
  std::vector<SegmentMm> out;
  const auto& p = path.points;
  if (p.size() == 1) out.push_back({p[0], p[0]});
  for (std::size_t i = 0; i + 1 < p.size(); ++i) out.push_back({p[i], p[i + 1]});
  if (path.closed && p.size() > 2) out.push_back({p.back(), p.front()});
  return out;
}

double distance(geometry::PointMm a, geometry::PointMm b) { return std::hypot(b.x_mm - a.x_mm, b.y_mm - a.y_mm); }

// Points every step along the path with their arc length; the path's last point is always included.
std::vector<std::pair<double, geometry::PointMm>> resample(const PathMm& path, double step) {
  std::vector<std::pair<double, geometry::PointMm>> out;
  if (path.points.empty()) return out;
  std::vector<geometry::PointMm> p = path.points;
  if (path.closed) p.push_back(p.front());
  out.push_back({0.0, p.front()});
  double s = 0, next = step;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const double len = distance(p[i], p[i + 1]);
    while (next <= s + len) {
      const double t = len > 0 ? (next - s) / len : 0;
      out.push_back({next, {p[i].x_mm + t * (p[i + 1].x_mm - p[i].x_mm), p[i].y_mm + t * (p[i + 1].y_mm - p[i].y_mm)}});
      next += step;
    }
    s += len;
  }
  if (s - out.back().first > 1e-9) out.push_back({s, p.back()});
  return out;
}

ErrorFigures figures_of(std::vector<double> errors, double length_mm, double band_mm) {
  ErrorFigures f;
  f.points = static_cast<int>(errors.size());
  f.length_mm = length_mm;
  if (errors.empty()) return f;
  double sum2 = 0;
  int covered = 0, covered_wide = 0;
  for (double e : errors) {
    sum2 += e * e;
    if (e <= band_mm) ++covered;
    if (e <= kWideBandFactor * band_mm) ++covered_wide;
  }
  f.rms_mm = std::sqrt(sum2 / static_cast<double>(errors.size()));
  std::sort(errors.begin(), errors.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(errors.size())));
  f.p95_mm = errors[std::clamp<std::size_t>(rank, 1, errors.size()) - 1];
  f.max_mm = errors.back();
  f.covered_fraction = covered / static_cast<double>(errors.size());
  f.covered_wide_fraction = covered_wide / static_cast<double>(errors.size());
  return f;
}

// Ink within the wide band: its length, the length-weighted sum of squared distances, the max.
struct InkSum {
  double length_mm = 0, sum2 = 0, max_mm = 0, stray_mm = 0;
  void add(double piece_mm, double distance_mm, double wide_mm) {
    if (distance_mm > wide_mm) {
      stray_mm += piece_mm;
      return;
    }
    length_mm += piece_mm;
    sum2 += piece_mm * distance_mm * distance_mm;
    max_mm = std::max(max_mm, distance_mm);
  }
  void into(ErrorFigures& f) const {
    f.ink_mm = length_mm;
    f.ink_rms_mm = length_mm > 0 ? std::sqrt(sum2 / length_mm) : 0;
    f.ink_max_mm = max_mm;
    f.stray_mm = stray_mm;
  }
};

}  // namespace

std::vector<IntendedRing> intended_path(const robot::RobotDescription& robot, const robot::SampledProgram& program) {
  std::vector<IntendedRing> rings;
  int ring = 0;
  for (const robot::ProgramSegment& seg : program.segments) {
    if (seg.kind != robot::SegmentKind::draw) continue;
    IntendedRing r{ring++, {}};
    for (std::size_t i = seg.first_sample; i < seg.first_sample + seg.sample_count; ++i) {
      const robot::ProgramSample& sample = program.samples[i];
      if (!sample.pen_down) continue;
      const robot::ToolPose pose = robot::forward_kinematics(robot.links, sample.q);
      const geometry::PointMm p{pose.x_mm, pose.y_mm};
      // A sample at rest repeats the point: one is enough.
      if (r.path.points.empty() || distance(r.path.points.back(), p) > 1e-9) r.path.points.push_back(p);
    }
    rings.push_back(std::move(r));
  }
  return rings;
}

std::optional<Measurement> measure(const std::vector<IntendedRing>& intended, const std::vector<PathMm>& drawn,
                                   double band_mm) {
  std::vector<SegmentMm> drawn_segments;
  for (const PathMm& d : drawn) {
    auto s = segments_of(d);
    drawn_segments.insert(drawn_segments.end(), s.begin(), s.end());
  }
  const SegmentIndex drawn_index(std::move(drawn_segments));
  std::vector<SegmentMm> intended_segments;
  std::vector<std::size_t> ring_of_segment;  // position in `intended`
  for (std::size_t r = 0; r < intended.size(); ++r) {
    auto s = segments_of(intended[r].path);
    intended_segments.insert(intended_segments.end(), s.begin(), s.end());
    ring_of_segment.insert(ring_of_segment.end(), s.size(), r);
  }
  const SegmentIndex intended_index(std::move(intended_segments));
  if (drawn_index.empty() || intended_index.empty()) return std::nullopt;

  Measurement m;
  m.band_mm = band_mm;
  std::vector<double> all;
  double total_length = 0;
  for (const IntendedRing& ring : intended) {
    std::vector<double> errors;
    const auto samples = resample(ring.path, kSampleStepMm);
    for (const auto& [s, p] : samples) {
      const double e = drawn_index.nearest(p)->distance_mm;
      m.points.push_back({ring.ring, s, p, e});
      errors.push_back(e);
    }
    const double length = samples.empty() ? 0 : samples.back().first;
    total_length += length;
    all.insert(all.end(), errors.begin(), errors.end());
    m.rings.push_back({ring.ring, figures_of(std::move(errors), length, band_mm)});
  }
  m.total = figures_of(std::move(all), total_length, band_mm);
  // The ink: the drawn paths in 0.1 mm pieces, each judged at its middle.
  constexpr double kPieceMm = 0.1;
  const double wide_mm = kWideBandFactor * band_mm;
  InkSum total_ink;
  std::vector<InkSum> ring_ink(m.rings.size());
  for (const PathMm& d : drawn) {
    std::vector<geometry::PointMm> p = d.points;
    if (d.closed && p.size() > 2) p.push_back(p.front());
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
      const double len = distance(p[i], p[i + 1]);
      const int pieces = std::max(1, static_cast<int>(std::ceil(len / kPieceMm)));
      for (int k = 0; k < pieces; ++k) {
        const double t = (k + 0.5) / pieces;
        const geometry::PointMm mid{p[i].x_mm + t * (p[i + 1].x_mm - p[i].x_mm), p[i].y_mm + t * (p[i + 1].y_mm - p[i].y_mm)};
        const auto near = intended_index.nearest(mid);
        total_ink.add(len / pieces, near->distance_mm, wide_mm);
        ring_ink[ring_of_segment[near->segment]].add(len / pieces, near->distance_mm, wide_mm);
      }
    }
  }
  total_ink.into(m.total);
  for (std::size_t r = 0; r < m.rings.size(); ++r) ring_ink[r].into(m.rings[r].figures);
  return m;
}

}  // namespace scara::compiler::verify
