#pragma once
// The two-state friction switch (docs/model.md §2.4, paper SI "Phenomenological model
// parameters"): S(μp) = [1 + (μp/μt)^(−k)]^(−1), S(0) = 0, and the interpolation
// q(μp) = (1 − S) q⁽⁰⁾ + S q⁽∞⁾ of a closure coefficient between its μp → 0 and μp → ∞ limits.
namespace granlc::solver {

struct TwoStateSwitch {
  double mu_t = 0.1;  // transition friction μt > 0
  double k = 1.75;    // sharpness k > 0 (paper: ≈ 1.75)

  double weight(double mu) const;  // S(μ), μ >= 0
  double interpolate(double q0, double qInf, double mu) const { const double s = weight(mu); return (1.0 - s) * q0 + s * qInf; }
};

}  // namespace granlc::solver
