#include "solver/observe/Observables.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_legendre.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/Error.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/observe/Projection2D.hpp"

namespace granlc::solver {

namespace {
constexpr double kPi = std::numbers::pi;

// f̄(θ), the average of f over the circle at polar angle θ about n: by the addition theorem
// the circle average of a degree-l harmonic is P_l(cos θ) times its value on the axis, so
// f̄(θ) = Σ_l F_l P_l(cos θ) with F_l = Σ_m f_lm Y_lm(n).
class CircleAverage {
 public:
  CircleAverage(const SphericalHarmonicBasis& b, const std::vector<double>& c, const Eigen::Vector3d& n)
      : F_(static_cast<std::size_t>(b.lmax()) + 1, 0.0), P_(F_.size()) {
    const auto y = b.evaluate({n.x(), n.y(), n.z()});
    for (std::size_t i = 0; i < c.size(); ++i) F_[static_cast<std::size_t>(b.degreeOf(i))] += c[i] * y[i];
  }
  double operator()(double theta) {
    const int lmax = static_cast<int>(F_.size()) - 1;
    if (gsl_sf_legendre_Pl_array(lmax, std::cos(theta), P_.data()) != GSL_SUCCESS) {
      throw NumericalError("gsl_sf_legendre_Pl_array failed");
    }
    double v = 0.0;
    for (std::size_t l = 0; l < F_.size(); l += 2) v += F_[l] * P_[l];
    return v;
  }

