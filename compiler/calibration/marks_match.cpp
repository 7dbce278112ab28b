// Matching crosses to marks: a lattice walk from neighbour to neighbour, or a prior's nearest.
#include "compiler/calibration/marks_match.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <optional>

#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;

// A neighbour is within this share of the pitch of where one grid step puts it.
constexpr double kStepTolerance = 0.25;
// The x bar is 1.5 / 1.25 = 1.2 times the y bar; below this ratio of the mean lengths it is not told apart.
constexpr double kLengthRatioMin = 1.08;

std::string place(const FoundCross& c) {
  return concat("(", format_fixed(c.photo_px.x_px, 1), ", ", format_fixed(c.photo_px.y_px, 1), ") px");
}

Xy scaled(const Xy& a, double s) { return {a[0] * s, a[1] * s}; }
double dot(const Xy& a, const Xy& b) { return a[0] * b[0] + a[1] * b[1]; }
Xy unit(const Xy& a) {
  const double n = std::hypot(a[0], a[1]);
  return n > 0 ? scaled(a, 1 / n) : a;
}

MarkMatch finish(const std::vector<FoundCross>& crosses, const MarkSet& marks, std::vector<std::optional<std::size_t>> mark_of,
                 std::vector<std::string> why_not) {
  MarkMatch m;
  std::vector<std::optional<std::size_t>> cross_of(marks.marks.size());
  for (std::size_t c = 0; c < crosses.size(); ++c) {
    if (mark_of[c]) cross_of[*mark_of[c]] = c;
    else m.left_out.push_back({crosses[c].photo_px, why_not[c]});
  }
  for (std::size_t k = 0; k < cross_of.size(); ++k) {
    if (cross_of[k]) m.pairs.emplace_back(*cross_of[k], k);
    else if (marks.marks[k].drawn) m.missing.push_back(k);
  }
  return m;
}

}  // namespace

