#pragma once
// Parts and gaps a few px wide standing on a straight edge (spikes and slots), rebuilt from a
// model of the blurred bar fitted to the photo's pixels (internal).
#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include <array>
#include <optional>
#include <vector>

#include "compiler/camera/pixel_point.hpp"

namespace scara::compiler::vision {

class WorkBudget;

//! A stretch of a mask contour that goes out and comes back along two parallel sides at most
//! max_width_px apart: a bar standing on the rest of the outline.
struct Hairpin {
  std::size_t apex = 0;   //!< contour index of the bar's end
  std::size_t reach = 0;  //!< contour[apex ± reach] are the first points off the bar, on its base
};

//! Every hairpin of a closed contour whose sides stay parallel (their spacing within 1.8 px,
//! growing by under 0.1 px a step) for at least 10 contour steps from the end, at most
//! max_width_px apart, and then turn away onto a base (their spacing grows by at least 4 px
//! over the next 6 steps).
std::vector<Hairpin> find_hairpins(const std::vector<cv::Point>& contour, double max_width_px);

//! A rectangular bar of width_px on a straight edge perpendicular to it, in the frame of
//! `origin` and unit `axis` (v along the axis, from the base towards the end; u across, the
//! axis turned +90°): the bar level over u_c ± w/2 between the base and the end, and beyond the
//! base (the part it stands on: the object for a spike, the ground for a slot), the surround
//! level elsewhere, blurred with a Gaussian of sigma_px.
struct BlurredBar {
  PointPx origin;
  double axis_x = 1, axis_y = 0;
  double centre_px = 0, width_px = 2, base_px = -10, end_px = 0, sigma_px = 1;
  //! The base's and the end's lines v = base_px + base_slope (u - centre_px), and the same for
  //! the end: a rectangle's image through a camera that scales x and y differently, or tilts,
  //! is a parallelogram.
  double base_slope = 0, end_slope = 0;
  //! What it stands on ends flush with the bar's side at u_c - w/2 (-1) or u_c + w/2 (+1), or
  //! reaches past both sides (0).
  int flush_side = 0;
  double bar_level = 0, surround_level = 255;
  double rms = 0;             //!< fit: rms residual over its pixels, grey levels
  double width_error_px = 0;  //!< fit: standard error of width_px
};

//! The model's grey level at the photo point (x_px, y_px). Separable (the slopes are small):
//! across the bar Φ((u - u_c + w/2)/σ) - Φ((u - u_c - w/2)/σ), along it Φ((v - base)/σ) - Φ((v - end)/σ),
//! plus Φ((base - v)/σ) for what it stands on (base and end on their lines at u), times
//! Φ(±(u - u_c ± w/2)/σ) when that is flush with a side.
double blurred_bar_level(const BlurredBar& bar, double x_px, double y_px);

//! The same, and its derivatives in the bar's turn about its origin (rad) and in centre_px,
//! width_px, base_px, end_px, sigma_px, bar_level, surround_level, base_slope and end_slope, in
//! that order (the fit's parameters).
double blurred_bar_level(const BlurredBar& bar, double x_px, double y_px, std::array<double, 10>& gradient);

//! Least-squares fit (Levenberg-Marquardt, 100 evaluations at most) of every parameter of `guess` but its frame origin
//! and flush_side (its axis may turn) to the grey levels of the pixels within 4 px of the
//! guessed bar extended by 6 px beyond its end, and of its base's edge 7 px either side. Where
//! the fitted end (or base) lies more than 3 px beyond the guess's, the fit is repeated from
//! there (up to 6 px farther each time, three times): the mask stops short of a thin bar's end.
//! Nothing when the guess leaves the photo, the fit is not finite, or no end or base is found
//! within 6 px of the last guess's, or budget (when given) was spent before a try began.
std::optional<BlurredBar> fit_blurred_bar(const cv::Mat& grey, BlurredBar guess, WorkBudget* budget = nullptr);

//! The first guess of a hairpin's bar: its frame from the contour (pixel centres), its width
//! from the sides' spacing, its levels the object's and the ground's (the bar's the object's
//! when bar_is_object, a spike; else the ground's, a slot), σ 1 px.
BlurredBar guess_bar(const std::vector<cv::Point>& contour, const Hairpin& hairpin, bool bar_is_object,
                     double object_level, double ground_level);

//! A fit that describes a bar near its guess: end and base at most 3 px inside the guess's, width
//! 0.5 px to max_width_px and at least 4 of its standard errors (resolved against the photo's
//! noise), σ 0.3-2.5 px, slopes under 0.2, the guess's contrast sign and at least min_contrast,
//! residual rms under 8 % of the contrast.
bool fits_a_bar(const BlurredBar& fit, const BlurredBar& guess, double max_width_px, double min_contrast);

//! The bar's outline: its two base corners and two end corners, in the order that continues a
//! ring arriving at the base from the side of `from`.
std::vector<PointPx> bar_corners(const BlurredBar& bar, PointPx from);

//! Replaces the points of `ring` that came from the hairpin's contour points (contour_index
//! gives each ring point's, the contour has contour_size points) and lie on the bar or on its
//! base within 2.5 σ + 0.5 px of it by the bar's four corners. False (ring unchanged) when no
//! such point is left.
bool replace_bar_outline(RingPx& ring, std::vector<std::size_t>& contour_index, std::size_t contour_size,
                         const Hairpin& hairpin, const BlurredBar& bar);

}  // namespace scara::compiler::vision
