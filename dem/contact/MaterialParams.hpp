#pragma once
// Elastic constants of the grain material, from the physical inputs of docs/model.md §1/§3:
// Young's modulus E = κ^{3/2} P (contact-stiffness number κ, imposed stress P), Poisson
// ratio ν (default 0.3), shear modulus G = E / (2(1 + ν)). All grains are one material,
// so the pair moduli are E* = E / (2(1 − ν²)) and G* = G / (2(2 − ν)).
namespace granlc::dem {

struct MaterialParams {
  double youngsModulus = 0.0;  // E
  double poissonRatio = 0.3;   // ν

  // Throws ParameterError unless E > 0 (finite) and ν ∈ (−1, 0.5).
  MaterialParams(double youngsModulus, double poissonRatio = 0.3);
  // E = κ^{3/2} P; κ ≥ 2000 (docs/model.md §1.3), P > 0.
  static MaterialParams fromKappa(double kappa, double pressure = 1.0, double poissonRatio = 0.3);

  double shearModulus() const { return youngsModulus / (2.0 * (1.0 + poissonRatio)); }
  double effectiveYoungs() const { return youngsModulus / (2.0 * (1.0 - poissonRatio * poissonRatio)); }
  double effectiveShear() const { return shearModulus() / (2.0 * (2.0 - poissonRatio)); }
};

}  // namespace granlc::dem
