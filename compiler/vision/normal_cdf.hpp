#pragma once
// Φ, the standard normal distribution function: the share of a Gaussian blur's weight on one
// side of a straight edge, used by every blurred-shape model (corner, wedge, bar). From a table
// of quintic Hermite pieces, within 6e-16 of 0.5 erfc(-z/√2) and a few times faster: the fits
// evaluate it tens of millions of times a photo.
namespace scara::compiler::vision {

double normal_cdf(double z);
double fast_normal_cdf(double z);

}  // namespace scara::compiler::vision
