#pragma once
// Excluded-volume kernels V̄(cos χ) = Σ_k B_k P_k(cos χ) (even k) of the mean-field steric
// potential, and the Parsons–Lee / Carnahan–Starling density factor F(φ).
// Conventions: docs/model.md §2.1. The steric strengths are U_l = −F(φ) B_l.
#include <string>
#include <vector>

namespace granlc::solver {

// The largest aspect ratio the continuum commands accept (solve, equilibrium,
// compare-experiment): far beyond the paper's 1.2-9, and below the values at which the
// steric strengths overflow (U_l ~ alpha^2 phi) and the solver's tolerances underflow.
inline constexpr double kMaxAspectRatio = 100.0;
// The largest |U_l| given directly (equilibrium --u): the Maier-Saupe peak of width
// ~ |U|^(-1/2) is still resolved by the quadrature; far beyond it the node count overflows.
inline constexpr double kMaxStericStrength = 1e4;

enum class KernelKind {
  None,                   // dilute limit: V̄ ≡ 0
  SpheroidBernePechukas,  // paper default for spheroids: B2, B4 (O(β⁴) truncation)
  RodOnsager,             // cylinders, Onsager: B2, B4
  GaussianOverlap,        // V̄ = 8√(1 − β² cos²χ)/√(1 − β²), projected numerically on every even k ≤ lmax
};

KernelKind parseKernelKind(const std::string& name);  // "none", "spheroid-bp", "rod-onsager", "gaussian-overlap"
std::string kernelKindName(KernelKind kind);

// Parsons–Lee factor F(φ) = φ(1 − 3φ/4)/(1 − φ)², φ ∈ (0, 1).
double parsonsLeeFactor(double phi);

// Bretherton parameter β = (α² − 1)/(α² + 1).
double brethertonBeta(double alpha);

// Immutable table of Legendre coefficients B_k, k = 0..lmax (odd k are zero).
class ExcludedVolumeKernel {
 public:
  // alpha >= 1 (else ParameterError("alpha", ">= 1", ...)), lmax >= 0. lmax: highest degree kept (only used by numerically projected kernels; the
  // paper kernels have B_k = 0 for k > 4 whatever lmax is).
  ExcludedVolumeKernel(KernelKind kind, double alpha, int lmax);

  KernelKind kind() const { return kind_; }
  double alpha() const { return alpha_; }
  // B_k; zero for odd k and for k beyond the kernel's degree or beyond lmax.
  // The paper kernels (spheroid-bp, rod-onsager) give B2 and B4 only (B0 = 0: a constant
  // potential, not part of their formulas) and ignore lmax. gaussian-overlap: B0 = ⟨V̄⟩,
  // the isotropic average, = 4 + 4 asin(β)/(β√(1−β²)); every B_k accurate to ~1e-16·B0
  // (composite Gauss–Legendre, self-checked; see ExcludedVolumeKernel.cpp).
  double B(int k) const;
  // Highest k with B_k != 0 (0 for None; 4 for the paper kernels; <= lmax otherwise).
  int degree() const { return degree_; }
  // Steric strengths U_k = −F(φ) B_k for every stored k: k = 0..lmax for the numerically
  // projected kernels, k = 0..4 for the paper kernels (whatever lmax), k = 0 for None.
  // Throws ParameterError("phi", ...) outside (0, 1).
  std::vector<double> stericStrengths(double phi) const;

 private:
  KernelKind kind_;
  double alpha_;
  int degree_ = 0;
  std::vector<double> b_;
};

}  // namespace granlc::solver
