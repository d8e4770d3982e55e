#include "calibration/DriveSwitchFit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "core/Error.hpp"
#include "stats/NonlinearLeastSquares.hpp"

namespace granlc::calibration {

namespace {
Eigen::Matrix3d covarianceOf(const FitResult& d) {
  const std::vector<std::string> cn{"c0", "c2", "s2"};
  Eigen::Matrix3d C = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (d.covariance.size() == 0) return C;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k)
      C(j, k) = d.covariance(static_cast<Eigen::Index>(d.index(cn[static_cast<std::size_t>(j)])),
                             static_cast<Eigen::Index>(d.index(cn[static_cast<std::size_t>(k)])));
  return C;
}
// eigenvalues (ascending) and vectors of the symmetrised covariance; empty when unusable
std::optional<Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>> spectrum(const FitResult& d) {
  const Eigen::Matrix3d C = covarianceOf(d);
  if (!C.allFinite()) return std::nullopt;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(0.5 * (C + C.transpose()));
  if (es.info() != Eigen::Success) return std::nullopt;
  const double lmax = es.eigenvalues().maxCoeff();
  if (!(lmax > 0.0 && std::isfinite(lmax))) return std::nullopt;
  return es;
}
}  // namespace

Eigen::Vector3d DriveSwitchFit::coefficients(const FitResult& d) {
  return {d.value("c0"), d.value("c2"), d.value("s2")};
}

std::optional<Eigen::Matrix3d> DriveSwitchFit::whitening(const FitResult& d) {
  const auto es = spectrum(d);
  if (!es) return std::nullopt;
  const Eigen::Vector3d lam = es->eigenvalues().cwiseMax(1e-12 * es->eigenvalues().maxCoeff());
  return Eigen::Matrix3d(lam.cwiseSqrt().cwiseInverse().asDiagonal() * es->eigenvectors().transpose());
}

bool DriveSwitchFit::identified(const FitResult& d, double ratio) {
  const auto es = spectrum(d);
  return es && coefficients(d).norm() > ratio * std::sqrt(es->eigenvalues().maxCoeff());
}

void DriveSwitchFit::switchedRow(double S, const Eigen::Matrix3d& W, Eigen::Index k, Eigen::Ref<Eigen::VectorXd> g) {
  g.head(3) = (1.0 - S) * W.row(k).transpose();
  g.tail(3) = S * W.row(k).transpose();
}

DriveSwitchFit::Result DriveSwitchFit::fit(const std::vector<double>& S, const std::vector<FitResult>& drives,
                                           const std::string& context) {
  if (S.size() != drives.size())
    throw InputError(fmt::format("drive switch fit ({}): {} weights for {} drive fits", context, S.size(), drives.size()));
  if (S.size() < 2) throw InputError(fmt::format("drive switch fit ({}): needs at least two runs", context));
  const std::vector<std::string> cn{"c0", "c2", "s2"};
  Result res;
  std::vector<Eigen::Matrix3d> whiten;
  std::vector<double> x, y, e;
  for (std::size_t r = 0; r < drives.size(); ++r) {
    const FitResult& d = drives[r];
    const Eigen::Vector3d c = coefficients(d);
    Eigen::Matrix3d W = Eigen::Matrix3d::Zero();
    if (const auto w = whitening(d)) {
      W = *w;
    } else {
      res.diagonalFallback.push_back(r);
      for (int j = 0; j < 3; ++j) {
        const double err = d.error(cn[static_cast<std::size_t>(j)]);
        if (!(std::isfinite(err) && err > 0.0))
          throw InputError(fmt::format("drive switch fit ({}): run {} has no usable error for {}", context, r,
                                       cn[static_cast<std::size_t>(j)]));
        W(j, j) = 1.0 / err;
      }
    }
    whiten.push_back(W);
    const Eigen::Vector3d wc = W * c;
    for (int k = 0; k < 3; ++k) {
      x.push_back(static_cast<double>(3 * r + static_cast<std::size_t>(k)));
      y.push_back(wc(k));
      e.push_back(1.0);
    }
  }
  // ∂(W_r c(S_r))_k / ∂(c_low, c_high) for the point x = 3r + k.
  auto rowOf = [&](double xi, Eigen::Ref<Eigen::VectorXd> g) {
    const auto r = static_cast<std::size_t>(xi) / 3;
    switchedRow(S[r], whiten[r], static_cast<Eigen::Index>(static_cast<std::size_t>(xi) % 3), g);
  };
  stats::NonlinearLeastSquares::Options o;
  o.context = "two-state switch of the drive coefficients at " + context;
  o.xName = "run component";
  o.yName = "whitened drive coefficient";
  stats::NonlinearLeastSquares lin(
      {"c0_low", "c2_low", "s2_low", "c0_high", "c2_high", "s2_high"},
      [&](double xi, const Eigen::VectorXd& q) {
        Eigen::VectorXd g(6);
        rowOf(xi, g);
        return g.dot(q);
      },
      [&](double xi, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g) { rowOf(xi, g); }, o);
  // Start: the runs with the smallest and the largest weight.
  const auto lo = static_cast<std::size_t>(std::min_element(S.begin(), S.end()) - S.begin());
  const auto hi = static_cast<std::size_t>(std::max_element(S.begin(), S.end()) - S.begin());
  Eigen::VectorXd p0(6);
  for (int j = 0; j < 3; ++j) {
    p0(j) = drives[lo].value(cn[static_cast<std::size_t>(j)]);
    p0(3 + j) = drives[hi].value(cn[static_cast<std::size_t>(j)]);
  }
  res.fit = lin.fit(x, y, e, p0);
  return res;
}

}  // namespace granlc::calibration
