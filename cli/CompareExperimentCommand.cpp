// `granlc compare-experiment (--hist HIST.csv | --angles ANGLES.txt [--bins 36]) --alpha A --phi PHI
//  [--shape rod] [--phi-uncertainty 0.1] [--clip-tol 0.01] --out fig.png`: a measured in-plane
// orientation histogram against the equilibrium theory (paper Fig. 3c; docs/plots.md).
//
// The measurement: a histogram CSV (cli/histogram/AngleHistogramCsv.hpp), repaired as
// cli/histogram/HistogramRepair.hpp says (sorted, exact duplicates merged, negatives within
// --clip-tol × peak set to 0; what was changed goes to summary["warnings"] and
// summary["histogram_repairs"]), or raw angles, one per grain, binned into --bins equal bins
// of [−90°, 90°) (cli/histogram/AngleSamples.hpp). Exactly one of --hist and --angles.
//
// Theory: the Maier–Saupe / Parsons–Lee equilibrium at (shape, α, φ) (solver/equilibrium/EquilibriumSolver,
// global minimum; docs/model.md §2.1), projected on a plane containing the director
// (solver/observe/Projection2D; docs/model.md §1) and shifted to the histogram's axial mean angle
// ½ atan2(Σ p sin 2θ, Σ p cos 2θ). The band spans the projections at φ and at
// φ·(1 + phi-uncertainty) (the paper's one-sided "+10 %" for an underestimated φ).
// √JSD (base 2, solver/observe/JensenShannon) between the histogram's bin masses and the theory's
// exact bin averages on the same bins.
//
// Outputs (no HDF5 file: Command::writesResultFile() is false): the figure at --out and its
// data as CSV beside it (same basename): the experiment's density and the theory g (and
// g at φ(1 + u)) per degree; the numbers (sqrt_jsd, sqrt_jsd_upper, mean_angle_deg, S2eq,
// S2eq_upper, U2, U4, phi_upper, bins, input, samples, histogram_repairs) in the JSON summary.
#include <cmath>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/Command.hpp"
#include "cli/histogram/AngleHistogramCsv.hpp"
#include "cli/histogram/AngleSamples.hpp"
#include "cli/plot/FigureSize.hpp"
#include "cli/plot/ImageOutput.hpp"
#include "cli/plot/PythonRunner.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "io/JsonSummary.hpp"
#include "solver/equilibrium/EquilibriumConfig.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/observe/JensenShannon.hpp"
#include "solver/observe/Projection2D.hpp"

