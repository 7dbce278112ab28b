#pragma once
// A corner's fillet radius from the grey levels around it (internal): a Gaussian-blurred wedge
// minus its fillet's cap, its edges held where the edge lines put them, fitted to the photo.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <vector>

#include "compiler/camera/pixel_point.hpp"
#include "compiler/vision/corners/wedge_fit.hpp"

namespace scara::compiler::vision {

class WorkBudget;

//! The corner (photo px), the blur, and how far along each edge the pixels show nothing but that
//! edge.
struct FilletSeed {
  CornerRays corner;
  double sigma_px = 1;        //!< the edges' blur (σ of a Gaussian), px
  double clear_px = 10;       //!< pixels up to this far from the vertex see no other corner, px
  double max_radius_px = 6;   //!< radii are searched from 0 to this, px
};

//! The fitted radius and what the pixels say about it.
struct FilletFit {
  double radius_px = 0;       //!< the radius of least squares, px
  double radius_low_px = 0;   //!< the radii within 3 standard errors of the fit (the profile's), from
  double radius_high_px = 0;  //!< to
  double searched_to_px = 0;  //!< the largest radius searched (the seed's), px
};

//! Grey level share (0 outside, 1 inside) of the cap a fillet of radius radius_px cuts from a
//! wedge of opening wedge_rad (vertex at the origin, bisector along +x: the region between the
//! vertex, the two tangent points and the arc), blurred with a Gaussian of σ sigma_px, at
//! share(x_px, y_px). The filleted wedge's share is blurred_wedge_share (wedge_fit.hpp) minus
//! this. Within 3e-5 of the exact integral wherever the radius is up to 12 px and σ from 0.5 px
//! (corners_test.cpp); what depends on the fillet alone (the quadrature's depths and widths)
//! is worked out once, for the many pixels of a fit.
class BlurredFilletCap {
 public:
  BlurredFilletCap(double wedge_rad, double radius_px, double sigma_px);
  double share(double x_px, double y_px) const;
  //! The quadrature's nodes (a share's cost): more where the cap is many σ deep.
  int nodes() const { return static_cast<int>(open_.size() + arc_.size()); }

 private:
  struct Node {
    double u = 0, w = 0, disk = 0;  // depth along the bisector, the wedge's and the disk's half-widths, in σ
    double weight = 0;              // the rule's weight, times the piece's Jacobian and the Gaussian's normalisation
  };
  bool cap_ = false;
  double sigma_ = 1, tangent_x_ = 0, half_chord_ = 0;
  std::vector<Node> open_, arc_;  // before the disk, along the arc (each may be empty)
};

//! Fits B + (A - B) (wedge - cap(R)) to the CV_8U grey pixels within seed.clear_px of the vertex
//! (and the tangent points of a fillet of half the largest radius, plus the band) and within
//! 3σ + 1.5 px of an edge, the edges and σ held near the seed's: for the R of a 0.25 px grid
//! (a scan every px and the steps about its best; the interval's ends from the scan, then its steps) the
//! levels A, B and five small moves of the wedge (its vertex, σ, both edges' angles, linearised)
//! by linear least squares, the minimum refined by a parabola; then once more about the wedge
//! so moved. The interval is the profile's, its variance inflated by the residuals' correlation
//! between nearby pixels as it weighs on the cap's change with R. Nothing when fewer than 20
//! pixels lie in the window, the levels differ by under 8 grey levels, or the moves exceed σ
//! (vertex), σ/2 or 0.1 rad, or budget (when given) was spent before it began (it takes what
//! the fit did from it).
std::optional<FilletFit> fit_fillet(const cv::Mat& grey, const FilletSeed& seed, WorkBudget* budget = nullptr);

}  // namespace scara::compiler::vision
