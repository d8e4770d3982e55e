// Implementation of solver/equilibrium/EquilibriumSolver.hpp (method and conventions documented there).
#include "solver/equilibrium/EquilibriumSolver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_legendre.h>

#include "core/Error.hpp"
#include "solver/equilibrium/EquilibriumQuadrature.hpp"

namespace granlc::solver {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The active degrees (U_l != 0, l even >= 2) and their strengths.
struct Active {
  std::vector<int> l;
  std::vector<double> u;
  std::size_t size() const { return l.size(); }
};

Active activeSet(const std::vector<double>& U) {
  Active a;
  for (std::size_t l = 0; l < U.size(); ++l) {
    if (!std::isfinite(U[l])) throw InputError(fmt::format("steric strength U_{} is not finite", l));
    if (l % 2 == 1 && U[l] != 0.0)
      throw InputError(fmt::format("steric strength U_{} must be 0 (head-tail symmetry: even l only)", l));
    if (l >= 2 && l % 2 == 0 && U[l] != 0.0) {
      a.l.push_back(static_cast<int>(l));
      a.u.push_back(U[l]);
    }
  }
  return a;
}

// Moments ⟨P_l⟩ and their covariance under exp(Σ_j h_j P_{l_j}(x)) on [0, 1], with a
// tabulated Gauss–Legendre rule, in precision Real.
template <class Real>
class Moments {
 public:
  using Mat = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
  using Vec = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

  Moments(const std::vector<int>& ls, int nodes) : k_(ls.size()) {
    const auto rule = eqdetail::GaussLegendre01::get(nodes);
    n_ = static_cast<std::size_t>(rule->size());
    w_.resize(n_);
    p_.resize(n_ * k_);
    const int lmax = ls.empty() ? 0 : ls.back();
    std::vector<long double> pl(static_cast<std::size_t>(lmax) + 1);
    for (std::size_t i = 0; i < n_; ++i) {
      w_[i] = static_cast<Real>(rule->weights()[i]);
      eqdetail::legendreP(lmax, rule->nodes()[i], pl.data());
      for (std::size_t j = 0; j < k_; ++j) p_[i * k_ + j] = static_cast<Real>(pl[static_cast<std::size_t>(ls[j])]);
    }
    f_.resize(n_);
  }

  std::size_t size() const { return k_; }

  // m_j = ⟨P_{l_j}⟩; cov (if given) = ⟨P P⟩ − m mᵀ.
  void compute(const Vec& h, Vec& m, Mat* cov) {
    Real emax = -std::numeric_limits<Real>::infinity();
    for (std::size_t i = 0; i < n_; ++i) {
      Real e = 0;
      for (std::size_t j = 0; j < k_; ++j) e += h[static_cast<Eigen::Index>(j)] * p_[i * k_ + j];
      f_[i] = e;
      emax = std::max(emax, e);
    }
    Real z = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      f_[i] = w_[i] * std::exp(f_[i] - emax);
      z += f_[i];
    }
    m = Vec::Zero(static_cast<Eigen::Index>(k_));
    if (cov != nullptr) *cov = Mat::Zero(static_cast<Eigen::Index>(k_), static_cast<Eigen::Index>(k_));
    for (std::size_t i = 0; i < n_; ++i) {
      const Real fi = f_[i] / z;
      const Real* pi = &p_[i * k_];
      for (std::size_t j = 0; j < k_; ++j) {
        m[static_cast<Eigen::Index>(j)] += fi * pi[j];
        if (cov != nullptr)
          for (std::size_t q = 0; q <= j; ++q)
            (*cov)(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(q)) += fi * pi[j] * pi[q];
      }
    }
    if (cov != nullptr) {
      for (std::size_t j = 0; j < k_; ++j)
        for (std::size_t q = 0; q <= j; ++q) {
          const auto J = static_cast<Eigen::Index>(j);
          const auto Q = static_cast<Eigen::Index>(q);
          (*cov)(J, Q) -= m[J] * m[Q];
          (*cov)(Q, J) = (*cov)(J, Q);
        }
    }
  }

 private:
  std::size_t k_;
  std::size_t n_ = 0;
  std::vector<Real> w_;
  std::vector<Real> p_;  // P_{l_j}(x_i), row-major (i, j)
  std::vector<Real> f_;
};

