#pragma once
// 2D projection of a uniaxial orientation distribution, for camera-type experiments
// (paper, main text after Fig. 3; docs/model.md §1).
//
// What θ_2d is. Take the plane Π that contains the director n (for a camera: the image
// plane, which contains n), with an in-plane unit vector m ⟂ n and the normal k. Each axis
// u is seen as its projection u_Π = (u·n) n + (u·m) m; θ_2d is the angle of that projected
// line measured from n within Π: θ_2d = atan2(u·m, u·n), folded by head–tail symmetry
// (u ~ −u turns the projected line by π) into [−90°, 90°).
//
// Derivation. Write u = cos ε (cos ψ n + sin ψ m) + sin ε k (ε: elevation out of Π,
// dΩ = cos ε dε dψ). Then u·n = cos ε cos ψ, θ_2d = ψ, and for f(u) = f̄(θ) with
// cos θ = |u·n|,
//     p(ψ) = ∫ f cos ε dε (both hemispheres) = 4 ∫₀^{π/2} f̄(arccos(cos ε |cos ψ|)) cos ε dε.
// With t = |cos ψ| cos ε this is the formula of docs/model.md §1 and the paper
//     g(θ_2d) ∝ 1/|cos θ_2d| ∫₀^{|cos θ_2d|} t f̄(arccos t)/√(cos²θ_2d − t²) dt,
// and with t = c sin s (c = |cos θ_2d|) the endpoint singularity disappears:
//     G(θ_2d) = ∫₀^{π/2} sin s f̄(arccos(c sin s)) ds       (smooth; G(±90°) = f̄(90°)).
// Normalisation: ∫_{−π/2}^{π/2} p dψ = ∫_{S²} f dΩ, so
//     g(θ_2d) = G(θ_2d) / (π H),   H = ∫₀^{π/2} f̄(θ) sin θ dθ,
// normalised to ∫_{−π/2}^{π/2} g dθ_2d = 1 (per radian) whatever the normalisation of f̄.
// The paper's 1/π prefactor is this with H = 1, i.e. f normalised as ∫₀^{π/2} f sin θ dθ = 1.
// tests/solver/test_projection2d.cpp checks the formula (docs/model.md §1.9) against direct
// sampling of a Maier–Saupe f projected onto a plane containing n: they agree within the
// sampling error.
//
// Experiments report the in-plane distribution about the flow direction, with the mean
// in-plane angle set by the measured alignment: densityShifted(θ, mean) = g(θ − mean), the
// difference wrapped into [−π/2, π/2).
//
// Integrals by GSL QAG (relative tolerance relTol); f̄ must be finite on [0, π/2].
// Not thread-safe only in that f̄ itself may not be; the object is immutable.
#include <functional>
#include <vector>

namespace granlc::solver {

class Projection2D {
 public:
  // fbar(θ): density per solid angle about the director, θ ∈ [0, π/2] in radians
  // (any positive normalisation).
  explicit Projection2D(std::function<double(double)> fbar, double relTol = 1e-10);

  // g(θ_2d) per radian, θ_2d in radians (any value; folded with period π).
  double density(double theta2d) const;
  // g(θ_2d − mean), the difference wrapped into [−π/2, π/2).
  double densityShifted(double theta2d, double mean) const;
  // g on a grid given in degrees, returned per degree (∫ g dθ_2d[deg] = 1), shifted by meanDeg.
  std::vector<double> densityPerDegree(const std::vector<double>& theta2dDeg,
                                       double meanDeg = 0.0) const;
  // Bin averages of g (per radian) on edges in radians (strictly increasing, spanning at
  // most π), shifted by mean; Gauss–Legendre with nodesPerBin nodes per bin.
  std::vector<double> binAverages(const std::vector<double>& edges, double mean = 0.0,
                                  int nodesPerBin = 8) const;

  // H = ∫₀^{π/2} f̄ sin θ dθ.
  double hemisphereIntegral() const { return h_; }
  // The unnormalised G(θ_2d) = ∫₀^{π/2} sin s f̄(arccos(|cos θ_2d| sin s)) ds.
  double projectedIntegral(double theta2d) const;

 private:
  double integrate(const std::function<double(double)>& f, double a, double b) const;
  std::function<double(double)> fbar_;
  double relTol_;
  double h_ = 0.0;
};

}  // namespace granlc::solver
