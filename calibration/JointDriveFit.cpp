#include "calibration/JointDriveFit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "calibration/DriveSwitchFit.hpp"
#include "core/Error.hpp"
#include "stats/NonlinearLeastSquares.hpp"

namespace granlc::calibration {

namespace {

// One run's model with caches: its vector (profile bins, S2, η) and Jacobian at the last c.
struct RunModel {
  RunModel(DriveFit d, const DriveFit::Profile* p, double s, std::size_t nb)
      : drive(std::move(d)), profile(p), S(s), bins(nb) {}
  DriveFit drive;
  const DriveFit::Profile* profile;
  double S;
  std::size_t bins;
  Eigen::Vector3d valuesAt = Eigen::Vector3d::Constant(NAN), jacobianAt = Eigen::Vector3d::Constant(NAN);
  std::vector<double> values;
  std::vector<Eigen::Vector3d> jacobian;
  bool penalised = false;

  static solver::DriveCoefficients coeffs(const Eigen::Vector3d& c) { return {c(0), c(1), c(2)}; }

  const std::vector<double>& at(const Eigen::Vector3d& c) {
    if (values.empty() || c != valuesAt) {
      try {
        values = drive.modelProfile(coeffs(c));
        penalised = false;
      } catch (const NumericalError&) {  // no steady state: a penalty the trust region rejects
        values = DriveFit::penaltyProfile(*profile);
        penalised = true;
      }
      valuesAt = c;
    }
    return values;
  }
  const std::vector<Eigen::Vector3d>& gradient(const Eigen::Vector3d& c) {
    if (jacobian.empty() || c != jacobianAt) {
      at(c);
      if (penalised) {
        jacobian.assign(bins + 2, Eigen::Vector3d::Zero());  // flat: the step is rejected anyway
      } else {
        jacobian = drive.modelJacobian(coeffs(c));
      }
      jacobianAt = c;
    }
    return jacobian;
  }
};

}  // namespace

JointDriveFit::Result JointDriveFit::fit(const std::vector<Run>& runs, const std::vector<Anchor>& anchors,
                                         const Eigen::Matrix<double, 6, 1>& start, const std::string& context,
                                         const Options& options) {
  if (runs.size() + anchors.size() < 2)
    throw InputError(fmt::format("joint drive fit ({}): needs at least 2 runs, got {}", context,
                                 runs.size() + anchors.size()));
  for (const Anchor& a : anchors)
    if (!(a.S >= 0.0 && a.S <= 1.0) || !a.c.allFinite() || !a.whiten.allFinite())
      throw InputError(fmt::format("joint drive fit ({}): {}: switch weight S = {} outside [0, 1] or coefficients not "
                                   "finite",
                                   context, a.name, a.S));
  std::vector<RunModel> models;
  models.reserve(runs.size());
  std::vector<double> y, sig;
  std::vector<std::pair<std::size_t, std::size_t>> where;  // data row → (run, model row)
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Run& run = runs[r];
    if (!(run.S >= 0.0 && run.S <= 1.0))
      throw InputError(fmt::format("joint drive fit ({}): {}: switch weight S = {} outside [0, 1]", context,
                                   run.name, run.S));
    const DriveFit::Profile& p = run.profile;
    const std::size_t nb = p.theta_deg.size();
    solver::SolveConfig base = run.base;
    base.profile_bins = static_cast<int>(nb);
    base.max_strain = std::min(base.max_strain, options.maxStrain);
    models.emplace_back(DriveFit(base), &p, run.S, nb);
    // the rows DriveFit::fit uses: finite bins with σ > 0, then S2 and η when given
    for (std::size_t i = 0; i < nb; ++i) {
      if (!(i < p.omega.size() && i < p.sigma.size() && std::isfinite(p.omega[i]) && std::isfinite(p.sigma[i]) &&
            p.sigma[i] > 0.0))
        continue;
      where.push_back({r, i});
      y.push_back(p.omega[i]);
      sig.push_back(p.sigma[i]);
    }
    if (std::isfinite(p.S2) && std::isfinite(p.S2_err) && p.S2_err > 0.0) {
      where.push_back({r, nb});
      y.push_back(p.S2);
      sig.push_back(p.S2_err);
    }
    if (std::isfinite(p.eta_deg) && std::isfinite(p.eta_err) && p.eta_err > 0.0) {
      where.push_back({r, nb + 1});
      y.push_back(p.eta_deg);
      sig.push_back(p.eta_err);
    }
  }
  auto cOf = [&](std::size_t r, const Eigen::VectorXd& q) -> Eigen::Vector3d {
    return (1.0 - models[r].S) * q.head<3>() + models[r].S * q.tail<3>();
  };
  // Passes: runs whose model has no steady state at the pass's start are left out (no
  // Jacobian there); after a pass, runs that have become steady at its result join and the
  // fit is repeated from there, until the set stops growing.
  stats::NonlinearLeastSquares::Options o;
  o.context = "joint drive fit (" + context + ")";
  o.xName = "data row";
  o.yName = "omega_tilde, S2, eta";
  o.maxIterations = options.maxIterations;
  o.xtol = 1e-6;
  o.gtol = 1e-8;
  Result out;
  Eigen::VectorXd at = start;
  std::vector<bool> used(runs.size(), false);
  for (int pass = 0;; ++pass) {
    std::vector<bool> keep(runs.size());
    std::size_t kept = 0;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      models[r].at(cOf(r, at));
      keep[r] = !models[r].penalised;
      kept += keep[r];
    }
    if (kept + anchors.size() < 2 || (kept == 0 && !runs.empty()))
      throw NumericalError(fmt::format("joint drive fit ({}): the model has a steady state at the start for only {} "
                                       "of {} runs (need {})",
                                       context, kept, runs.size(), anchors.empty() ? 2 : 1));
    if (pass > 0 && keep == used) break;  // no run joined: the last pass stands
    bool grew = pass == 0;
    for (std::size_t r = 0; r < runs.size(); ++r) grew = grew || (keep[r] && !used[r]);
    if (!grew || pass == 4) break;
    // rows: 3 per anchor (whitened coefficients, x < 3·anchors), then the kept runs' data
    std::vector<double> xs, ys, ss;
    for (std::size_t a = 0; a < anchors.size(); ++a) {
      const Eigen::Vector3d wc = anchors[a].whiten * anchors[a].c;
      for (int k = 0; k < 3; ++k) {
        xs.push_back(static_cast<double>(xs.size()));
        ys.push_back(wc(k));
        ss.push_back(1.0);
      }
    }
    const std::size_t nAnchorRows = xs.size();
    std::vector<std::pair<std::size_t, std::size_t>> ws;
    for (std::size_t k = 0; k < where.size(); ++k)
      if (keep[where[k].first]) {
        ws.push_back(where[k]);
        ys.push_back(y[k]);
        ss.push_back(sig[k]);
        xs.push_back(static_cast<double>(xs.size()));
      }
    // ∂(W_a c(S_a))_k / ∂(c_low, c_high) of anchor row x = 3a + k
    auto anchorRow = [&](std::size_t x, Eigen::Ref<Eigen::VectorXd> g) {
      const Anchor& an = anchors[x / 3];
      DriveSwitchFit::switchedRow(an.S, an.whiten, static_cast<Eigen::Index>(x % 3), g);
    };
    auto model = [&](double xi, const Eigen::VectorXd& q) {
      const auto x = static_cast<std::size_t>(xi);
      if (x < nAnchorRows) {
        Eigen::VectorXd g(6);
        anchorRow(x, g);
        return g.dot(q);
      }
      const auto [r, row] = ws[x - nAnchorRows];
      return models[r].at(cOf(r, q))[row];
    };
    auto gradient = [&](double xi, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> g) {
      const auto x = static_cast<std::size_t>(xi);
      if (x < nAnchorRows) {
        anchorRow(x, g);
        return;
      }
      const auto [r, row] = ws[x - nAnchorRows];
      const Eigen::Vector3d& jr = models[r].gradient(cOf(r, q))[row];
      g.head(3) = (1.0 - models[r].S) * jr;
      g.tail(3) = models[r].S * jr;
    };
    stats::NonlinearLeastSquares nlls({"c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high"}, model,
                                      gradient, o);
    out.fit = nlls.fit(xs, ys, ss, at);
    out.passes = pass + 1;
    used = keep;
    at = out.fit.values;
  }
  out.excluded.clear();
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (!used[r]) out.excluded.push_back(r);
  for (const RunModel& m : models) out.solves += m.drive.solves();
  return out;
}

}  // namespace granlc::calibration
