#pragma once
// Φ, the standard normal distribution function: the share of a Gaussian blur's weight on one
// side of a straight edge, used by every blurred-shape model (corner, wedge, bar, fillet).
namespace scara::compiler::vision {

//! Φ(z) = erfc(-z/√2) / 2.
double normal_cdf(double z);

//! Φ(z) from a table of quintic Hermite pieces, within 6e-16 of normal_cdf and a few times
//! faster: for the fillet model's sums (tens of millions of terms a photo, linear least squares).
//! The iterative fits keep normal_cdf: their stopping tests turn a change of 1e-16 in it into
//! one of 1e-8 in what they fit, which the programs' last digits show.
double fast_normal_cdf(double z);

}  // namespace scara::compiler::vision
