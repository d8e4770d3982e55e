#pragma once
// What every C callback that CVODE or KINSOL calls has in common (docs/model.md §2.6): an
// exception must never cross into the C library. The first exception of a callback is kept
// in `pending` (the integrator rethrows it when the SUNDIALS call returns) and every later
// callback refuses at once (−1, unrecoverable). A body returns whether its output is finite:
// a non-finite output is a recoverable failure (1: SUNDIALS retries with a smaller step).
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <string>

namespace granlc::solver::sundials {

inline bool allFinite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// A number in full precision, for error messages.
inline std::string exactNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <class Body>
int guardedCallback(std::exception_ptr& pending, Body&& body) noexcept {
  if (pending) return -1;
  try {
    return body() ? 0 : 1;
  } catch (...) {
    pending = std::current_exception();
    return -1;
  }
}

}  // namespace granlc::solver::sundials
