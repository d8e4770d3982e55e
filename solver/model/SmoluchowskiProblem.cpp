#include "solver/model/SmoluchowskiProblem.hpp"

#include <cmath>
#include <numbers>

#include "core/Error.hpp"
#include "solver/steady/SparsePreconditioner.hpp"

namespace granlc::solver {

namespace {
SphericalGrid gridFor(int L, int lU) { return SphericalGrid::forDegree(2 * L + std::max(2, lU)); }
}  // namespace

SmoluchowskiProblem::SmoluchowskiProblem(SmoluchowskiModel model, int L, Symmetry symmetry)
    : model_(std::move(model)),
      transform_(SphericalHarmonicBasis(L, symmetry), gridFor(L, model_.potentialDegree(L))),
      lU_(model_.potentialDegree(L)) {
  if (symmetry == Symmetry::Reflection && !model_.drive.preservesReflection()) {
    throw InputError("the drive breaks the z -> -z reflection symmetry: use symmetry = full");
  }
  const auto& b = transform_.basis();
  const std::size_t n = b.size();
  eig_.resize(n);
  uFactor_.assign(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const int l = b.degreeOf(k);
    eig_[k] = -l * (l + 1.0);
    if (l >= 2 && l <= lU_) {
      uFactor_[k] = -(4.0 * std::numbers::pi / (2.0 * l + 1.0)) * model_.U[static_cast<std::size_t>(l)];
    }
  }
  // Drift field and the l = 2 projections of u_i u_j − δ_ij/3 on the grid.
  const std::size_t g = transform_.gridSize();
  const int nPhi = transform_.nPhi();
  jTheta_.resize(g);
  jPhi_.resize(g);
  std::vector<std::vector<double>> uu(6, std::vector<double>(g));
  const auto& grid = transform_.grid();
  for (int r = 0; r < transform_.rings(); ++r) {
    const double ct = grid.cosTheta(r), st = grid.sinTheta(r);
    for (int j = 0; j < nPhi; ++j) {
      const double cp = std::cos(grid.phi(j)), sp = std::sin(grid.phi(j));
      const Eigen::Vector3d u(st * cp, st * sp, ct);
      const Eigen::Vector3d eT(ct * cp, ct * sp, -st), eP(-sp, cp, 0.0);
      const Eigen::Vector3d v = model_.drive.velocity(u);
      const std::size_t k = static_cast<std::size_t>(r) * nPhi + j;
      jTheta_[k] = v.dot(eT);
      jPhi_[k] = v.dot(eP);
      uu[0][k] = u.x() * u.x() - 1.0 / 3.0;
      uu[1][k] = u.y() * u.y() - 1.0 / 3.0;
      uu[2][k] = u.z() * u.z() - 1.0 / 3.0;
      uu[3][k] = u.x() * u.y();
      uu[4][k] = u.x() * u.z();
      uu[5][k] = u.y() * u.z();
    }
  }
  if (L >= 2) {
    l2Offset_ = b.offset(2);
    const std::size_t n2 = b.offset(4 <= L ? 4 : L + 2) - l2Offset_;
    q2_.resize(6, static_cast<Eigen::Index>(n2));
    q2_.setZero();
    std::vector<double> c(n);
    for (int p = 0; p < 6; ++p) {
      // Odd-in-z components vanish identically in a reflection-symmetric basis.
      if (symmetry == Symmetry::Reflection && (p == 4 || p == 5)) continue;
      transform_.analyze(uu[static_cast<std::size_t>(p)].data(), c.data());
      for (std::size_t k = 0; k < n2; ++k) q2_(p, static_cast<Eigen::Index>(k)) = c[l2Offset_ + k];
    }
  }
  fg_.resize(g);
  ut_.resize(g);
  up_.resize(g);
  vt_.resize(g);
  vp_.resize(g);
  ucoef_.resize(n);
  div_.resize(n);
}

Eigen::Matrix3d SmoluchowskiProblem::secondMoment(const double* c) const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity() / 3.0;
  if (q2_.cols() == 0) return m;
  // ⟨g⟩ = ∫ f g = Σ f_lm g_lm: only the l = 2 coefficients of u_i u_j − δ/3 are non-zero.
  const Eigen::Map<const Eigen::VectorXd> f2(c + l2Offset_, q2_.cols());
  const Eigen::Matrix<double, 6, 1> q = q2_ * f2;
  m(0, 0) += q(0);
  m(1, 1) += q(1);
  m(2, 2) += q(2);
  m(0, 1) = m(1, 0) = q(3);
  m(0, 2) = m(2, 0) = q(4);
  m(1, 2) = m(2, 1) = q(5);
  return m;
}

