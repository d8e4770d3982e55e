#pragma once
// SphericalGrid: Gauss–Legendre nodes in x = cos θ times a uniform azimuth grid.
// Conventions of SphericalHarmonicBasis.hpp (polar axis z). Grid values are stored
// ring-major: value[i * nPhi() + j] at (θ_i, φ_j), φ_j = 2π j / nPhi.
//
// The quadrature Σ_ij w_i (2π/nPhi) g(θ_i, φ_j) integrates exactly every g whose
// Legendre degree in x is < 2 nTheta and whose azimuthal frequency is < nPhi.
#include <array>
#include <cstddef>
#include <vector>

namespace granlc::solver {

class SphericalGrid {
 public:
  SphericalGrid(int nTheta, int nPhi);

  // The smallest grid on which products of total degree `degree` (e.g. 2L + extra for the
  // projection of a product of two degree-L fields and a degree-`extra` field on degree ≤ L)
  // are integrated exactly, with nPhi an FFT-friendly even number.
  static SphericalGrid forDegree(int degree);

  int nTheta() const { return nTheta_; }
  int nPhi() const { return nPhi_; }
  std::size_t size() const { return static_cast<std::size_t>(nTheta_) * nPhi_; }
  double cosTheta(int i) const { return x_[i]; }
  double sinTheta(int i) const { return s_[i]; }
  double weight(int i) const { return w_[i]; }  // Gauss–Legendre weight in x (Σ w = 2)
  double phi(int j) const;
  // Quadrature weight of node (i, j): w_i · 2π / nPhi.
  double area(int i) const;
  std::array<double, 3> point(int i, int j) const;
  // ∫ g dΩ by the grid quadrature.
  double integrate(const double* g) const;

 private:
  int nTheta_, nPhi_;
  std::vector<double> x_, s_, w_;
};

}  // namespace granlc::solver
