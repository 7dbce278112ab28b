#pragma once
// Rebuilds sharp corners that blur and edge refinement rounded (internal).
#include <functional>
#include <optional>

#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/corners/fillet_fit.hpp"

namespace scara::compiler::vision {

//! Tuning of corner rebuilding.
struct CornerSharpening {
  double min_turn_deg = 20;       //!< corners turning less than this are left alone, degrees
  //! At an edge's end with no paired corner, points within this arc length of the candidate
  //! are left out of its line; a rounding may depart from both lines within 2 max(this, reach)
  //! of their vertex, px.
  double trim_px = 5;
  double straight_rms_px = 0.2;   //!< an edge counts as straight when its line fit rms is below this, px
  double blur_sigma_px = 0.8;     //!< the blur of the ring's edges (σ of a Gaussian, px), from refine_ring
  //! The smallest fillet radius that must stay round, px: where the photo gives no radius (or
  //! none it bounds, or the corner is acute), a corner is rebuilt when its outline recedes from the edges' intersection by less than halfway
  //! between what the corner model (corner_model.hpp) predicts for a sharp corner and for a
  //! fillet of this radius.
  double kept_fillet_px = 3;
  double dp_tolerance_px = 0.7;   //!< Douglas-Peucker tolerance that finds corner candidates, px
  //! Rebuilt corners of an opening below this are handed to the vertex refiner, and get no
  //! fillet radius, degrees (the lines' intersection multiplies their lateral error by
  //! 1/(2 sin(opening/2))).
  double refine_opening_below_deg = 50;
};

//! A rebuilt corner as its edge lines give it, ideal px.
struct CornerVertex {
  PointPx vertex_px;          //!< the lines' intersection
  double a_dx = 1, a_dy = 0;  //!< unit direction of one edge, away from the vertex
  double b_dx = 0, b_dy = 1;  //!< of the other
  double reach_px = 0;        //!< how far from the vertex the corner disturbs its edges (left out of the lines)
  double clear_px = 0;        //!< how far from the vertex the nearer of its edges' fitted stretches ends
};

//! Locates a rebuilt corner's vertex anew (from the photo's grey levels); nothing keeps the lines'.
using VertexRefiner = std::function<std::optional<PointPx>(const CornerVertex&)>;

//! A corner's fillet radius from the photo's grey levels (fillet_fit.hpp), at the lines' vertex.
using FilletEstimator = std::function<std::optional<FilletFit>(const CornerVertex&)>;

//! How many of a ring's corners were rebuilt sharp, and how many replaced by an arc of the radius
//! the photo allows.
struct RebuiltCorners {
  int sharp = 0;
  int arcs = 0;
};

//! For every corner between two straight edges (found by Douglas-Peucker, each edge a
//! total-least-squares line through its points away from the corners), replaces the
//! rounded points near the corner by the intersection of the two lines when the rounding is
//! the blur's, not a fillet's: by the radius estimate_fillet fits to the photo where it gives
//! one (corners of an opening below tuning.refine_opening_below_deg are not fitted), else by the
//! corner model's recession. Curves, short edges, shallow corners and fillets are left
//! untouched, but a fillet the photo bounds is replaced by the arc of the smallest radius the
//! photo allows, tangent to both lines, where its tangent points lie within the points replaced. A rebuilt corner of an opening
//! below tuning.refine_opening_below_deg takes its vertex from refine_vertex when that gives one.
//! Returns how many corners were rebuilt each way.
RebuiltCorners sharpen_corners(RingPx& ring, const CornerSharpening& tuning, const VertexRefiner& refine_vertex = {},
                               const FilletEstimator& estimate_fillet = {});

}  // namespace scara::compiler::vision