double SmoluchowskiProblem::diffusivity(const double* c) const {
  if (!model_.diffusivity.dependsOnOrder()) return model_.diffusivity.value(0.0);
  const Eigen::Matrix3d m = secondMoment(c);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m, Eigen::EigenvaluesOnly);
  const double S2 = 1.5 * (es.eigenvalues()(2) - 1.0 / 3.0);
  return model_.diffusivity.value(S2);
}

void SmoluchowskiProblem::potential(const double* c, double* u) const {
  for (std::size_t k = 0; k < size(); ++k) u[k] = uFactor_[k] * c[k];
}

void SmoluchowskiProblem::rhs(double /*t*/, const double* y, double* ydot) {
  const double D = diffusivity(y);
  const std::size_t g = transform_.gridSize();
  transform_.synthesize(y, fg_.data());
  if (lU_ > 0) {
    potential(y, ucoef_.data());
    transform_.synthesizeGradient(ucoef_.data(), ut_.data(), up_.data(), lU_);
    for (std::size_t k = 0; k < g; ++k) {
      vt_[k] = fg_[k] * (jTheta_[k] - D * ut_[k]);
      vp_[k] = fg_[k] * (jPhi_[k] - D * up_[k]);
    }
  } else {
    for (std::size_t k = 0; k < g; ++k) {
      vt_[k] = fg_[k] * jTheta_[k];
      vp_[k] = fg_[k] * jPhi_[k];
    }
  }
  transform_.analyzeDivergence(vt_.data(), vp_.data(), div_.data());
  const std::size_t n = size();
  for (std::size_t k = 0; k < n; ++k) ydot[k] = D * eig_[k] * y[k] - div_[k];
  ydot[0] = 0.0;  // exactly conserved; removes round-off drift of the normalisation
}

SmoluchowskiProblem::~SmoluchowskiProblem() = default;

void SmoluchowskiProblem::precSetup(double /*t*/, const double* y, double gamma) {
  if (useSparsePc_) {
    if (!sparsePc_) sparsePc_ = std::make_unique<SmoluchowskiPreconditioner>(*this);
    sparsePc_->setupOde(y, gamma);
    return;
  }
  precGammaD_ = gamma * diffusivity(y);
}

void SmoluchowskiProblem::precSolve(const double* r, double* z) {
  if (useSparsePc_ && sparsePc_) {
    sparsePc_->solve(r, z);
    return;
  }
  const std::size_t n = size();
  for (std::size_t k = 0; k < n; ++k) z[k] = r[k] / (1.0 - precGammaD_ * eig_[k]);
}

void SmoluchowskiProblem::gridFields(const double* c, std::vector<double>& f,
                                     std::vector<double>& jTheta, std::vector<double>& jPhi) {
  const std::size_t g = transform_.gridSize();
  const double D = diffusivity(c);
  f.resize(g);
  jTheta.resize(g);
  jPhi.resize(g);
  transform_.synthesize(c, f.data());
  // ∇(f + ... ) : gradient of f, then of U.
  std::vector<double> ft(g), fp(g);
  transform_.synthesizeGradient(c, ft.data(), fp.data());
  std::fill(ut_.begin(), ut_.end(), 0.0);
  std::fill(up_.begin(), up_.end(), 0.0);
  if (lU_ > 0) {
    potential(c, ucoef_.data());
    transform_.synthesizeGradient(ucoef_.data(), ut_.data(), up_.data(), lU_);
  }
  for (std::size_t k = 0; k < g; ++k) {
    jTheta[k] = jTheta_[k] * f[k] - D * (ft[k] + f[k] * ut_[k]);
    jPhi[k] = jPhi_[k] * f[k] - D * (fp[k] + f[k] * up_[k]);
  }
}

}  // namespace granlc::solver
