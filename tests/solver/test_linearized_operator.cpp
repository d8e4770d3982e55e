// Tests of LinearizedOperator (sparse assembly of the Jacobian of SmoluchowskiProblem::rhs)
// and SparsePreconditioner (sparse LU of I − γA and of the steady Jacobian).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "solver/steady/CvodeIntegrator.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/model/InitialState.hpp"
#include "solver/steady/KinsolSolver.hpp"
#include "solver/steady/LinearizedOperator.hpp"
#include "solver/model/SmoluchowskiProblem.hpp"
#include "solver/steady/SparsePreconditioner.hpp"
#include "solver/steady/SteadyResidual.hpp"

using namespace granlc::solver;
using Terms = LinearizedOptions::Terms;

namespace {

SmoluchowskiModel defaultModel(int L, bool generalDrive) {
  ExcludedVolumeKernel k(KernelKind::SpheroidBernePechukas, 5.0, L);
  SmoluchowskiModel m;
  m.U = k.stericStrengths(0.6);
  if (generalDrive) {
    Eigen::Matrix3d M;
    M << 0.1, 0.3, 0.2, -0.6, -0.15, 0.1, 0.05, -0.2, 0.05;
    m.drive = DrivingFlux::general(M);
  } else {
    m.drive = DrivingFlux::screenedJeffery(5.0, 12.0);
  }
  m.diffusivity = RotationalDiffusivity::tube(1, 2, 5, 0.6);
  return m;
}

std::vector<double> tiltedNematic(SmoluchowskiProblem& p, bool full) {
  const std::array<double, 3> n = full ? std::array<double, 3>{0.8, 0.5, 0.331662479}
                                       : std::array<double, 3>{std::cos(0.2), std::sin(0.2), 0.0};
  return nematicState(p.transform(), 3.0, n);
}

double maxAbs(const Eigen::MatrixXd& a) { return a.cwiseAbs().maxCoeff(); }

// Assembled A against the dense column-by-column application of the same operator.
void checkAssembly(Symmetry sym, Terms terms) {
  const int L = 16;
  const bool full = sym == Symmetry::Full;
  SmoluchowskiProblem p(defaultModel(L, full), L, sym);
  const std::vector<double> y = tiltedNematic(p, full);
  LinearizedOptions o;
  o.terms = terms;
  LinearizedOperator op(p, o);
  op.setState(y.data());
  const auto& A = op.assemble();
  const std::size_t n = p.size();
  Eigen::MatrixXd dense(n, n);
  std::vector<double> e(n, 0.0), col(n);
  for (std::size_t j = 0; j < n; ++j) {
    e[j] = 1.0;
    op.apply(e.data(), col.data());
    e[j] = 0.0;
    for (std::size_t i = 0; i < n; ++i) dense(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = col[i];
  }
  const Eigen::MatrixXd diff = Eigen::MatrixXd(A) - dense;
  EXPECT_LE(maxAbs(diff), 1e-12 * maxAbs(dense)) << "colours " << op.colours();
  EXPECT_LT(A.nonZeros(), static_cast<long>(n * n) / 2);
}

}  // namespace

TEST(LinearizedOperator, AssemblyMatchesDenseReflection) {
  checkAssembly(Symmetry::Reflection, Terms::Frozen);
  checkAssembly(Symmetry::Reflection, Terms::Exact);
}

TEST(LinearizedOperator, AssemblyMatchesDenseFull) {
  checkAssembly(Symmetry::Full, Terms::Frozen);
  checkAssembly(Symmetry::Full, Terms::WithPotential);
}

// The exact variant is the Jacobian of rhs: compare with central differences.
TEST(LinearizedOperator, ExactTermsAreTheJacobianOfRhs) {
  for (Symmetry sym : {Symmetry::Reflection, Symmetry::Full}) {
    const int L = 16;
    const bool full = sym == Symmetry::Full;
    SmoluchowskiProblem p(defaultModel(L, full), L, sym);
    const std::vector<double> y = tiltedNematic(p, full);
    const std::size_t n = p.size();
    LinearizedOperator op(p);
    op.setState(y.data());
    const auto& A = op.assemble();
    std::vector<double> v(n), yp(n), ym(n), fp(n), fm(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = std::sin(1.0 + 3.7 * static_cast<double>(k)) / (1.0 + static_cast<double>(k));
    const double h = 1e-6;
    for (std::size_t k = 0; k < n; ++k) {
      yp[k] = y[k] + h * v[k];
      ym[k] = y[k] - h * v[k];
    }
    p.rhs(0.0, yp.data(), fp.data());
    p.rhs(0.0, ym.data(), fm.data());
    Eigen::VectorXd fd(n);
    for (std::size_t k = 0; k < n; ++k) fd(static_cast<Eigen::Index>(k)) = (fp[k] - fm[k]) / (2 * h);
    const Eigen::VectorXd Av = A * Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n));
    EXPECT_LE((Av - fd).norm(), 1e-7 * fd.norm());
    // The frozen part alone misses the potential and diffusivity responses.
    LinearizedOptions fo;
    fo.terms = Terms::Frozen;
    LinearizedOperator fr(p, fo);
    fr.setState(y.data());
    const Eigen::VectorXd Fv = fr.assemble() * Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(n));
    EXPECT_GT((Fv - fd).norm(), 1e-4 * fd.norm());
  }
}

