#include "solver/steady/SundialsContext.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <kinsol/kinsol.h>
#include <kinsol/kinsol_ls.h>
#include <sundials/sundials_context.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "core/Error.hpp"

namespace granlc::solver {

SundialsContext::SundialsContext() {
  SUNContext ctx = nullptr;
  const int flag = SUNContext_Create(nullptr, &ctx);
  if (flag != 0 || ctx == nullptr) {
    throw NumericalError("SUNContext_Create failed (flag " + std::to_string(flag) + ")");
  }
  ctx_ = ctx;
}

SundialsContext::~SundialsContext() {
  if (ctx_ != nullptr) {
    SUNContext ctx = ctx_;
    SUNContext_Free(&ctx);
  }
}

SundialsContext::SundialsContext(SundialsContext&& other) noexcept
    : ctx_(std::exchange(other.ctx_, nullptr)) {}

SundialsContext& SundialsContext::operator=(SundialsContext&& other) noexcept {
  if (this != &other) {
    if (ctx_ != nullptr) {
      SUNContext ctx = ctx_;
      SUNContext_Free(&ctx);
    }
    ctx_ = std::exchange(other.ctx_, nullptr);
  }
  return *this;
}

namespace sundials {

namespace {

// The SUNDIALS *GetReturnFlagName functions return a malloc'ed string owned by the caller.
std::string takeName(char* name) {
  if (name == nullptr) return "UNKNOWN";
  std::string s(name);
  std::free(name);
  return s;
}

bool startsWith(const char* s, const char* prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

bool isLinearSolverInterface(const char* call) {
  if (std::strstr(call, "LinSolvSetups") != nullptr) return false;  // CVodeGetNumLinSolvSetups
  return std::strstr(call, "Lin") != nullptr || std::strstr(call, "Jac") != nullptr ||
         std::strstr(call, "Prec") != nullptr;
}

struct NamedFlag {
  int flag;
  const char* name;
};

// CVODE / KINSOL return codes from cvode.h and kinsol.h. SUNDIALS 6.4's
// CVodeGetReturnFlagName / KINGetReturnFlagName miss several of them (e.g. "NONE" for
// KIN_FIRST_SYSFUNC_ERR, CV_CONSTR_FAIL) and misspell CV_NLS_SETUP_FAIL, so look here first.
#define GRANLC_FLAG(x) {x, #x}
constexpr NamedFlag kCvodeFlags[] = {
    GRANLC_FLAG(CV_SUCCESS),           GRANLC_FLAG(CV_TSTOP_RETURN),
    GRANLC_FLAG(CV_ROOT_RETURN),       GRANLC_FLAG(CV_WARNING),
    GRANLC_FLAG(CV_TOO_MUCH_WORK),     GRANLC_FLAG(CV_TOO_MUCH_ACC),
    GRANLC_FLAG(CV_ERR_FAILURE),       GRANLC_FLAG(CV_CONV_FAILURE),
    GRANLC_FLAG(CV_LINIT_FAIL),        GRANLC_FLAG(CV_LSETUP_FAIL),
    GRANLC_FLAG(CV_LSOLVE_FAIL),       GRANLC_FLAG(CV_RHSFUNC_FAIL),
    GRANLC_FLAG(CV_FIRST_RHSFUNC_ERR), GRANLC_FLAG(CV_REPTD_RHSFUNC_ERR),
    GRANLC_FLAG(CV_UNREC_RHSFUNC_ERR), GRANLC_FLAG(CV_RTFUNC_FAIL),
    GRANLC_FLAG(CV_NLS_INIT_FAIL),     GRANLC_FLAG(CV_NLS_SETUP_FAIL),
    GRANLC_FLAG(CV_CONSTR_FAIL),       GRANLC_FLAG(CV_NLS_FAIL),
    GRANLC_FLAG(CV_MEM_FAIL),          GRANLC_FLAG(CV_MEM_NULL),
    GRANLC_FLAG(CV_ILL_INPUT),         GRANLC_FLAG(CV_NO_MALLOC),
    GRANLC_FLAG(CV_BAD_K),             GRANLC_FLAG(CV_BAD_T),
    GRANLC_FLAG(CV_BAD_DKY),           GRANLC_FLAG(CV_TOO_CLOSE),
    GRANLC_FLAG(CV_VECTOROP_ERR),      GRANLC_FLAG(CV_PROJ_MEM_NULL),
    GRANLC_FLAG(CV_PROJFUNC_FAIL),     GRANLC_FLAG(CV_REPTD_PROJFUNC_ERR),
    GRANLC_FLAG(CV_CONTEXT_ERR),       GRANLC_FLAG(CV_UNRECOGNIZED_ERR),
};
constexpr NamedFlag kKinsolFlags[] = {
    GRANLC_FLAG(KIN_SUCCESS),           GRANLC_FLAG(KIN_INITIAL_GUESS_OK),
    GRANLC_FLAG(KIN_STEP_LT_STPTOL),    GRANLC_FLAG(KIN_WARNING),
    GRANLC_FLAG(KIN_MEM_NULL),          GRANLC_FLAG(KIN_ILL_INPUT),
    GRANLC_FLAG(KIN_NO_MALLOC),         GRANLC_FLAG(KIN_MEM_FAIL),
    GRANLC_FLAG(KIN_LINESEARCH_NONCONV), GRANLC_FLAG(KIN_MAXITER_REACHED),
    GRANLC_FLAG(KIN_MXNEWT_5X_EXCEEDED), GRANLC_FLAG(KIN_LINESEARCH_BCFAIL),
    GRANLC_FLAG(KIN_LINSOLV_NO_RECOVERY), GRANLC_FLAG(KIN_LINIT_FAIL),
    GRANLC_FLAG(KIN_LSETUP_FAIL),       GRANLC_FLAG(KIN_LSOLVE_FAIL),
    GRANLC_FLAG(KIN_SYSFUNC_FAIL),      GRANLC_FLAG(KIN_FIRST_SYSFUNC_ERR),
    GRANLC_FLAG(KIN_REPTD_SYSFUNC_ERR), GRANLC_FLAG(KIN_VECTOROP_ERR),
    GRANLC_FLAG(KIN_CONTEXT_ERR),
};
#undef GRANLC_FLAG

template <std::size_t N>
const char* lookup(const NamedFlag (&table)[N], int flag) {
  for (const NamedFlag& f : table) {
    if (f.flag == flag) return f.name;
  }
  return nullptr;
}

}  // namespace

Module moduleOf(const char* call) {
  if (call == nullptr) return Module::Generic;
  if (startsWith(call, "CVode")) {
    return isLinearSolverInterface(call) ? Module::CvodeLs : Module::Cvode;
  }
  if (startsWith(call, "KIN")) {
    return isLinearSolverInterface(call) ? Module::KinsolLs : Module::Kinsol;
  }
  return Module::Generic;
}

std::string flagName(int flag, Module module) {
  switch (module) {
    case Module::Cvode:
      if (const char* n = lookup(kCvodeFlags, flag)) return n;
      return takeName(CVodeGetReturnFlagName(flag));
    case Module::CvodeLs: return takeName(CVodeGetLinReturnFlagName(flag));
    case Module::Kinsol:
      if (const char* n = lookup(kKinsolFlags, flag)) return n;
      return takeName(KINGetReturnFlagName(flag));
    case Module::KinsolLs: return takeName(KINGetLinReturnFlagName(flag));
    case Module::Auto:
    case Module::Generic: break;
  }
  return "flag " + std::to_string(flag);
}

void check(int flag, const char* call, Module module, const std::string& detail) {
  if (flag >= 0) return;
  if (module == Module::Auto) module = moduleOf(call);
  std::string msg = std::string(call != nullptr ? call : "SUNDIALS call") + " failed: ";
  if (module == Module::Generic) {
    msg += "flag " + std::to_string(flag);
  } else {
    msg += flagName(flag, module) + " (flag " + std::to_string(flag) + ")";
  }
  if (!detail.empty()) msg += ": " + detail;
  throw NumericalError(msg);
}

void checkNotNull(const void* p, const char* call) {
  if (p == nullptr) {
    throw NumericalError(std::string(call != nullptr ? call : "SUNDIALS constructor") +
                         " returned NULL");
  }
}

}  // namespace sundials
}  // namespace granlc::solver
