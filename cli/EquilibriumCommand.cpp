// `granlc equilibrium`: every self-consistent Maier–Saupe / Parsons–Lee branch for a grain
// model (shape, kernel, α, φ) or for given steric strengths U_l (docs/model.md §2.1).
//
// Output (HDF5):
//   /equilibrium/U              U_l, l = 0..L (attributes U2, U4, source, and for kernels
//                               kernel, alpha, phi, parsons_lee_factor; /equilibrium/B holds B_l)
//   /branches/<i>/S             S_l = ⟨P_l⟩, l = 0..max(L, 4); attributes S2, S4, free_energy
//                               (per particle relative to isotropic, kT), stable, kind,
//                               global_minimum, stability_margin, uniaxial_margin, goldstone
//   /distribution/theta_deg     bin centres on [0°, 90°] (`bins` equal bins)
//   /distribution/f_bar         bin averages of f̄ (per solid angle) of the global minimum
//   /distribution/f_tilde       bin averages of f̃ (pdf of θ per radian) of the global minimum
//   /distribution/legendre_a    Legendre coefficients a_l, l = 0..128, of f_eq (global minimum)
// Branch order: isotropic first, then by decreasing S2.
#include <cmath>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/Command.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"
#include "io/JsonSummary.hpp"
#include "solver/equilibrium/EquilibriumConfig.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/equilibrium/MaierSaupeDistribution.hpp"

namespace {

using granlc::io::jsonNumber;

class EquilibriumCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "equilibrium"; }
  std::string description() const override {
    return "Maier-Saupe / Parsons-Lee equilibrium: all self-consistent branches, stability, free energy";
  }
  std::string defaultOutput() const override { return "granlc-equilibrium.h5"; }
  void describe(granlc::ParameterSet& params) override { config_.describe(params); }
  void run(granlc::cli::RunContext& ctx) override;

 private:
  // The Parsons–Lee factor (NaN for direct U) and the kernel name ("direct" for direct U).
  struct Model {
    double plFactor = std::nan("");
    std::string kernelName = "direct";
  };
  // /equilibrium: U_l and, for a kernel, B_l and the grain model.
  Model writeModel(granlc::io::H5Output& out, const std::vector<double>& U, std::size_t global) const;
  // /branches/<i>; the branches' summary entries.
  static nlohmann::json writeBranches(granlc::io::H5Output& out,
                                      const std::vector<granlc::solver::EquilibriumBranch>& branches);
  // /distribution of the global minimum.
  void writeDistribution(granlc::io::H5Output& out, const granlc::solver::EquilibriumBranch& b,
                         std::size_t global) const;
  void logResult(std::ostream& log, const std::vector<double>& U, const Model& model,
                 const std::vector<granlc::solver::EquilibriumBranch>& branches) const;
  granlc::solver::EquilibriumConfig config_;
};

double at(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; }

EquilibriumCommand::Model EquilibriumCommand::writeModel(granlc::io::H5Output& out, const std::vector<double>& U,
                                                         std::size_t global) const {
  using namespace granlc::solver;
  const bool direct = config_.directStrengths();
  out.write("/equilibrium/U", U);
  out.attribute("/equilibrium", "U2", at(U, 2));
  out.attribute("/equilibrium", "U4", at(U, 4));
  out.attribute("/equilibrium", "source", std::string(direct ? "direct" : "kernel"));
  out.attribute("/equilibrium", "global_branch", static_cast<std::int64_t>(global));
  Model m;
  if (!direct) {
    const KernelKind kind = config_.resolvedKernel();
    m.kernelName = kernelKindName(kind);
    m.plFactor = parsonsLeeFactor(config_.phi);
    const ExcludedVolumeKernel kernel(kind, config_.alpha, config_.lmax);
    std::vector<double> B(U.size());
    for (std::size_t l = 0; l < B.size(); ++l) B[l] = kernel.B(static_cast<int>(l));
    out.write("/equilibrium/B", B);
    out.attribute("/equilibrium", "kernel", m.kernelName);
    out.attribute("/equilibrium", "shape", config_.shape);
    out.attribute("/equilibrium", "alpha", config_.alpha);
    out.attribute("/equilibrium", "phi", config_.phi);
    out.attribute("/equilibrium", "parsons_lee_factor", m.plFactor);
  }
  return m;
}

