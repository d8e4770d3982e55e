#include "solver/SolveConfig.hpp"

#include <cmath>
#include <string>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/ModelNames.hpp"
#include "solver/model/TwoStateSwitch.hpp"

namespace granlc::solver {

void SolveConfig::describe(ParameterSet& ps) {
  ps.add("shape", shape, "grain shape", choices(shapeNames()));
  ps.add("alpha", alpha, "1", "aspect ratio", Range::closed(1.0, kMaxAspectRatio));
  ps.add("phi", phi, "1", "packing fraction", Range::open(0.0, 1.0));
  ps.add("kernel", kernel, "excluded-volume kernel (auto: spheroid-bp for spheroids, rod-onsager for rods)",
         choices(kernelNames()));
  ps.add("diffusivity", diffusivity, "rotational diffusivity model", choices(diffusivityNames()));
  ps.add("dr", dr, "1", "constant D_r/gamma-dot (diffusivity = constant)", Range::positive());
  ps.add("cd", cd, "1", "tube-model prefactor C_D", Range::positive());
  ps.add("nu", nu, "1", "tube-model exponent nu", Range::positive());
  ps.add("drive", drive, "driving flux", choices(driveNames()));
  ps.add("eta0", eta0, "deg", "screened Jeffery: in-plane angle of zero rotation", Range::open(-90.0, 90.0));
  ps.add("c0", c0, "1", "empirical drive: omega_z/gamma-dot = c0 + c2 cos 2t + s2 sin 2t");
  ps.add("c2", c2, "1", "empirical drive coefficient c2");
  ps.add("s2", s2, "1", "empirical drive coefficient s2");
  ps.add("friction-switch", friction_switch, "interpolate c0, c2, s2, cd, nu by the two-state switch at mu");
  ps.add("mu", mu, "1", "interparticle friction coefficient mu_p", Range::closed(0.0, 100.0));
  ps.add("mu-t", mu_t, "1", "two-state switch: transition friction", Range::positive());
  ps.add("k", k, "1", "two-state switch: sharpness", Range::positive());
  ps.add("c0-low", c0_low, "1", "c0 at mu -> 0");
  ps.add("c0-high", c0_high, "1", "c0 at mu -> infinity");
  ps.add("c2-low", c2_low, "1", "c2 at mu -> 0");
  ps.add("c2-high", c2_high, "1", "c2 at mu -> infinity");
  ps.add("s2-low", s2_low, "1", "s2 at mu -> 0");
  ps.add("s2-high", s2_high, "1", "s2 at mu -> infinity");
  ps.add("cd-low", cd_low, "1", "C_D at mu -> 0", Range::positive());
  ps.add("cd-high", cd_high, "1", "C_D at mu -> infinity", Range::positive());
  ps.add("nu-low", nu_low, "1", "nu at mu -> 0", Range::positive());
  ps.add("nu-high", nu_high, "1", "nu at mu -> infinity", Range::positive());
  ps.add("calibration", calibration,
         "calibration file of `granlc calibrate`: closures (drive, switch, tube model) for --alpha and --mu, "
         "phi from the table unless --phi is given");
  auto& pl = ps.add("L", L, "1", "truncation degree (0: chosen from tail-tol)", Range::closed(0, 512));
  pl.even_only = true;
  ps.add("tail-tol", tail_tol, "1", "accepted max |f_LM|/f_00 at l = L", Range::open(0.0, 1.0));
  ps.add("l-start", l_start, "1", "first L of the automatic search", Range::closed(2, 512)).even_only = true;
  ps.add("l-max", l_max, "1", "largest L of the automatic search", Range::closed(2, 512)).even_only = true;
  ps.add("symmetry", symmetry, "basis symmetry (auto = reflection z -> -z: every drive of this command keeps it; a file start is projected on it; full: all m)",
         {"auto", "reflection", "full"});
  ps.add("initial", initial, "initial state", {"nematic", "perturbed", "isotropic", "file"});
  ps.add("initial-angle", initial_angle, "deg", "initial director angle in the flow-gradient plane",
         Range::closed(-90.0, 90.0));
  ps.add("initial-strength", initial_strength, "1", "nematic start: f ~ exp(strength P2(u.n))", Range::nonnegative());
  ps.add("initial-amplitude", initial_amplitude, "1", "perturbed start: relative l=2 amplitude", Range::open(-2.0, 2.0));
  ps.add("initial-file", initial_file, "initial = file: a granlc solve output (.h5)");
  ps.add("mode", mode, "steady: to steady state; strain: over a given strain", {"steady", "strain"});
  ps.add("strain", strain, "strain", "mode = strain: strain to integrate", Range::positive());
  ps.add("max-strain", max_strain, "strain", "mode = steady: largest strain of time integration before giving up", Range::positive());
  ps.add("method", method, "steady solver: kinsol (Newton-Krylov; falls back to cvode) or cvode (time integration)",
         {"kinsol", "cvode"});
  ps.add("steady-tol", steady_tol, "1", "steady when |df/dgamma| <= tol * D_r * |f|", Range::open(0.0, 1.0));
  ps.add("rtol", rtol, "1", "CVODE relative tolerance (time integration)", Range::open(0.0, 1.0));
  ps.add("atol", atol, "1", "CVODE absolute tolerance (time integration)", Range::positive());
  ps.add("linear-solver", linear_solver, "linear solver (auto: GMRES with the sparse preconditioner for Newton; otherwise dense up to 400 unknowns, else GMRES)",
         {"auto", "dense", "gmres"});
  ps.add("preconditioner", preconditioner,
         "Krylov preconditioner: sparse (LU of the exact Jacobian) or diagonal (diffusion only)",
         {"sparse", "diagonal"});
  ps.add("bins", bins, "1", "polar-angle bins on [0, 90] deg", Range::closed(2, 10000));
  ps.add("profile-bins", profile_bins, "1", "bins of the in-plane rotation profile omega(vartheta) on [-90, 90) deg", Range::closed(1, 360));
}

KernelKind SolveConfig::resolvedKernel() const { return resolveKernel(kernel, shape); }

void SolveConfig::validate() const {
  const KernelKind kk = resolvedKernel();
  if (shape == names::kRod && (kk == KernelKind::SpheroidBernePechukas || kk == KernelKind::GaussianOverlap)) {
    throw ParameterError("kernel", "rod-onsager or none for shape = rod", kernel);
  }
  if (shape == names::kSpheroid && kk == KernelKind::RodOnsager) {
    throw ParameterError("kernel", "spheroid-bp, gaussian-overlap or none for shape = spheroid", kernel);
  }
  if (L != 0 && L < 2) throw ParameterError("L", "0 (automatic) or an even integer >= 2", std::to_string(L));
  if (l_max < l_start) throw ParameterError("l-max", ">= l-start = " + std::to_string(l_start), std::to_string(l_max));
  if (initial == "file" && initial_file.empty()) {
    throw ParameterError("initial-file", "a granlc solve output file when initial = file", "\"\"");
  }
}

bool SolveConfig::uncalibrated() const { return drive == names::kScreenedJeffery && !friction_switch; }

Symmetry SolveConfig::resolvedSymmetry() const {
  if (symmetry == "full") return Symmetry::Full;
  return Symmetry::Reflection;  // every drive of this command is in the flow–gradient block
}

SmoluchowskiModel SolveConfig::model(int Ltrunc) const {
  SmoluchowskiModel m;
  ExcludedVolumeKernel kern(resolvedKernel(), alpha, std::max(Ltrunc, 4));
  m.U = kern.stericStrengths(phi);
  DriveCoefficients c{c0, c2, s2};
  double cdv = cd, nuv = nu;
  if (friction_switch) {
    const TwoStateSwitch sw{mu_t, k};
    c = {sw.interpolate(c0_low, c0_high, mu), sw.interpolate(c2_low, c2_high, mu),
         sw.interpolate(s2_low, s2_high, mu)};
    cdv = sw.interpolate(cd_low, cd_high, mu);
    nuv = sw.interpolate(nu_low, nu_high, mu);
    m.drive = DrivingFlux::empirical(c);
  } else if (drive == names::kScreenedJeffery) {
    m.drive = DrivingFlux::screenedJeffery(alpha, eta0);
  } else if (drive == names::kJeffery) {
    m.drive = DrivingFlux::jeffery(alpha);
  } else if (drive == names::kEmpirical) {
    m.drive = DrivingFlux::empirical(c);
  } else {
    m.drive = DrivingFlux::none();
  }
  m.diffusivity = diffusivity == names::kConstant ? RotationalDiffusivity::constant(dr)
                                            : RotationalDiffusivity::tube(cdv, nuv, alpha, phi);
  return m;
}

}  // namespace granlc::solver
