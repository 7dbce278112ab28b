// Mark grid, cross rings and the marks.* / mark.I.J header lines.
#include "compiler/calibration/marks_layout.hpp"

#include <cmath>
#include <algorithm>
#include <map>
#include <sstream>

#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {

using scara::concat;
using scara::format_fixed;

constexpr int kGridDecimals = 4;
constexpr int kMarkDecimals = 6;
constexpr int kMaxCount = 99;
constexpr double kMinMarkMm = 2;

std::string pair_text(double a, double b, int decimals) { return concat(format_fixed(a, decimals), ",", format_fixed(b, decimals)); }

std::optional<std::pair<double, double>> parse_pair(const std::string& text, int decimals) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) return std::nullopt;
  const auto a = scara::parse_fixed(std::string_view(text).substr(0, comma), decimals);
  const auto b = scara::parse_fixed(std::string_view(text).substr(comma + 1), decimals);
  if (!a || !b) return std::nullopt;
  return std::pair{*a, *b};
}

}  // namespace

std::string mark_name(int i, int j) { return concat(std::to_string(i), ",", std::to_string(j)); }

std::vector<Mark> grid_marks(const MarkGrid& g) {
  std::vector<Mark> marks;
  for (int j = 0; j < g.count_y; ++j)
    for (int i = 0; i < g.count_x; ++i) {
      const geometry::PointMm p{g.centre_mm.x_mm + (i - 0.5 * (g.count_x - 1)) * g.pitch_mm,
                                g.centre_mm.y_mm + (j - 0.5 * (g.count_y - 1)) * g.pitch_mm};
      marks.push_back({i, j, p, p, true, robot::Elbow::positive, std::nullopt});
    }
  return marks;
}

std::vector<std::size_t> serpentine_order(const MarkGrid& g) {
  std::vector<std::size_t> order;
  for (int j = 0; j < g.count_y; ++j)
    for (int k = 0; k < g.count_x; ++k) {
      const int i = j % 2 == 0 ? k : g.count_x - 1 - k;
      order.push_back(static_cast<std::size_t>(j * g.count_x + i));
    }
  return order;
}

robot::Elbow mark_elbow(int i, int j) { return (i + j) % 2 == 0 ? robot::Elbow::positive : robot::Elbow::negative; }

bool mark_turns_wrist(int, int j) { return j % 2 != 0; }

std::vector<std::size_t> both_elbows_order(const MarkGrid& g) {
  std::vector<std::size_t> order;
  for (robot::Elbow elbow : {robot::Elbow::positive, robot::Elbow::negative})
    for (std::size_t index : serpentine_order(g)) {
      const int i = static_cast<int>(index) % g.count_x, j = static_cast<int>(index) / g.count_x;
      if (mark_elbow(i, j) == elbow) order.push_back(index);
    }
  return order;
}

std::vector<geometry::PointMm> cross_ring(const MarkGrid& g, geometry::PointMm c) {
  const double x = g.mark_mm, y = kYArmShare * g.mark_mm, s = kShortArmShare * g.mark_mm;
  return {{c.x_mm + x, c.y_mm}, c, {c.x_mm, c.y_mm + y}, c, {c.x_mm - s, c.y_mm}, c, {c.x_mm, c.y_mm - s}, c};
}

std::optional<std::string> grid_problem(const MarkGrid& g) {
  if (g.count_x < 2 || g.count_y < 2 || g.count_x > kMaxCount || g.count_y > kMaxCount)
    return concat("the grid needs 2 to ", std::to_string(kMaxCount), " marks along x and along y");
  if (!(g.pitch_mm > 0) || !std::isfinite(g.pitch_mm)) return std::string("the pitch must be a positive number of mm");
  if (!(g.mark_mm >= kMinMarkMm) || !std::isfinite(g.mark_mm))
    return concat("the mark size must be at least ", format_fixed(kMinMarkMm, 0),
                  " mm: a smaller cross has too few pen-down samples on its arms, and its arms vanish under the pen's line");
  if (!std::isfinite(g.centre_mm.x_mm) || !std::isfinite(g.centre_mm.y_mm)) return std::string("the centre must be finite");
  // A long arm and the next mark's short arm must leave a gap of at least a quarter of the pitch.
  if (1.5 * g.mark_mm > 0.75 * g.pitch_mm)
    return concat("marks of ", format_fixed(g.mark_mm, 3), " mm would nearly touch at a pitch of ",
                  format_fixed(g.pitch_mm, 3), " mm; the mark size must be at most half the pitch");
  return std::nullopt;
}

std::vector<std::pair<std::string, std::string>> mark_options(const MarkSet& set) {
  const MarkGrid& g = set.grid;
  std::vector<std::pair<std::string, std::string>> out{
      {"marks.grid", concat(std::to_string(g.count_x), "x", std::to_string(g.count_y))},
      {"marks.pitch_mm", format_fixed(g.pitch_mm, kGridDecimals)},
      {"marks.centre_mm", pair_text(g.centre_mm.x_mm, g.centre_mm.y_mm, kGridDecimals)},
      {"marks.mark_mm", format_fixed(g.mark_mm, kGridDecimals)}};
  if (g.both_elbows) out.emplace_back("marks.elbows", "both");
  std::string not_drawn;
  for (const Mark& m : set.marks)
    if (!m.drawn) not_drawn += concat(not_drawn.empty() ? "" : " ", mark_name(m.i, m.j));
  if (!not_drawn.empty()) out.emplace_back("marks.not_drawn", not_drawn);
  for (const Mark& m : set.marks)
    if (m.drawn)
      out.emplace_back(concat("mark.", std::to_string(m.i), ".", std::to_string(m.j)),
                     pair_text(m.commanded_mm.x_mm, m.commanded_mm.y_mm, kMarkDecimals));
  if (g.both_elbows)
    for (const Mark& m : set.marks)
      if (m.drawn)
        out.emplace_back(concat("mark_pose.", std::to_string(m.i), ".", std::to_string(m.j)),
                         concat(m.elbow == robot::Elbow::positive ? "pos," : "neg,",
                                format_fixed(robot::rad_to_deg(m.phi_rad.value_or(0)), kMarkDecimals)));
  return out;
}

