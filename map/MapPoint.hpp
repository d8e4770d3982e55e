#pragma once
// MapPoint: the calibrated model at one (α, μp) of a regime map (docs/map.md), on the branch
// followed upward in μp and, with sweep-down, on the branch followed back down.
#include <string>
#include <vector>

namespace granlc::map {

// One steady solve of a map point on one branch. NaN where a quantity is undefined (Π where
// S2eq = 0; everything but the failure reason when the solve failed).
struct MapBranch {
  bool solved = false;                // a solve ran (false: failed, see failure)
  std::string status;                 // the solver's status (steady, tumbling, ...)
  std::string failure;                // why the solve failed numerically ("" if it did not)
  int L = 0;
  double S2 = 0, S4 = 0, eta_deg = 0, r = 0;
  double omega_axis = 0;              // the model's axis rotation ω̃_axis = −2⟨(u × J̃)_z⟩
  double dr = 0, U2 = 0, S2eq = 0;
  double Pi = 0;                      // the paper's Π = ω̃/(2 D̃_r U2 S2eq), ω̃ of the grains
  double Pi_axis = 0;                 // the same with the model's axis rotation
  double Pe = 0;                      // ω̃/(2 D̃_r), ω̃ of the grains
  double relative_deviation = 0;      // |S2 − S2eq|/S2
  double sqrt_jsd = 0;                // √JSD of f̃(θ) against the equilibrium f̃eq(θ)
  double seconds = 0;
  std::vector<double> coeffs;         // the solution (continuation start of the next point)
  std::vector<int> degree, order;
};

struct MapPoint {
  double alpha = 0, mu = 0, phi = 0;
  double omega_grains = 0;            // ω̃ = −2⟨ω_z⟩/γ̇ of the grains (table's two-state law)
  MapBranch up, down;                 // down.solved only with sweep-down
  std::string state;                  // one of mapStates()
};

// steady, isotropic, tumbling, wagging, multistable, failed (the one list of them).
const std::vector<std::string>& mapStates();

}  // namespace granlc::map
