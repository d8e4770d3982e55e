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

// The drive of a model run at the joint parameters q = (c_low, c_high): c = (1 − S) c_low + S c_high.
Eigen::Vector3d switched(const RunModel& m, const Eigen::VectorXd& q) {
  return (1.0 - m.S) * q.head<3>() + m.S * q.tail<3>();
}

void checkAnchors(const std::vector<JointDriveFit::Anchor>& anchors, const std::string& context) {
  for (const JointDriveFit::Anchor& a : anchors)
    if (!(a.S >= 0.0 && a.S <= 1.0) || !a.c.allFinite() || !a.whiten.allFinite())
      throw InputError(fmt::format("joint drive fit ({}): {}: switch weight S = {} outside [0, 1] or coefficients not "
                                   "finite",
                                   context, a.name, a.S));
}

// Every model run's data rows: y ± sig, and where[k] = (run, row of its model vector).
struct DataRows {
  std::vector<double> y, sig;
  std::vector<std::pair<std::size_t, std::size_t>> where;
  void add(std::size_t run, std::size_t row, double value, double sigma) {
    where.push_back({run, row});
    y.push_back(value);
    sig.push_back(sigma);
  }
};

// The model of every run (its profile bins, its fit's strain limit) and their data rows:
// the rows DriveFit::fit uses, finite bins with σ > 0, then S2 and η when given.
std::vector<RunModel> runModels(const std::vector<JointDriveFit::Run>& runs, const std::string& context,
                                const JointDriveFit::Options& options, DataRows& rows) {
  std::vector<RunModel> models;
  models.reserve(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const JointDriveFit::Run& run = runs[r];
    if (!(run.S >= 0.0 && run.S <= 1.0))
      throw InputError(fmt::format("joint drive fit ({}): {}: switch weight S = {} outside [0, 1]", context,
                                   run.name, run.S));
    const DriveFit::Profile& p = run.profile;
    const std::size_t nb = p.theta_deg.size();
    solver::SolveConfig base = run.base;
    base.profile_bins = static_cast<int>(nb);
    base.max_strain = std::min(base.max_strain, options.maxStrain);
    models.emplace_back(DriveFit(base), &p, run.S, nb);
    for (std::size_t i = 0; i < nb; ++i) {
      if (!(i < p.omega.size() && i < p.sigma.size() && std::isfinite(p.omega[i]) && std::isfinite(p.sigma[i]) &&
            p.sigma[i] > 0.0))
        continue;
      rows.add(r, i, p.omega[i], p.sigma[i]);
    }
    if (std::isfinite(p.S2) && std::isfinite(p.S2_err) && p.S2_err > 0.0) rows.add(r, nb, p.S2, p.S2_err);
    if (std::isfinite(p.eta_deg) && std::isfinite(p.eta_err) && p.eta_err > 0.0) rows.add(r, nb + 1, p.eta_deg, p.eta_err);
  }
  return models;
}

stats::NonlinearLeastSquares::Options fitOptions(const std::string& context, const JointDriveFit::Options& options) {
  stats::NonlinearLeastSquares::Options o;
  o.context = "joint drive fit (" + context + ")";
  o.xName = "data row";
  o.yName = "omega_tilde, S2, eta";
  o.maxIterations = options.maxIterations;
  o.xtol = 1e-6;
  o.gtol = 1e-8;
  return o;
}

// The rows of one pass: 3 per anchor (whitened coefficients, x < nAnchorRows), then the
// kept runs' data (ws[x − nAnchorRows] = (run, model row)).
struct PassRows {
  std::vector<double> xs, ys, ss;
  std::vector<std::pair<std::size_t, std::size_t>> ws;
  std::size_t nAnchorRows = 0;
};

PassRows passRows(const std::vector<JointDriveFit::Anchor>& anchors, const DataRows& rows,
                  const std::vector<bool>& keep) {
  PassRows p;
  for (std::size_t a = 0; a < anchors.size(); ++a) {
    const Eigen::Vector3d wc = anchors[a].whiten * anchors[a].c;
    for (int k = 0; k < 3; ++k) {
      p.xs.push_back(static_cast<double>(p.xs.size()));
      p.ys.push_back(wc(k));
      p.ss.push_back(1.0);
    }
  }
  p.nAnchorRows = p.xs.size();
  for (std::size_t k = 0; k < rows.where.size(); ++k)
    if (keep[rows.where[k].first]) {
      p.ws.push_back(rows.where[k]);
      p.ys.push_back(rows.y[k]);
      p.ss.push_back(rows.sig[k]);
      p.xs.push_back(static_cast<double>(p.xs.size()));
    }
  return p;
}