Expected<MarkSet, std::string> marks_from_options(const std::vector<std::pair<std::string, std::string>>& options) {
  std::map<std::string, std::string> by_key(options.begin(), options.end());
  const auto value = [&](const std::string& key) -> std::optional<std::string> {
    const auto it = by_key.find(key);
    if (it == by_key.end()) return std::nullopt;
    return it->second;
  };
  const auto bad = [](const std::string& key, const std::string& why) {
    return Unexpected(concat("option ", key, ": ", why));
  };
  MarkSet set;
  MarkGrid& g = set.grid;
  const auto grid = value("marks.grid");
  if (!grid) return Unexpected(std::string("no 'option marks.grid' line: not a marks program (scara-calib marks)"));
  const auto x = grid->find('x');
  const auto nx = x == std::string::npos ? std::nullopt : scara::parse_int(std::string_view(*grid).substr(0, x), 2, kMaxCount);
  const auto ny = x == std::string::npos ? std::nullopt : scara::parse_int(std::string_view(*grid).substr(x + 1), 2, kMaxCount);
  if (!nx || !ny) return bad("marks.grid", concat("'", *grid, "' is not NXxNY"));
  g.count_x = static_cast<int>(*nx);
  g.count_y = static_cast<int>(*ny);
  for (auto [key, target] : {std::pair{"marks.pitch_mm", &g.pitch_mm}, std::pair{"marks.mark_mm", &g.mark_mm}}) {
    const auto v = value(key);
    const auto parsed = v ? scara::parse_fixed(*v, kGridDecimals) : std::nullopt;
    if (!parsed) return bad(key, v ? "not a number with 4 decimals" : "missing");
    *target = *parsed;
  }
  const auto centre = value("marks.centre_mm");
  const auto c = centre ? parse_pair(*centre, kGridDecimals) : std::nullopt;
  if (!c) return bad("marks.centre_mm", centre ? "not X,Y with 4 decimals" : "missing");
  g.centre_mm = {c->first, c->second};
  if (const auto elbows = value("marks.elbows")) {
    if (*elbows != "both") return bad("marks.elbows", concat("'", *elbows, "' is not 'both'"));
    g.both_elbows = true;
  }
  if (auto problem = grid_problem(g)) return Unexpected(*problem);
  set.marks = grid_marks(g);
  if (const auto not_drawn = value("marks.not_drawn")) {
    std::istringstream in(*not_drawn);
    for (std::string name; in >> name;) {
      const auto it = std::find_if(set.marks.begin(), set.marks.end(), [&](const Mark& m) { return mark_name(m.i, m.j) == name; });
      if (it == set.marks.end() || !it->drawn) return bad("marks.not_drawn", concat("'", name, "' is not a mark of the grid, or repeated"));
      it->drawn = false;
    }
  }
  std::size_t drawn = 0;
  for (Mark& m : set.marks) {
    if (!m.drawn) continue;
    ++drawn;
    const std::string key = concat("mark.", std::to_string(m.i), ".", std::to_string(m.j));
    const auto v = value(key);
    const auto p = v ? parse_pair(*v, kMarkDecimals) : std::nullopt;
    if (!p) return bad(key, v ? "not X_MM,Y_MM with 6 decimals" : "missing");
    m.commanded_mm = {p->first, p->second};
    if (!g.both_elbows) continue;
    const std::string pose_key = concat("mark_pose.", std::to_string(m.i), ".", std::to_string(m.j));
    const auto pose = value(pose_key);
    const bool elbow_ok = pose && (pose->starts_with("pos,") || pose->starts_with("neg,"));
    const auto phi_deg = elbow_ok ? scara::parse_fixed(std::string_view(*pose).substr(4), kMarkDecimals) : std::nullopt;
    if (!phi_deg) return bad(pose_key, pose ? "not pos|neg,PHI_DEG with 6 decimals" : "missing");
    m.elbow = pose->starts_with("pos,") ? robot::Elbow::positive : robot::Elbow::negative;
    m.phi_rad = robot::deg_to_rad(*phi_deg);
  }
  std::size_t pose_lines = 0;
  for (const auto& kv : options) pose_lines += kv.first.rfind("mark_pose.", 0) == 0;
  if (pose_lines != (g.both_elbows ? drawn : 0))
    return Unexpected(concat("the header lists ", std::to_string(pose_lines), " mark_pose lines, the grid has ",
                             std::to_string(g.both_elbows ? drawn : 0), " drawn marks drawn with both elbows"));
  std::size_t mark_lines = 0;
  for (const auto& kv : options) mark_lines += kv.first.rfind("mark.", 0) == 0;
  if (mark_lines != drawn)
    return Unexpected(concat("the header lists ", std::to_string(mark_lines), " mark lines, the ",
                             *grid, " grid has ", std::to_string(drawn), " drawn marks"));
  return set;
}

}  // namespace scara::compiler
