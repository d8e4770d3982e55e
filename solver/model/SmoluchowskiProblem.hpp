#pragma once
// SmoluchowskiProblem: the right-hand side of Eq. 1 in the spectral basis, as an OdeProblem.
//
//   ∂f/∂γ = D̃_r ∇²f − ∇·(f V),   V = J̃ − D̃_r ∇U
//
// Diffusion is diagonal (−l(l+1)); the flux f V is formed pseudo-spectrally on a grid fine
// enough that its projection on degree ≤ L is exact (degree 2L + max(2, L_U), L_U the
// potential's degree), so the f_00 equation is identically zero and normalisation is
// conserved to round-off. The state vector is the coefficient vector of
// SphericalHarmonicBasis (basis()).
//
// Preconditioner (CVODE's (I − γJ)): by default a sparse LU of I − γA with A the exact
// Jacobian assembled by column colouring (SparsePreconditioner.hpp); optionally only the
// diffusion diagonal, (1 + γ D̃_r l(l+1))⁻¹.
#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "solver/model/OdeProblem.hpp"
#include "solver/model/SmoluchowskiModel.hpp"
#include "solver/basis/SphericalTransform.hpp"

namespace granlc::solver {

class SmoluchowskiPreconditioner;

class SmoluchowskiProblem : public OdeProblem {
 public:
  SmoluchowskiProblem(SmoluchowskiModel model, int L, Symmetry symmetry);
  ~SmoluchowskiProblem() override;
  SmoluchowskiProblem(const SmoluchowskiProblem&) = delete;
  SmoluchowskiProblem& operator=(const SmoluchowskiProblem&) = delete;
  // true (default): sparse exact-Jacobian preconditioner; false: diffusion diagonal.
  void useSparsePreconditioner(bool on) { useSparsePc_ = on; }
  bool usesSparsePreconditioner() const { return useSparsePc_; }

  std::size_t size() const override { return transform_.basis().size(); }
  void rhs(double t, const double* y, double* ydot) override;
  bool hasPreconditioner() const override { return true; }
  void precSetup(double t, const double* y, double gamma) override;
  void precSolve(const double* r, double* z) override;

  const SmoluchowskiModel& model() const { return model_; }
  // J̃ = 0: Eq. 1 is the gradient flow of the mean-field free energy. Its time integration
  // settles on minima, and every rotation of an ordered stationary state is stationary
  // (neutral modes): the steady solvers neither stability-check integrated states nor
  // kick saddles there (SteadyStateSolver, SmoluchowskiSolver::settle).
  bool gradientFlow() const { return model_.drive.isZero(); }
  const SphericalHarmonicBasis& basis() const { return transform_.basis(); }
  SphericalTransform& transform() { return transform_; }
  int potentialDegree() const { return lU_; }

  // ⟨uu⟩ of the distribution with coefficients c (exact: only l ≤ 2 contribute).
  Eigen::Matrix3d secondMoment(const double* c) const;
  double diffusivity(const double* c) const;
  // Coefficients of the mean-field potential U (degrees ≤ potentialDegree()).
  void potential(const double* c, double* u) const;

  // Grid fields for observables: f, and the total probability current
  // j = J̃ f − D̃_r (∇f + f ∇U) on (e_θ, e_φ); each of transform().gridSize().
  void gridFields(const double* c, std::vector<double>& f, std::vector<double>& jTheta,
                  std::vector<double>& jPhi);
  // The drift field J̃ on the grid.
  const std::vector<double>& driftTheta() const { return jTheta_; }
  const std::vector<double>& driftPhi() const { return jPhi_; }

 private:
  SmoluchowskiModel model_;
  SphericalTransform transform_;
  int lU_;
  std::vector<double> eig_;                 // −l(l+1) per coefficient
  std::vector<double> uFactor_;             // −(4π/(2l+1)) U_l per coefficient (0 beyond L_U)
  Eigen::Matrix<double, 6, Eigen::Dynamic> q2_;  // ⟨u_i u_j⟩ − δ/3 from the l = 2 block
  std::size_t l2Offset_ = 0;
  std::vector<double> jTheta_, jPhi_;       // drift on the grid
  std::vector<double> fg_, ut_, up_, vt_, vp_, ucoef_, div_;  // work
  double precGammaD_ = 0.0;
  bool useSparsePc_ = true;
  std::unique_ptr<SmoluchowskiPreconditioner> sparsePc_;
};

}  // namespace granlc::solver
