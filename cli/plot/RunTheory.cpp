#include "cli/plot/RunTheory.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include "core/Error.hpp"
#include "io/H5Input.hpp"
#include "solver/equilibrium/EquilibriumConfig.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/reference/JefferyReference.hpp"
#include "solver/observe/JensenShannon.hpp"
#include "solver/observe/PolarHistogram.hpp"

namespace granlc::cli::plot {

namespace {

double attrNumber(const io::H5Input& in, const std::string& key, const std::string& group = "/config") {
  if (!in.hasAttribute(group, key)) return std::nan("");
  try {
    return in.attributeDouble(group, key);
  } catch (const InputError&) {
    return std::nan("");
  }
}

std::string attrText(const io::H5Input& in, const std::string& key, const std::string& group = "/config") {
  if (!in.hasAttribute(group, key)) return "";
  try {
    return in.attributeString(group, key);
  } catch (const InputError&) {
    return "";
  }
}

}  // namespace

nlohmann::json RunTheory::equilibrium(const std::string& shape, double alpha, double phi) {
  const auto key = std::make_tuple(shape, alpha, phi);
  if (const auto it = cache_.find(key); it != cache_.end()) return it->second;
  solver::EquilibriumConfig cfg;
  cfg.shape = shape;
  cfg.alpha = alpha;
  cfg.phi = phi;
  cfg.validate();
  const std::vector<double> U = cfg.stericStrengths();
  const auto branches = solver::EquilibriumSolver::solve(U);
  const auto& b = branches[solver::EquilibriumSolver::globalMinimum(branches)];
  std::vector<double> deg, rad;
  for (int i = 0; i <= 180; ++i) {
    deg.push_back(0.5 * i);
    rad.push_back(0.5 * i * std::numbers::pi / 180.0);
  }
  nlohmann::json t = {{"U2", U.size() > 2 ? U[2] : 0.0},
                      {"U4", U.size() > 4 ? U[4] : 0.0},
                      {"S2eq", b.S2()},
                      {"S4eq", b.S4()},
                      {"phi", phi},
                      {"branch", b.kind},
                      {"fbar_theta_deg", deg},
                      {"fbar", b.distribution.fBar(rad)}};
  cache_[key] = t;
  distributions_[key] = b.distribution;
  return t;
}

nlohmann::json RunTheory::describe(const std::string& path) {
  io::H5Input in(path);
  if (!in.isGroup("/config")) throw InputError(path + ": no /config group (not a granlc result file)");
  // `granlc analyze` output and imported runs (docs/import.md): the run's shape, α and μp
  // are the attributes of /source.
  const std::string command = attrText(in, "command");
  const std::string runGroup = (command == "analyze" || command == "import") && in.isGroup("/source") ? "/source" : "/config";
  nlohmann::json e = {{"path", path}, {"command", command}, {"shape", attrText(in, "shape", runGroup)}};
  // A sphere run's /config still carries the (unused) alpha default of `granlc dem`: a
  // sphere is α = 1, and its equilibrium theory is the spheroid's at α = 1 (isotropic).
  const bool sphere = e["shape"] == "sphere";
  const double alpha = sphere ? 1.0 : attrNumber(in, "alpha", runGroup);
  const double mu = attrNumber(in, "mu", runGroup);
  double phi = attrNumber(in, "phi");
  // Unknown values are left out (the figure scripts default them to NaN; a JSON null
  // would not convert).
  if (std::isfinite(alpha)) e["alpha"] = alpha;
  if (std::isfinite(mu) && mu >= 0) e["mu"] = mu;  // an imported run's −1: not stated
  if (std::isfinite(phi)) e["phi"] = phi;
  if (in.isDataset("/observables/phi")) phi = in.readDouble("/observables/phi");
  nlohmann::json theory;
  try {
    if (!std::isfinite(alpha)) throw InputError("no alpha in /config");
    if (!std::isfinite(phi)) throw InputError("no phi in /config or /observables");
    const std::string shape =
        e["shape"].get<std::string>().empty() || sphere ? "spheroid" : e["shape"].get<std::string>();
    theory = equilibrium(shape, alpha, phi);
    if (in.isDataset("/distribution/theta_deg") && in.isDataset("/distribution/f_tilde")) {
      const auto run = solver::polarFromCentresDeg(in.readDoubles("/distribution/theta_deg"),
                                                   in.readDoubles("/distribution/f_tilde"), path);
      // f̃_eq as exact bin averages on the run's bins (not from the 0.5° table).
      const solver::MaierSaupeDistribution& d = distributions_.at(std::make_tuple(shape, alpha, phi));
      const auto eq = solver::polarFromFbar([&d](double th) { return d.value(std::cos(th)); }, run.edges);
      const auto cmp = solver::compareDistributions(run, eq, 0, path, "equilibrium");
      theory["sqrt_jsd"] = cmp.sqrt_jsd;
    }
  } catch (const InputError& ex) {
    theory = {{"error", ex.what()}};
  }
  e["theory"] = theory;
  return e;
}

nlohmann::json RunTheory::jefferyCurve(double alphaMax, int points) {
  std::vector<double> a, s2, r;
  const double hi = std::max(alphaMax, 1.5);
  for (int i = 0; i < points; ++i) {
    const double alpha = 1.0 + (hi - 1.0) * i / (points - 1);
    const auto st = solver::JefferyReference(alpha).steady();
    a.push_back(alpha);
    s2.push_back(st.order.S2);
    r.push_back(st.order.r);
  }
  return {{"alpha", a}, {"S2", s2}, {"r", r}};
}

}  // namespace granlc::cli::plot