namespace {

using namespace granlc::cli::plot;
using namespace granlc::cli::histogram;
using granlc::io::jsonNumber;
constexpr double kDeg = std::numbers::pi / 180.0;

struct Projected {
  double S2eq = 0.0, U2 = 0.0, U4 = 0.0;
  std::vector<double> line;   // g per degree on the line grid
  std::vector<double> masses; // bin masses on the histogram's bins
};

Projected project(const std::string& shape, double alpha, double phi, const AngleHistogram& h, double meanDeg,
                  const std::vector<double>& lineDeg) {
  granlc::solver::EquilibriumConfig cfg;
  cfg.shape = shape;
  cfg.alpha = alpha;
  cfg.phi = phi;
  cfg.validate();
  const auto U = cfg.stericStrengths();
  const auto branches = granlc::solver::EquilibriumSolver::solve(U);
  const auto& b = branches[granlc::solver::EquilibriumSolver::globalMinimum(branches)];
  const granlc::solver::MaierSaupeDistribution d = b.distribution;
  const granlc::solver::Projection2D proj([d](double th) { return d.value(std::cos(th)); });
  Projected p;
  p.S2eq = b.S2();
  p.U2 = U.size() > 2 ? U[2] : 0.0;
  p.U4 = U.size() > 4 ? U[4] : 0.0;
  p.line = proj.densityPerDegree(lineDeg, meanDeg);
  std::vector<double> edges;
  for (double e : h.edges_deg) edges.push_back(e * kDeg);
  const auto avg = proj.binAverages(edges, meanDeg * kDeg);
  for (std::size_t i = 0; i < avg.size(); ++i) p.masses.push_back(avg[i] * (edges[i + 1] - edges[i]));
  return p;
}

// summary["histogram_repairs"] (docs/plots.md).
nlohmann::json repairsJson(const HistogramRepairs& r) {
  return {{"clip_tol", r.clip_tol},
          {"rows", r.rows},
          {"reordered", r.reordered},
          {"merged_duplicates", r.merged},
          {"clipped", r.clipped},
          {"largest_clipped", r.largest_clipped},
          {"largest_clipped_line", r.largest_clipped_line},
          {"peak_density", r.peak},
          {"clipped_mass_fraction", r.clipped_mass_fraction}};
}

class CompareExperimentCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "compare-experiment"; }
  std::string description() const override {
    return "measured in-plane histogram (or raw angles) vs the projected equilibrium theory, with sqrt(JSD) (paper Fig. 3c)";
  }
  std::string defaultOutput() const override { return image_.path(); }
  void describe(granlc::ParameterSet& ps) override {
    ps.add("hist", hist_,
           "CSV of the measured in-plane histogram: angle_deg, density (sorted, exact duplicates merged and "
           "small negatives clipped, with a warning; exactly one of --hist, --angles)");
    ps.add("angles", angles_,
           "file of raw in-plane angles in degrees, one per line (folded modulo 180 into [-90, 90) and binned "
           "into --bins; exactly one of --hist, --angles)");
    ps.add("bins", bins_, "1", "equal bins of [-90, 90) deg for --angles", granlc::Range::closed(5.0, 3600.0));
    ps.add("clip-tol", clipTol_, "1",
           "--hist: negative densities with |d| <= clip-tol x the peak density are set to 0 (with a warning), larger "
           "ones refused; 0 refuses every negative",
           granlc::Range{0.0, 1.0, false, true});
    ps.add("alpha", alpha_, "1", "aspect ratio of the grains (required, in [1, 100])",
           granlc::Range::closed(0.0, granlc::solver::kMaxAspectRatio));
    ps.add("phi", phi_, "1", "measured packing fraction (required, in (0, 1))", granlc::Range::closed(0.0, 1.0));
    ps.add("shape", shape_, "grain shape of the theory (rod: Onsager kernel; spheroid: Berne-Pechukas)",
           {"rod", "spheroid"});
    ps.add("phi-uncertainty", phiUnc_, "1", "relative underestimate of phi shown as a band: phi to phi*(1+u)",
           granlc::Range::closed(0.0, 1.0));
    size_.describe(ps);
  }
  void positionals(CLI::App& sub) override { image_.bind(sub); }
  bool writesResultFile() const override { return false; }
  std::vector<granlc::cli::OutputFile> outputs(const std::string& out) const override {
    return {{"out", out}, {"out", ImageOutput::csvPath(out)}};
  }
  std::vector<std::string> inputs() const override {
    std::vector<std::string> in;
    for (const std::string* f : {&hist_, &angles_})
      if (!f->empty()) in.push_back(*f);
    return in;
  }
  void run(granlc::cli::RunContext& ctx) override { runWithoutResultFile(ctx); }
  void runWithoutResultFile(granlc::cli::CommandContext& ctx) override;

 private:
  // The measured histogram (--hist or --angles), with its summary entries.
  AngleHistogram measurement(nlohmann::json& summary) const;

  std::string hist_;
  std::string angles_;
  int bins_ = kDefaultAngleBins;
  double clipTol_ = kDefaultClipTol;
  double alpha_ = 0.0;
  double phi_ = 0.0;
  std::string shape_ = "rod";
  double phiUnc_ = 0.1;
  FigureSize size_;
  ImageOutput image_{"granlc-compare-experiment.png", {".png", ".pdf"}};
};

AngleHistogram CompareExperimentCommand::measurement(nlohmann::json& s) const {
  if (!angles_.empty()) {
    const std::vector<double> a = readAngleSamples(angles_);
    s["input"] = "angles";
    s["samples"] = a.size();
    s["histogram_repairs"] = nullptr;
    return binAngles(a, bins_);
  }
  HistogramRepairs r;
  AngleHistogram h = readAngleHistogramCsv(hist_, clipTol_, r);
  s["input"] = "hist";
  s["samples"] = nullptr;
  s["histogram_repairs"] = repairsJson(r);
  if (r.any()) s["warnings"].push_back(r.warning(hist_));
  return h;
}

