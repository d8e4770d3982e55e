// Implementation of solver/model/ExcludedVolumeKernel.hpp (docs/model.md §2.1).
//
// Numerical projection (Gaussian overlap): B_k = (2k+1)/2 ∫_{-1}^{1} V̄(x) P_k(x) dx
// = (2k+1) ∫_0^1 V̄(x) P_k(x) dx (V̄ even). V̄(x) = 8√(1 − β²x²)/√(1 − β²) is analytic on
// [0, 1] with branch points at x = ±1/β, a distance d = 1/β − 1 ≈ 2/α² from x = 1 for
// large α. The integral uses a composite Gauss–Legendre rule (gsl_integration_glfixed)
// with panels graded geometrically toward x = 1 down to width d (every panel then sees
// the singularity at least one panel width away: convergence ~ 5.8^(−2m) for m nodes),
// merged with breakpoints uniform in θ = arccos x (Δθ <= 4/(lmax+1)), so that P_k is
// resolved for every k ≤ lmax (its zeros are nearly uniform in θ).
// Two rules (m = 24 and m = 32 nodes per panel) are evaluated; their difference is
// checked against 1e-13 · max(1, B_0) and a NumericalError is thrown if it is larger.
// The accumulation is done in long double.
#include "solver/model/ExcludedVolumeKernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "solver/equilibrium/EquilibriumQuadrature.hpp"
#include "solver/model/ModelNames.hpp"

namespace granlc::solver {

namespace {

std::string numberText(double v) { return fmt::format("{}", v); }

// 1 − β² = 4α²/(α²+1)², without cancellation for large α.
double oneMinusBetaSquared(double alpha) {
  const double a2 = alpha * alpha;
  return 4.0 * a2 / ((a2 + 1.0) * (a2 + 1.0));
}

struct Panel {
  double a;
  double b;
};

// Panels on [0, 1] (see file comment): breakpoints uniform in θ = arccos x with
// Δθ <= 4/(lmax+1) (P_k has at most ~1.3 oscillations per panel), merged with a
// geometric grading toward x = 1 down to the distance d of the singularity.
std::vector<Panel> gradedPanels(double beta, int lmax) {
  std::vector<double> breaks{0.0, 1.0};
  const double halfPi = 0.5 * std::numbers::pi;
  const int nTheta = std::max(8, static_cast<int>(std::ceil(halfPi * (lmax + 1.0) / 4.0)));
  for (int j = 1; j < nTheta; ++j) breaks.push_back(std::cos(halfPi * j / nTheta));
  if (beta > 0.0) {
    const double d = std::max(1.0 / beta - 1.0, 1e-300);
    for (double w = d; w < 0.5; w *= 2.0) breaks.push_back(1.0 - w);
  }
  std::sort(breaks.begin(), breaks.end());
  std::vector<Panel> panels;
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i)
    if (breaks[i + 1] > breaks[i]) panels.push_back({breaks[i], breaks[i + 1]});
  return panels;
}

// (2k+1) ∫_0^1 V̄ P_k dx for k = 0..lmax with an m-point rule per panel.
std::vector<long double> projectGaussianOverlap(double alpha, int lmax, int m) {
  const double beta = brethertonBeta(alpha);
  const long double b2 = static_cast<long double>(beta) * beta;
  const long double omb2 = oneMinusBetaSquared(alpha);
  const long double pref = 8.0L / std::sqrt(omb2);
  // GSL Gauss–Legendre nodes, polished in long double (EquilibriumQuadrature).
  const auto rule = eqdetail::GaussLegendre01::get(m);
  std::vector<long double> sum(static_cast<std::size_t>(lmax) + 1, 0.0L);
  std::vector<long double> p(static_cast<std::size_t>(lmax) + 1);
  for (const Panel& panel : gradedPanels(beta, lmax)) {
    const long double a = panel.a;
    const long double width = static_cast<long double>(panel.b) - a;
    for (int i = 0; i < m; ++i) {
      const long double x = a + width * rule->nodes()[static_cast<std::size_t>(i)];
      // 1 − β²x² = (1 − β²) + β²(1 − x)(1 + x): accurate near x = 1 for β → 1.
      const long double v = pref * std::sqrt(omb2 + b2 * (1.0L - x) * (1.0L + x));
      eqdetail::legendreP(lmax, x, p.data());
      const long double wv = width * rule->weights()[static_cast<std::size_t>(i)] * v;
      for (int k = 0; k <= lmax; k += 2) sum[static_cast<std::size_t>(k)] += wv * p[static_cast<std::size_t>(k)];
    }
  }
  for (int k = 0; k <= lmax; ++k) sum[static_cast<std::size_t>(k)] *= (2.0L * k + 1.0L);
  return sum;
}

}  // namespace

