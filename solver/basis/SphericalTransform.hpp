#pragma once
// SphericalTransform: spectral <-> grid transforms for a SphericalHarmonicBasis on a
// SphericalGrid (Legendre sums as dense matrix products per m, FFTW in azimuth).
//
// Grid fields are stored ring-major over the *active rings* (see rings()):
//   * Symmetry::Full       — every Gauss–Legendre ring, i = 0..nTheta−1;
//   * Symmetry::Reflection — only the northern rings (x = cos θ ≥ 0). Every field of such a
//     basis is reflection-symmetric, so the southern half is implied: scalars and the φ
//     component of tangent vectors are even in x, the θ component is odd.
// value[r * nPhi + j] is at (θ_r, φ_j).
//
// Tangent vector fields are given by their components on (e_θ, e_φ).
// Not thread-safe (owns FFT work buffers): use one transform per thread.
#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "solver/basis/SphericalGrid.hpp"
#include "solver/basis/SphericalHarmonicBasis.hpp"

namespace granlc::solver {

class SphericalTransform {
 public:
  SphericalTransform(SphericalHarmonicBasis basis, SphericalGrid grid);
  ~SphericalTransform();
  SphericalTransform(const SphericalTransform&) = delete;
  SphericalTransform& operator=(const SphericalTransform&) = delete;

  const SphericalHarmonicBasis& basis() const { return basis_; }
  const SphericalGrid& grid() const { return grid_; }
  int rings() const { return nRings_; }
  int nPhi() const { return grid_.nPhi(); }
  std::size_t gridSize() const { return static_cast<std::size_t>(nRings_) * grid_.nPhi(); }
  // Quadrature weight of an active-ring node (includes the implied mirror ring).
  double area(int ring) const { return area_[ring]; }
  // ∫ g dΩ over the whole sphere for a grid scalar of this basis' symmetry.
  double integrate(const double* g) const;

  // grid = Σ c_lm Y_lm, using only degrees l <= lmax (lmax < 0: all).
  void synthesize(const double* coeffs, double* grid, int lmax = -1);
  // coeffs_lm = ∫ g Y_lm dΩ (exact for band-limited g within the grid's degree).
  void analyze(const double* grid, double* coeffs);
  // (∂_θ f, (1/sin θ) ∂_φ f) of f = Σ c_lm Y_lm, degrees l <= lmax.
  void synthesizeGradient(const double* coeffs, double* gTheta, double* gPhi, int lmax = -1);
  // Coefficients of ∇·V for the tangent field V = vTheta e_θ + vPhi e_φ, computed as
  // −∫ ∇Y_lm · V dΩ (exact when the integrand is within the grid's degree).
  void analyzeDivergence(const double* vTheta, const double* vPhi, double* coeffs);

 private:
  struct Order;  // the Legendre tables of one m
  void legendreSynthesis(const Eigen::MatrixXd Order::*table, const double* coeffs, int lmax);
  void fourierSynthesis(double* grid);
  void fourierAnalysis(const double* grid);

  SphericalHarmonicBasis basis_;
  SphericalGrid grid_;
  int nRings_;
  int nFreq_;
  std::vector<double> area_;
  std::vector<Order> orders_;
  // FFT work buffers (FFTW-allocated) and plans.
  double* real_ = nullptr;
  std::complex<double>* spec_ = nullptr;
  void* planC2R_ = nullptr;
  void* planR2C_ = nullptr;
  Eigen::MatrixXd work_, work2_;
};

}  // namespace granlc::solver
