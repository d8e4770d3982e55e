#include "calibration/DriveFit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "core/Error.hpp"
#include "solver/model/DriveSensitivity.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/ModelNames.hpp"
#include "solver/equilibrium/MaierSaupeDistribution.hpp"
#include "solver/model/RotationalDiffusivity.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "stats/NonlinearLeastSquares.hpp"

namespace granlc::calibration {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

// Maier–Saupe strength a with ⟨P2⟩ = S2 for f ∝ exp(a P2) (S2 in (−0.5, 1)).
double maierSaupeStrength(double S2) {
  if (!(S2 > -0.49 && S2 < 0.999)) S2 = std::clamp(S2, -0.49, 0.999);
  if (std::abs(S2) < 1e-12) return 0.0;
  auto s2of = [](double a) { return solver::MaierSaupeDistribution::fromField({0.0, 0.0, a}).orderParameter(2); };
  double lo = S2 > 0 ? 0.0 : -2000.0, hi = S2 > 0 ? 2000.0 : 0.0;
  for (int it = 0; it < 200; ++it) {  // bisection: S2(a) is monotonic
    const double mid = 0.5 * (lo + hi);
    if (s2of(mid) < S2) lo = mid; else hi = mid;
    if (hi - lo < 1e-10 * std::max(1.0, std::abs(mid))) break;
  }
  return 0.5 * (lo + hi);
}

std::string coeffText(const solver::DriveCoefficients& c) {
  return fmt::format("(c0, c2, s2) = ({:.6g}, {:.6g}, {:.6g})", c.c0, c.c2, c.s2);
}
}  // namespace

DriveFit::DriveFit(solver::SolveConfig base, Options options) : base_(std::move(base)), options_(options) {
  if (base_.L <= 0) throw ParameterError("drive fit L", "a fixed even truncation degree >= 2", std::to_string(base_.L));
  base_.drive = solver::names::kEmpirical;
  base_.friction_switch = false;
  base_.mode = "steady";
  base_.validate();
}

void DriveFit::checkProfile(const Profile& p) const {
  const std::size_t n = p.theta_deg.size();
  if (n == 0 || p.omega.size() != n || p.sigma.size() != n)
    throw InputError(fmt::format("drive fit: profile theta_deg, omega_tilde and omega_tilde_err must have the same "
                                 "nonzero length (got {}, {}, {})",
                                 n, p.omega.size(), p.sigma.size()));
  for (std::size_t i = 0; i < n; ++i) {
    const double centre = -90.0 + (static_cast<double>(i) + 0.5) * 180.0 / static_cast<double>(n);
    if (!(std::abs(p.theta_deg[i] - centre) < 1e-6))
      throw InputError(fmt::format("drive fit: profile bin {} is centred at {} deg; the profile must use {} uniform "
                                   "bins on [-90, 90) deg (centre {} deg)",
                                   i, p.theta_deg[i], n, centre));
  }
}

std::vector<double> DriveFit::modelProfile(const solver::DriveCoefficients& c) {
  solver::SolveConfig cfg = base_;
  cfg.c0 = c.c0;
  cfg.c2 = c.c2;
  cfg.s2 = c.s2;
  if (!warmValues_.empty()) {
    cfg.initial = "file";
    cfg.initial_file = "(previous drive-fit solve)";
  }
  solver::SmoluchowskiSolver s(cfg);
  if (!warmValues_.empty()) s.setInitialCoefficients(warmDegree_, warmOrder_, warmValues_);
  const solver::SolveResult r = s.solve();
  ++solves_;
  if (r.steady.status != solver::SteadyStatus::Steady) {
    throw NumericalError(fmt::format("drive fit: the continuum model has no steady state at {} (status {})",
                                     coeffText(c), toString(r.steady.status)));
  }
  warmDegree_ = r.degree;
  warmOrder_ = r.order;
  warmValues_ = r.coeffs;
  last_ = r;
  lastAt_ = c;
  return lastProfile();
}

std::vector<double> DriveFit::penaltyProfile(const Profile& p) {
  const std::size_t nbins = p.theta_deg.size();
  std::vector<double> pen(nbins + 2, 1e6);  // S2, η: 1e6
  for (std::size_t i = 0; i < nbins; ++i) pen[i] = p.omega[i] + 1e6 * std::max(p.sigma[i], 1e-3);
  return pen;
}

std::vector<double> DriveFit::lastProfile() const {
  std::vector<double> out = last_.observables.profile_omega;
  out.push_back(last_.observables.order.S2);
  out.push_back(last_.observables.order.eta_deg);
  return out;
}

