#pragma once
// SteadyStateSolver: drives a SmoluchowskiProblem to a steady state (or over a fixed strain)
// with CVODE, or solves ∂f/∂γ = 0 directly with KINSOL (falling back to CVODE).
//
// Steady criterion (docs/model.md §2.6): ‖∂f/∂γ‖₂ ≤ steady_tol · D̃_r · ‖f‖₂ — the relative rate
// of change is below steady_tol times the slowest (diffusive) rate.
// Director motion is watched while integrating: a director that keeps rotating is reported as
// "tumbling", one that oscillates as "wagging", each with its period in strain, instead of a
// false steady state.
#include <optional>
#include <string>
#include <vector>

#include "solver/steady/CvodeIntegrator.hpp"
#include "solver/steady/KinsolSolver.hpp"
#include "solver/steady/StabilityCheck.hpp"
#include "solver/steady/SteadyStatus.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::solver {

struct SteadyOptions {
  enum class Method { Cvode, Kinsol };
  Method method = Method::Cvode;
  double steady_tol = 1e-8;
  double max_strain = 2e4;          // give up (or classify the dynamics) beyond this strain
  double fixed_strain = 0.0;        // > 0: integrate exactly this strain, no steady test
  double rtol = 1e-9;
  double atol = 1e-13;
  CvodeOptions::LinearSolver linear_solver = CvodeOptions::LinearSolver::Auto;
  std::size_t dense_max = 400;
  bool stability_limit_detection = true;  // BDF orders 3–5 are unstable for the near-imaginary
                                          // drift eigenvalues; CVODE's detection lowers the order
  int max_order = 5;
  bool check_stability = true;      // KINSOL answers must pass checkStability (StabilityCheck.hpp)
  double kinsol_start_tol = 1e-3;   // KINSOL: integrate to this relative rate before Newton
  double escape_kick = 1e-2;        // leaving an unstable stationary state y*: start from
                                    // y* + escape_kick ‖y*‖ v (v its unstable direction)
  int escape_attempts = 3;          // unstable answers left this way before giving up on them
  double stability_tail = -1.0;     // >= 0: when Newton converges to a state whose tail is at most
                                    // this, its stability is judged at once by shift-invert
                                    // Arnoldi on the sparse factorisation Newton holds
                                    // (arnoldiStability; SteadyResult::stability)
  bool pin_director = true;         // KINSOL with J̃ = 0: fix the director (rotations are null modes)
  double sample_strain = 0.05;      // spacing of the (γ, S2, η) history
  double tail_abort = 0.0;          // > 0: stop with SteadyStatus::UnderResolved as soon as the
                                    // tail max_m |f_LM|/f_00 exceeds this (raise L and go on)
  double strain_offset = 0.0;       // strain already integrated before y0 (history, fixed strain)
};

struct SteadyResult {
  std::vector<double> coeffs;
  SteadyStatus status = SteadyStatus::NotConverged;  // solver/steady/SteadyStatus.hpp
  std::string method;          // "cvode", "kinsol", "kinsol->cvode"
  double strain = 0.0;         // strain at the end (including strain_offset)
  double residual = 0.0;       // ‖∂f/∂γ‖₂ / (D̃_r ‖f‖₂) at the end
  double period = 0.0;         // tumbling/wagging period in strain (0 otherwise)
  CvodeStats cvode;
  KinsolResult kinsol;
  long rhs_evals = 0;          // all right-hand-side evaluations (CVODE + KINSOL + checks)
  std::optional<StabilityReport> stability;  // Newton's answer judged as it converged (stability_tail)
  double stability_growth = 0.0;  // KINSOL answers: max |Cayley eigenvalue| (> 1 unstable); 0 = not checked
  int rejected_unstable = 0;      // KINSOL answers rejected as linearly unstable
  std::vector<double> history_strain, history_S2, history_eta;
};

class SteadyStateSolver {
 public:
  explicit SteadyStateSolver(SteadyOptions options) : options_(std::move(options)) {}
  SteadyResult run(SmoluchowskiProblem& problem, const std::vector<double>& y0) const;
  // The KINSOL path after a direct Newton solve from y0 failed or was rejected (`rejected`
  // answers found unstable so far): time integration to kinsol_start_tol, Newton again
  // (stability-checked), then time integration to steady_tol (stability-checked too).
  SteadyResult runFallback(SmoluchowskiProblem& problem, const std::vector<double>& y0, int rejected) const;
  // Leaves the unstable stationary state y* (report: its failed StabilityCheck) along its
  // unstable direction — y* + escape_kick ‖y*‖ v — and continues on the fallback path from
  // there: a saddle is left in a few strain units instead of being approached again.
  SteadyResult leave(SmoluchowskiProblem& problem, const std::vector<double>& saddle, const StabilityReport& report,
                     int rejected) const;
  // Newton (KINSOL) alone from y: true when it converges to a state that is not the
  // isotropic one from an ordered start and (check_stability) is linearly stable; y and
  // out then hold it. No time integration.
  bool newton(SmoluchowskiProblem& problem, std::vector<double>& y, SteadyResult& out) const;
  // ‖rhs‖₂ / (D̃_r ‖f‖₂).
  static double relativeRate(SmoluchowskiProblem& problem, const std::vector<double>& y);

 private:
  SteadyResult integrate(SmoluchowskiProblem& problem, const std::vector<double>& y0) const;
  bool solveKinsol(SmoluchowskiProblem& problem, std::vector<double>& y, SteadyResult& out) const;
  // Newton's (or the integration's) answer must be linearly stable to count as the steady
  // state; the check's report is kept in *report when given.
  bool acceptable(SmoluchowskiProblem& problem, const std::vector<double>& y, SteadyResult& out,
                  StabilityReport* report = nullptr) const;
  SteadyResult runFallback(SmoluchowskiProblem& problem, const std::vector<double>& y0, int rejected,
                           int escapes) const;
  SteadyResult leave(SmoluchowskiProblem& problem, const std::vector<double>& saddle, const StabilityReport& report,
                     int rejected, int escapes, double strain) const;
  SteadyOptions options_;
};

}  // namespace granlc::solver
