#pragma once
// Normalised associated Legendre functions P̄_l^m(x) of SphericalHarmonicBasis.hpp
// (no Condon–Shortley phase), by the standard stable three-term recurrence in l.
#include <vector>

namespace granlc::solver {

// P̄_l^m(x) for l = m..lmax, written to out[l - m]. Values that underflow are zero.
void associatedLegendre(int m, int lmax, double x, double* out);

// dP̄_l^m/dθ at x = cos θ (sin θ = s > 0) for l = m..lmax from the values p[l - m]
// produced by associatedLegendre(m, lmax, x, p).
void associatedLegendreDTheta(int m, int lmax, double x, double s, const double* p, double* out);

}  // namespace granlc::solver
