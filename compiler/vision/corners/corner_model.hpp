#pragma once
// How far the refined outline of an ideal blurred corner recedes from its vertex (internal):
// the model that tells a sharp corner rounded by the optics from a real fillet.
namespace scara::compiler::vision {

//! Share of a Gaussian-blurred (σ sigma_px) wedge of opening wedge_rad (0 < wedge < π) seen at
//! the point of its bisector at signed distance s_px from the vertex (s < 0: inside the wedge).
double blurred_wedge_level(double wedge_rad, double sigma_px, double s_px);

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
