#include "compiler/planning/time_optimal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "base/number_text.hpp"

namespace scara::compiler {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kJoints = robot::kJointCount;
// A coefficient of u smaller than this is zero (the inequality bounds x alone).
constexpr double kZeroCoefficient = 1e-300;
// The bisection on x stops after this many steps or at this relative width.
constexpr int kMaxBisections = 80;
constexpr double kRelativeWidth = 1e-13;

// A linear inequality p u + r x <= w in the interval's unknowns (x = x_i, u = u_i).
struct Inequality {
  double p, r, w;
};

// The admissible u range at x, or empty (lo > hi).
struct URange {
  double lo = -kInf, hi = kInf;
  bool empty() const { return lo > hi; }
};

// The inequalities by what they bound: u from above (p > 0), u from below (p < 0), x alone.
struct Inequalities {
  std::vector<Inequality> upper, lower, x_only;
  void clear() { upper.clear(), lower.clear(), x_only.clear(); }
  void add(const Inequality& c) { (std::abs(c.p) < kZeroCoefficient ? x_only : c.p > 0 ? upper : lower).push_back(c); }
};

URange u_range(const Inequalities& ineq, double x) {
  for (const Inequality& c : ineq.x_only)
    if (c.w - c.r * x < 0) return {1, 0};
  URange r;
  for (const Inequality& c : ineq.upper) r.hi = std::min(r.hi, (c.w - c.r * x) / c.p);
  for (const Inequality& c : ineq.lower) r.lo = std::max(r.lo, (c.w - c.r * x) / c.p);
  return r;
}

// -a <= dq u + ddq X <= a with X = x + k u (k = 0 at the interval's start, 2 ds at its end).
void add_acceleration(Inequalities& ineq, const PathGridPoint& g, const MotionLimits& lim, double k) {
  for (std::size_t j = 0; j < kJoints; ++j) {
    const double p = g.dq[j] + g.ddq[j] * k;
    // 0 u + 0 x <= a bounds nothing (d1 while drawing).
    if (std::abs(p) < kZeroCoefficient && g.ddq[j] == 0 && lim.acceleration[j] >= 0) continue;
    ineq.add({p, g.ddq[j], lim.acceleration[j]});
    ineq.add({-p, -g.ddq[j], lim.acceleration[j]});
  }
}

// Largest x in [0, x_hi] with a nonempty u range; the feasible set is an interval containing 0.
double largest_feasible_x(const Inequalities& ineq, double x_hi) {
  if (!u_range(ineq, x_hi).empty()) return x_hi;
  double lo = 0, hi = x_hi;
  for (int it = 0; it < kMaxBisections && hi - lo > kRelativeWidth * std::max(1.0, hi); ++it) {
    const double mid = 0.5 * (lo + hi);
    (u_range(ineq, mid).empty() ? hi : lo) = mid;
  }
  return lo;
}

}  // namespace