Expected<MarkMatch, std::string> match_by_grid(const std::vector<FoundCross>& crosses, const MarkSet& marks) {
  if (crosses.size() < 2) return Unexpected(concat("found ", std::to_string(crosses.size()), " crosses; a grid needs more"));
  // Bars 0 and 1 of every cross in the first cross's labelling and sense.
  const Xy ref = crosses.front().bars[0].line.direction;
  struct Axes {
    Xy dir[2];
    double forward[2], back[2];
  };
  std::vector<Axes> axes;
  double length[2] = {0, 0};
  for (const FoundCross& c : crosses) {
    const int a = std::abs(dot(c.bars[0].line.direction, ref)) >= std::abs(dot(c.bars[1].line.direction, ref)) ? 0 : 1;
    Axes x;
    for (int k = 0; k < 2; ++k) {
      const CrossBar& bar = c.bars[k == 0 ? a : 1 - a];
      const Xy r = k == 0 ? ref : Xy{-ref[1], ref[0]};
      const double sense = dot(bar.line.direction, r) >= 0 ? 1 : -1;
      x.dir[k] = scaled(bar.line.direction, sense);
      x.forward[k] = sense > 0 ? bar.reach_forward_px : bar.reach_back_px;
      x.back[k] = sense > 0 ? bar.reach_back_px : bar.reach_forward_px;
      length[k] += x.forward[k] + x.back[k];
    }
    axes.push_back(x);
  }
  const double ratio = length[0] / length[1];
  if (ratio < kLengthRatioMin && 1 / ratio < kLengthRatioMin)
    return Unexpected(concat("the two bars of the crosses have the same length (ratio ", format_fixed(ratio, 3),
                             "): these are not marks drawn by scara-calib marks, or too blurred to tell x from y; give --calib"));
  const int x_bar = ratio > 1 ? 0 : 1;
  // Robot +x and +y in the photo: each bar's longer side, by the sum over all crosses.
  Xy axis[2] = {{0, 0}, {0, 0}};
  for (int k = 0; k < 2; ++k) {
    const int bar = k == 0 ? x_bar : 1 - x_bar;
    double vote = 0;
    Xy sum{0, 0};
    for (const Axes& x : axes) {
      vote += x.forward[bar] - x.back[bar];
      sum = {sum[0] + x.dir[bar][0], sum[1] + x.dir[bar][1]};
    }
    axis[k] = scaled(unit(sum), vote >= 0 ? 1 : -1);
  }
  // Pitch along each axis: the median distance to the nearest cross in that direction.
  double pitch_px[2];
  for (int k = 0; k < 2; ++k) {
    std::vector<double> nearest;
    for (std::size_t a = 0; a < crosses.size(); ++a) {
      double best = 0;
      for (std::size_t b = 0; b < crosses.size(); ++b) {
        const Xy d{crosses[b].centre_px.x_px - crosses[a].centre_px.x_px, crosses[b].centre_px.y_px - crosses[a].centre_px.y_px};
        const double n = std::hypot(d[0], d[1]);
        if (b == a || n == 0 || std::abs(dot(d, axis[k])) < std::cos(0.35) * n) continue;
        if (best == 0 || n < best) best = n;
      }
      if (best > 0) nearest.push_back(best);
    }
    if (nearest.empty()) return Unexpected(std::string("no two crosses lie side by side along a bar: not a grid of marks"));
    std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
    pitch_px[k] = nearest[nearest.size() / 2];
  }
  const Xy step[2] = {scaled(axis[0], pitch_px[0]), scaled(axis[1], pitch_px[1])};
  const double det = step[0][0] * step[1][1] - step[0][1] * step[1][0];
  // Walk from the cross nearest the middle to neighbours one step away, diagonals too (a mark
  // whose row and column neighbours were out of reach still has a corner neighbour).
  double mx = 0, my = 0;
  for (const FoundCross& c : crosses) {
    mx += c.centre_px.x_px / static_cast<double>(crosses.size());
    my += c.centre_px.y_px / static_cast<double>(crosses.size());
  }
  std::size_t seed = 0;
  for (std::size_t c = 1; c < crosses.size(); ++c)
    if (distance_px(crosses[c].centre_px, {mx, my}) < distance_px(crosses[seed].centre_px, {mx, my}))
      seed = c;
  std::vector<std::optional<std::array<int, 2>>> cell(crosses.size());
  cell[seed] = std::array<int, 2>{0, 0};
  std::deque<std::size_t> queue{seed};
  while (!queue.empty()) {
    const std::size_t a = queue.front();
    queue.pop_front();
    for (std::size_t b = 0; b < crosses.size(); ++b) {
      if (b == a) continue;
      const double dx = crosses[b].centre_px.x_px - crosses[a].centre_px.x_px, dy = crosses[b].centre_px.y_px - crosses[a].centre_px.y_px;
      const double s = (dx * step[1][1] - dy * step[1][0]) / det, t = (step[0][0] * dy - step[0][1] * dx) / det;
      const double rs = std::round(s), rt = std::round(t);
      if ((rs == 0 && rt == 0) || std::abs(rs) > 1 || std::abs(rt) > 1 || std::abs(s - rs) > kStepTolerance || std::abs(t - rt) > kStepTolerance) continue;
      const std::array<int, 2> at{(*cell[a])[0] + static_cast<int>(rs), (*cell[a])[1] + static_cast<int>(rt)};
      if (cell[b]) {
        if (*cell[b] != at)
          return Unexpected(concat("the cross at ", place(crosses[b]), " is reached at two different grid places: ambiguous"));
        continue;
      }
      cell[b] = at;
      queue.push_back(b);
    }
  }
  std::map<std::array<int, 2>, std::size_t> taken;
  int lo[2] = {0, 0}, hi[2] = {0, 0};
  for (std::size_t c = 0; c < crosses.size(); ++c) {
    if (!cell[c]) continue;
    if (auto it = taken.find(*cell[c]); it != taken.end())
      return Unexpected(concat("the crosses at ", place(crosses[it->second]), " and ", place(crosses[c]),
                               " take the same grid place: ambiguous"));
    taken.emplace(*cell[c], c);
    for (int k = 0; k < 2; ++k) {
      lo[k] = std::min(lo[k], (*cell[c])[k]);
      hi[k] = std::max(hi[k], (*cell[c])[k]);
    }
  }
  const int span_x = hi[0] - lo[0] + 1, span_y = hi[1] - lo[1] + 1;
  const MarkGrid& g = marks.grid;
  // The grid places the program drew (all of them unless some were out of reach).
  int drawn_lo[2] = {g.count_x, g.count_y}, drawn_hi[2] = {-1, -1};
  for (const Mark& m : marks.marks)
    if (m.drawn) {
      drawn_lo[0] = std::min(drawn_lo[0], m.i), drawn_hi[0] = std::max(drawn_hi[0], m.i);
      drawn_lo[1] = std::min(drawn_lo[1], m.j), drawn_hi[1] = std::max(drawn_hi[1], m.j);
    }
  const int drawn_x = drawn_hi[0] - drawn_lo[0] + 1, drawn_y = drawn_hi[1] - drawn_lo[1] + 1;
  if (span_x != drawn_x || span_y != drawn_y)
    return Unexpected(concat("the crosses found span ", std::to_string(span_x), "x", std::to_string(span_y), " grid places, the program drew ",
                             std::to_string(drawn_x), "x", std::to_string(drawn_y),
                             (span_x > drawn_x || span_y > drawn_y)
                                 ? ": a photo of another grid"
                                 : ": a whole edge row or column is missing (or a photo of another grid), so the match is ambiguous; give --calib"));
  std::vector<std::optional<std::size_t>> mark_of(crosses.size());
  std::vector<std::string> why_not(crosses.size(), "not one grid step from the other marks");
  for (std::size_t c = 0; c < crosses.size(); ++c) {
    if (!cell[c]) continue;
    const auto k = static_cast<std::size_t>(((*cell[c])[1] - lo[1] + drawn_lo[1]) * g.count_x + ((*cell[c])[0] - lo[0] + drawn_lo[0]));
    if (marks.marks[k].drawn) mark_of[c] = k;
    else why_not[c] = concat("at the place of mark ", mark_name(marks.marks[k].i, marks.marks[k].j), ", which was not drawn");
  }
  return finish(crosses, marks, std::move(mark_of), std::move(why_not));
}

