#include "solver/model/DriveSensitivity.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/Error.hpp"
#include "solver/observe/Observables.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/model/ModelNames.hpp"
#include "solver/steady/SparsePreconditioner.hpp"
#include "stats/NematicTensor.hpp"

namespace granlc::solver {

namespace {

SolveConfig withDrive(SolveConfig c, int j, double delta) {
  double* coeff[3] = {&c.c0, &c.c2, &c.s2};
  *coeff[j] += delta;
  return c;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The fit observables at (f, c): profile bins, then S2, then η in degrees.
std::vector<double> observablesAt(SmoluchowskiProblem& p, const std::vector<double>& f, int bins) {
  std::vector<double> out = rotationProfile(p, f, bins);
  const stats::NematicOrder q = stats::nematicOrder(p.secondMoment(f.data()));
  out.push_back(q.S2);
  out.push_back(q.eta_deg);
  return out;
}

}  // namespace

DriveSensitivity::DriveSensitivity(const SolveConfig& config, const SolveResult& steady)
    : config_(config), steady_(steady) {
  if (config_.drive != names::kEmpirical)
    throw InputError(fmt::format("drive sensitivity: the drive must be empirical (got {})", config_.drive));
  if (steady_.steady.status != SteadyStatus::Steady)
    throw InputError(fmt::format("drive sensitivity: the state is not steady (status {})", toString(steady_.steady.status)));
  if (steady_.L <= 0 || steady_.coeffs.empty()) throw InputError("drive sensitivity: no solution coefficients");
  if (config_.profile_bins < 1)
    throw ParameterError("profile-bins", ">= 1", std::to_string(config_.profile_bins));
}

namespace {

// b = −∂F/∂c_j at the steady state f: rhs(f; c + e_j) − rhs(f; c) (exact: rhs is linear in
// c); row 0 (the normalisation) zero. F0 = rhs(f; c).
std::vector<double> driveForcing(const SolveConfig& config, const SolveResult& steady, int j,
                                 const std::vector<double>& F0) {
  const std::vector<double>& f = steady.coeffs;
  const std::size_t n = f.size();
  std::vector<double> rp(n), b(n);
  SmoluchowskiProblem up(withDrive(config, j, 1.0).model(steady.L), steady.L, steady.symmetry);
  up.rhs(0.0, f.data(), rp.data());
  for (std::size_t i = 0; i < n; ++i) b[i] = -(rp[i] - F0[i]);
  b[0] = 0.0;
  return b;
}

// t = A⁻¹ b by iterative refinement on the preconditioner's solve, with the exact action
// applyA(t, out) of A; counts the refinements. NumericalError when it does not converge.
template <class ApplyA>
std::vector<double> refinedSolve(SmoluchowskiPreconditioner& pc, ApplyA&& applyA, std::vector<double>& b, int j,
                                 int& refinements) {
  const std::size_t n = b.size();
  std::vector<double> t(n), r(n), dt(n), At(n);
  pc.solve(b.data(), t.data());
  bool converged = false;
  double lastCorrection = 0.0;
  for (int it = 0; it < 30; ++it) {
    applyA(t, At);
    for (std::size_t i = 0; i < n; ++i) r[i] = b[i] - At[i];
    pc.solve(r.data(), dt.data());
    for (std::size_t i = 0; i < n; ++i) t[i] += dt[i];
    ++refinements;
    lastCorrection = maxAbs(dt) / std::max(maxAbs(t), 1e-300);
    if (!std::isfinite(lastCorrection)) break;
    if (lastCorrection <= 1e-8) {
      converged = true;
      break;
    }
  }
  // The exact action carries round-off ~1e-12 ‖A‖‖t‖, amplified near a soft mode by the
  // condition number of A: a refinement stalled at that noise level (≤ 1e-5) is accepted.
  if (!converged && !(lastCorrection <= 1e-5))
    throw NumericalError(fmt::format("drive sensitivity: the linear solve for d f/d c{} did not converge (last "
                                     "relative correction {:.2e}); the Jacobian is singular at this state",
                                     j == 0 ? "0" : j == 1 ? "2" : "s2", lastCorrection));
  return t;
}

// The derivatives of the observables (profile, S2, η) along (t_j, e_j), by central
// differences, into d.
void observablesAlong(const SolveConfig& config, const SolveResult& steady, int j, const std::vector<double>& t,
                      DriveDerivatives& d) {
  const std::vector<double>& f = steady.coeffs;
  const std::size_t n = f.size();
  const int bins = config.profile_bins;
  const double eps = 1e-5 * std::abs(f[0]) / std::max(maxAbs(t), 1e-300);
  SmoluchowskiProblem up(withDrive(config, j, eps).model(steady.L), steady.L, steady.symmetry);
  SmoluchowskiProblem down(withDrive(config, j, -eps).model(steady.L), steady.L, steady.symmetry);
  std::vector<double> fp(n), fm(n);
  for (std::size_t i = 0; i < n; ++i) {
    fp[i] = f[i] + eps * t[i];
    fm[i] = f[i] - eps * t[i];
  }
  const std::vector<double> op = observablesAt(up, fp, bins), om = observablesAt(down, fm, bins);
  const auto jj = static_cast<std::size_t>(j);
  d.profile[jj].resize(static_cast<std::size_t>(bins));
  for (int i = 0; i < bins; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.profile[jj][k] = (op[k] - om[k]) / (2.0 * eps);
  }
  const auto kS2 = static_cast<std::size_t>(bins);
  d.S2[jj] = (op[kS2] - om[kS2]) / (2.0 * eps);
  double deta = op[kS2 + 1] - om[kS2 + 1];  // η is defined modulo 180°
  deta -= 180.0 * std::round(deta / 180.0);
  d.eta_deg[jj] = deta / (2.0 * eps);
}

}  // namespace

DriveDerivatives DriveSensitivity::derivatives() const {
  const int L = steady_.L;
  const std::vector<double>& f = steady_.coeffs;
  SmoluchowskiProblem base(config_.model(L), L, steady_.symmetry);
  const std::size_t n = base.size();
  if (n != f.size())
    throw InputError(fmt::format("drive sensitivity: {} coefficients for a basis of {} (L = {})", f.size(), n, L));
  SmoluchowskiPreconditioner pc(base);
  pc.setupSteady(f.data(), {});

  std::vector<double> fp(n), fm(n), rp(n), rm(n);
  // Exact action of A = ∂F/∂f on t (row 0: the normalisation, identity).
  auto applyA = [&](const std::vector<double>& t, std::vector<double>& out) {
    const double s = 1e-2 * maxAbs(f) / std::max(maxAbs(t), 1e-300);
    for (std::size_t i = 0; i < n; ++i) {
      fp[i] = f[i] + s * t[i];
      fm[i] = f[i] - s * t[i];
    }
    base.rhs(0.0, fp.data(), rp.data());
    base.rhs(0.0, fm.data(), rm.data());
    for (std::size_t i = 0; i < n; ++i) out[i] = (rp[i] - rm[i]) / (2.0 * s);
    out[0] = t[0];
  };

  DriveDerivatives d;
  std::vector<double> F0(n);
  base.rhs(0.0, f.data(), F0.data());
  for (int j = 0; j < 3; ++j) {
    std::vector<double> b = driveForcing(config_, steady_, j, F0);
    std::vector<double> t = refinedSolve(pc, applyA, b, j, d.refinements);
    observablesAlong(config_, steady_, j, t, d);
    d.tangent[static_cast<std::size_t>(j)] = std::move(t);
  }
  return d;
}

}  // namespace granlc::solver
