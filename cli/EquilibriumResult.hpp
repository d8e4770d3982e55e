#pragma once
// The result of `granlc equilibrium` (cli/EquilibriumCommand.cpp), written to any sink with
// the H5Output interface (write(name, data), attribute(object, key, value)): the HDF5 result
// file of the command line, or the dictionary of the Python module's direct path
// (python/DictSink.hpp, docs/python.md). One home for the layout and the summary entries:
//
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
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/JsonSummary.hpp"
#include "solver/equilibrium/EquilibriumConfig.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/equilibrium/MaierSaupeDistribution.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"

namespace granlc::cli {

// The computation: the config's own validate(), U_l, every branch and the global minimum.
struct EquilibriumResult {
  std::vector<double> U;
  std::vector<solver::EquilibriumBranch> branches;
  std::size_t global = 0;
  double plFactor = std::nan("");   // Parsons–Lee factor F(φ); NaN for direct U
  std::string kernelName = "direct";
};

inline double equilibriumAt(const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : 0.0; }

inline EquilibriumResult computeEquilibrium(const solver::EquilibriumConfig& config) {
  config.validate();
  EquilibriumResult r;
  r.U = config.stericStrengths();
  r.branches = solver::EquilibriumSolver::solve(r.U);
  r.global = solver::EquilibriumSolver::globalMinimum(r.branches);
  if (!config.directStrengths()) {
    r.kernelName = solver::kernelKindName(config.resolvedKernel());
    r.plFactor = solver::parsonsLeeFactor(config.phi);
  }
  return r;
}

// /equilibrium: U_l and, for a kernel, B_l and the grain model.
template <class Sink>
void writeEquilibriumModel(Sink& out, const solver::EquilibriumConfig& config, const EquilibriumResult& r) {
  const std::vector<double>& U = r.U;
  out.write("/equilibrium/U", U);
  out.attribute("/equilibrium", "U2", equilibriumAt(U, 2));
  out.attribute("/equilibrium", "U4", equilibriumAt(U, 4));
  out.attribute("/equilibrium", "source", std::string(config.directStrengths() ? "direct" : "kernel"));
  out.attribute("/equilibrium", "global_branch", static_cast<std::int64_t>(r.global));
  if (config.directStrengths()) return;
  const solver::ExcludedVolumeKernel kernel(config.resolvedKernel(), config.alpha, config.lmax);
  std::vector<double> B(U.size());
  for (std::size_t l = 0; l < B.size(); ++l) B[l] = kernel.B(static_cast<int>(l));
  out.write("/equilibrium/B", B);
  out.attribute("/equilibrium", "kernel", r.kernelName);
  out.attribute("/equilibrium", "shape", config.shape);
  out.attribute("/equilibrium", "alpha", config.alpha);
  out.attribute("/equilibrium", "phi", config.phi);
  out.attribute("/equilibrium", "parsons_lee_factor", r.plFactor);
}

// /branches/<i>; returns the branches' summary entries.
template <class Sink>
nlohmann::json writeEquilibriumBranches(Sink& out, const std::vector<solver::EquilibriumBranch>& branches) {
  using io::jsonNumber;
  nlohmann::json jb = nlohmann::json::array();
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const solver::EquilibriumBranch& b = branches[i];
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

// /distribution of the global minimum.
template <class Sink>
void writeEquilibriumDistribution(Sink& out, const solver::EquilibriumConfig& config, const EquilibriumResult& r) {
  using solver::MaierSaupeDistribution;
  const solver::EquilibriumBranch& b = r.branches[r.global];
  const MaierSaupeDistribution& d = b.distribution;
  out.write("/distribution/theta_deg", MaierSaupeDistribution::binCentresDeg(config.bins));
  out.write("/distribution/f_bar", d.binnedFBar(config.bins));
  out.write("/distribution/f_tilde", d.binnedFTilde(config.bins));
  out.write("/distribution/legendre_a", d.legendreCoefficients(128));
  out.attribute("/distribution", "branch", static_cast<std::int64_t>(r.global));
  out.attribute("/distribution", "kind", b.kind);
  out.attribute("/distribution", "binning",
                std::string("bin averages: f_tilde = P(bin)/dtheta [1/rad], "
                            "f_bar = P(bin)/(solid angle of the bin on both hemispheres) [1/sr]"));
}

// Everything above into `out`, the command's summary entries into `summary`.
template <class Sink>
void writeEquilibrium(Sink& out, nlohmann::json& summary, const solver::EquilibriumConfig& config,
                      const EquilibriumResult& r) {
  using io::jsonNumber;
  writeEquilibriumModel(out, config, r);
  const nlohmann::json jb = writeEquilibriumBranches(out, r.branches);
  writeEquilibriumDistribution(out, config, r);
  summary["U2"] = jsonNumber(equilibriumAt(r.U, 2));
  summary["U4"] = jsonNumber(equilibriumAt(r.U, 4));
  summary["F"] = jsonNumber(r.plFactor);  // Parsons–Lee factor F(φ); null for direct U
  summary["kernel"] = r.kernelName;
  summary["branches"] = jb;
  summary["global"] = r.global;
  summary["S2"] = jsonNumber(r.branches[r.global].S2());
  summary["S4"] = jsonNumber(r.branches[r.global].S4());
}

}  // namespace granlc::cli