// One pass: the least-squares fit of the anchors and the kept runs' data from `at`.
FitResult fitPass(std::vector<RunModel>& models, const std::vector<JointDriveFit::Anchor>& anchors,
                  const PassRows& p, const Eigen::VectorXd& at, const stats::NonlinearLeastSquares::Options& o) {
  // ∂(W_a c(S_a))_k / ∂(c_low, c_high) of anchor row x = 3a + k
  auto anchorRow = [&](std::size_t x, Eigen::Ref<Eigen::VectorXd> g) {
    const JointDriveFit::Anchor& an = anchors[x / 3];
    DriveSwitchFit::switchedRow(an.S, an.whiten, static_cast<Eigen::Index>(x % 3), g);
  };
  auto model = [&](double xi, const Eigen::VectorXd& q) {
    const auto x = static_cast<std::size_t>(xi);
    if (x < p.nAnchorRows) {
      Eigen::VectorXd g(6);
      anchorRow(x, g);
      return g.dot(q);
    }
    const auto [r, row] = p.ws[x - p.nAnchorRows];
    return models[r].at(switched(models[r], q))[row];
  };
  auto gradient = [&](double xi, const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> g) {
    const auto x = static_cast<std::size_t>(xi);
    if (x < p.nAnchorRows) {
      anchorRow(x, g);
      return;
    }
    const auto [r, row] = p.ws[x - p.nAnchorRows];
    const Eigen::Vector3d& jr = models[r].gradient(switched(models[r], q))[row];
    g.head(3) = (1.0 - models[r].S) * jr;
    g.tail(3) = models[r].S * jr;
  };
  stats::NonlinearLeastSquares nlls({"c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high"}, model, gradient,
                                    o);
  return nlls.fit(p.xs, p.ys, p.ss, at);
}

// The runs whose model has a steady state at `at` (the others are penalised: no Jacobian).
std::vector<bool> steadyRuns(std::vector<RunModel>& models, const Eigen::VectorXd& at, std::size_t& kept) {
  std::vector<bool> keep(models.size());
  kept = 0;
  for (std::size_t r = 0; r < models.size(); ++r) {
    models[r].at(switched(models[r], at));
    keep[r] = !models[r].penalised;
    kept += keep[r];
  }
  return keep;
}

}  // namespace

JointDriveFit::Result JointDriveFit::fit(const std::vector<Run>& runs, const std::vector<Anchor>& anchors,
                                         const Eigen::Matrix<double, 6, 1>& start, const std::string& context,
                                         const Options& options) {
  if (runs.size() + anchors.size() < 2)
    throw InputError(fmt::format("joint drive fit ({}): needs at least 2 runs, got {}", context,
                                 runs.size() + anchors.size()));
  checkAnchors(anchors, context);
  DataRows rows;
  std::vector<RunModel> models = runModels(runs, context, options, rows);
  // Passes: runs whose model has no steady state at the pass's start are left out (no
  // Jacobian there); after a pass, runs that have become steady at its result join and the
  // fit is repeated from there, until the set stops growing.
  const stats::NonlinearLeastSquares::Options o = fitOptions(context, options);
  Result out;
  Eigen::VectorXd at = start;
  std::vector<bool> used(runs.size(), false);
  for (int pass = 0;; ++pass) {
    std::size_t kept = 0;
    const std::vector<bool> keep = steadyRuns(models, at, kept);
    if (kept + anchors.size() < 2 || (kept == 0 && !runs.empty()))
      throw NumericalError(fmt::format("joint drive fit ({}): the model has a steady state at the start for only {} "
                                       "of {} runs (need {})",
                                       context, kept, runs.size(), anchors.empty() ? 2 : 1));
    if (pass > 0 && keep == used) break;  // no run joined: the last pass stands
    bool grew = pass == 0;
    for (std::size_t r = 0; r < runs.size(); ++r) grew = grew || (keep[r] && !used[r]);
    if (!grew || pass == 4) break;
    out.fit = fitPass(models, anchors, passRows(anchors, rows, keep), at, o);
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
