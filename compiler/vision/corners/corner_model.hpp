#pragma once
// How far the refined outline of an ideal blurred corner recedes from its vertex (internal):
// the model that tells a sharp corner rounded by the optics from a real fillet.
#include <vector>

namespace scara::compiler::vision {

//! Share of a Gaussian-blurred (σ sigma_px) wedge of opening wedge_rad (0 < wedge < π) seen at
//! the points of its bisector at signed distances s = from_px + i step_px from the vertex (s < 0:
//! inside the wedge), i = 0, 1, ..., from_px a multiple of step_px: ∫ φσ(x + s) (2 Φ(x tan(β/2) / σ)
//! - 1) dx over x > 0 (the Gaussian's integral across the wedge is exact), by Simpson's rule on
//! one grid for all the points, every step_px / k from the vertex (k >= 4, even, at least 20
//! nodes a σ and a σ / tan(β/2)) and within 7σ of the point, extrapolated from every other node:
//! the wedge's width term is worked out once a node and the Gaussian's weight once an offset, so
//! a level costs multiply-adds. Within 1e-10 of the integral (corners_test.cpp).
class BlurredWedgeBisector {
 public:
  BlurredWedgeBisector(double wedge_rad, double sigma_px, double from_px, double step_px);
  double level(int i) const;

 private:
  double sigma_, from_, h_;
  int per_step_ = 4, reach_ = 0;  // nodes a step (h_ = step / per_step_); the weights' reach, nodes
  std::vector<double> width_;     // 2 Φ(x tan(β/2) / σ) - 1 at the nodes x = j h
  std::vector<double> weight_;    // φσ at j h from the point
};

//! Distance (px) from the vertex of a sharp corner of opening wedge_rad, blurred with σ
//! sigma_px, to the point where the edge refinement (subpixel_edges.cpp: mid-level between
//! local levels 2-3 px either side, re-centred once) puts the outline on the bisector. The
//! same for a convex corner (the object's wedge) and a reflex one (the ground's wedge).
double sharp_corner_recession_px(double wedge_rad, double sigma_px);

//! The same for a corner rounded with radius radius_px: the arc's own distance from the
//! vertex, R (1/sin(wedge/2) - 1), plus the iso-line's inward bias on a curve, σ²/(2R).
double fillet_recession_px(double wedge_rad, double radius_px, double sigma_px);

//! Points of an edge closer to a corner than this (px) see the other edge, in their own blurred
//! profile (within 3σ) or in their level samples 2-3 px deep (within 2σ of them), and are left
//! out of the edge's line fit.
double corner_reach_px(double wedge_rad, double sigma_px);

}  // namespace scara::compiler::vision
