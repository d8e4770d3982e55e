#pragma once
// Observables of a solved distribution (docs/model.md §1, §2.5), computed from its coefficients.
#include <optional>
#include <string>
#include <vector>

#include "stats/NematicTensor.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::solver {

struct Observables {
  stats::NematicOrder order;            // Q, eigenvalues, director, S2, η, r
  double S4 = 0.0;               // ⟨P4(u·n)⟩
  double omega_tilde = 0.0;      // −2⟨(u × J̃)_z⟩ (the drift carries all net rotation)
  double omega_tilde_total = 0.0;  // the same from the total current (equal up to round-off)
  double dr = 0.0;               // D̃_r used
  double U2 = 0.0, U4 = 0.0;     // steric strengths
  double S2eq = 0.0;             // Maier–Saupe / Parsons–Lee S2 at the same U (global minimum)
  std::optional<double> Pi;      // |ω̃| / (2 D̃_r U2 S2eq); undefined where S2eq = 0
  double Pe = 0.0;               // |ω̃| / (2 D̃_r)
  std::vector<double> theta_deg, f_bar, f_tilde;   // polar distribution about n, bin centres
  std::vector<double> f_tilde_equilibrium;        // the equilibrium (S2eq) f̃ at the same centres
  std::vector<double> theta2d_deg, g2d;            // 2D projection on the plane containing n (per rad)
  std::string projection_warning;                 // non-empty: g2d is NaN (quadrature failed)
  std::vector<double> profile_deg, profile_omega;  // ω̃(ϑ) from the total current
  std::vector<double> spectrum;  // max_m |f_lm| / f_00 per even l
  double tail = 0.0;             // spectrum at l = L
  double f_min = 0.0;            // minimum of f on the grid
  double f_max = 0.0;            // maximum of f on the grid
  double normalisation = 0.0;    // ∫ f dΩ
};

Observables computeObservables(SmoluchowskiProblem& problem, const std::vector<double>& coeffs,
                               int bins, int profileBins);

// Only the ω̃(ϑ) profile of computeObservables (the same numbers, without the rest).
std::vector<double> rotationProfile(SmoluchowskiProblem& problem, const std::vector<double>& coeffs, int profileBins);

// max_m |f_lm| / f_00 for l = 0, 2, ..., L.
std::vector<double> degreeSpectrum(const SphericalHarmonicBasis& b, const std::vector<double>& c);

}  // namespace granlc::solver
