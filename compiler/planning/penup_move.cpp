#include "compiler/planning/penup_move.hpp"

#include <algorithm>

namespace scara::compiler {
namespace {

using robot::JointVector;

// d1 from draw z to `peak`, rest to rest, under d1's limits only.
LineProfile d1_profile(double draw_z, double peak, const MotionLimits& limits) {
  return line_profile({peak - draw_z, 0, 0, 0}, limits);
}

// When the rising d1 of `up` passes the clearance.
double clearance_time(const LineProfile& up, const PenUpHeights& h, double peak) {
  return peak > h.draw_z_mm ? up.t_at((h.clearance_z_mm - h.draw_z_mm) / (peak - h.draw_z_mm)) : 0.0;
}

}  // namespace

double clear_peak_z_mm(double travel_s, const PenUpHeights& h, const MotionLimits& limits) {
  const double v = limits.velocity[0], a = limits.acceleration[0];
  const double clearance = h.clearance_z_mm - h.draw_z_mm;
  // The lowest peak whose rising d1 passes the clearance before it starts to slow down: any
  // higher peak passes it no sooner.
  const double earliest_crossing_peak = clearance + std::min(clearance, v * v / (2 * a));
  // While the crossing lies in the slowing-down part, d1 is above the clearance for
  // 2 sqrt(2 (peak - clearance) / a): the shortest move stays there exactly for the travel.
  const double travel_peak = clearance + a * travel_s * travel_s / 8;
  return h.draw_z_mm + std::min({earliest_crossing_peak, travel_peak, h.ceiling_z_mm - h.draw_z_mm});
}

JointVector PenUpMove::joints_at(double t) const {
  if (t <= 0) return q0;
  if (t >= duration_s) return q1;
  const double s = xy.s_at(t - xy_start_s);
  auto a = q0.as_array();
  const auto b = q1.as_array();
  for (std::size_t j = 1; j < robot::kJointCount; ++j) a[j] = s <= 0 ? a[j] : s >= 1 ? b[j] : a[j] + s * (b[j] - a[j]);
  const double rise = peak_z_mm - draw_z_mm;
  const double up_s = up.duration_s();
  if (t < up_s) a[0] = draw_z_mm + rise * up.s_at(t);
  else if (t > duration_s - up_s) a[0] = draw_z_mm + rise * up.s_at(duration_s - t);
  else a[0] = peak_z_mm;
  return JointVector::from_array(a);
}

robot::SegmentKind PenUpMove::phase_at(double t) const {
  if (t < xy_start_s) return robot::SegmentKind::lift;
  if (t <= xy_start_s + xy.duration_s()) return robot::SegmentKind::travel;
  return robot::SegmentKind::plunge;
}

PenUpMove plan_penup_move(const JointVector& q0, const JointVector& q1, const PenUpHeights& h,
                          const std::optional<OverDrawn>& over_drawn, bool to_ceiling, const MotionLimits& limits) {
  PenUpMove m;
  m.q0 = q0;
  m.q1 = q1;
  m.draw_z_mm = h.draw_z_mm;
  JointArray dq{};
  for (std::size_t j = 1; j < robot::kJointCount; ++j) dq[j] = q1.as_array()[j] - q0.as_array()[j];
  m.xy = line_profile(dq, limits);
  const double travel_s = m.xy.duration_s();

  m.peak_z_mm = over_drawn || to_ceiling ? h.ceiling_z_mm : clear_peak_z_mm(travel_s, h, limits);
  m.up = d1_profile(h.draw_z_mm, m.peak_z_mm, limits);
  const double up_s = m.up.duration_s();
  const double cross_s = clearance_time(m.up, h, m.peak_z_mm);
  m.xy_start_s = cross_s;
  // Down: d1 leaves the peak at duration - up_s and reaches the clearance at duration - cross_s.
  m.duration_s = std::max(2 * up_s, m.xy_start_s + travel_s + cross_s);
  if (over_drawn) {
    // At the ceiling (and at rest) while the tool is over drawn rings.
    const double over_from = m.xy.t_at(over_drawn->first), over_to = m.xy.t_at(over_drawn->last);
    m.xy_start_s = std::max(cross_s, up_s - over_from);
    m.duration_s = std::max(m.xy_start_s + travel_s + cross_s, m.xy_start_s + over_to + up_s);
  }
  return m;
}

}  // namespace scara::compiler