std::vector<Eigen::Vector3d> DriveFit::modelJacobian(const solver::DriveCoefficients& c) {
  if (!(last_.steady.status == solver::SteadyStatus::Steady && lastAt_.c0 == c.c0 && lastAt_.c2 == c.c2 && lastAt_.s2 == c.s2))
    modelProfile(c);  // throws NumericalError if c has no steady state
  solver::SolveConfig cfg = base_;
  cfg.c0 = c.c0;
  cfg.c2 = c.c2;
  cfg.s2 = c.s2;
  const solver::DriveDerivatives d = solver::DriveSensitivity(cfg, last_).derivatives();
  const std::size_t nbins = last_.observables.profile_omega.size();
  std::vector<Eigen::Vector3d> jac(nbins + 2, Eigen::Vector3d::Zero());
  for (std::size_t i = 0; i < nbins + 2; ++i)
    for (std::size_t j = 0; j < 3; ++j)
      jac[i](static_cast<Eigen::Index>(j)) = i < nbins ? d.profile[j][i] : i == nbins ? d.S2[j] : d.eta_deg[j];
  return jac;
}

solver::DriveCoefficients DriveFit::initialGuess(const Profile& p, const State& st) const {
  checkProfile(p);
  const solver::ExcludedVolumeKernel kern(base_.resolvedKernel(), base_.alpha, 4);
  const auto U = kern.stericStrengths(base_.phi);
  const double U2 = U.size() > 2 ? U[2] : 0.0;
  const double dr = base_.diffusivity == solver::names::kConstant
                        ? base_.dr
                        : solver::RotationalDiffusivity::tube(base_.cd, base_.nu, base_.alpha, base_.phi).value(st.S2);
  const double a = maierSaupeStrength(st.S2);
  const double inPlane = (2.0 + st.S2) / 3.0;
  // Weighted linear least squares for (c0, c2, s2).
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::size_t i = 0; i < p.theta_deg.size(); ++i) {
    if (!(std::isfinite(p.omega[i]) && std::isfinite(p.sigma[i]) && p.sigma[i] > 0.0)) continue;
    const double t = p.theta_deg[i] * kDeg;
    const double y =
        (-0.5 * p.omega[i] - dr * 1.5 * (a - U2 * st.S2) * std::sin(2.0 * (t - st.eta_deg * kDeg))) / inPlane;
    const Eigen::Vector3d row(1.0, std::cos(2.0 * t), std::sin(2.0 * t));
    const double w = 1.0 / (p.sigma[i] * p.sigma[i]);
    A += w * row * row.transpose();
    b += w * y * row;
    ++used;
  }
  if (used < 4) throw InputError(fmt::format("drive fit: only {} usable profile bins (need >= 4)", used));
  const Eigen::Vector3d c = A.ldlt().solve(b);
  return {c(0), c(1), c(2)};
}

FitResult DriveFit::fit(const Profile& p, const State& s) { return fit(p, initialGuess(p, s)); }

namespace {

// The rows a drive fit matches: x = index into the model vector, y ± sig. The finite
// profile bins with σ > 0 (at least 4), then the director constraints: "bins" nbins (S2)
// and nbins + 1 (η) of the model vector.
struct FitRows {
  std::vector<double> x, y, sig;
};

FitRows fitRows(const DriveFit::Profile& p) {
  FitRows r;
  for (std::size_t i = 0; i < p.theta_deg.size(); ++i) {
    if (!(std::isfinite(p.omega[i]) && std::isfinite(p.sigma[i]) && p.sigma[i] > 0.0)) continue;
    r.x.push_back(static_cast<double>(i));
    r.y.push_back(p.omega[i]);
    r.sig.push_back(p.sigma[i]);
  }
  if (r.x.size() < 4) throw InputError(fmt::format("drive fit: only {} usable profile bins (need >= 4)", r.x.size()));
  const std::size_t nbins = p.theta_deg.size();
  if (std::isfinite(p.S2) && std::isfinite(p.S2_err) && p.S2_err > 0.0) {
    r.x.push_back(static_cast<double>(nbins));
    r.y.push_back(p.S2);
    r.sig.push_back(p.S2_err);
  }
  if (std::isfinite(p.eta_deg) && std::isfinite(p.eta_err) && p.eta_err > 0.0) {
    r.x.push_back(static_cast<double>(nbins + 1));
    r.y.push_back(p.eta_deg);
    r.sig.push_back(p.eta_err);
  }
  return r;
}

stats::NonlinearLeastSquares::Options fitOptions(int maxIterations) {
  stats::NonlinearLeastSquares::Options o;
  o.context = "drive fit";
  o.xName = "profile bin";
  o.yName = "omega_tilde";
  o.maxIterations = maxIterations;
  o.xtol = 1e-6;
  o.gtol = 1e-8;
  return o;
}

// The start of the profile offset: the weighted mean of DEM − model over the profile bins.
double startingOffset(const FitRows& r, const std::vector<double>& profile, std::size_t nbins) {
  double sw = 0.0, swd = 0.0;
  for (std::size_t k = 0; k < r.x.size(); ++k) {
    const auto i = static_cast<std::size_t>(r.x[k]);
    if (i >= nbins) continue;
    const double w = 1.0 / (r.sig[k] * r.sig[k]);
    sw += w;
    swd += w * (r.y[k] - profile[i]);
  }
  return sw > 0.0 ? swd / sw : 0.0;
}

}  // namespace

