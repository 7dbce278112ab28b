#include "compiler/vision/strokes/stroke_assembly.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "compiler/vision/strokes/stroke_corners.hpp"

namespace scara::compiler::vision {
namespace {

using Vec = cv::Point2d;
double dot(Vec a, Vec b) { return a.dot(b); }
Vec unit(Vec a) {
  const double n = std::hypot(a.x, a.y);
  return n > 0 ? a * (1 / n) : Vec{};
}

// Least-squares meeting point of the branch lines at a junction (the pixel centroid when the
// branches are parallel).
Vec meeting_point(const std::vector<std::pair<Vec, Vec>>& lines, Vec fallback) {
  double a11 = 0, a12 = 0, a22 = 0, b1 = 0, b2 = 0;
  for (const auto& [p, d] : lines) {
    const double m11 = 1 - d.x * d.x, m12 = -d.x * d.y, m22 = 1 - d.y * d.y;
    a11 += m11, a12 += m12, a22 += m22;
    b1 += m11 * p.x + m12 * p.y;
    b2 += m12 * p.x + m22 * p.y;
  }
  const double det = a11 * a22 - a12 * a12;
  if (lines.size() < 2 || det < 0.05 * static_cast<double>(lines.size() * lines.size())) return fallback;
  return {(a22 * b1 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det};
}

}  // namespace

void assemble_strokes(const std::vector<StrokePiece>& pieces, const std::vector<Vec>& node_centre, double min_length_px,
                      StrokeResult& result) {
  // Junctions: where the branch lines meet; branches in roughly opposite directions continue
  // through it (best pairs first).
  struct End {
    std::size_t piece;
    bool at_start;
    Vec inward;  // from the junction into the branch
  };
  std::map<int, std::vector<End>> ends_at;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const auto& pts = pieces[i].points;
    const std::size_t n = pts.size(), k = std::min<std::size_t>(4, n - 1);
    if (pieces[i].node_a >= 0) ends_at[pieces[i].node_a].push_back({i, true, unit(pts[k] - pts[0])});
    if (pieces[i].node_b >= 0) ends_at[pieces[i].node_b].push_back({i, false, unit(pts[n - 1 - k] - pts[n - 1])});
  }
  std::map<std::pair<std::size_t, bool>, std::pair<std::size_t, bool>> partner;
  std::map<int, Vec> junction_at;
  for (auto& [node, ends] : ends_at) {
    std::vector<std::pair<Vec, Vec>> lines;
    for (const End& e : ends) lines.emplace_back(e.at_start ? pieces[e.piece].points.front() : pieces[e.piece].points.back(), e.inward);
    junction_at[node] = meeting_point(lines, node_centre[static_cast<std::size_t>(node)]);
    if (ends.size() >= 3) result.junctions.push_back({{junction_at[node].x, junction_at[node].y}, static_cast<int>(ends.size())});
    std::vector<bool> used(ends.size(), false);
    for (;;) {
      double best = ends.size() == 2 ? 2.0 : -0.5;  // two branches always join; more only when nearly opposite
      std::size_t bi = 0, bj = 0;
      for (std::size_t i = 0; i < ends.size(); ++i)
        for (std::size_t j = i + 1; j < ends.size(); ++j)
          if (!used[i] && !used[j] && dot(ends[i].inward, ends[j].inward) < best) {
            best = dot(ends[i].inward, ends[j].inward);
            bi = i, bj = j;
          }
      if (bi == bj) break;
      used[bi] = used[bj] = true;
      partner[{ends[bi].piece, ends[bi].at_start}] = {ends[bj].piece, ends[bj].at_start};
      partner[{ends[bj].piece, ends[bj].at_start}] = {ends[bi].piece, ends[bi].at_start};
    }
  }

  // Assembly: walk from every end that does not continue, then what is left (loops).
  std::vector<bool> taken(pieces.size(), false);
  auto walk = [&](std::size_t first, bool from_start) {
    StrokePx s;
    auto push = [&](Vec v, double w) {
      s.points.push_back({v.x, v.y});
      s.width_px.push_back(w);
    };
    const StrokePiece& p0 = pieces[first];
    const int start_node = from_start ? p0.node_a : p0.node_b;
    if (start_node >= 0) {
      s.start = StrokeEnd::kJunction;
      push(junction_at[start_node], from_start ? p0.width.front() : p0.width.back());
    }
    std::size_t i = first;
    bool forward = from_start;
    for (;;) {
      taken[i] = true;
      const StrokePiece& p = pieces[i];
      for (std::size_t k = 0; k < p.points.size(); ++k) {
        const std::size_t j = forward ? k : p.points.size() - 1 - k;
        push(p.points[j], p.width[j]);
      }
      const int node = forward ? p.node_b : p.node_a;
      if (node < 0) break;
      const auto next = partner.find({i, !forward});
      if (next == partner.end()) {
        s.end = StrokeEnd::kJunction;
        push(junction_at[node], s.width_px.back());
        break;
      }
      const auto [ni, nstart] = next->second;
      if (taken[ni]) {  // back where the walk began: a loop through junctions
        s.closed = true;
        s.start = s.end = StrokeEnd::kFree;  // its first point is this junction already
        break;
      }
      push(junction_at[node], s.width_px.back());
      i = ni;
      forward = nstart;
    }
    return s;
  };
  std::vector<StrokePx> strokes;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    for (bool at_start : {true, false})
      if (!taken[i] && !pieces[i].closed && !partner.contains({i, at_start})) strokes.push_back(walk(i, at_start));
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (taken[i]) continue;
    if (!pieces[i].closed) {  // a loop through junctions
      strokes.push_back(walk(i, true));
      continue;
    }
    taken[i] = true;
    StrokePx loop;
    loop.closed = true;
    for (std::size_t k = 0; k < pieces[i].points.size(); ++k) {
      loop.points.push_back({pieces[i].points[k].x, pieces[i].points[k].y});
      loop.width_px.push_back(pieces[i].width[k]);
    }
    strokes.push_back(std::move(loop));
  }
  // Short leftovers go; a loop starts at its topmost-leftmost point; strokes sorted by their first point.
  for (StrokePx& s : strokes) {
    std::vector<double> widths = s.width_px;
    std::nth_element(widths.begin(), widths.begin() + static_cast<std::ptrdiff_t>(widths.size() / 2), widths.end());
    StrokeCornerTuning corners;
    corners.rounding_px = 0.5 * widths[widths.size() / 2] + 1;
    sharpen_stroke_corners(s.points, s.width_px, s.closed, corners);
    double len = 0;
    for (std::size_t i = 1; i < s.points.size(); ++i)
      len += distance_px(s.points[i], s.points[i - 1]);
    if (len < min_length_px) continue;
    if (s.closed) {
      const auto first = std::min_element(s.points.begin(), s.points.end(), [](const PointPx& a, const PointPx& b) {
        return std::pair(a.y_px, a.x_px) < std::pair(b.y_px, b.x_px);
      });
      const auto shift = first - s.points.begin();
      std::rotate(s.points.begin(), first, s.points.end());
      std::rotate(s.width_px.begin(), s.width_px.begin() + shift, s.width_px.end());
    }
    result.strokes.push_back(std::move(s));
  }
  std::stable_sort(result.strokes.begin(), result.strokes.end(), [](const StrokePx& a, const StrokePx& b) {
    return std::pair(a.points.front().y_px, a.points.front().x_px) < std::pair(b.points.front().y_px, b.points.front().x_px);
  });
}

}  // namespace scara::compiler::vision