std::optional<PathTiming> time_optimal_timing(const std::vector<PathGridPoint>& grid, const MotionLimits& lim,
                                              double path_speed_max, std::string* why) {
  const std::size_t n = grid.size();
  PathTiming timing;
  if (n < 2) {
    timing.x.assign(n, 0.0);
    timing.t.assign(n, 0.0);
    return timing;
  }
  // Velocity bound per point (and the speed limit of the path parameter).
  std::vector<double> x_max(n);
  Inequalities ineq;
  for (std::size_t i = 0; i < n; ++i) {
    double v = path_speed_max;
    for (std::size_t j = 0; j < kJoints; ++j)
      if (std::abs(grid[i].dq[j]) > 0) v = std::min(v, lim.velocity[j] / std::abs(grid[i].dq[j]));
    x_max[i] = v * v;
    // Acceleration alone at this point (the maximum velocity curve).
    ineq.clear();
    add_acceleration(ineq, grid[i], lim, 0);
    x_max[i] = largest_feasible_x(ineq, x_max[i]);
  }
  // Backward pass: b[i] is the largest x_i from which x_N = 0 stays reachable.
  std::vector<double> b(n);
  b[n - 1] = 0;
  for (std::size_t i = n - 1; i-- > 0;) {
    const double ds = grid[i + 1].s - grid[i].s;
    ineq.clear();
    add_acceleration(ineq, grid[i], lim, 0);
    add_acceleration(ineq, grid[i + 1], lim, 2 * ds);
    ineq.add({2 * ds, 1, b[i + 1]});  // x_{i+1} <= b_{i+1}
    ineq.add({-2 * ds, -1, 0});       // x_{i+1} >= 0
    b[i] = largest_feasible_x(ineq, x_max[i]);
  }
  // Forward pass: from x_0 = 0, the largest acceleration that stays controllable.
  timing.x.assign(n, 0.0);
  timing.t.assign(n, 0.0);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double ds = grid[i + 1].s - grid[i].s;
    ineq.clear();
    add_acceleration(ineq, grid[i], lim, 0);
    add_acceleration(ineq, grid[i + 1], lim, 2 * ds);
    ineq.add({2 * ds, 1, b[i + 1]});
    ineq.add({-2 * ds, -1, 0});
    const double x = timing.x[i];
    const URange u = u_range(ineq, x);
    double x_next = x;
    if (ds > 0) {
      // The range is nonempty up to rounding; take its top and stay within the controllable set.
      const double u_top = u.empty() ? u.lo : u.hi;
      x_next = std::clamp(x + 2 * ds * u_top, 0.0, b[i + 1]);
    } else {
      x_next = std::min(x, b[i + 1]);
    }
    timing.x[i + 1] = x_next;
    double dt = 0;
    if (ds > 0) {
      const double speed_sum = std::sqrt(x) + std::sqrt(x_next);
      if (!(speed_sum > 0)) {
        if (why) *why = "no admissible speed at path parameter " + scara::format_fixed(grid[i].s, 6);
        return std::nullopt;
      }
      dt = 2 * ds / speed_sum;
    }
    timing.t[i + 1] = timing.t[i] + dt;
  }
  return timing;
}

double path_position(const std::vector<PathGridPoint>& grid, const PathTiming& timing, std::size_t i, double tau) {
  const double ds = grid[i + 1].s - grid[i].s;
  if (!(ds > 0)) return grid[i].s;
  const double u = (timing.x[i + 1] - timing.x[i]) / (2 * ds);
  const double s = grid[i].s + std::sqrt(timing.x[i]) * tau + 0.5 * u * tau * tau;
  return std::clamp(s, grid[i].s, grid[i + 1].s);
}

double LineProfile::s_at(double t) const {
  if (!(duration_s() > 0)) return t > 0 ? 1.0 : 0.0;
  t = std::clamp(t, 0.0, duration_s());
  const double s_ramp = 0.5 * accel_s * t_ramp_s * t_ramp_s;
  double s = 0;
  if (t <= t_ramp_s) {
    s = 0.5 * accel_s * t * t;
  } else if (t <= t_ramp_s + t_cruise_s) {
    s = s_ramp + v_peak * (t - t_ramp_s);
  } else {
    const double r = duration_s() - t;
    s = 1.0 - 0.5 * accel_s * r * r;
  }
  return std::clamp(s, 0.0, 1.0);
}

double LineProfile::t_at(double s) const {
  if (!(duration_s() > 0)) return 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const double s_ramp = 0.5 * accel_s * t_ramp_s * t_ramp_s;
  if (s <= s_ramp) return std::sqrt(2 * s / accel_s);
  if (s <= 1.0 - s_ramp) return t_ramp_s + (s - s_ramp) / v_peak;
  return duration_s() - std::sqrt(2 * (1.0 - s) / accel_s);
}

LineProfile line_profile(const JointArray& dq, const MotionLimits& lim) {
  double v = kInf, a = kInf;
  for (std::size_t j = 0; j < kJoints; ++j) {
    const double d = std::abs(dq[j]);
    if (d == 0) continue;
    v = std::min(v, lim.velocity[j] / d);
    a = std::min(a, lim.acceleration[j] / d);
  }
  LineProfile p;
  if (v == kInf) return p;
  p.accel_s = a;
  // Triangle when the peak speed is not reached within half the move.
  if (v * v / a >= 1.0) {
    p.t_ramp_s = std::sqrt(1.0 / a);
    p.v_peak = a * p.t_ramp_s;
  } else {
    p.v_peak = v;
    p.t_ramp_s = v / a;
    p.t_cruise_s = (1.0 - v * v / a) / v;
  }
  return p;
}

}  // namespace scara::compiler
