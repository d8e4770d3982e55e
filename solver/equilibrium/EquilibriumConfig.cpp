// Implementation of solver/equilibrium/EquilibriumConfig.hpp.
#include "solver/equilibrium/EquilibriumConfig.hpp"

#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/ModelNames.hpp"

namespace granlc::solver {

void EquilibriumConfig::describe(ParameterSet& ps) {
  ps.add("shape", shape, "grain shape", choices(shapeNames()));
  ps.add("kernel", kernel,
         "excluded-volume kernel (auto: spheroid-bp for spheroids, rod-onsager for rods)",
         choices(kernelNames()));
  ps.add("alpha", alpha, "1", "aspect ratio", Range::closed(1.0, kMaxAspectRatio));
  ps.add("phi", phi, "1", "packing fraction", Range::open(0.0, 1.0));
  ps.add("u", u, "1",
         "steric strengths U2, U4, U6, ... used directly instead of shape/kernel/alpha/phi "
         "(empty: computed as U_l = -F(phi) B_l)",
         Range::closed(-kMaxStericStrength, kMaxStericStrength));
  ps.add("lmax", lmax, "1", "highest Legendre degree of the gaussian-overlap kernel", Range::atLeast(2)).even_only = true;
  ps.add("bins", bins, "1", "polar-angle bins on [0, 90] deg for f_bar and f_tilde", Range::closed(1, 10000));
}

KernelKind EquilibriumConfig::resolvedKernel() const { return resolveKernel(kernel, shape); }

void EquilibriumConfig::validate() const {
  if (shape != names::kSpheroid && shape != names::kRod) throw ParameterError("shape", "one of spheroid, rod", shape);
  const KernelKind k = resolvedKernel();  // throws for an unknown name
  if (!(alpha >= 1.0 && alpha <= kMaxAspectRatio))
    throw ParameterError("alpha", fmt::format("in [1, {}]", kMaxAspectRatio), fmt::format("{}", alpha));
  if (!(phi > 0.0 && phi < 1.0)) throw ParameterError("phi", "in (0, 1)", fmt::format("{}", phi));
  if (lmax < 2 || lmax % 2 != 0) throw ParameterError("lmax", "an even integer >= 2", std::to_string(lmax));
  if (bins < 1 || bins > 10000) throw ParameterError("bins", "in [1, 10000]", std::to_string(bins));
  for (const double v : u)
    if (!(std::abs(v) <= kMaxStericStrength))
      throw ParameterError("u", fmt::format("a list of numbers, each in [-{0}, {0}]", kMaxStericStrength),
                           fmt::format("{}", fmt::join(u, ",")));
  if (!directStrengths()) {
    if (shape == names::kSpheroid && k == KernelKind::RodOnsager)
      throw ParameterError("kernel", "spheroid-bp, gaussian-overlap, none or auto for shape = spheroid", kernel);
    if (shape == names::kRod && (k == KernelKind::SpheroidBernePechukas || k == KernelKind::GaussianOverlap))
      throw ParameterError("kernel", "rod-onsager, none or auto for shape = rod", kernel);
  }
}

std::vector<double> EquilibriumConfig::stericStrengths() const {
  validate();
  if (directStrengths()) {
    std::vector<double> U(2 * u.size() + 1, 0.0);
    for (std::size_t i = 0; i < u.size(); ++i) U[2 * i + 2] = u[i];
    return U;
  }
  const ExcludedVolumeKernel kern(resolvedKernel(), alpha, lmax);
  std::vector<double> U = kern.stericStrengths(phi);
  U[0] = 0.0;  // a constant potential: no effect on f
  return U;
}

}  // namespace granlc::solver
