#include "solver/steady/LinearizedOperator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/Error.hpp"

namespace granlc::solver {

LinearizedOperator::LinearizedOperator(SmoluchowskiProblem& problem, LinearizedOptions options)
    : problem_(problem), options_(options), n_(problem.size()), g_(problem.transform().gridSize()) {
  if (options_.potential_degree_cap < 0) throw InputError("LinearizedOperator: potential_degree_cap < 0");
  const auto& b = problem_.basis();
  eig_.resize(n_);
  for (std::size_t k = 0; k < n_; ++k) {
    const int l = b.degreeOf(k);
    eig_[k] = -l * (l + 1.0);
  }
  // Degree of U* actually used: the highest l <= cap with a non-zero U_l.
  lU_ = problem_.model().potentialDegree(std::min(problem_.potentialDegree(), options_.potential_degree_cap));
  reach_ = std::max(2, lU_);
  if (options_.terms != LinearizedOptions::Terms::Frozen) {
    for (std::size_t k = 0; k < n_; ++k) {
      const int l = b.degreeOf(k);
      if (l >= 2 && l <= lU_) denseIdx_.push_back(k);
    }
    if (options_.terms == LinearizedOptions::Terms::Exact && problem_.model().diffusivity.dependsOnOrder() &&
        lU_ < 2 && b.lmax() >= 2) {
      for (std::size_t k = b.offset(2); k < n_ && b.degreeOf(k) == 2; ++k) denseIdx_.push_back(k);
    }
  }
  dense_.setZero(static_cast<Eigen::Index>(n_), static_cast<Eigen::Index>(denseIdx_.size()));
  fstar_.assign(n_, 0.0);
  for (auto* v : {&wt_, &wp_, &fg_, &xg_, &vt_, &vp_, &ut_, &up_}) v->assign(g_, 0.0);
  div_.assign(n_, 0.0);
  ucoef_.assign(n_, 0.0);
  buildColouring();
}

// Colours: columns (l, m) with equal (l/2 mod p, |m|/mStep mod q, sign m) have disjoint row
// reaches {|l' − l| ≤ r, ||m'| − |m|| ≤ r}: l differs by a multiple of 2p ≥ 2r + 2, |m| by a
// multiple of q·mStep ≥ 2r + 1.
void LinearizedOperator::buildColouring() {
  const auto& b = problem_.basis();
  const int r = reach_;
  const int step = b.mStep();
  const int p = r + 1;
  const int q = step == 1 ? 2 * r + 1 : r + 1;
  colourCols_.assign(static_cast<std::size_t>(p * q * 2), {});
  for (std::size_t k = 0; k < n_; ++k) {
    const int l = b.degreeOf(k), m = b.orderOf(k);
    const int am = std::abs(m);
    const int c = ((l / 2) % p) * q * 2 + ((am / step) % q) * 2 + (m < 0 ? 1 : 0);
    colourCols_[static_cast<std::size_t>(c)].push_back(k);
  }
  colourCols_.erase(std::remove_if(colourCols_.begin(), colourCols_.end(),
                                   [](const std::vector<std::size_t>& v) { return v.empty(); }),
                    colourCols_.end());
}

void LinearizedOperator::setState(const double* y) {
  auto& t = problem_.transform();
  std::copy(y, y + n_, fstar_.begin());
  D_ = problem_.diffusivity(y);
  t.synthesize(y, fg_.data());
  std::fill(ut_.begin(), ut_.end(), 0.0);
  std::fill(up_.begin(), up_.end(), 0.0);
  if (lU_ > 0) {
    problem_.potential(y, ucoef_.data());
    t.synthesizeGradient(ucoef_.data(), ut_.data(), up_.data(), lU_);
  }
  const auto& jt = problem_.driftTheta();
  const auto& jp = problem_.driftPhi();
  for (std::size_t k = 0; k < g_; ++k) {
    wt_[k] = jt[k] - D_ * ut_[k];
    wp_[k] = jp[k] - D_ * up_[k];
  }
  stateSet_ = true;
  computeDenseColumns();
}

void LinearizedOperator::applyFrozen(const double* x, double* out) {
  if (!stateSet_) throw InputError("LinearizedOperator: setState() not called");
  auto& t = problem_.transform();
  t.synthesize(x, xg_.data());
  for (std::size_t k = 0; k < g_; ++k) {
    vt_[k] = xg_[k] * wt_[k];
    vp_[k] = xg_[k] * wp_[k];
  }
  t.analyzeDivergence(vt_.data(), vp_.data(), div_.data());
  for (std::size_t k = 0; k < n_; ++k) out[k] = D_ * eig_[k] * x[k] - div_[k];
  out[0] = 0.0;
}

void LinearizedOperator::apply(const double* x, double* out) {
  applyFrozen(x, out);
  for (std::size_t c = 0; c < denseIdx_.size(); ++c) {
    const double xc = x[denseIdx_[c]];
    if (xc == 0.0) continue;
    const auto col = dense_.col(static_cast<Eigen::Index>(c));
    for (std::size_t k = 0; k < n_; ++k) out[k] += xc * col(static_cast<Eigen::Index>(k));
  }
}

void LinearizedOperator::computeDenseColumns() {
  if (denseIdx_.empty()) return;
  auto& t = problem_.transform();
  const auto& b = problem_.basis();
  const bool exact = options_.terms == LinearizedOptions::Terms::Exact && problem_.model().diffusivity.dependsOnOrder();
  std::vector<double> e(n_, 0.0), Bstar;
  if (exact) {
    // B* = ∂rhs/∂D = ∇²f* + ∇·(f* ∇U*).
    Bstar.assign(n_, 0.0);
    for (std::size_t k = 0; k < g_; ++k) {
      vt_[k] = fg_[k] * ut_[k];
      vp_[k] = fg_[k] * up_[k];
    }
    t.analyzeDivergence(vt_.data(), vp_.data(), div_.data());
    for (std::size_t k = 0; k < n_; ++k) Bstar[k] = eig_[k] * fstar_[k] + div_[k];
    Bstar[0] = 0.0;
  }
  std::vector<double> gt(g_), gp(g_), yp(fstar_), ym(fstar_);
  for (std::size_t c = 0; c < denseIdx_.size(); ++c) {
    const std::size_t k = denseIdx_[c];
    auto col = dense_.col(static_cast<Eigen::Index>(c));
    col.setZero();
    if (b.degreeOf(k) <= lU_) {
      // δU part: D* ∇·(f* ∇U(e_k)).
      e[k] = 1.0;
      problem_.potential(e.data(), ucoef_.data());
      e[k] = 0.0;
      t.synthesizeGradient(ucoef_.data(), gt.data(), gp.data(), lU_);
      for (std::size_t i = 0; i < g_; ++i) {
        vt_[i] = fg_[i] * gt[i];
        vp_[i] = fg_[i] * gp[i];
      }
      t.analyzeDivergence(vt_.data(), vp_.data(), div_.data());
      for (std::size_t i = 1; i < n_; ++i) col(static_cast<Eigen::Index>(i)) = D_ * div_[i];
    }
    if (exact && b.degreeOf(k) == 2) {
      // δD part: (∂D/∂f_k) B*, central difference of the (cheap) diffusivity.
      const double h = 1e-6 * std::max(1.0, std::abs(fstar_[k]));
      yp[k] = fstar_[k] + h;
      ym[k] = fstar_[k] - h;
      const double dD = (problem_.diffusivity(yp.data()) - problem_.diffusivity(ym.data())) / (2.0 * h);
      yp[k] = ym[k] = fstar_[k];
      for (std::size_t i = 1; i < n_; ++i) col(static_cast<Eigen::Index>(i)) += dD * Bstar[i];
    }
  }
}

const LinearizedOperator::SparseMatrix& LinearizedOperator::assemble() {
  if (!stateSet_) throw InputError("LinearizedOperator: setState() not called");
  const auto& b = problem_.basis();
  const int L = b.lmax(), r = reach_, step = b.mStep();
  using Triplet = Eigen::Triplet<double, int>;
  std::vector<Triplet> trip;
  trip.reserve(n_ * static_cast<std::size_t>((r + 1) * (2 * r / step + 1) * 2) + n_ * denseIdx_.size());
  std::vector<double> x(n_, 0.0), out(n_);
  for (const auto& cols : colourCols_) {
    for (std::size_t j : cols) x[j] = 1.0;
    applyFrozen(x.data(), out.data());
    for (std::size_t j : cols) {
      x[j] = 0.0;
      const int l = b.degreeOf(j), am = std::abs(b.orderOf(j));
      for (int l2 = std::max(0, l - r); l2 <= std::min(L, l + r); l2 += 2) {
        const int a0 = std::max(0, am - r);
        for (int a = a0 + (a0 % step); a <= std::min(l2, am + r); a += step) {
          for (int s : {1, -1}) {
            if (s < 0 && a == 0) continue;
            const std::size_t i = b.index(l2, s * a);
            if (i == 0) continue;
            trip.emplace_back(static_cast<int>(i), static_cast<int>(j), out[i]);
          }
        }
      }
    }
  }
  for (std::size_t c = 0; c < denseIdx_.size(); ++c) {
    const auto col = dense_.col(static_cast<Eigen::Index>(c));
    for (std::size_t i = 1; i < n_; ++i) {
      const double v = col(static_cast<Eigen::Index>(i));
      if (v != 0.0) trip.emplace_back(static_cast<int>(i), static_cast<int>(denseIdx_[c]), v);
    }
  }
  const auto N = static_cast<Eigen::Index>(n_);
  A_.resize(N, N);
  A_.setFromTriplets(trip.begin(), trip.end());
  // Without a drop tolerance the pattern is the structural one (exact zeros kept), the same
  // at every state: the sparse LU's symbolic analysis is then done once per truncation.
  if (options_.drop_tolerance > 0.0) {
    double maxAbs = 0.0;
    for (Eigen::Index k = 0; k < A_.nonZeros(); ++k) maxAbs = std::max(maxAbs, std::abs(A_.valuePtr()[k]));
    const double tol = options_.drop_tolerance * maxAbs;
    A_.prune([tol](Eigen::Index, Eigen::Index, double v) { return std::abs(v) > tol; });
  }
  A_.makeCompressed();
  return A_;
}

}  // namespace granlc::solver
