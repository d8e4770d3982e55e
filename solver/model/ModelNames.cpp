// Implementation of solver/model/ModelNames.hpp.
#include "solver/model/ModelNames.hpp"

namespace granlc::solver {

const std::vector<ModelName>& shapeNames() {
  static const std::vector<ModelName> list{
      {names::kSpheroid, "prolate spheroid of aspect ratio alpha"},
      {names::kRod, "rod (cylinder) of aspect ratio alpha"},
  };
  return list;
}

const std::vector<ModelName>& kernelNames() {
  static const std::vector<ModelName> list{
      {names::kAuto, "spheroid-bp for spheroids, rod-onsager for rods"},
      {names::kKernelNone, "dilute limit: no steric potential"},
      {names::kSpheroidBp, "spheroids, Berne-Pechukas: B2, B4"},
      {names::kRodOnsager, "cylinders, Onsager: B2, B4"},
      {names::kGaussianOverlap, "Gaussian overlap, projected on every even degree up to lmax"},
  };
  return list;
}

const std::vector<ModelName>& diffusivityNames() {
  static const std::vector<ModelName> list{
      {names::kTube, "extended tube model: D_r/gamma-dot = C_D [(6 phi alpha^2/pi) g(alpha, S2)]^(-nu)"},
      {names::kConstant, "constant D_r/gamma-dot = dr"},
  };
  return list;
}

const std::vector<ModelName>& driveNames() {
  static const std::vector<ModelName> list{
      {names::kScreenedJeffery, "Jeffery rotation screened to zero at the in-plane angle eta0"},
      {names::kJeffery, "Jeffery rotation of an isolated grain"},
      {names::kEmpirical, "omega_z/gamma-dot = c0 + c2 cos 2t + s2 sin 2t"},
      {names::kDriveNone, "no driving flux: rotational diffusion and the steric potential only"},
  };
  return list;
}

std::vector<std::string> choices(const std::vector<ModelName>& list) {
  std::vector<std::string> out;
  out.reserve(list.size());
  for (const ModelName& n : list) out.emplace_back(n.name);
  return out;
}

KernelKind autoKernel(const std::string& shape) {
  return shape == names::kRod ? KernelKind::RodOnsager : KernelKind::SpheroidBernePechukas;
}

KernelKind resolveKernel(const std::string& kernel, const std::string& shape) {
  if (kernel == names::kAuto) return autoKernel(shape);
  return parseKernelKind(kernel);
}

}  // namespace granlc::solver