 private:
  std::vector<double> F_, P_;
};
}  // namespace

std::vector<double> degreeSpectrum(const SphericalHarmonicBasis& b, const std::vector<double>& c) {
  std::vector<double> s(static_cast<std::size_t>(b.lmax() / 2 + 1), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) {
    auto& v = s[static_cast<std::size_t>(b.degreeOf(i) / 2)];
    v = std::max(v, std::abs(c[i]));
  }
  const double f00 = std::abs(c[0]);
  for (double& v : s) v /= f00;
  return s;
}

namespace {
struct GridRotation {
  double drift = 0.0, total = 0.0;                  // ω̃ from the drift and from the total current
  std::vector<double> profile_deg, profile_omega;  // ω̃(ϑ) from the total current
};

// Rotation rates from the grid fields f and j_φ (SmoluchowskiProblem::gridFields, which
// also leaves the drift in problem.driftPhi()).
GridRotation gridRotation(SmoluchowskiProblem& problem, const std::vector<double>& f, const std::vector<double>& jp,
                          int profileBins) {
  SphericalTransform& t = problem.transform();
  const auto& grid = t.grid();
  const int nPhi = t.nPhi();
  const auto& dPhi = problem.driftPhi();
  double rotDrift = 0.0, rotTotal = 0.0;
  std::vector<double> num(static_cast<std::size_t>(profileBins), 0.0), den(num.size(), 0.0);
  for (int r = 0; r < t.rings(); ++r) {
    const double st = grid.sinTheta(r), w = t.area(r);
    for (int j = 0; j < nPhi; ++j) {
      const std::size_t k = static_cast<std::size_t>(r) * nPhi + j;
      // (u × v)_z = sin θ v_φ for a tangent vector v.
      rotDrift += w * f[k] * st * dPhi[k];
      rotTotal += w * st * jp[k];
      double vt = grid.phi(j) * 180.0 / kPi;  // ϑ = φ, folded into [−90°, 90°)
      while (vt >= 90.0) vt -= 180.0;
      const auto bin = std::min<std::size_t>(num.size() - 1, static_cast<std::size_t>((vt + 90.0) / 180.0 * profileBins));
      num[bin] += w * st * jp[k];
      den[bin] += w * f[k];
    }
  }
  GridRotation g;
  g.drift = -2.0 * rotDrift;
  g.total = -2.0 * rotTotal;
  for (int i = 0; i < profileBins; ++i) {
    g.profile_deg.push_back(-90.0 + (i + 0.5) * 180.0 / profileBins);
    g.profile_omega.push_back(den[static_cast<std::size_t>(i)] > 0 ? -2.0 * num[static_cast<std::size_t>(i)] / den[static_cast<std::size_t>(i)] : 0.0);
  }
  return g;
}
}  // namespace

std::vector<double> rotationProfile(SmoluchowskiProblem& problem, const std::vector<double>& coeffs, int profileBins) {
  std::vector<double> f, jt, jp;
  problem.gridFields(coeffs.data(), f, jt, jp);
  return gridRotation(problem, f, jp, profileBins).profile_omega;
}

namespace {

// S2, η, Q (nematic order), S4 = (4π/9) Σ_m f_4m Y_4m(n), D̃_r, U2 and U4 into o.
void orderAndModel(SmoluchowskiProblem& problem, const std::vector<double>& coeffs, Observables& o) {
  const auto& b = problem.basis();
  o.order = stats::nematicOrder(problem.secondMoment(coeffs.data()));
  if (b.lmax() >= 4) {
    const auto y = b.evaluate({o.order.director.x(), o.order.director.y(), o.order.director.z()});
    double s = 0.0;
    for (int m = -4; m <= 4; ++m)
      if (b.contains(4, m)) s += coeffs[b.index(4, m)] * y[b.index(4, m)];
    o.S4 = 4.0 * kPi / 9.0 * s;
  }
  o.dr = problem.diffusivity(coeffs.data());
  const auto& U = problem.model().U;
  o.U2 = U.size() > 2 ? U[2] : 0.0;
  o.U4 = U.size() > 4 ? U[4] : 0.0;
}

// Grid quantities into o: extremes and integral of f, the rotation from the total current.
void gridObservables(SmoluchowskiProblem& problem, const std::vector<double>& coeffs, int profileBins,
                     Observables& o) {
  std::vector<double> f, jt, jp;
  problem.gridFields(coeffs.data(), f, jt, jp);
  o.f_min = *std::min_element(f.begin(), f.end());
  o.f_max = *std::max_element(f.begin(), f.end());
  o.normalisation = problem.transform().integrate(f.data());
  const GridRotation rot = gridRotation(problem, f, jp, profileBins);
  o.omega_tilde = rot.drift;
  o.omega_tilde_total = rot.total;
  o.profile_deg = rot.profile_deg;
  o.profile_omega = rot.profile_omega;
}

// Equilibrium reference S2eq and the diagnostics Pe, Π (docs/model.md §2.5) into o.
// The equilibrium f̃ (global minimum; isotropic without order) at the bin centres of
// polarDistribution, for √JSD against equilibrium.
void equilibriumDiagnostics(const SmoluchowskiProblem& problem, int bins, Observables& o) {
  const auto& U = problem.model().U;
  const int lmax = problem.basis().lmax();
  std::vector<double> Ueq(U.begin(), U.begin() + std::min<std::size_t>(U.size(), static_cast<std::size_t>(lmax) + 1));
  std::vector<double> centres;
  for (int i = 0; i < bins; ++i) centres.push_back((i + 0.5) * 0.5 * kPi / bins);
  if (Ueq.size() > 2) {
    const auto branches = EquilibriumSolver::solve(Ueq);
    const auto& eq = branches[EquilibriumSolver::globalMinimum(branches)];
    o.S2eq = eq.S2();
    o.f_tilde_equilibrium = eq.distribution.fTilde(centres);
  } else {
    for (const double th : centres) o.f_tilde_equilibrium.push_back(std::sin(th));
  }
  o.Pe = std::abs(o.omega_tilde) / (2.0 * o.dr);
  if (o.S2eq > 1e-8 && o.U2 > 0.0) o.Pi = std::abs(o.omega_tilde) / (2.0 * o.dr * o.U2 * o.S2eq);
}

// The polar distribution about the director: f̄ and f̃ at the bin centres into o.
void polarDistribution(CircleAverage& fbar, int bins, Observables& o) {
  double norm = 0.0;
  for (int i = 0; i < bins; ++i) {
    const double th = (i + 0.5) * 0.5 * kPi / bins;
    o.theta_deg.push_back(th * 180.0 / kPi);
    o.f_bar.push_back(fbar(th));
    norm += o.f_bar.back() * std::sin(th) * 0.5 * kPi / bins;
  }
  for (int i = 0; i < bins; ++i) o.f_tilde.push_back(o.f_bar[static_cast<std::size_t>(i)] * std::sin((i + 0.5) * 0.5 * kPi / bins) / norm);
}

// The 2D projection g on 2·bins angles from a spline of f̄ on a fine grid including both
// ends; NaN with a warning when the quadrature fails.
void projection2D(CircleAverage& fbar, int bins, Observables& o) {
  const int nFine = std::max(4 * bins, 181);
  std::vector<double> tf(static_cast<std::size_t>(nFine)), ff(static_cast<std::size_t>(nFine));
  for (int i = 0; i < nFine; ++i) {
    tf[static_cast<std::size_t>(i)] = 0.5 * kPi * i / (nFine - 1);
    ff[static_cast<std::size_t>(i)] = fbar(tf[static_cast<std::size_t>(i)]);
  }
  gsl_interp_accel* acc = gsl_interp_accel_alloc();
  gsl_spline* spline = gsl_spline_alloc(gsl_interp_cspline, static_cast<std::size_t>(nFine));
  if (acc == nullptr || spline == nullptr || gsl_spline_init(spline, tf.data(), ff.data(), tf.size()) != GSL_SUCCESS) {
    if (spline) gsl_spline_free(spline);
    if (acc) gsl_interp_accel_free(acc);
    throw NumericalError("Observables: spline of f_bar failed");
  }
  for (int i = 0; i < 2 * bins; ++i) o.theta2d_deg.push_back((-90.0 + (i + 0.5) * 180.0 / (2 * bins)));
  try {
    Projection2D proj([&](double th) { return gsl_spline_eval(spline, std::clamp(th, 0.0, 0.5 * kPi), acc); }, 1e-8);
    for (const double deg : o.theta2d_deg) o.g2d.push_back(proj.density(deg * kPi / 180.0));
  } catch (const NumericalError& e) {
    // An under-resolved (oscillating) f̄ can defeat the adaptive quadrature: report, do not fail.
    o.g2d.assign(o.theta2d_deg.size(), std::numeric_limits<double>::quiet_NaN());
    o.projection_warning = e.what();
  }
  gsl_spline_free(spline);
  gsl_interp_accel_free(acc);
}

}  // namespace

Observables computeObservables(SmoluchowskiProblem& problem, const std::vector<double>& coeffs,
                               int bins, int profileBins) {
  Observables o;
  orderAndModel(problem, coeffs, o);
  gridObservables(problem, coeffs, profileBins, o);
  equilibriumDiagnostics(problem, bins, o);
  CircleAverage fbar(problem.basis(), coeffs, o.order.director);
  polarDistribution(fbar, bins, o);
  projection2D(fbar, bins, o);
  o.spectrum = degreeSpectrum(problem.basis(), coeffs);
  o.tail = o.spectrum.back();
  return o;
}

}  // namespace granlc::solver
