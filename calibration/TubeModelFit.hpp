#pragma once
// Fit of the extended tube model of the rotational diffusivity (docs/model.md §2.2, SI
// "Rotational diffusion"; solver/model/RotationalDiffusivity.hpp):
//   D̃_r = C_D [ (6 φ α²/π) g(α, S2) ]^(−ν),  g = (1 + π/α) + (2π/α − 1) S2²,
// to measured (α, φ, S2, D̃_r[, σ]) points, as the straight line
//   log D̃_r = log C_D − ν log X,  X = (6 φ α²/π) g(α, S2),
// with the NonlinearLeastSquares machinery (analytic Jacobian) for uniform reporting.
// A measurement error σ of D̃_r enters as σ_log = σ/D̃_r (first order). The result reports
// (C_D, nu); C_D = exp(log C_D) with a delta-method error.
//
// Errors (granlc::InputError): fewer than three points or fewer than two distinct X,
// non-finite values, α ≤ 0, φ outside (0, 1), S2 outside [−0.5, 1], D̃_r ≤ 0, σ ≤ 0, σ
// given for some points only.
#include <optional>
#include <vector>

#include "stats/FitResult.hpp"

namespace granlc::calibration {
using stats::FitResult;

class TubeModelFit {
 public:
  struct Point {
    double alpha = 1.0;  // aspect ratio
    double phi = 0.0;    // packing fraction
    double S2 = 0.0;     // nematic order parameter
    double dr = 0.0;     // measured D̃_r = D_r/γ̇
    std::optional<double> sigma;  // standard error of dr (all points or none)
  };

  // X = (6 φ α²/π) g(α, S2) and the model C_D X^(−ν).
  static double crowding(double alpha, double phi, double S2);
  static double model(double alpha, double phi, double S2, double cD, double nu);

  static FitResult fit(const std::vector<Point>& points);
};

}  // namespace granlc::calibration
