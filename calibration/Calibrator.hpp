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
//     μt, k; with S_i = S(μp_i) each drive coefficient q ∈ {c0, c2, s2} is fitted as
//     q_i = (1 − S_i) q_low + S_i q_high (weighted by the drive-fit errors).
//  4. Across aspect ratios: TubeModelFit of the measured D̃_r on the "low-friction" runs
//     (S(μp) < 1/2 with their α's μt, k) and separately on the "high-friction" runs
//     (S ≥ 1/2); each needs ≥ 3 runs (InputError naming the set otherwise). Its C_D, ν are
//     the cd/nu low/high values of every α.
//  4b. Per aspect ratio (options.jointDrive, off by default): JointDriveFit of the two drive states to the
//     raw profiles and director constraints of all its runs at once, each run with its
//     calibrated closures (φ, the tube D̃_r of step 4, switched), started from step 3; it
//     replaces step 3's drive states and covariance. If its start has no steady state at
//     some run, step 3's result is kept with a warning.
//  5. φ table, run records and diagnostics per run (calibration/Diagnostics.hpp); with
//     options.compareModel the calibrated continuum solution at each run's (α, μp, φ) is
//     solved and its f̃(θ) compared with the run's by √JSD.
#include <functional>
#include <string>
#include <vector>

#include "calibration/CalibrationTable.hpp"
#include "calibration/RunSummary.hpp"

namespace granlc::calibration {

struct CalibratorOptions {
  std::string kernel = "auto";   // solver kernel for the drive fits (auto: by shape)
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
  // step 4b: the joint drive fit (calibration/JointDriveFit.hpp); false: step 3's states.
  // Off by default: on data/'s runs it passes the screening points from step 3's start but
  // not from a jittered one, and its α = 3 model is bistable at the main command's point
  // (docs/calibration.md "Joint drive fit").
  bool jointDrive = false;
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
