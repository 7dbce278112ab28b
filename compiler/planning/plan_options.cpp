#include <algorithm>
#include <cmath>

#include "compiler/planning/pen_heights.hpp"
#include "compiler/planning/plan.hpp"
#include "base/number_text.hpp"
#include "robot/units.hpp"

namespace scara::compiler {
namespace {


std::vector<std::string_view> split_commas(std::string_view text) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return parts;
}

OptionError error(std::string_view key, std::string message) { return {std::string(key), std::move(message)}; }

std::string quoted(std::string_view v) {
  std::string text(1, '\'');
  text.append(v);
  text.push_back('\'');
  return text;
}

// A number in (lo, hi] or [lo, hi] as asked.
std::optional<OptionError> number_in(std::string_view key, std::string_view value, double lo, bool lo_open, double hi,
                                     double& out) {
  const auto v = scara::parse_number(value);
  if (!v) return error(key, quoted(value) + " is not a number");
  if ((lo_open ? !(*v > lo) : !(*v >= lo)) || !(*v <= hi))
    return error(key, quoted(value) + " is outside " + (lo_open ? "(" : "[") + scara::format_fixed(lo, 3) + ", " +
                          scara::format_fixed(hi, 3) + "]");
  out = *v;
  return std::nullopt;
}

}  // namespace

std::vector<std::string> plan_option_keys() {
  return {"feed", "tol", "period-ms", "phi", "phi-tol", "elbow", "place", "scale", "tool-radius",
          "draw-z", "travel-z", "clearance-mm", "low-travel", "corners", "order"};
}

std::optional<OptionError> set_plan_option(PlanOptions& options, std::string_view key, std::string_view value) {
  PlanOptions o = options;
  double v = 0;
  if (key == "feed") {
    if (auto e = number_in(key, value, 0, true, 1000, v)) return e;
    o.feed_mm_s = v;
  } else if (key == "tol") {
    // Below 1 um (far below one servo tick) the corner blends get so tight that no sampling keeps the limits.
    if (auto e = number_in(key, value, 0.001, false, 10, v)) return e;
    o.tol_mm = v;
  } else if (key == "period-ms") {
    if (auto e = number_in(key, value, 1, false, 1000, v)) return e;
    o.period_s = v / 1000.0;
  } else if (key == "phi") {
    if (value == "auto") {
      o.phi_mode = PhiMode::automatic;
    } else {
      if (auto e = number_in(key, value, -360, false, 360, v)) return error(key, quoted(value) + " is not 'auto' or a number of degrees in [-360, 360]");
      o.phi_mode = PhiMode::constant;
      o.phi_rad = robot::deg_to_rad(v);
    }
  } else if (key == "phi-tol") {
    if (auto e = number_in(key, value, 0, false, 10, v)) return e;
    o.phi_tolerance_rad = robot::deg_to_rad(v);
  } else if (key == "elbow") {
    if (value == "pos") o.elbow = ElbowChoice::positive;
    else if (value == "neg") o.elbow = ElbowChoice::negative;
    else if (value == "auto") o.elbow = ElbowChoice::automatic;
    else return error(key, quoted(value) + " is not pos, neg or auto");
  } else if (key == "place") {
    const auto parts = split_commas(value);
    if (parts.size() < 2 || parts.size() > 3) return error(key, quoted(value) + " is not DX_MM,DY_MM[,ROT_DEG]");
    double dx = 0, dy = 0, rot = 0;
    if (auto e = number_in(key, parts[0], -10000, false, 10000, dx)) return e;
    if (auto e = number_in(key, parts[1], -10000, false, 10000, dy)) return e;
    if (parts.size() == 3)
      if (auto e = number_in(key, parts[2], -360, false, 360, rot)) return e;
    o.place_dx_mm = dx;
    o.place_dy_mm = dy;
    o.place_rot_rad = robot::deg_to_rad(rot);
  } else if (key == "scale") {
    if (auto e = number_in(key, value, 0.01, false, 100, v)) return e;
    o.scale = v;
  } else if (key == "tool-radius") {
    if (auto e = number_in(key, value, 0, false, 100, v)) return e;
    o.tool_radius_mm = v;
  } else if (key == "draw-z") {
    if (auto e = number_in(key, value, -10000, false, 10000, v)) return e;
    o.draw_z_mm = v;
  } else if (key == "travel-z") {
    if (auto e = number_in(key, value, -10000, false, 10000, v)) return e;
    o.travel_z_mm = v;
  } else if (key == "clearance-mm") {
    if (auto e = number_in(key, value, 0, true, 10000, v)) return e;
    o.clearance_mm = v;
  } else if (key == "low-travel") {
    if (value == "on") o.low_travel = true;
    else if (value == "off") o.low_travel = false;
    else return error(key, quoted(value) + " is not on or off");
  } else if (key == "corners") {
    if (value == "stop") o.corners = CornerMode::stop;
    else if (value == "blend") o.corners = CornerMode::blend;
    else return error(key, quoted(value) + " is not stop or blend");
  } else if (key == "order") {
    if (value == "on") o.optimize_order = true;
    else if (value == "off") o.optimize_order = false;
    else return error(key, quoted(value) + " is not on or off");
  } else {
    return error(key, "unknown planning option");
  }
  options = o;
  return std::nullopt;
}

