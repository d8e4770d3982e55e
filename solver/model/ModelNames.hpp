#pragma once
// ModelNames: the names a continuum command accepts for the model's choices — grain shape,
// excluded-volume kernel, rotational diffusivity (the closure D̃_r) and driving flux — each
// with a short description (docs/model.md §2). Every command (solve, equilibrium, calibrate,
// sweep) builds its ParameterSet choices from these lists, and the model compares against the
// named constants below, so a name is spelled in this header and nowhere else.
#include <string>
#include <string_view>
#include <vector>

#include "solver/model/ExcludedVolumeKernel.hpp"

namespace granlc::solver {

// One accepted value of a choice parameter and what it selects.
struct ModelName {
  std::string_view name;
  std::string_view description;
};

namespace names {
// Shared by kernel selection: resolved by the grain shape (autoKernel).
inline constexpr std::string_view kAuto = "auto";
// Grain shapes of the continuum model.
inline constexpr std::string_view kSpheroid = "spheroid";
inline constexpr std::string_view kRod = "rod";
// Excluded-volume kernels (KernelKind).
inline constexpr std::string_view kKernelNone = "none";
inline constexpr std::string_view kSpheroidBp = "spheroid-bp";
inline constexpr std::string_view kRodOnsager = "rod-onsager";
inline constexpr std::string_view kGaussianOverlap = "gaussian-overlap";
// Rotational diffusivity closures.
inline constexpr std::string_view kTube = "tube";
inline constexpr std::string_view kConstant = "constant";
// Driving fluxes.
inline constexpr std::string_view kScreenedJeffery = "screened-jeffery";
inline constexpr std::string_view kJeffery = "jeffery";
inline constexpr std::string_view kEmpirical = "empirical";
inline constexpr std::string_view kDriveNone = "none";
}  // namespace names

// The accepted names, in the order the commands list them.
const std::vector<ModelName>& shapeNames();        // spheroid, rod
const std::vector<ModelName>& kernelNames();       // auto, none, spheroid-bp, rod-onsager, gaussian-overlap
const std::vector<ModelName>& diffusivityNames();  // tube, constant
const std::vector<ModelName>& driveNames();        // screened-jeffery, jeffery, empirical, none

// The names of a list, as ParameterSet choices.
std::vector<std::string> choices(const std::vector<ModelName>& list);

// The kernel "auto" stands for: rod-onsager for rods, spheroid-bp for every other shape.
KernelKind autoKernel(const std::string& shape);
// A kernel name (auto or a KernelKind name) resolved for `shape`; throws ParameterError for an
// unknown name.
KernelKind resolveKernel(const std::string& kernel, const std::string& shape);

}  // namespace granlc::solver