// Gaussian-overlap kernel: L_U = L, the operator caps U* at potential_degree_cap.
TEST(LinearizedOperator, CappedPotentialForFullDegreeKernels) {
  const int L = 16;
  SmoluchowskiModel m = defaultModel(L, false);
  m.U = ExcludedVolumeKernel(KernelKind::GaussianOverlap, 5.0, L).stericStrengths(0.6);
  SmoluchowskiProblem p(m, L, Symmetry::Reflection);
  ASSERT_EQ(p.potentialDegree(), L);
  const std::vector<double> y = tiltedNematic(p, false);
  LinearizedOperator op(p);  // cap 6
  EXPECT_EQ(op.potentialDegree(), 6);
  op.setState(y.data());
  const auto& A = op.assemble();
  const std::size_t n = p.size();
  std::vector<double> e(n, 0.0), col(n);
  double err = 0.0, big = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    e[j] = 1.0;
    op.apply(e.data(), col.data());
    e[j] = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      err = std::max(err, std::abs(A.coeff(static_cast<int>(i), static_cast<int>(j)) - col[i]));
      big = std::max(big, std::abs(col[i]));
    }
  }
  EXPECT_LE(err, 1e-12 * big);
}

TEST(SparsePreconditioner, ShiftedAndSteadyFactorisationsInvert) {
  const int L = 16;
  SmoluchowskiProblem p(defaultModel(L, false), L, Symmetry::Reflection);
  const std::vector<double> y = tiltedNematic(p, false);
  SmoluchowskiPreconditioner pc(p);
  const std::size_t n = p.size();
  const double gamma = 3.0;
  pc.setupOde(y.data(), gamma);
  const auto& A = pc.op().matrix();
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < v.size(); ++k) v(k) = std::cos(0.3 * static_cast<double>(k));
  Eigen::VectorXd r = v - gamma * (A * v), z(n);
  pc.solve(r.data(), z.data());
  EXPECT_LE((z - v).norm(), 1e-10 * v.norm());
  // Same pattern: a second setup reuses the symbolic analysis.
  pc.setupOde(y.data(), 0.5 * gamma, false);
  EXPECT_EQ(pc.factor().analyses(), 1);
  EXPECT_EQ(pc.factor().factorisations(), 2);
  // Steady: A with rows 0 and 3 replaced by identity rows.
  const std::vector<std::size_t> pinned{3};
  pc.setupSteady(y.data(), pinned);
  r = A * v;
  r(0) = v(0);
  r(3) = v(3);
  pc.solve(r.data(), z.data());
  EXPECT_LE((z - v).norm(), 1e-9 * v.norm());
  EXPECT_GT(pc.factor().factorNonZeros(), 0);
}

namespace {
// SmoluchowskiProblem with the sparse preconditioner instead of the diffusion diagonal.
class SparsePcProblem : public SmoluchowskiProblem {
 public:
  SparsePcProblem(SmoluchowskiModel m, int L, Symmetry s) : SmoluchowskiProblem(std::move(m), L, s), pc_(*this) {}
  void precSetup(double, const double* y, double gamma) override { pc_.setupOde(y, gamma); }
  void precSolve(const double* r, double* z) override { pc_.solve(r, z); }

 private:
  SmoluchowskiPreconditioner pc_;
};

class SparseSteadyResidual : public SteadyResidual {
 public:
  SparseSteadyResidual(SmoluchowskiProblem& p, const std::vector<double>& y0)
      : SteadyResidual(p, y0, false), pc_(p) {}
  void precSetup(const double* y) override { pc_.setupSteady(y, {}); }
  void precSolve(const double* r, double* z) override { pc_.solve(r, z); }

 private:
  SmoluchowskiPreconditioner pc_;
};
}  // namespace

TEST(SparsePreconditioner, CvodeGmresNeedsFewLinearIterations) {
  const int L = 24;
  SparsePcProblem p(defaultModel(L, false), L, Symmetry::Reflection);
  const std::vector<double> y0 = tiltedNematic(p, false);
  CvodeOptions o;
  o.linear_solver = CvodeOptions::LinearSolver::Gmres;
  o.rtol = 1e-6;
  o.atol = 1e-10;
  CvodeIntegrator cv(p, 0.0, y0, o);
  std::vector<double> y;
  cv.advance(50.0, y);
  const CvodeStats s = cv.stats();
  EXPECT_GT(s.prec_evals, 0);
  EXPECT_LE(static_cast<double>(s.linear_iterations), 1.5 * static_cast<double>(s.nonlinear_iterations)) << s.linear_iterations;
  EXPECT_NEAR(y[0], 0.5 / std::sqrt(std::numbers::pi), 1e-12);
}

TEST(SparsePreconditioner, KinsolNewtonKrylovConvergesWithExactJacobian) {
  const int L = 24;
  SmoluchowskiProblem p(defaultModel(L, false), L, Symmetry::Reflection);
  // Straight from the default nematic start (the diagonal preconditioner fails from here).
  std::vector<double> y = nematicState(p.transform(), 5.0, {std::cos(0.2), std::sin(0.2), 0.0});
  SparseSteadyResidual res(p, y);
  KinsolOptions ko;
  ko.linear_solver = KinsolOptions::LinearSolver::Gmres;
  ko.max_setup_calls = 1;
  ko.fnormtol = 1e-13;
  KinsolSolver kin(res, ko);
  const KinsolResult r = kin.solve(y);
  EXPECT_TRUE(r.converged) << r.flag_name;
  EXPECT_LE(r.iterations, 8);
  EXPECT_LE(r.linear_iterations, 3 * r.iterations);
  std::vector<double> f(p.size());
  p.rhs(0.0, y.data(), f.data());
  double nf = 0.0;
  for (double v : f) nf = std::max(nf, std::abs(v));
  EXPECT_LT(nf, 1e-12);
}