KernelKind parseKernelKind(const std::string& name) {
  if (name == names::kKernelNone) return KernelKind::None;
  if (name == names::kSpheroidBp) return KernelKind::SpheroidBernePechukas;
  if (name == names::kRodOnsager) return KernelKind::RodOnsager;
  if (name == names::kGaussianOverlap) return KernelKind::GaussianOverlap;
  std::string allowed;  // the kernelNames() after "auto"
  for (const ModelName& n : kernelNames())
    if (n.name != names::kAuto) allowed += (allowed.empty() ? "" : ", ") + std::string(n.name);
  throw ParameterError("kernel", "one of " + allowed, name);
}

std::string kernelKindName(KernelKind kind) {
  switch (kind) {
    case KernelKind::None: return std::string(names::kKernelNone);
    case KernelKind::SpheroidBernePechukas: return std::string(names::kSpheroidBp);
    case KernelKind::RodOnsager: return std::string(names::kRodOnsager);
    case KernelKind::GaussianOverlap: return std::string(names::kGaussianOverlap);
  }
  return "unknown";
}

double parsonsLeeFactor(double phi) {
  if (!(phi > 0.0 && phi < 1.0)) throw ParameterError("phi", "in (0, 1)", numberText(phi));
  return phi * (1.0 - 0.75 * phi) / ((1.0 - phi) * (1.0 - phi));
}

double brethertonBeta(double alpha) {
  if (!(alpha >= 1.0) || !std::isfinite(alpha)) throw ParameterError("alpha", ">= 1", numberText(alpha));
  const double a2 = alpha * alpha;
  return (a2 - 1.0) / (a2 + 1.0);
}

ExcludedVolumeKernel::ExcludedVolumeKernel(KernelKind kind, double alpha, int lmax)
    : kind_(kind), alpha_(alpha) {
  if (!(alpha >= 1.0) || !std::isfinite(alpha)) throw ParameterError("alpha", ">= 1", numberText(alpha));
  if (lmax < 0) throw ParameterError("lmax", ">= 0", std::to_string(lmax));
  const double beta = brethertonBeta(alpha);
  switch (kind) {
    case KernelKind::None:
      b_.assign(1, 0.0);
      break;
    case KernelKind::SpheroidBernePechukas: {
      // docs/model.md §2.1 (paper SI): O(β⁴) truncation; B_0 (a constant potential) is not
      // part of the paper's kernel and is left 0.
      const double b2 = beta * beta;
      const double root = std::sqrt(oneMinusBetaSquared(alpha));
      b_.assign(5, 0.0);
      b_[2] = -(8.0 / 3.0) * b2 / root * (1.0 + 3.0 * b2 / 14.0);
      b_[4] = -(8.0 / 35.0) * b2 * b2 / root;
      break;
    }
    case KernelKind::RodOnsager: {
      const double pi = std::numbers::pi;
      const double g = 8.0 * alpha / pi + 2.0 / alpha;
      b_.assign(5, 0.0);
      b_[2] = -(5.0 * pi / 32.0) * g + 5.0 / 4.0 + 0.385 * 8.0 / pi;
      b_[4] = -(9.0 * pi / 256.0) * g - 3.0 / 8.0 - 0.065 * 8.0 / pi;
      break;
    }
    case KernelKind::GaussianOverlap: {
      b_.assign(static_cast<std::size_t>(lmax) + 1, 0.0);
      if (alpha == 1.0) {  // spheres: V̄ ≡ 8 exactly
        b_[0] = 8.0;
        break;
      }
      const std::vector<long double> coarse = projectGaussianOverlap(alpha, lmax, 24);
      const std::vector<long double> fine = projectGaussianOverlap(alpha, lmax, 32);
      const long double tol = 1e-13L * std::max(1.0L, std::fabs(fine[0]));
      for (int k = 0; k <= lmax; k += 2) {
        const long double diff = std::fabs(fine[static_cast<std::size_t>(k)] - coarse[static_cast<std::size_t>(k)]);
        if (diff > tol)
          throw NumericalError(fmt::format(
              "gaussian-overlap kernel: projection on P_{} not converged at alpha = {} (difference {:.3g})",
              k, alpha, static_cast<double>(diff)));
        b_[static_cast<std::size_t>(k)] = static_cast<double>(fine[static_cast<std::size_t>(k)]);
      }
      break;
    }
  }
  degree_ = 0;
  for (int k = static_cast<int>(b_.size()) - 1; k >= 0; --k)
    if (b_[static_cast<std::size_t>(k)] != 0.0) {
      degree_ = k;
      break;
    }
}

double ExcludedVolumeKernel::B(int k) const {
  if (k < 0 || k >= static_cast<int>(b_.size()) || k % 2 != 0) return 0.0;
  return b_[static_cast<std::size_t>(k)];
}

std::vector<double> ExcludedVolumeKernel::stericStrengths(double phi) const {
  const double F = parsonsLeeFactor(phi);
  std::vector<double> u(b_.size(), 0.0);
  for (std::size_t k = 0; k < b_.size(); ++k) u[k] = b_[k] == 0.0 ? 0.0 : -F * b_[k];
  return u;
}

}  // namespace granlc::solver
