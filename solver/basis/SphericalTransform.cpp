#include "solver/basis/SphericalTransform.hpp"

#include <fftw3.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <numbers>

#include "core/Error.hpp"
#include "solver/basis/AssociatedLegendre.hpp"

namespace granlc::solver {

namespace {
std::mutex& fftwPlannerMutex() {
  static std::mutex m;  // the FFTW planner is not thread-safe
  return m;
}
}  // namespace

// Tables of one azimuthal order m >= 0, transposed: rows = active rings, columns = the
// even degrees l = lmin, lmin+2, ..., L of this m.
struct SphericalTransform::Order {
  int m = 0;
  int lmin = 0;
  std::vector<std::size_t> idxCos, idxSin;  // basis indices of (l, m) and (l, −m)
  Eigen::MatrixXd P, D, Q;                  // P̄_l^m, dP̄/dθ, m P̄/sin θ
  int columnsUpTo(int lmax) const {
    if (lmax < 0) return static_cast<int>(idxCos.size());
    if (lmax < lmin) return 0;
    return std::min(static_cast<int>(idxCos.size()), (lmax - lmin) / 2 + 1);
  }
};

SphericalTransform::SphericalTransform(SphericalHarmonicBasis basis, SphericalGrid grid)
    : basis_(std::move(basis)), grid_(std::move(grid)) {
  const int L = basis_.lmax();
  const int nTheta = grid_.nTheta();
  const int nPhi = grid_.nPhi();
  if (nPhi < 2 * L + 2) {
    throw NumericalError("SphericalTransform: nPhi = " + std::to_string(nPhi) +
                         " cannot represent azimuthal order " + std::to_string(L));
  }
  if (2 * nTheta - 1 < 2 * L) {
    throw NumericalError("SphericalTransform: nTheta = " + std::to_string(nTheta) +
                         " cannot integrate products of degree " + std::to_string(2 * L));
  }
  const bool reflect = basis_.symmetry() == Symmetry::Reflection;
  nRings_ = reflect ? (nTheta + 1) / 2 : nTheta;
  nFreq_ = nPhi / 2 + 1;
  area_.resize(nRings_);
  for (int r = 0; r < nRings_; ++r) {
    const bool selfMirror = (2 * r + 1 == nTheta);
    area_[r] = grid_.area(r) * ((reflect && !selfMirror) ? 2.0 : 1.0);
  }

  std::vector<double> p(static_cast<std::size_t>(L) + 1), dp(static_cast<std::size_t>(L) + 1);
  for (int m = 0; m <= L; m += basis_.mStep()) {
    Order o;
    o.m = m;
    o.lmin = (m % 2 == 0) ? m : m + 1;
    for (int l = o.lmin; l <= L; l += 2) {
      o.idxCos.push_back(basis_.index(l, m));
      if (m > 0) o.idxSin.push_back(basis_.index(l, -m));
    }
    const auto nl = static_cast<Eigen::Index>(o.idxCos.size());
    if (nl == 0) continue;
    o.P.resize(nRings_, nl);
    o.D.resize(nRings_, nl);
    o.Q.resize(nRings_, nl);
    for (int r = 0; r < nRings_; ++r) {
      const double x = grid_.cosTheta(r), s = grid_.sinTheta(r);
      associatedLegendre(m, L, x, p.data());
      associatedLegendreDTheta(m, L, x, s, p.data(), dp.data());
      for (Eigen::Index k = 0; k < nl; ++k) {
        const auto l = static_cast<std::size_t>(o.lmin + 2 * k - m);
        o.P(r, k) = p[l];
        o.D(r, k) = dp[l];
        o.Q(r, k) = m * p[l] / s;
      }
    }
    orders_.push_back(std::move(o));
  }

  real_ = fftw_alloc_real(gridSize());
  spec_ = reinterpret_cast<std::complex<double>*>(
      fftw_alloc_complex(static_cast<std::size_t>(nRings_) * nFreq_));
  if (real_ == nullptr || spec_ == nullptr) throw NumericalError("SphericalTransform: fftw_alloc failed");
  {
    std::lock_guard<std::mutex> lock(fftwPlannerMutex());
    int n[] = {nPhi};
    auto* cspec = reinterpret_cast<fftw_complex*>(spec_);
    planC2R_ = fftw_plan_many_dft_c2r(1, n, nRings_, cspec, nullptr, 1, nFreq_, real_, nullptr, 1,
                                      nPhi, FFTW_ESTIMATE);
    planR2C_ = fftw_plan_many_dft_r2c(1, n, nRings_, real_, nullptr, 1, nPhi, cspec, nullptr, 1,
                                      nFreq_, FFTW_ESTIMATE);
  }
  if (planC2R_ == nullptr || planR2C_ == nullptr) throw NumericalError("SphericalTransform: FFTW planning failed");
}

SphericalTransform::~SphericalTransform() {
  std::lock_guard<std::mutex> lock(fftwPlannerMutex());
  if (planC2R_) fftw_destroy_plan(static_cast<fftw_plan>(planC2R_));
  if (planR2C_) fftw_destroy_plan(static_cast<fftw_plan>(planR2C_));
  fftw_free(real_);
  fftw_free(spec_);
}

double SphericalTransform::integrate(const double* g) const {
  double total = 0.0;
  const int nPhi = grid_.nPhi();
  for (int r = 0; r < nRings_; ++r) {
    double ring = 0.0;
    for (int j = 0; j < nPhi; ++j) ring += g[static_cast<std::size_t>(r) * nPhi + j];
    total += area_[r] * ring;
  }
  return total;
}

void SphericalTransform::fourierSynthesis(double* grid) {
  fftw_execute(static_cast<fftw_plan>(planC2R_));
  std::memcpy(grid, real_, gridSize() * sizeof(double));
}

void SphericalTransform::fourierAnalysis(const double* grid) {
  std::memcpy(real_, grid, gridSize() * sizeof(double));
  fftw_execute(static_cast<fftw_plan>(planR2C_));
}

namespace {
constexpr double kHalfSqrt2 = 0.5 * std::numbers::sqrt2;
}

void SphericalTransform::legendreSynthesis(const Eigen::MatrixXd Order::*table, const double* coeffs, int lmax) {
  // Fourier coefficients of Σ_l c_lm T_l^m(θ) c_m(φ) on every ring, for the table T.
  std::fill(spec_, spec_ + static_cast<std::size_t>(nRings_) * nFreq_, std::complex<double>(0.0));
  for (const Order& o : orders_) {
    const int nc = o.columnsUpTo(lmax);
    if (nc == 0) continue;
    work_.resize(nc, 2);
    for (int k = 0; k < nc; ++k) {
      work_(k, 0) = coeffs[o.idxCos[k]];
      work_(k, 1) = o.m > 0 ? coeffs[o.idxSin[k]] : 0.0;
    }
    work2_.noalias() = (o.*table).leftCols(nc) * work_;
    for (int r = 0; r < nRings_; ++r) {
      auto& c = spec_[static_cast<std::size_t>(r) * nFreq_ + o.m];
      c = o.m == 0 ? std::complex<double>(work2_(r, 0), 0.0)
                   : kHalfSqrt2 * std::complex<double>(work2_(r, 0), -work2_(r, 1));
    }
  }
}

void SphericalTransform::synthesize(const double* coeffs, double* grid, int lmax) {
  legendreSynthesis(&Order::P, coeffs, lmax);
  fourierSynthesis(grid);
}

void SphericalTransform::synthesizeGradient(const double* coeffs, double* gTheta, double* gPhi,
                                            int lmax) {
  // θ component: Σ dP̄/dθ · c_m(φ).
  legendreSynthesis(&Order::D, coeffs, lmax);
  fourierSynthesis(gTheta);
  // φ component: (m P̄/sin θ)·[a_s √2 cos mφ − a_c √2 sin mφ].
  std::fill(spec_, spec_ + static_cast<std::size_t>(nRings_) * nFreq_, std::complex<double>(0.0));
  for (const Order& o : orders_) {
    if (o.m == 0) continue;
    const int nc = o.columnsUpTo(lmax);
    if (nc == 0) continue;
    work_.resize(nc, 2);
    for (int k = 0; k < nc; ++k) {
      work_(k, 0) = coeffs[o.idxSin[k]];   // → cos mφ
      work_(k, 1) = -coeffs[o.idxCos[k]];  // → sin mφ
    }
    work2_.noalias() = o.Q.leftCols(nc) * work_;
    for (int r = 0; r < nRings_; ++r) {
      spec_[static_cast<std::size_t>(r) * nFreq_ + o.m] =
          kHalfSqrt2 * std::complex<double>(work2_(r, 0), -work2_(r, 1));
    }
  }
  fourierSynthesis(gPhi);
}

void SphericalTransform::analyze(const double* grid, double* coeffs) {
  fourierAnalysis(grid);
  for (const Order& o : orders_) {
    const double f = o.m == 0 ? 1.0 : std::numbers::sqrt2;
    work_.resize(nRings_, 2);
    for (int r = 0; r < nRings_; ++r) {
      const auto G = spec_[static_cast<std::size_t>(r) * nFreq_ + o.m];
      work_(r, 0) = area_[r] * f * G.real();
      work_(r, 1) = -area_[r] * f * G.imag();
    }
    work2_.noalias() = o.P.transpose() * work_;
    for (std::size_t k = 0; k < o.idxCos.size(); ++k) {
      coeffs[o.idxCos[k]] = work2_(static_cast<Eigen::Index>(k), 0);
      if (o.m > 0) coeffs[o.idxSin[k]] = work2_(static_cast<Eigen::Index>(k), 1);
    }
  }
}

void SphericalTransform::analyzeDivergence(const double* vTheta, const double* vPhi, double* coeffs) {
  // Cθ, Sθ: weighted cos/sin projections of vθ on each ring; likewise for vφ.
  const auto nR = static_cast<Eigen::Index>(nRings_);
  Eigen::MatrixXd th(nR, 2 * static_cast<Eigen::Index>(orders_.size()));
  fourierAnalysis(vTheta);
  for (std::size_t q = 0; q < orders_.size(); ++q) {
    const Order& o = orders_[q];
    const double f = o.m == 0 ? 1.0 : std::numbers::sqrt2;
    for (int r = 0; r < nRings_; ++r) {
      const auto G = spec_[static_cast<std::size_t>(r) * nFreq_ + o.m];
      th(r, 2 * static_cast<Eigen::Index>(q)) = area_[r] * f * G.real();
      th(r, 2 * static_cast<Eigen::Index>(q) + 1) = -area_[r] * f * G.imag();
    }
  }
  fourierAnalysis(vPhi);
  for (std::size_t q = 0; q < orders_.size(); ++q) {
    const Order& o = orders_[q];
    const double f = o.m == 0 ? 1.0 : std::numbers::sqrt2;
    // Columns: [Cθ, Sθ] and the combinations multiplying Q: [−Sφ, Cφ].
    work_.resize(nR, 2);
    Eigen::MatrixXd phiPart(nR, 2);
    for (int r = 0; r < nRings_; ++r) {
      const auto G = spec_[static_cast<std::size_t>(r) * nFreq_ + o.m];
      const double C = area_[r] * f * G.real();
      const double S = -area_[r] * f * G.imag();
      work_(r, 0) = th(r, 2 * static_cast<Eigen::Index>(q));
      work_(r, 1) = th(r, 2 * static_cast<Eigen::Index>(q) + 1);
      phiPart(r, 0) = -S;
      phiPart(r, 1) = C;
    }
    work2_.noalias() = o.D.transpose() * work_;
    if (o.m > 0) work2_.noalias() += o.Q.transpose() * phiPart;
    for (std::size_t k = 0; k < o.idxCos.size(); ++k) {
      coeffs[o.idxCos[k]] = -work2_(static_cast<Eigen::Index>(k), 0);
      if (o.m > 0) coeffs[o.idxSin[k]] = -work2_(static_cast<Eigen::Index>(k), 1);
    }
  }
}

}  // namespace granlc::solver