nlohmann::json EquilibriumCommand::writeBranches(granlc::io::H5Output& out,
                                                 const std::vector<granlc::solver::EquilibriumBranch>& branches) {
  nlohmann::json jb = nlohmann::json::array();
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const granlc::solver::EquilibriumBranch& b = branches[i];
    const std::string g = fmt::format("/branches/{}", i);
    out.write(g + "/S", b.S);
    out.attribute(g, "S2", b.S2());
    out.attribute(g, "S4", b.S4());
    out.attribute(g, "free_energy", b.freeEnergy);
    out.attribute(g, "stable", static_cast<std::int64_t>(b.stable ? 1 : 0));
    out.attribute(g, "kind", b.kind);
    out.attribute(g, "global_minimum", static_cast<std::int64_t>(b.globalMinimum ? 1 : 0));
    out.attribute(g, "stability_margin", b.stabilityMargin);
    out.attribute(g, "uniaxial_margin", b.uniaxialMargin);
    out.attribute(g, "goldstone", b.goldstone);
    jb.push_back({{"S2", jsonNumber(b.S2())},
                  {"S4", jsonNumber(b.S4())},
                  {"free_energy", jsonNumber(b.freeEnergy)},
                  {"stable", b.stable},
                  {"kind", b.kind}});
  }
  return jb;
}

void EquilibriumCommand::writeDistribution(granlc::io::H5Output& out, const granlc::solver::EquilibriumBranch& b,
                                           std::size_t global) const {
  using granlc::solver::MaierSaupeDistribution;
  const MaierSaupeDistribution& d = b.distribution;
  out.write("/distribution/theta_deg", MaierSaupeDistribution::binCentresDeg(config_.bins));
  out.write("/distribution/f_bar", d.binnedFBar(config_.bins));
  out.write("/distribution/f_tilde", d.binnedFTilde(config_.bins));
  out.write("/distribution/legendre_a", d.legendreCoefficients(128));
  out.attribute("/distribution", "branch", static_cast<std::int64_t>(global));
  out.attribute("/distribution", "kind", b.kind);
  out.attribute("/distribution", "binning",
                std::string("bin averages: f_tilde = P(bin)/dtheta [1/rad], "
                            "f_bar = P(bin)/(solid angle of the bin on both hemispheres) [1/sr]"));
}

void EquilibriumCommand::logResult(std::ostream& log, const std::vector<double>& U, const Model& model,
                                   const std::vector<granlc::solver::EquilibriumBranch>& branches) const {
  if (config_.directStrengths()) {
    log << fmt::format("equilibrium: U2 = {:.6g}, U4 = {:.6g} (given directly)\n", at(U, 2), at(U, 4));
  } else {
    log << fmt::format("equilibrium: {} alpha = {:g}, phi = {:g}, kernel {}: F(phi) = {:.6g}, U2 = {:.6g}, U4 = {:.6g}\n",
                       config_.shape, config_.alpha, config_.phi, model.kernelName, model.plFactor, at(U, 2), at(U, 4));
  }
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const granlc::solver::EquilibriumBranch& b = branches[i];
    log << fmt::format("  [{}] {:<9} S2 = {:+.6f}  S4 = {:+.6f}  F = {:+.6f}  {}{}\n", i, b.kind, b.S2(), b.S4(),
                       b.freeEnergy, b.stable ? "stable" : "unstable", b.globalMinimum ? "  <- global minimum" : "");
  }
}

void EquilibriumCommand::run(granlc::cli::RunContext& ctx) {
  using namespace granlc::solver;
  config_.validate();
  const std::vector<double> U = config_.stericStrengths();
  const std::vector<EquilibriumBranch> branches = EquilibriumSolver::solve(U);
  const std::size_t global = EquilibriumSolver::globalMinimum(branches);
  const Model model = writeModel(ctx.out, U, global);
  const nlohmann::json jb = writeBranches(ctx.out, branches);
  writeDistribution(ctx.out, branches[global], global);

  ctx.summary["U2"] = jsonNumber(at(U, 2));
  ctx.summary["U4"] = jsonNumber(at(U, 4));
  ctx.summary["F"] = jsonNumber(model.plFactor);  // Parsons–Lee factor F(φ); null for direct U
  ctx.summary["kernel"] = model.kernelName;
  ctx.summary["branches"] = jb;
  ctx.summary["global"] = global;
  ctx.summary["S2"] = jsonNumber(branches[global].S2());
  ctx.summary["S4"] = jsonNumber(branches[global].S4());
  logResult(ctx.log, U, model, branches);
}

}  // namespace

GRANLC_REGISTER_COMMAND(EquilibriumCommand);