// Number of nodes for fields up to |h_l| <= |U_l| (S_l <= 1), cf. MaierSaupeDistribution.
int scanNodes(const std::vector<double>& U) {
  std::vector<double> h(U.size(), 0.0);
  for (std::size_t l = 2; l < U.size(); l += 2) h[l] = std::fabs(U[l]);
  return MaierSaupeDistribution::fromField(h).quadratureNodes(0);
}

// The reduced residual G(s) = (⟨P_p⟩ − s)/s with the other active S_l solved at fixed
// field U_p s (continuation: the inner solution of the previous call is the initial guess).
class ReducedResidual {
 public:
  using Vec = Eigen::VectorXd;
  using Mat = Eigen::MatrixXd;

  ReducedResidual(const Active& a, int nodes) : a_(a), mom_(a.l, nodes), y_(Vec::Zero(static_cast<Eigen::Index>(a.size()) - 1)) {
    g0_ = a.u[0] / (2.0 * a.l[0] + 1.0) - 1.0;
  }

  const Vec& inner() const { return y_; }
  void setInner(const Vec& y) {
    y_ = y;
    haveJ_ = false;
  }

  // Returns NaN if the inner system did not converge (y_ is then left unchanged).
  double operator()(double s) {
    const auto k = static_cast<Eigen::Index>(a_.size());
    Vec h(k);
    Vec m;
    h[0] = a_.u[0] * s;
    Vec y = y_;
    if (k > 1) {
      // Newton with the Jacobian J = I − C diag(U) of the inner block, reused across
      // iterations and across calls (chord method) while it contracts well.
      Mat cov;
      double last = std::numeric_limits<double>::infinity();
      bool converged = false;
      for (int it = 0; it < 60; ++it) {
        for (Eigen::Index j = 1; j < k; ++j) h[j] = a_.u[static_cast<std::size_t>(j)] * y[j - 1];
        mom_.compute(h, m, nullptr);
        const Vec r = y - m.tail(k - 1);
        const double norm = r.lpNorm<Eigen::Infinity>();
        if (!std::isfinite(norm)) break;
        if (norm < 1e-14) {
          converged = true;
          break;
        }
        if (!haveJ_ || norm > 0.2 * last) {
          mom_.compute(h, m, &cov);
          Mat J = Mat::Identity(k - 1, k - 1);
          for (Eigen::Index c = 1; c < k; ++c)
            for (Eigen::Index rr = 1; rr < k; ++rr) J(rr - 1, c - 1) -= cov(rr, c) * a_.u[static_cast<std::size_t>(c)];
          lu_.compute(J);
          haveJ_ = true;
        }
        last = norm;
        y -= lu_.solve(r);
      }
      if (!converged) {
        haveJ_ = false;
        return kNaN;
      }
      for (Eigen::Index j = 1; j < k; ++j) h[j] = a_.u[static_cast<std::size_t>(j)] * y[j - 1];
      y_ = y;
    }
    mom_.compute(h, m, nullptr);
    if (std::fabs(s) < 1e-12) return g0_;
    return (m[0] - s) / s;
  }

 private:
  const Active& a_;
  Moments<double> mom_;
  Vec y_;
  double g0_;
  Eigen::PartialPivLU<Mat> lu_;
  bool haveJ_ = false;
};

