#pragma once
// Test outlines in the reference robot's workspace (base frame, mm).
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "geometry/polygon.hpp"

namespace scara::compiler::testing {

inline geometry::RingMm square_ring(double cx, double cy, double side, bool ccw = true) {
  const double h = side / 2;
  geometry::RingMm r{{{cx - h, cy - h}, {cx + h, cy - h}, {cx + h, cy + h}, {cx - h, cy + h}}};
  if (!ccw) r.points = {r.points[0], r.points[3], r.points[2], r.points[1]};
  return r;
}

inline geometry::ShapeMm square(double cx, double cy, double side) { return {square_ring(cx, cy, side), {}}; }

//! A random star-shaped polygon (CCW) around (cx, cy): n vertices at radii in [r_min, r_max].
inline geometry::RingMm random_ring(std::mt19937_64& rng, double cx, double cy, double r_min, double r_max, int n) {
  std::uniform_real_distribution<double> radius(r_min, r_max), jitter(-0.3, 0.3);
  geometry::RingMm ring;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.5 + jitter(rng)) / n;
    const double r = radius(rng);
    ring.points.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return ring;
}

}  // namespace scara::compiler::testing