void CompareExperimentCommand::runWithoutResultFile(granlc::cli::CommandContext& ctx) {
  if (hist_.empty() == angles_.empty())
    throw granlc::InputError(std::string("exactly one of --hist (a histogram CSV) and --angles (raw angles) must be "
                                         "given, got ") + (hist_.empty() ? "neither" : "both"));
  if (!(alpha_ >= 1.0)) throw granlc::ParameterError("alpha", ">= 1 (required)", fmt::format("{}", alpha_));
  if (!(phi_ > 0.0 && phi_ < 1.0)) throw granlc::ParameterError("phi", "in (0, 1) (required)", fmt::format("{}", phi_));
  const double phiUp = phi_ * (1.0 + phiUnc_);
  if (phiUnc_ > 0.0 && !(phiUp < 1.0))
    throw granlc::ParameterError("phi-uncertainty", fmt::format("such that phi*(1+u) < 1 (u < {:.4g})", 1.0 / phi_ - 1.0),
                                 fmt::format("{}", phiUnc_));
  const AngleHistogram h = measurement(ctx.summary);
  const double mean = h.meanAngleDeg();
  std::vector<double> lineDeg;
  for (int i = 0; i <= 360; ++i) lineDeg.push_back(-90.0 + 0.5 * i);
  const Projected p = project(shape_, alpha_, phi_, h, mean, lineDeg);
  const auto hm = h.masses();
  const double sj = granlc::solver::sqrtJensenShannon(hm, p.masses);
  Projected up;
  double sjUp = std::nan("");
  if (phiUnc_ > 0.0) {
    up = project(shape_, alpha_, phiUp, h, mean, lineDeg);
    sjUp = granlc::solver::sqrtJensenShannon(hm, up.masses);
  }
  std::vector<double> densNorm(hm.size());
  for (std::size_t i = 0; i < hm.size(); ++i) densNorm[i] = hm[i] / (h.edges_deg[i + 1] - h.edges_deg[i]);

  nlohmann::json job = {{"task", "experiment"}, {"out", image_.path()}};
  size_.addTo(job);
  job["experiment"] = {{"alpha", alpha_},         {"phi", phi_},
                       {"phi_uncertainty", phiUnc_}, {"hist_theta_deg", h.centres_deg},
                       {"hist_density", densNorm}, {"theory_theta_deg", lineDeg},
                       {"g", p.line},              {"g_upper", phiUnc_ > 0.0 ? nlohmann::json(up.line) : nlohmann::json()},
                       {"sqrt_jsd", sj},           {"mean_angle_deg", mean}};
  const nlohmann::json result = PythonRunner::run(job);

  auto& s = ctx.summary;
  s["sqrt_jsd"] = jsonNumber(sj);
  s["sqrt_jsd_upper"] = phiUnc_ > 0.0 ? jsonNumber(sjUp) : nlohmann::json(nullptr);
  s["mean_angle_deg"] = jsonNumber(mean);
  s["S2eq"] = jsonNumber(p.S2eq);
  s["S2eq_upper"] = phiUnc_ > 0.0 ? jsonNumber(up.S2eq) : nlohmann::json(nullptr);
  s["U2"] = jsonNumber(p.U2);
  s["U4"] = jsonNumber(p.U4);
  s["phi_upper"] = phiUnc_ > 0.0 ? jsonNumber(phiUp) : nlohmann::json(nullptr);
  s["bins"] = h.centres_deg.size();
  s["image"] = image_.path();
  s["output"] = image_.path();
  s["csv"] = result.value("csv", "");
  s["pixels"] = result.value("pixels", nlohmann::json::array());
  s["panels"] = result.value("panels", nlohmann::json::array());
  ctx.log << fmt::format("compare-experiment: {} bins, mean angle {:.2f} deg; theory {} alpha = {:g}, phi = {:g}: "
                         "S2eq = {:.4f}, sqrt(JSD) = {:.4f}", h.centres_deg.size(), mean, shape_, alpha_, phi_, p.S2eq, sj);
  if (phiUnc_ > 0.0) ctx.log << fmt::format(" (phi = {:.4g}: S2eq = {:.4f}, sqrt(JSD) = {:.4f})", phiUp, up.S2eq, sjUp);
  ctx.log << fmt::format("\n  wrote {} and {}\n", image_.path(), result.value("csv", ""));
}

}  // namespace

GRANLC_REGISTER_COMMAND(CompareExperimentCommand);