// G on the scan points `fine` (in sweep order, continuation), evaluated adaptively: first on
// every stride-th point (and the last), then on every point of the coarse cells next to a
// coarse local minimum of |G| or a failed evaluation — the only places where two roots (a
// fold) can hide between two coarse points of equal sign. Out: the evaluated points in
// sweep order with G and the inner solution at each. Equals the full scan wherever a root
// pair is resolved by the fine grid and leaves a local minimum of |G| on the coarse one.
void scanAdaptive(ReducedResidual& g, const std::vector<double>& fine, int stride, std::vector<double>& sOut,
                  std::vector<double>& gOut, std::vector<Eigen::VectorXd>& innerOut) {
  const std::size_t n = fine.size();
  const auto step = static_cast<std::size_t>(std::max(stride, 1));
  std::vector<std::size_t> coarse;
  for (std::size_t j = 0; j < n; j += step) coarse.push_back(j);
  if (coarse.back() != n - 1) coarse.push_back(n - 1);
  std::vector<double> gc(coarse.size());
  std::vector<Eigen::VectorXd> ic(coarse.size());
  for (std::size_t c = 0; c < coarse.size(); ++c) {
    gc[c] = g(fine[coarse[c]]);
    ic[c] = g.inner();
  }
  // Cells [coarse[c], coarse[c+1]] to scan on every fine point.
  std::vector<char> refine(coarse.size(), 0);
  for (std::size_t c = 0; c < coarse.size(); ++c) {
    const bool failed = std::isnan(gc[c]);
    const bool dip = c > 0 && c + 1 < coarse.size() && std::fabs(gc[c]) <= std::fabs(gc[c - 1]) &&
                     std::fabs(gc[c]) <= std::fabs(gc[c + 1]);
    if (failed || dip) {
      if (c > 0) refine[c - 1] = 1;
      if (c + 1 < coarse.size()) refine[c] = 1;
    }
  }
  for (std::size_t c = 0; c < coarse.size(); ++c) {
    sOut.push_back(fine[coarse[c]]);
    gOut.push_back(gc[c]);
    innerOut.push_back(ic[c]);
    if (c + 1 == coarse.size() || !refine[c]) continue;
    g.setInner(ic[c]);
    for (std::size_t j = coarse[c] + 1; j < coarse[c + 1]; ++j) {
      sOut.push_back(fine[j]);
      gOut.push_back(g(fine[j]));
      innerOut.push_back(g.inner());
    }
  }
}

double gslReduced(double s, void* params) { return (*static_cast<ReducedResidual*>(params))(s); }

// Brent on G over [lo, hi] (G(lo), G(hi) of opposite signs).
double polishPrimary(ReducedResidual& g, double lo, double hi) {
  gsl_function fn;
  fn.function = &gslReduced;
  fn.params = &g;
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
  if (!solver) throw NumericalError("gsl_root_fsolver_alloc failed");
  int status = gsl_root_fsolver_set(solver.get(), &fn, lo, hi);
  if (status != GSL_SUCCESS) throw NumericalError(std::string("gsl_root_fsolver_set: ") + gsl_strerror(status));
  for (int it = 0; it < 200; ++it) {
    status = gsl_root_fsolver_iterate(solver.get());
    if (status != GSL_SUCCESS) throw NumericalError(std::string("gsl_root_fsolver_iterate: ") + gsl_strerror(status));
    const double a = gsl_root_fsolver_x_lower(solver.get());
    const double b = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(a, b, 1e-15, 1e-15) == GSL_SUCCESS) break;
  }
  return gsl_root_fsolver_root(solver.get());
}

// Newton on the full active system S_j = ⟨P_{l_j}⟩ in long double. Returns the residual.
double polishFull(const Active& a, Eigen::Matrix<long double, Eigen::Dynamic, 1>& S, int nodes) {
  using Vec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  using Mat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  const auto k = static_cast<Eigen::Index>(a.size());
  Moments<long double> mom(a.l, nodes);
  Vec h(k);
  Vec m;
  Mat cov;
  long double best = std::numeric_limits<long double>::infinity();
  Vec bestS = S;
  for (int it = 0; it < 40; ++it) {
    for (Eigen::Index j = 0; j < k; ++j) h[j] = static_cast<long double>(a.u[static_cast<std::size_t>(j)]) * S[j];
    mom.compute(h, m, &cov);
    const Vec r = S - m;
    const long double norm = r.lpNorm<Eigen::Infinity>();
    if (!(norm < best)) break;  // no more progress (rounding level) or divergence
    best = norm;
    bestS = S;
    if (norm < 1e-19L) break;
    Mat J = Mat::Identity(k, k);
    for (Eigen::Index c = 0; c < k; ++c)
      for (Eigen::Index rr = 0; rr < k; ++rr) J(rr, c) -= cov(rr, c) * static_cast<long double>(a.u[static_cast<std::size_t>(c)]);
    S -= J.partialPivLu().solve(r);
  }
  S = bestS;
  return static_cast<double>(best);
}

// Stability blocks (see header). Returns {margin, uniaxial margin, goldstone}.
struct Stability {
  double margin = 0.0;
  double uniaxial = 0.0;
  double goldstone = kNaN;
};

