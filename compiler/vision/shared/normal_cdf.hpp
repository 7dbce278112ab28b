#pragma once
// Φ, the standard normal distribution function: the share of a Gaussian blur's weight on one
// side of a straight edge, used by every blurred-shape model (corner, wedge, bar, fillet).
namespace scara::compiler::vision {

//! Φ(z) = erfc(-z/√2) / 2.
double normal_cdf(double z);

//! Φ(z) from a table of quintic Hermite pieces, within 6e-16 of normal_cdf and a few times
//! faster: for the fillet and thin-bar models (tens of millions of terms a photo). The wedge fit
//! and the corner model keep normal_cdf: there a change of 1e-16 moves the sample programs' last
//! digits (samples/golden), here it does not.
double fast_normal_cdf(double z);

}  // namespace scara::compiler::vision