namespace {
// Defaults without a pen block: draw z this share of d1's range above its minimum; travel z at
// most kDefaultLiftMm (and this share of the range) above it; the clearance at most 1 mm.
constexpr double kDefaultRangeShare = 0.25;
constexpr double kDefaultLiftMm = 3.0;
constexpr double kDefaultClearanceMm = 1.0;
// Heights in the program file have 6 decimals.
constexpr double kHeightStepsPerMm = 1e6;
}  // namespace

PenHeightsMm resolve_pen_heights(const PlanOptions& options, const robot::RobotDescription& robot) {
  const robot::JointLimits& d1 = robot.joint(robot::JointId::d1).limits;
  const double range = d1.max - d1.min;
  PenHeightsMm pen;
  pen.draw_z_mm = robot.pen ? robot.pen->draw_z_mm : d1.min + kDefaultRangeShare * range;
  pen.travel_z_mm = robot.pen ? robot.pen->travel_z_mm : pen.draw_z_mm + std::min(kDefaultLiftMm, kDefaultRangeShare * range);
  if (options.draw_z_mm) pen.draw_z_mm = *options.draw_z_mm;
  if (options.travel_z_mm) pen.travel_z_mm = *options.travel_z_mm;
  pen.clearance_mm = options.clearance_mm                           ? *options.clearance_mm
                     : robot.pen && robot.pen->clearance_mm ? *robot.pen->clearance_mm
                                                            : std::min(kDefaultClearanceMm, pen.travel_z_mm - pen.draw_z_mm);
  return pen;
}

double PenHeightsMm::clearance_z_mm() const {
  return std::round((draw_z_mm + clearance_mm) * kHeightStepsPerMm) / kHeightStepsPerMm;
}

PenUpHeights penup_move_heights(const PenHeightsMm& pen) {
  // The pen-up moves aim this far above the clearance height the program states, mm.
  constexpr double kClearanceAimMm = 1e-6;
  return {.draw_z_mm = pen.draw_z_mm,
          .clearance_z_mm = std::min(pen.clearance_z_mm() + kClearanceAimMm, pen.travel_z_mm),
          .ceiling_z_mm = pen.travel_z_mm};
}

std::vector<std::pair<std::string, std::string>> canonical_plan_options(const PlanOptions& o,
                                                                       const robot::RobotDescription& robot) {
  const double to_deg = robot::kDegPerRad;
  const PenHeightsMm pen = resolve_pen_heights(o, robot);
  return {
      {"feed", scara::format_fixed(o.feed_mm_s, 3)},
      {"tol", scara::format_fixed(o.tol_mm, 4)},
      {"period-ms", scara::format_fixed(o.period_s * 1000.0, 3)},
      {"phi", o.phi_mode == PhiMode::automatic ? "auto" : scara::format_fixed(o.phi_rad * to_deg, 4)},
      {"phi-tol", scara::format_fixed(o.phi_tolerance_rad * to_deg, 4)},
      {"elbow", o.elbow == ElbowChoice::positive ? "pos" : o.elbow == ElbowChoice::negative ? "neg" : "auto"},
      {"place", scara::format_fixed(o.place_dx_mm, 4) + "," + scara::format_fixed(o.place_dy_mm, 4) + "," +
                    scara::format_fixed(o.place_rot_rad * to_deg, 4)},
      {"scale", scara::format_fixed(o.scale, 6)},
      {"tool-radius", scara::format_fixed(o.tool_radius_mm, 4)},
      {"draw-z", scara::format_fixed(pen.draw_z_mm, 4)},
      {"travel-z", scara::format_fixed(pen.travel_z_mm, 4)},
      {"clearance-mm", scara::format_fixed(pen.clearance_mm, 4)},
      {"low-travel", o.low_travel ? "on" : "off"},
      {"corners", o.corners == CornerMode::stop ? "stop" : "blend"},
      {"order", o.optimize_order ? "on" : "off"},
  };
}

}  // namespace scara::compiler