// The quadrature of the stability blocks: weights w_i f(x_i) / Σ and, per node, the table
// of √(4π/(2l+1)) Y_l^m(x_i) normalisations c_l^m(x_i) = √((l−m)!/(l+m)!) P_l^m(x_i)
// (gsl_sf_legendre_array, GSL_SF_LEGENDRE_SPHARM) up to lmax.
struct HarmonicTable {
  std::size_t n = 0, nlm = 0;
  std::vector<double> wf, table;  // table[i * nlm + index(l, m)]
  double at(std::size_t i, int l, int m) const {
    return table[i * nlm + gsl_sf_legendre_array_index(static_cast<size_t>(l), static_cast<size_t>(m))];
  }
};

HarmonicTable harmonicTable(const MaierSaupeDistribution& dist, int lmax) {
  const auto rule = eqdetail::GaussLegendre01::get(dist.quadratureNodes(2 * lmax));
  HarmonicTable h;
  h.n = static_cast<std::size_t>(rule->size());
  h.wf.resize(h.n);
  double z = 0.0;
  for (std::size_t i = 0; i < h.n; ++i) {
    h.wf[i] = static_cast<double>(rule->weights()[i]) * dist.value(static_cast<double>(rule->nodes()[i]));
    z += h.wf[i];
  }
  h.nlm = gsl_sf_legendre_array_n(static_cast<size_t>(lmax));
  h.table.resize(h.n * h.nlm);
  for (std::size_t i = 0; i < h.n; ++i) {
    h.wf[i] /= z;
    const int status = gsl_sf_legendre_array_e(GSL_SF_LEGENDRE_SPHARM, static_cast<size_t>(lmax),
                                               static_cast<double>(rule->nodes()[i]), -1.0, &h.table[i * h.nlm]);
    if (status != GSL_SUCCESS) throw NumericalError(std::string("gsl_sf_legendre_array_e: ") + gsl_strerror(status));
  }
  return h;
}

// The covariance C under f of the harmonics of order m and the degrees a.l[idx] (for
// m = 0 about their means).
Eigen::MatrixXd covarianceBlock(const Active& a, const HarmonicTable& h, int m, const std::vector<std::size_t>& idx) {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  const auto k = static_cast<Eigen::Index>(idx.size());
  Mat C = Mat::Zero(k, k);
  Vec mean = Vec::Zero(k);
  Vec c(k);
  for (std::size_t i = 0; i < h.n; ++i) {
    for (Eigen::Index j = 0; j < k; ++j) {
      const int l = a.l[idx[static_cast<std::size_t>(j)]];
      c[j] = std::sqrt(4.0 * std::numbers::pi / (2.0 * l + 1.0)) * h.at(i, l, m);
    }
    C.noalias() += h.wf[i] * c * c.transpose();
    mean += h.wf[i] * c;
  }
  if (m == 0) C -= mean * mean.transpose();
  return C;
}

// The block's stability matrix M = I − C^{1/2} U C^{1/2} (Cholesky factor, or the symmetric
// square root of a numerically singular C); for m = 1 also the director-rotation direction
// in M's coordinates (empty without the Cholesky factor).
Eigen::MatrixXd stabilityMatrix(const Active& a, const std::vector<std::size_t>& idx, const Eigen::MatrixXd& C,
                                const std::vector<double>& S, int m, Eigen::VectorXd& goldstoneDir) {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  const auto k = static_cast<Eigen::Index>(idx.size());
  Vec u(k);
  for (Eigen::Index j = 0; j < k; ++j) u[j] = a.u[idx[static_cast<std::size_t>(j)]];
  Eigen::LLT<Mat> llt(C);
  if (llt.info() == Eigen::Success) {
    const Mat L = llt.matrixL();
    Mat M = Mat::Identity(k, k) - L.transpose() * u.asDiagonal() * L;
    if (m == 1) {
      Vec v(k);
      for (Eigen::Index j = 0; j < k; ++j) {
        const int l = a.l[idx[static_cast<std::size_t>(j)]];
        v[j] = S[static_cast<std::size_t>(l)] * std::sqrt(l * (l + 1.0));
      }
      goldstoneDir = llt.matrixL().solve(v);
    }
    return M;
  }
  // numerically singular covariance: symmetric square root
  Eigen::SelfAdjointEigenSolver<Mat> es(C);
  const Vec root = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Mat R = es.eigenvectors() * root.asDiagonal() * es.eigenvectors().transpose();
  return Mat::Identity(k, k) - R * u.asDiagonal() * R;
}