Expected<MarkMatch, std::string> match_by_prior(const std::vector<FoundCross>& crosses, const MarkSet& marks,
                                                const Calibration& prior) {
  const double reach_mm = marks.grid.pitch_mm / 3;
  std::vector<std::optional<std::size_t>> mark_of(crosses.size());
  std::vector<std::string> why_not(crosses.size());
  std::map<std::size_t, std::size_t> claimed;
  for (std::size_t c = 0; c < crosses.size(); ++c) {
    const geometry::PointMm p = px_to_mm(prior, crosses[c].centre_px);
    std::size_t best = 0;
    double best_d = -1;
    for (std::size_t k = 0; k < marks.marks.size(); ++k) {
      if (!marks.marks[k].drawn) continue;
      const double d = std::hypot(p.x_mm - marks.marks[k].commanded_mm.x_mm, p.y_mm - marks.marks[k].commanded_mm.y_mm);
      if (best_d < 0 || d < best_d) {
        best_d = d;
        best = k;
      }
    }
    if (!maps_forward(prior, crosses[c].centre_px) || best_d > reach_mm) {
      why_not[c] = concat("no mark within ", format_fixed(reach_mm, 1), " mm of where the prior calibration puts it");
      continue;
    }
    if (auto it = claimed.find(best); it != claimed.end())
      return Unexpected(concat("the crosses at ", place(crosses[it->second]), " and ", place(crosses[c]), " are both nearest mark ",
                               mark_name(marks.marks[best].i, marks.marks[best].j), ": ambiguous"));
    claimed.emplace(best, c);
    mark_of[c] = best;
  }
  return finish(crosses, marks, std::move(mark_of), std::move(why_not));
}

}  // namespace scara::compiler
