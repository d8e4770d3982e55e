#pragma once
// SphericalHarmonicBasis — the one place that fixes the spectral conventions of granlc.
//
// Coordinates (docs/model.md §1): x flow, y gradient, z vorticity. The harmonics use z (the
// vorticity axis) as their polar axis:
//     u = (sin θ cos φ, sin θ sin φ, cos θ),
// so the azimuth φ is the in-plane flow angle ϑ = atan2(u_y, u_x) of docs/model.md §1.
//
// Real orthonormal spherical harmonics (no Condon–Shortley phase):
//     Y_lm(θ, φ) = P̄_l^|m|(cos θ) · c_m(φ),
//     P̄_l^m(x)  = sqrt((2l+1)/(4π) · (l−m)!/(l+m)!) · P_l^m(x),
//     c_0 = 1,  c_m = √2 cos(mφ) (m > 0),  c_−m = √2 sin(mφ) (m > 0),
// so that ∫_{S²} Y_lm Y_l'm' dΩ = δ_ll' δ_mm'. A distribution is f(u) = Σ f_lm Y_lm(u);
// normalisation ∫ f dΩ = 1 means f_00 = 1/√(4π).
//
// Only even l appear (head–tail symmetry f(u) = f(−u)). With Symmetry::Reflection the
// basis keeps only even m as well: these are exactly the functions invariant under the
// reflection z → −z, which simple shear with a drive in the flow–gradient block preserves
// (docs/model.md §2.6). Symmetry::Full keeps all m.
//
// Ordering: l-major, then m ascending:
//     index(l, m) = offset(l) + (m + l)        (Full,       m = −l..l)
//     index(l, m) = offset(l) + (m + l)/2      (Reflection, m = −l, −l+2, ..., l)
// with offset(l) the number of coefficients of all even degrees below l.
//
// The object is immutable and cheap to copy.
#include <array>
#include <cstddef>
#include <vector>

namespace granlc::solver {

enum class Symmetry { Full, Reflection };

class SphericalHarmonicBasis {
 public:
  // lmax: even, >= 0.
  SphericalHarmonicBasis(int lmax, Symmetry symmetry);

  int lmax() const { return lmax_; }
  Symmetry symmetry() const { return symmetry_; }
  std::size_t size() const { return size_; }
  // Step between successive m of one degree (1 for Full, 2 for Reflection).
  int mStep() const { return symmetry_ == Symmetry::Full ? 1 : 2; }

  bool contains(int l, int m) const;
  std::size_t index(int l, int m) const;  // precondition: contains(l, m)
  std::size_t offset(int l) const;        // index of (l, −l)
  int degreeOf(std::size_t idx) const { return l_[idx]; }
  int orderOf(std::size_t idx) const { return m_[idx]; }

  // All Y_lm at one unit vector u (|u| = 1), in basis order.
  void evaluate(const std::array<double, 3>& u, double* out) const;
  std::vector<double> evaluate(const std::array<double, 3>& u) const;

  // Copy coefficients between bases (zero-padding or truncating in l; dropping odd m
  // when going Full -> Reflection).
  static std::vector<double> convert(const SphericalHarmonicBasis& from, const double* coeffs,
                                     const SphericalHarmonicBasis& to);

 private:
  int lmax_;
  Symmetry symmetry_;
  std::size_t size_;
  std::vector<int> l_, m_;
};

}  // namespace granlc::solver
