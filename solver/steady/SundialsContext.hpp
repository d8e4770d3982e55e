#pragma once
// SundialsContext: RAII owner of one SUNDIALS 6 SUNContext, plus the error-checking helpers
// used by CvodeIntegrator and KinsolSolver.
//
// Ownership: the context is created in the constructor (SUNContext_Create(NULL, &ctx)) and
// freed in the destructor (SUNContext_Free). Every SUNDIALS object (N_Vector, SUNMatrix,
// SUNLinearSolver, CVODE/KINSOL memory) created with a context must be destroyed before the
// context; the wrappers guarantee this by holding the context in a shared_ptr that they
// release last.
//
// Non-copyable, movable (a moved-from context holds nullptr).
//
// Thread-safety: a SUNContext is not thread-safe. Use one context (and one integrator or
// solver) per thread; never share one between threads that run concurrently.
//
// No SUNDIALS header is needed to use this header: SUNContext is `struct _SUNContext*`.
#include <string>

struct _SUNContext;

namespace granlc::solver {

class SundialsContext {
 public:
  // Throws granlc::NumericalError if SUNContext_Create fails.
  SundialsContext();
  ~SundialsContext();
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  SundialsContext(SundialsContext&& other) noexcept;
  SundialsContext& operator=(SundialsContext&& other) noexcept;

  // The raw SUNContext (same type as SUNContext in sundials_context.h).
  _SUNContext* get() const { return ctx_; }
  operator _SUNContext*() const { return ctx_; }

 private:
  _SUNContext* ctx_ = nullptr;
};

namespace sundials {

// Which family of return codes a SUNDIALS call uses; selects the flag-name function.
enum class Module {
  Auto,      // inferred from the call name (see check below)
  Cvode,     // CV_*       : CVodeGetReturnFlagName
  CvodeLs,   // CVLS_*     : CVodeGetLinReturnFlagName
  Kinsol,    // KIN_*      : KINGetReturnFlagName
  KinsolLs,  // KINLS_*    : KINGetLinReturnFlagName
  Generic    // others (SUNLinSol_*, SUNContext_*): number only
};

// Name of a return flag, e.g. flagName(-1, Module::Cvode) == "CV_TOO_MUCH_WORK".
std::string flagName(int flag, Module module);

// Module a call belongs to, inferred from its name: "CVode…" → Cvode, except the CVLS
// interface (names containing Lin/Jac/Prec, e.g. CVodeSetLinearSolver,
// CVodeGetNumLinIters; not CVodeGetNumLinSolvSetups) → CvodeLs; likewise "KIN…" →
// Kinsol / KinsolLs; anything else → Generic.
Module moduleOf(const char* call);

// Throws granlc::NumericalError if flag < 0 (every SUNDIALS failure code is negative; 0 and
// positive values are success / informational). The message names the call and the flag,
// "CVode failed: CV_TOO_MUCH_WORK (flag -1)", followed by ": detail" if detail is non-empty
// (the wrappers pass SUNDIALS' own error message there).
void check(int flag, const char* call, Module module = Module::Auto,
           const std::string& detail = {});

// Throws granlc::NumericalError "<call> returned NULL" if p is null (constructors such as
// CVodeCreate, N_VNew_Serial, SUNDenseMatrix, SUNLinSol_SPGMR).
void checkNotNull(const void* p, const char* call);

}  // namespace sundials
}  // namespace granlc::solver
