#pragma once
// The DEM time step (docs/model.md §3): a fixed fraction of the smaller of the Rayleigh and
// Hertz times of the smallest grain.
//
//   Rayleigh time  t_R = π r √(ρ/G) / (0.1631 ν + 0.8766),  G = E / (2 (1 + ν)),
//                  r the smallest radius (the time a Rayleigh wave needs to cross the grain);
//   Hertz time     t_H = 2.9432 (5 m*/(4 k))^{2/5} v^{−1/5}, the duration of an elastic
//                  head-on collision of two smallest grains (m* = m/2, R* = r/2,
//                  k = (4/3) E* √R*, E* = E / (2 (1 − ν²))) at impact speed v.
// The reference impact speed v is the largest relative velocity the run imposes: the
// velocity jump γ̇ Ly across the box, and at least √(P/ρ) (one velocity unit). For the
// default run (κ = 2150, r = 0.4) t_R ≈ 6.9e-3 < t_H ≈ 2.3e-2, so the Rayleigh time sets dt.
// The default fraction is 0.12; dt = fraction · min(t_R, t_H).
namespace granlc::dem {

struct TimeStep {
  static double rayleighTime(double radius, double density, double youngsModulus, double poisson);
  static double hertzTime(double radius, double density, double youngsModulus, double poisson,
                          double impactSpeed);
  static double automatic(double fraction, double radius, double density, double youngsModulus,
                          double poisson, double impactSpeed);
};

}  // namespace granlc::dem
