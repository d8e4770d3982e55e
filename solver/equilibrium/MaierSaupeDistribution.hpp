#pragma once
// MaierSaupeDistribution: the uniaxial (extended) Maier–Saupe orientation distribution
//
//   f(u) = exp(h(x)) / (4π Z),   x = cos θ = u·n,   h(x) = Σ_{l even ≥ 2} h_l P_l(x),
//   Z = ∫_0^1 exp(h(x)) dx,      h_l = U_l S_l (docs/model.md §2.1, Eq. 2),
//
// normalised per solid angle: ∫_{S²} f dΩ = 1 (docs/model.md §1). f is even in x (head–tail
// symmetry), so f = Σ_l a_l P_l(x) has only even l, with
//   a_l = (2l+1)/(4π) · S_l,   S_l = ⟨P_l(u·n)⟩ = ∫ f P_l dΩ,   a_0 = 1/(4π).
// In the orthonormal real spherical harmonics with the director along z, the only nonzero
// coefficients are f_l0 = √(4π/(2l+1)) · a_l.
//
// Polar distribution about the director (docs/model.md §1), θ = arccos|u·n| ∈ [0, π/2]:
//   f̄(θ) = f(cos θ)                       (density per solid angle, azimuthal average)
//   f̃(θ) = 4π f̄(θ) sin θ                   (pdf of θ per radian, ∫_0^{π/2} f̃ dθ = 1).
//
// All integrals use a Gauss–Legendre rule on [0, 1] in long double (EquilibriumQuadrature),
// with the number of nodes chosen from the sharpness of exp(h) and from the highest
// Legendre degree requested; ln Z is kept separately so that very sharp distributions
// (|h| in the thousands) neither overflow nor lose accuracy. S_l and a_l/a_0 are accurate
// to ~1e-16 absolute (checked in tests against independent adaptive quadrature).
#include <vector>

namespace granlc::solver {

class MaierSaupeDistribution {
 public:
  // The isotropic distribution f = 1/(4π).
  MaierSaupeDistribution();
  // From steric strengths U_l and order parameters S_l (both indexed by l = 0, 1, ...;
  // l = 0 and odd l are ignored; missing entries are 0): h_l = U_l S_l.
  MaierSaupeDistribution(const std::vector<double>& U, const std::vector<double>& S);
  // Directly from the field coefficients h_l (index l; l = 0 and odd l ignored).
  static MaierSaupeDistribution fromField(const std::vector<double>& h);

  // Field coefficients h_l, l = 0..L (h_0 = 0, odd = 0).
  const std::vector<double>& field() const { return h_; }
  // h(x) = Σ h_l P_l(x).
  double exponent(double cosTheta) const;
  // ln Z, Z = ∫_0^1 exp(h(x)) dx (Z = 1 for the isotropic state).
  double logZ() const { return logZ_; }

  // f(u) per solid angle as a function of cos θ = u·n ∈ [−1, 1].
  double value(double cosTheta) const;
  // ⟨P_l⟩ for l = 0..lmax (1, 0, S_2, 0, S_4, ...).
  std::vector<double> orderParameters(int lmax) const;
  double orderParameter(int l) const;
  // Legendre coefficients a_l, l = 0..lmax, of f = Σ a_l P_l(cos θ) (odd l are 0).
  std::vector<double> legendreCoefficients(int lmax) const;

  // f̄(θ) and f̃(θ) at polar angles θ (radians, folded: |cos θ| is used).
  std::vector<double> fBar(const std::vector<double>& thetaRad) const;
  std::vector<double> fTilde(const std::vector<double>& thetaRad) const;

  // The same on `bins` equal bins of θ ∈ [0, π/2], as exact bin averages (what a
  // histogram of samples estimates): binnedFTilde[i] = P(θ ∈ bin i)/Δθ (per radian,
  // Σ binnedFTilde·Δθ = 1), binnedFBar[i] = P(θ ∈ bin i)/Ω_i with Ω_i the solid angle of
  // the bin on both hemispheres, 4π(cos θ_i − cos θ_{i+1}).
  std::vector<double> binnedFTilde(int bins) const;
  std::vector<double> binnedFBar(int bins) const;
  // Bin centres in degrees for `bins` equal bins on [0°, 90°].
  static std::vector<double> binCentresDeg(int bins);
  // Probability of θ ∈ bin i for each of `bins` equal bins (sums to 1).
  std::vector<double> binProbabilities(int bins) const;

  // Number of Gauss–Legendre nodes on [0, 1] used for integrands up to Legendre degree
  // lmax (public for the stability analysis of EquilibriumSolver and for tests).
  int quadratureNodes(int lmax) const;

 private:
  void normalise();
  long double exponentLong(long double x, std::vector<long double>& p) const;

  std::vector<double> h_;  // h_l, l = 0..L
  double logZ_ = 0.0;
  double hmax_ = 0.0;  // max of h on [0, 1] (nodes and end points), subtracted before exp
};

}  // namespace granlc::solver
