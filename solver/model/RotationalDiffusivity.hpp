#pragma once
// Rotational diffusivity D̃_r = D_r/γ̇ (docs/model.md §2.2): a constant, or the extended tube
// model D̃_r(f) = C_D [ (6 φ α²/π) g(α, S2) ]^(−ν), g = (1 + π/α) + (2π/α − 1) S2²,
// with S2 = S2(f) of the current distribution.
namespace granlc::solver {

class RotationalDiffusivity {
 public:
  static RotationalDiffusivity constant(double dr);
  static RotationalDiffusivity tube(double cD, double nu, double alpha, double phi);

  bool dependsOnOrder() const { return tube_; }
  double value(double S2) const;
  // dD̃_r/dS2 (zero for a constant).
  double derivative(double S2) const;
  double cD() const { return cD_; }
  double nu() const { return nu_; }

 private:
  bool tube_ = false;
  double dr_ = 0.0, cD_ = 0.0, nu_ = 0.0, alpha_ = 1.0, phi_ = 0.0;
};

}  // namespace granlc::solver
