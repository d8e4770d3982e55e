#pragma once
// Constant-normal-stress control of the box (docs/model.md §3): the controlled lengths follow
// a rate-limited integral controller of the measured normal stress,
//     (1/L) dL/dt = clamp( gain · (P_meas − P)/P, −maxRate, +maxRate ),
// applied each step as L ← L (1 + rate dt) with an affine remap of the grains
// (LeesEdwardsBox::remapHeight / remapLengths). P_meas is P_yy (kinetic + contact virial,
// docs/dem.md sign: compressive positive) during shear, or the mean (P_xx+P_yy+P_zz)/3
// during isotropic compression. The box expands when P_meas > P. Because L integrates the
// error, the time average of P_meas equals P in a steady state where the rate limit is not
// hit. Stability needs gain · (K/P) · dt ≪ 1 with K ≈ (3/2) κ P the Hertz bulk stiffness;
// the default gain 0.02 gives ≈ 0.05 at κ = 2150 and the default dt.
// Units: gain and maxRate in 1/time (time unit d √(ρ/P)).
namespace granlc::dem {

class StressBarostat {
 public:
  StressBarostat(double target, double gain, double maxRate);
  double target() const { return target_; }
  double rate(double measured) const;
  // L_new / L_old for one step.
  double scale(double measured, double dt) const { return 1.0 + rate(measured) * dt; }

 private:
  double target_, gain_, maxRate_;
};

}  // namespace granlc::dem