Stability stabilityOf(const Active& a, const MaierSaupeDistribution& dist, const std::vector<double>& S) {
  using Mat = Eigen::MatrixXd;
  using Vec = Eigen::VectorXd;
  const int lmax = a.l.back();
  const HarmonicTable h = harmonicTable(dist, lmax);
  Stability st;
  st.margin = std::numeric_limits<double>::infinity();
  for (int m = 0; m <= lmax; ++m) {
    std::vector<std::size_t> idx;
    for (std::size_t j = 0; j < a.size(); ++j)
      if (a.l[j] >= m) idx.push_back(j);
    if (idx.empty()) continue;
    const auto k = static_cast<Eigen::Index>(idx.size());
    Vec goldstoneDir;
    const Mat M = stabilityMatrix(a, idx, covarianceBlock(a, h, m, idx), S, m, goldstoneDir);
    Eigen::SelfAdjointEigenSolver<Mat> es(M);
    const Vec& ev = es.eigenvalues();
    Eigen::Index skip = -1;
    if (m == 1) {
      if (goldstoneDir.size() == k && goldstoneDir.norm() > 0.0) {
        (es.eigenvectors().transpose() * goldstoneDir.normalized()).cwiseAbs().maxCoeff(&skip);
      } else {
        ev.cwiseAbs().minCoeff(&skip);
      }
      st.goldstone = ev[skip];
    }
    double blockMin = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < k; ++j)
      if (j != skip) blockMin = std::min(blockMin, ev[j]);
    if (m == 0) st.uniaxial = blockMin;
    st.margin = std::min(st.margin, blockMin);
  }
  return st;
}

constexpr double kStableTol = 1e-10;

EquilibriumBranch isotropicBranch(const std::vector<double>& U, std::size_t nS) {
  EquilibriumBranch b;
  b.S.assign(nS, 0.0);
  b.S[0] = 1.0;
  b.freeEnergy = 0.0;
  b.kind = "isotropic";
  b.stabilityMargin = EquilibriumSolver::isotropicMargin(U);
  b.uniaxialMargin = b.stabilityMargin;
  b.stable = b.stabilityMargin > kStableTol;
  b.residual = 0.0;
  return b;
}

// Polish a root of the scan on the full system and append it as a branch (unless it is
// spurious, isotropic or a duplicate).
void addBranch(const Active& a, const std::vector<double>& U, Eigen::Matrix<long double, Eigen::Dynamic, 1> S,
               std::size_t nS, std::vector<EquilibriumBranch>& branches) {
  std::vector<double> h(U.size(), 0.0);
  for (std::size_t q = 0; q < a.size(); ++q)
    h[static_cast<std::size_t>(a.l[q])] = a.u[q] * static_cast<double>(S[static_cast<Eigen::Index>(q)]);
  const int fullNodes = MaierSaupeDistribution::fromField(h).quadratureNodes(0);
  const double residual = polishFull(a, S, fullNodes);
  if (!(residual < 1e-12)) return;  // spurious bracket (the inner solve jumped)
  std::vector<double> Sfull(U.size(), 0.0);
  double smax = 0.0;
  for (std::size_t q = 0; q < a.size(); ++q) {
    const auto l = static_cast<std::size_t>(a.l[q]);
    Sfull[l] = static_cast<double>(S[static_cast<Eigen::Index>(q)]);
    smax = std::max(smax, std::fabs(Sfull[l]));
  }
  if (smax < 1e-9) return;  // the isotropic point itself (U_p = 2p + 1)
  for (std::size_t b = 1; b < branches.size(); ++b) {
    double d = 0.0;
    for (const int l : a.l) d = std::max(d, std::fabs(branches[b].S[static_cast<std::size_t>(l)] - Sfull[static_cast<std::size_t>(l)]));
    if (d < 1e-9) return;  // duplicate
  }
  EquilibriumBranch br;
  br.distribution = MaierSaupeDistribution(U, Sfull);
  br.S = br.distribution.orderParameters(static_cast<int>(nS) - 1);
  long double energy = 0.0L;
  double res = residual;
  for (const int li : a.l) {
    const auto l = static_cast<std::size_t>(li);
    energy += 0.5L * static_cast<long double>(U[l]) * static_cast<long double>(Sfull[l]) * static_cast<long double>(Sfull[l]);
    res = std::max(res, std::fabs(br.S[l] - Sfull[l]));
    br.S[l] = Sfull[l];  // the polished self-consistent values
  }
  br.freeEnergy = static_cast<double>(energy - static_cast<long double>(br.distribution.logZ()));
  br.residual = res;
  const double s2 = br.S[2] != 0.0 ? br.S[2] : Sfull[static_cast<std::size_t>(a.l[0])];
  br.kind = s2 > 0.0 ? "prolate" : "oblate";
  const Stability st = stabilityOf(a, br.distribution, br.S);
  br.stabilityMargin = st.margin;
  br.uniaxialMargin = st.uniaxial;
  br.goldstone = st.goldstone;
  br.stable = st.margin > kStableTol;
  branches.push_back(std::move(br));
}

}  // namespace

