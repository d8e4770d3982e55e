#pragma once
// SteadyStatus: how a steady-state search (or a fixed-strain run) of SteadyStateSolver ended
// (docs/model.md §2.6). toString gives the name written to outputs (/solution status, the
// JSON summary, the calibration table's model_status); steadyStatusFromString reads it back.
#include <iosfwd>
#include <string>

namespace granlc::solver {

enum class SteadyStatus {
  Steady,         // "steady": ‖∂f/∂γ‖₂ ≤ steady_tol · D̃_r · ‖f‖₂
  StrainReached,  // "strain-reached": the fixed strain is integrated
  Tumbling,       // "tumbling": the director keeps rotating (period in strain)
  Wagging,        // "wagging": the director keeps oscillating (period in strain)
  NotConverged,   // "not-converged": no steady state within max_strain
  UnderResolved,  // "under-resolved": the tail exceeded tail_abort (raise L and go on)
};

std::string toString(SteadyStatus status);
// The status named `name` (a toString value); throws InputError for any other text.
SteadyStatus steadyStatusFromString(const std::string& name);
// Writes toString(status) (test and log messages).
std::ostream& operator<<(std::ostream& os, SteadyStatus status);

}  // namespace granlc::solver
