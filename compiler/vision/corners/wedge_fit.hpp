#pragma once
// A corner's vertex from the grey levels around it (internal): a Gaussian-blurred wedge fitted
// to the photo's pixels near the vertex, where the edge lines' fits leave them out.
#include <opencv2/core/mat.hpp>

#include <optional>
#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

//! A corner in the photo, px: its vertex and the unit directions of its two edges away from it
//! (the wedge is the smaller angle between them). Where the wedge and fillet fits start.
struct CornerRays {
  PointPx vertex_px;
  double a_dx = 1, a_dy = 0;  //!< first edge, away from the vertex
  double b_dx = 0, b_dy = 1;  //!< second edge, away from the vertex
};

//! Where to start: the corner, the blur, and the window's reach.
struct WedgeSeed {
  CornerRays corner;
  double sigma_px = 1;        //!< the edges' blur (σ of a Gaussian), px
  double reach_px = 10;       //!< pixels up to this far from the vertex are fitted, px
};

//! The fitted wedge, photo px.
struct WedgeFit {
  PointPx vertex_px;
  double opening_rad = 0;     //!< angle between the two edges
  double sigma_px = 0;        //!< fitted blur, including the pixel's box
  double inside_level = 0;    //!< grey level inside the wedge
  double outside_level = 0;   //!< grey level outside it
  double rms_level = 0;       //!< rms residual of the fitted pixels, grey levels
  int pixels = 0;             //!< pixels fitted
};

//! Where a blurred model takes Φ from: erfc, or the table (normal_cdf.hpp, within 6e-16 of it).
enum class NormalCdf { kErfc, kTable };

//! Grey level share (0 outside, 1 inside) of a wedge of opening wedge_rad with its vertex at the
//! origin and its bisector along +x, blurred with a Gaussian of σ sigma_px, at (x_px, y_px).
//! The wedge fit takes Φ from erfc (its vertex moves the sample programs' last digits with Φ's);
//! the fillet fit from the table.
double blurred_wedge_share(double wedge_rad, double sigma_px, double x_px, double y_px, NormalCdf cdf = NormalCdf::kErfc);

//! How that share changes as the wedge moves (same frame; each a closed form, Φ from the table).
struct WedgeShareSlopes {
  double vertex_x = 0, vertex_y = 0;  //!< per px the vertex moves along x, along y
  double sigma = 0;                   //!< per px of σ
  double first_edge = 0;              //!< per rad the edge at -β/2 turns counter-clockwise
  double second_edge = 0;             //!< per rad the edge at +β/2 turns counter-clockwise
};
WedgeShareSlopes blurred_wedge_share_slopes(double wedge_rad, double sigma_px, double x_px, double y_px);

//! A wedge between two edge directions (image axes), counter-clockwise from its first edge.
struct WedgeAngles {
  double first_rad = 0;    //!< the first edge's direction
  double opening_rad = 0;  //!< from it to the other edge, in (0, π)
};

//! The wedge between the corner's two edges (the smaller angle between them), or nothing when it
//! opens within 0.05 rad of 0 or π (no corner to fit).
std::optional<WedgeAngles> wedge_angles(const CornerRays& corner);

//! A pixel of a CV_8U photo and its grey level.
struct GreyPixel {
  int column = 0, row = 0;
  double level = 0;
};

//! The pixels of grey within window_px of vertex_px and within band_px of one of the two edges,
//! rays from the vertex at angle_a_rad and angle_b_rad (image axes): where a corner's fits look.
std::vector<GreyPixel> wedge_window(const cv::Mat& grey, PointPx vertex_px, double angle_a_rad, double angle_b_rad,
                                    double window_px, double band_px);

//! Fits the blurred wedge (vertex, both edge directions, σ, two levels) to the CV_8U grey
//! pixels within seed.reach_px of the seed's vertex and within about 3σ of its edges, by
//! Levenberg-Marquardt from the seed (K. Rohr, "Recognizing corners by fitting parametric
//! models", IJCV 9(3), 1992). Pixels outside the photo are left out. Nothing when the fit does
//! not converge, its two levels differ by under 8 grey levels, or the wedge it finds is not the
//! seed's (an edge turned by over 10°, σ off by over 2×, the vertex moved by over 3σ: on the
//! hard photo the edge lines put acute vertices up to 1 px off).
std::optional<WedgeFit> fit_wedge(const cv::Mat& grey, const WedgeSeed& seed);

}  // namespace scara::compiler::vision