double EquilibriumSolver::isotropicMargin(const std::vector<double>& U) {
  double margin = 1.0;
  for (std::size_t l = 2; l < U.size(); l += 2) margin = std::min(margin, 1.0 - U[l] / (2.0 * static_cast<double>(l) + 1.0));
  return margin;
}

std::vector<EquilibriumBranch> EquilibriumSolver::solve(const std::vector<double>& U) { return solve(U, Options{}); }

std::vector<EquilibriumBranch> EquilibriumSolver::solve(const std::vector<double>& U, const Options& options) {
  gsl_set_error_handler_off();
  const Active a = activeSet(U);
  const std::size_t nS = std::max<std::size_t>(U.size(), 5);
  std::vector<EquilibriumBranch> branches;
  branches.push_back(isotropicBranch(U, nS));
  if (a.size() > 0) {
    const int p = a.l[0];
    // Range of S_p: (min_{[0,1]} P_p, 1).
    std::vector<long double> pl(static_cast<std::size_t>(p) + 1);
    long double pmin = 1.0L;
    for (int i = 0; i <= 4000; ++i) {
      eqdetail::legendreP(p, i / 4000.0L, pl.data());
      pmin = std::min(pmin, pl[static_cast<std::size_t>(p)]);
    }
    const double lo = static_cast<double>(pmin);
    const int N = std::max(options.gridPoints, 50);
    // Cosine-clustered grid on (lo, 1), split at 0 into an upward and a downward sweep.
    std::vector<double> up{0.0};
    std::vector<double> down{0.0};
    for (int j = 1; j < N; ++j) {
      const double s = lo + (1.0 - lo) * 0.5 * (1.0 - std::cos(std::numbers::pi * j / N));
      if (s > 1e-4) up.push_back(s);
      if (s < -1e-4) down.push_back(s);
    }
    std::reverse(down.begin() + 1, down.end());
    const int nodes = scanNodes(U);
    for (const std::vector<double>* full : {&up, &down}) {
      ReducedResidual g(a, nodes);
      std::vector<double> sv, gv;
      std::vector<Eigen::VectorXd> inner;
      scanAdaptive(g, *full, options.coarseStride, sv, gv, inner);
      const std::vector<double>* sweep = &sv;
      for (std::size_t j = 0; j + 1 < sweep->size(); ++j) {
        const double g1 = gv[j];
        const double g2 = gv[j + 1];
        if (std::isnan(g1) || std::isnan(g2) || g1 == 0.0) continue;
        double s0 = (*sweep)[j + 1];
        if (g2 == 0.0) {
          g.setInner(inner[j + 1]);
        } else {
          if ((g1 < 0.0) == (g2 < 0.0)) continue;
          g.setInner(inner[j]);
          s0 = polishPrimary(g, std::min((*sweep)[j], (*sweep)[j + 1]), std::max((*sweep)[j], (*sweep)[j + 1]));
        }
        if (std::isnan(g(s0))) continue;
        Eigen::Matrix<long double, Eigen::Dynamic, 1> S(static_cast<Eigen::Index>(a.size()));
        S[0] = s0;
        for (Eigen::Index q = 1; q < S.size(); ++q) S[q] = g.inner()[q - 1];
        addBranch(a, U, S, nS, branches);
      }
    }
    std::sort(branches.begin() + 1, branches.end(),
              [](const EquilibriumBranch& x, const EquilibriumBranch& y) { return x.S2() > y.S2(); });
  }
  std::size_t best = 0;
  for (std::size_t b = 1; b < branches.size(); ++b)
    if (branches[b].freeEnergy < branches[best].freeEnergy) best = b;
  branches[best].globalMinimum = true;
  return branches;
}

