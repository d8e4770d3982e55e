#pragma once
// EquilibriumConfig: parameters of `granlc equilibrium` (the Maier–Saupe / Parsons–Lee
// equilibrium of docs/model.md §2.1).
//
// The steric strengths U_l are either computed from the grain model,
//   U_l = −F(φ) B_l(kernel, α)        (kernel "auto": spheroid-bp for spheroids,
//                                       rod-onsager for rods),
// or given directly with `u` = [U2, U4, U6, ...] (even l from 2). A non-empty `u`
// overrides shape, kernel, alpha and phi (they are then ignored). Default: empty = unset.
//
// (Why a list and not two NaN-defaulted numbers u2, u4: the ParameterSet machinery
// rejects non-finite numbers, so a NaN default would fail validation and would not
// survive the re-runnable TOML configuration. The list also admits U6, U8, ....)
#include <string>
#include <vector>

#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/ModelNames.hpp"

namespace granlc {
class ParameterSet;
}

namespace granlc::solver {

struct EquilibriumConfig {
  std::string shape{names::kSpheroid};  // one of shapeNames() (solver/model/ModelNames.hpp)
  std::string kernel{names::kAuto};    // one of kernelNames()
  double alpha = 5.0;              // aspect ratio, >= 1
  double phi = 0.6;                // packing fraction, in (0, 1)
  std::vector<double> u;           // [U2, U4, ...] used directly if non-empty
  int lmax = 64;                   // highest degree of the numerically projected kernels (even, >= 2)
  int bins = 90;                   // polar-angle bins on [0°, 90°] for f̄, f̃

  // Binds every field (keys: shape, kernel, alpha, phi, u, lmax, bins).
  void describe(ParameterSet& ps);
  // Cross-field checks (throws granlc::ParameterError): ranges, and a kernel that matches
  // the shape (spheroid: spheroid-bp | gaussian-overlap | none; rod: rod-onsager | none).
  void validate() const;

  // True if U is given directly (`u` non-empty).
  bool directStrengths() const { return !u.empty(); }
  // The kernel actually used ("auto" resolved by shape).
  KernelKind resolvedKernel() const;
  // U[l], l = 0..L (U[0] = 0, odd l = 0): from `u`, or −F(φ) B_l of the kernel.
  std::vector<double> stericStrengths() const;
};

}  // namespace granlc::solver
