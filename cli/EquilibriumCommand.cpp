// `granlc equilibrium`: every self-consistent Maier–Saupe / Parsons–Lee branch for a grain
// model (shape, kernel, α, φ) or for given steric strengths U_l (docs/model.md §2.1).
//
// Output (HDF5): the layout of cli/EquilibriumResult.hpp (shared with the Python module).
#include <ostream>
#include <string>

#include <fmt/format.h>

#include "cli/Command.hpp"
#include "cli/EquilibriumResult.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"

namespace {

class EquilibriumCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "equilibrium"; }
  std::string description() const override {
    return "Maier-Saupe / Parsons-Lee equilibrium: all self-consistent branches, stability, free energy";
  }
  std::string defaultOutput() const override { return "granlc-equilibrium.h5"; }
  void describe(granlc::ParameterSet& params) override { config_.describe(params); }
  void run(granlc::cli::RunContext& ctx) override {
    const granlc::cli::EquilibriumResult r = granlc::cli::computeEquilibrium(config_);
    granlc::cli::writeEquilibrium(ctx.out, ctx.summary, config_, r);
    logResult(ctx.log, r);
  }

 private:
  void logResult(std::ostream& log, const granlc::cli::EquilibriumResult& r) const;
  granlc::solver::EquilibriumConfig config_;
};

void EquilibriumCommand::logResult(std::ostream& log, const granlc::cli::EquilibriumResult& r) const {
  using granlc::cli::equilibriumAt;
  if (config_.directStrengths()) {
    log << fmt::format("equilibrium: U2 = {:.6g}, U4 = {:.6g} (given directly)\n", equilibriumAt(r.U, 2),
                       equilibriumAt(r.U, 4));
  } else {
    log << fmt::format("equilibrium: {} alpha = {:g}, phi = {:g}, kernel {}: F(phi) = {:.6g}, U2 = {:.6g}, U4 = {:.6g}\n",
                       config_.shape, config_.alpha, config_.phi, r.kernelName, r.plFactor, equilibriumAt(r.U, 2),
                       equilibriumAt(r.U, 4));
  }
  for (std::size_t i = 0; i < r.branches.size(); ++i) {
    const granlc::solver::EquilibriumBranch& b = r.branches[i];
    log << fmt::format("  [{}] {:<9} S2 = {:+.6f}  S4 = {:+.6f}  F = {:+.6f}  {}{}\n", i, b.kind, b.S2(), b.S4(),
                       b.freeEnergy, b.stable ? "stable" : "unstable", b.globalMinimum ? "  <- global minimum" : "");
  }
}

}  // namespace

GRANLC_REGISTER_COMMAND(EquilibriumCommand);
