#include "calibration/Diagnostics.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/Error.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/observe/JensenShannon.hpp"

namespace granlc::calibration {

namespace {
constexpr double kIsotropic = 1e-8;  // S2eq below this: isotropic theory (as solver/observe/Observables)
}

std::optional<double> Diagnostics::ericksen(double omegaTilde, double dr, double U2, double S2eq) {
  if (!(dr > 0.0)) throw ParameterError("dr", "> 0", fmt::format("{}", dr));
  if (!(S2eq > kIsotropic) || !(U2 > 0.0)) return std::nullopt;
  return std::abs(omegaTilde) / (2.0 * dr * U2 * S2eq);
}

double Diagnostics::peclet(double omegaTilde, double dr) {
  if (!(dr > 0.0)) throw ParameterError("dr", "> 0", fmt::format("{}", dr));
  return std::abs(omegaTilde) / (2.0 * dr);
}

DiagnosticsResult Diagnostics::compute(const DiagnosticsInput& in) {
  if (!(in.alpha >= 1.0)) throw ParameterError("alpha", ">= 1", fmt::format("{}", in.alpha));
  if (!(in.phi > 0.0 && in.phi < 1.0)) throw ParameterError("phi", "in (0, 1)", fmt::format("{}", in.phi));
  if (!std::isfinite(in.omega_tilde)) throw InputError("diagnostics: omega_tilde is not finite");
  if (!std::isfinite(in.S2)) throw InputError("diagnostics: S2 is not finite");
  DiagnosticsResult r;
  const solver::KernelKind kind = in.kernel;
  const int lmax = kind == solver::KernelKind::GaussianOverlap ? 32 : 4;
  const solver::ExcludedVolumeKernel kern(kind, in.alpha, lmax);
  const auto U = kern.stericStrengths(in.phi);
  r.U2 = U.size() > 2 ? U[2] : 0.0;
  r.U4 = U.size() > 4 ? U[4] : 0.0;
  solver::MaierSaupeDistribution eq;  // isotropic unless the theory orders
  bool anyU = false;
  for (double u : U) anyU = anyU || u != 0.0;
  if (anyU && U.size() > 2) {
    const auto branches = solver::EquilibriumSolver::solve(U);
    const auto& b = branches[solver::EquilibriumSolver::globalMinimum(branches)];
    r.S2eq = b.S2();
    r.S4eq = b.S4();
    eq = b.distribution;
  }
  r.Pi = ericksen(in.omega_tilde, in.dr, r.U2, r.S2eq);
  r.Pe = peclet(in.omega_tilde, in.dr);
  if (in.S2 != 0.0) r.relative_deviation = std::abs(in.S2 - r.S2eq) / std::abs(in.S2);

  // Equilibrium f̃ as exact bin averages on the measured bins.
  const std::vector<double> edges = in.f_tilde ? in.f_tilde->edges : solver::uniformPolarEdges(90);
  r.f_tilde_equilibrium.edges = edges;
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    // P(θ ∈ bin) = ∫ f dΩ over both caps = 4π ∫_{cos θ_{i+1}}^{cos θ_i} f(x) dx, by Gauss–Legendre.
    const double a = std::cos(edges[i + 1]), bb = std::cos(edges[i]);
    static const double xg[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
    static const double wg[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
    double mass = 0.0;
    constexpr int kSub = 8;
    for (int s = 0; s < kSub; ++s) {
      const double lo = a + (bb - a) * s / kSub, hi = a + (bb - a) * (s + 1) / kSub;
      for (int g = 0; g < 4; ++g) mass += 0.5 * (hi - lo) * wg[g] * eq.value(0.5 * (hi + lo) + 0.5 * (hi - lo) * xg[g]);
    }
    r.f_tilde_equilibrium.f_tilde.push_back(4.0 * 3.14159265358979323846 * mass / (edges[i + 1] - edges[i]));
  }
  if (in.f_tilde) {
    in.f_tilde->validate("diagnostics: measured f_tilde");
    r.sqrt_jsd_equilibrium =
        solver::compareDistributions(*in.f_tilde, r.f_tilde_equilibrium, 0, "measured f_tilde", "equilibrium f_tilde")
            .sqrt_jsd;
    if (in.f_tilde_model) {
      r.sqrt_jsd_model =
          solver::compareDistributions(*in.f_tilde, *in.f_tilde_model, 0, "measured f_tilde", "model f_tilde").sqrt_jsd;
    }
  }
  return r;
}

}  // namespace granlc::calibration
