#pragma once
// The two states of the drive of one aspect ratio fitted to the raw data of all its runs at
// once (docs/calibration.md "Joint drive fit"; docs/model.md §2.3–2.4). Parameters
// θ = (c0, c2, s2)_low, (c0, c2, s2)_high; run i is modelled with
//   c_i = (1 − S_i) c_low + S_i c_high,   S_i = S(μp_i) (the two-state switch),
// by its own continuum model (`base`: the calibrated closures at the run's point — φ, the
// tube-model D̃_r, kernel, fixed L — everything but the drive), and every run's residuals
// enter one χ²: its ω̃(ϑ) profile bins and its director constraints (S2, η), exactly as in
// DriveFit (calibration/DriveFit.hpp), whose steady solves and implicit-function-theorem
// Jacobians it uses (chain rule: ∂c_i/∂c_low = 1 − S_i, ∂c_i/∂c_high = S_i). GSL nonlinear
// least squares (stats::NonlinearLeastSquares), σ known: unscaled covariance.
//
// Why, after DriveSwitchFit's generalised least squares of the per-run coefficients: at low
// friction a per-run fit fixes one combination of (c0, c2, s2) and ends anywhere in a flat
// χ² valley next to a saddle-node of the director, so its linearised covariance misstates
// where the run's data allow the coefficients to go. Combining such fits is fragile
// (measured: tables from two start jitters of 0.01 failed the screening closing check,
// Δη ≈ −4°, or tumbled). Fitted here, the switched model at every calibration point is the
// model whose residuals are minimised, so a start in the valley does not decide the result.
//
// A trial θ where some run's model has no steady state gets a penalty (residuals ~1e6 σ)
// and is rejected by the trust region, as in DriveFit. A run whose model has no steady
// state at the start (measured: α = 3, μp = 0.4 tumbles) is left out of the fit; if it is
// steady at the result, it joins and the fit is repeated from that result (at most four
// passes). Runs still out are listed in Result::excluded; fewer than two runs steady is a
// NumericalError. Errors (InputError): fewer than two runs, S outside [0, 1].
//
// Anchors (the default `anchored` drive states of `granlc calibrate`, docs/calibration.md
// step 4b): runs whose own drive fit determines their coefficients
// (DriveSwitchFit::identified) may enter by those coefficients instead of their raw data —
// the whitened residual W_a (c_a − c(S_a)) of DriveSwitchFit, three rows each, no solve —
// and only the others (the screening runs, whose data fix the direction of c but not its
// size) by their model residuals. Then no run that tumbles at the start can steer the fit,
// and the start need not come from the unidentified per-run fits (measured on data/'s runs:
// per-run fits from jittered starts, five seeds, give the same six coefficients to 1e-4 of
// their errors; docs/calibration.md "The anchored drive states, measured").
// Model runs plus anchors must be at least two.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calibration/DriveFit.hpp"
#include "solver/SolveConfig.hpp"
#include "stats/FitResult.hpp"

namespace granlc::calibration {

class JointDriveFit {
 public:
  struct Run {
    std::string name;           // for messages (the run file)
    solver::SolveConfig base;   // the run's model without the drive; fixed L > 0
    DriveFit::Profile profile;  // ω̃(ϑ) with errors and (optionally) the director constraints
    double S = 0.0;             // switch weight S(μp) in [0, 1]
  };
  // A run entering by its drive-fit coefficients c and whitening W (DriveSwitchFit::whitening).
  struct Anchor {
    std::string name;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    Eigen::Matrix3d whiten = Eigen::Matrix3d::Identity();
    double S = 0.0;
  };
  struct Options {
    int maxIterations = 60;
    // Steady solves of the fit give up after this much strain of time integration (the
    // fallback when Newton fails; SolveConfig::max_strain, default 2e4): a trial step
    // near the edge of tumbling otherwise spends minutes in one solve before its penalty
    // (measured: the α = 3 fit from a jittered start). Such a step is then not steady and
    // is rejected; the accepted states are steady by KINSOL's or CVODE's test as always.
    double maxStrain = 2000.0;
  };
  struct Result {
    FitResult fit;  // c0_low, c2_low, s2_low, c0_high, c2_high, s2_high
    std::vector<std::size_t> excluded;  // indices of (model) runs left out (no steady state at the start)
    int passes = 0;                     // fits done (runs joining after a pass: a further one)
    int solves = 0;
  };
  // start: (c0, c2, s2)_low then _high (e.g. DriveSwitchFit's result).
  static Result fit(const std::vector<Run>& runs, const std::vector<Anchor>& anchors,
                    const Eigen::Matrix<double, 6, 1>& start, const std::string& context, const Options& options);
  static Result fit(const std::vector<Run>& runs, const Eigen::Matrix<double, 6, 1>& start,
                    const std::string& context, const Options& options) {
    return fit(runs, {}, start, context, options);
  }
  static Result fit(const std::vector<Run>& runs, const Eigen::Matrix<double, 6, 1>& start,
                    const std::string& context) {
    return fit(runs, start, context, Options{});
  }
};

}  // namespace granlc::calibration
