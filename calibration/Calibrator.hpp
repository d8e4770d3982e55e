#pragma once
// Calibrator: from DEM runs (RunSummary) to a CalibrationTable (docs/calibration.md).
//
//  1. Checks before any fit (InputError naming the file or parameter; nothing is
//     written): at least one run; one shape for all runs; per aspect ratio at least
//     TwoStateFit::kMinimumFrictionValues (5) distinct μp values; finite φ, S2, ω̃ and
//     D̃_r > 0 in every run.
//  2. Per run: DriveFit of (c0, c2, s2) to the run's ω̃(ϑ) profile with the run's own
//     closures: its shape and α, the measured φ, D̃_r constant = the measured D̃_r, the
//     kernel of the options. L: an automatic solve at the initial guess (tail ≤
//     options.tailTol, up to options.lMax), then fixed for the fit (options.L > 0 fixes it).
//  3. Per aspect ratio: TwoStateFit of ω̃(μp) (with the runs' standard errors) gives
//     μt, k; with S_i = S(μp_i) the drive coefficients follow
//     c_i = (1 − S_i) c_low + S_i c_high, fitted by DriveSwitchFit (generalised least
//     squares with each run's covariance) — with options.driveStates = "anchored" (the
//     default) to the runs whose drive is identified (DriveSwitchFit::identified) only,
//     when at least two are and some are not.
//  4. Across aspect ratios: TubeModelFit of the measured D̃_r on the "low-friction" runs
//     (S(μp) < 1/2 with their α's μt, k) and separately on the "high-friction" runs
//     (S ≥ 1/2); each needs ≥ 3 runs (InputError naming the set otherwise). Its C_D, ν are
//     the cd/nu low/high values of every α.
//  4b. Per aspect ratio, JointDriveFit from step 3's states, every model run with its
//     calibrated closures (φ, the tube D̃_r of step 4, switched); it replaces step 3's drive
//     states and covariance:
//     - "anchored" (default), at aspect ratios with unidentified runs: those runs by their
//       profiles and director constraints, the identified ones by their coefficients
//       (JointDriveFit anchors);
//     - "joint": every run by its profile and director constraints;
//     - "switch": no step 4b.
//     If the fit is not possible (no steady state at its start), step 3's result is kept
//     with a warning.
//  5. φ table, run records and diagnostics per run (calibration/Diagnostics.hpp); with
//     options.compareModel the calibrated continuum solution at each run's (α, μp, φ) is
//     solved and its f̃(θ) compared with the run's by √JSD.
#include <functional>
#include <string>
#include <vector>

#include "calibration/CalibrationTable.hpp"
#include "calibration/RunSummary.hpp"
#include "solver/model/ModelNames.hpp"

namespace granlc::calibration {

struct CalibratorOptions {
  std::string kernel{solver::names::kAuto};  // solver kernel for the drive fits (auto: by shape)
  int L = 0;                     // drive-fit truncation (0: from tailTol)
  double tailTol = 1e-6;
  int lMax = 128;
  bool compareModel = true;      // √JSD against the calibrated continuum solution
  // drive fits also match the run's S2 and director angle η (errors floored, see below),
  // not only ω̃(ϑ): at low friction the profile alone leaves η undetermined (measured: the
  // profile-only table put the α = 3, μp ≤ 0.1 model at η ≈ 43° against the DEM's 21°).
  bool fitDirector = true;
  double directorS2ErrorFloor = 0.005;  // floors of the S2 and η errors (block errors of
  double directorEtaErrorFloor = 0.5;   // short runs are optimistic); η in degrees
  // drive fits with a free offset of the profile (DriveFit::Options::profileOffset)
  bool profileOffset = false;
  // robustness studies: every drive fit starts from its guess with each coefficient moved by
  // a uniform random amount in [-startJitter, startJitter] (seeded by startSeed and the run's
  // index); 0: the guess itself
  double startJitter = 0.0;
  int startSeed = 1;
  // How the two drive states of an aspect ratio are fitted (steps 3 and 4b above):
  // "anchored", "switch" or "joint". Measured on data/'s runs (docs/calibration.md): with
  // "switch" and "joint" the α = 3 screening verdict depends on where the per-run fits
  // start (jittered starts fail it); "anchored" ends at the same states from every start
  // tried and passes.
  std::string driveStates = "anchored";
  // DriveSwitchFit::identified: |c| > identifiedRatio · √λ_max(C)
  double identifiedRatio = 3.0;
  // Steady solves of the per-run and joint drive fits give up after this much strain of
  // time integration (the fallback when Newton fails; SolveConfig::max_strain is 2e4): a
  // trial step near the edge of tumbling otherwise integrates for minutes before its
  // penalty (measured: an α = 5, μp = 0.4 per-run fit still running after 22 min).
  double fitMaxStrain = 2000.0;
};

class Calibrator {
 public:
  using Progress = std::function<void(const std::string&)>;
  explicit Calibrator(CalibratorOptions options, Progress progress = {});
  // Step 1 only (cheap): throws InputError on unusable input.
  static void check(const std::vector<RunSummary>& runs);
  CalibrationTable calibrate(const std::vector<RunSummary>& runs);

  std::vector<std::string> warnings;

 private:
  CalibratorOptions options_;
  Progress progress_;
};

}  // namespace granlc::calibration