FitResult DriveFit::fit(const Profile& p, const solver::DriveCoefficients& start) {
  checkProfile(p);
  base_.profile_bins = static_cast<int>(p.theta_deg.size());
  const FitRows rows = fitRows(p);
  const std::size_t nbins = p.theta_deg.size();

  auto toC = [](const Eigen::VectorXd& q) { return solver::DriveCoefficients{q(0), q(1), q(2)}; };
  // Caches: one steady solve per parameter vector, one Jacobian (no solve) per vector.
  Eigen::VectorXd profileAt, jacobianAt;
  std::vector<double> profile;
  std::vector<Eigen::Vector3d> jac;
  // A trial step of the fit may leave the region where the model has a steady state (it
  // tumbles for a weak drive): that step gets a penalty profile (residuals ~1e6 σ), so the
  // trust-region method rejects it and shrinks the step. The start itself must be steady.
  auto profileOrPenalty = [&](const solver::DriveCoefficients& c) {
    try {
      return modelProfile(c);
    } catch (const NumericalError&) {
      return penaltyProfile(p);
    }
  };
  auto cached = [&](const Eigen::VectorXd& q) { return !profile.empty() && profileAt.size() == q.size() && profileAt == q; };
  const bool withOffset = options_.profileOffset;
  // the steady state depends on (c0, c2, s2) only: caches keyed by those
  auto head = [](const Eigen::VectorXd& q) { return Eigen::VectorXd(q.head(3)); };
  auto model = [&](double xi, const Eigen::VectorXd& q) {
    const Eigen::VectorXd c3 = head(q);
    if (!cached(c3)) {
      profile = profileOrPenalty(toC(c3));
      profileAt = c3;
    }
    const auto i = static_cast<std::size_t>(xi);
    return profile[i] + (withOffset && i < nbins ? q(3) : 0.0);
  };
  // Jacobian by the implicit function theorem at the steady state of q
  // (solver/model/DriveSensitivity.hpp): no solves beyond the one at q (usually cached).
  auto gradient = [&](double xi, const Eigen::VectorXd& qFull, Eigen::Ref<Eigen::VectorXd> g) {
    const Eigen::VectorXd q = head(qFull);
    if (jac.empty() || jacobianAt.size() != q.size() || jacobianAt != q) {
      const solver::DriveCoefficients c = toC(q);
      const bool solved = last_.steady.status == solver::SteadyStatus::Steady && lastAt_.c0 == c.c0 && lastAt_.c2 == c.c2 &&
                          lastAt_.s2 == c.s2;
      jac = modelJacobian(c);  // throws NumericalError if q has no steady state
      if (!solved) {
        profile = lastProfile();
        profileAt = q;
      }
      jacobianAt = q;
    }
    const auto i = static_cast<std::size_t>(xi);
    g.head(3) = jac[i];
    if (withOffset) g(3) = i < nbins ? 1.0 : 0.0;
  };
  std::vector<std::string> names{"c0", "c2", "s2"};
  if (withOffset) names.push_back("offset");
  stats::NonlinearLeastSquares nlls(names, model, gradient, fitOptions(options_.maxIterations));
  Eigen::VectorXd c3(3);
  c3 << start.c0, start.c2, start.s2;
  profile = modelProfile(start);  // throws NumericalError if the start has no steady state
  profileAt = c3;                 // and seeds the cache of the first model evaluation
  Eigen::VectorXd p0 = c3;
  if (withOffset) {
    p0.conservativeResize(4);
    p0(3) = startingOffset(rows, profile, nbins);
  }
  return nlls.fit(rows.x, rows.y, rows.sig, p0);
}

}  // namespace granlc::calibration