std::size_t EquilibriumSolver::globalMinimum(const std::vector<EquilibriumBranch>& branches) {
  for (std::size_t b = 0; b < branches.size(); ++b)
    if (branches[b].globalMinimum) return b;
  return 0;
}

namespace {

struct TransitionScan {
  const std::vector<double>& shape;
  EquilibriumSolver::Options options;
  std::vector<double> scaled(double lambda) const {
    std::vector<double> U(shape.size());
    for (std::size_t l = 0; l < U.size(); ++l) U[l] = lambda * shape[l];
    return U;
  }
  // Lowest-free-energy ordered branch at λ (nullopt-like: kind empty if none).
  EquilibriumBranch ordered(double lambda) const {
    const auto branches = EquilibriumSolver::solve(scaled(lambda), options);
    EquilibriumBranch best;
    best.freeEnergy = std::numeric_limits<double>::infinity();
    for (const auto& b : branches)
      if (b.kind != "isotropic" && b.freeEnergy < best.freeEnergy) best = b;
    return best;
  }
};

double gslTransition(double lambda, void* params) {
  const auto* scan = static_cast<const TransitionScan*>(params);
  const double f = scan->ordered(lambda).freeEnergy;
  return std::isfinite(f) ? f : kNaN;
}

}  // namespace

EquilibriumSolver::Transition EquilibriumSolver::transitionPoint(const std::vector<double>& shape) {
  return transitionPoint(shape, Options{});
}

EquilibriumSolver::Transition EquilibriumSolver::transitionPoint(const std::vector<double>& shape, const Options& options) {
  gsl_set_error_handler_off();
  (void)activeSet(shape);
  double spin = std::numeric_limits<double>::infinity();
  for (std::size_t l = 2; l < shape.size(); l += 2)
    if (shape[l] > 0.0) spin = std::min(spin, (2.0 * static_cast<double>(l) + 1.0) / shape[l]);
  if (!std::isfinite(spin)) throw NumericalError("transitionPoint: no U_l > 0, the isotropic state is always stable");
  const TransitionScan scan{shape, options};
  // Upper end: ordered global minimum (beyond the isotropic spinodal it must be).
  double hi = spin * 1.001;
  EquilibriumBranch bh = scan.ordered(hi);
  for (int i = 0; i < 20 && !(bh.freeEnergy < 0.0); ++i) {
    hi *= 1.5;
    bh = scan.ordered(hi);
  }
  if (!(bh.freeEnergy < 0.0)) throw NumericalError("transitionPoint: no ordered global minimum found");
  // Bisection until an ordered branch exists at the lower end too (F continuous there).
  double lo = 0.0;
  double flo = kNaN;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    const EquilibriumBranch b = scan.ordered(mid);
    if (b.freeEnergy < 0.0) {
      hi = mid;
    } else {
      lo = mid;
      flo = b.freeEnergy;
      if (std::isfinite(flo)) break;  // an ordered branch exists at lo: F is continuous on [lo, hi]
    }
  }
  double root = flo == 0.0 ? lo : hi;
  if (std::isfinite(flo) && flo > 0.0) {
    gsl_function fn;
    fn.function = &gslTransition;
    fn.params = const_cast<TransitionScan*>(&scan);
    std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
        gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
    if (!solver) throw NumericalError("gsl_root_fsolver_alloc failed");
    int status = gsl_root_fsolver_set(solver.get(), &fn, lo, hi);
    if (status != GSL_SUCCESS) throw NumericalError(std::string("transitionPoint: gsl_root_fsolver_set: ") + gsl_strerror(status));
    for (int it = 0; it < 100; ++it) {
      status = gsl_root_fsolver_iterate(solver.get());
      if (status != GSL_SUCCESS)
        throw NumericalError(std::string("transitionPoint: gsl_root_fsolver_iterate: ") + gsl_strerror(status));
      if (gsl_root_test_interval(gsl_root_fsolver_x_lower(solver.get()), gsl_root_fsolver_x_upper(solver.get()), 0.0,
                                 1e-14) == GSL_SUCCESS)
        break;
    }
    root = gsl_root_fsolver_root(solver.get());
  }
  Transition t;
  t.scale = root;
  t.U = scan.scaled(root);
  t.ordered = scan.ordered(root);
  return t;
}

}  // namespace granlc::solver
