#include "solver/basis/SphericalGrid.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <numbers>
#include <string>

#include "core/Error.hpp"
#include "solver/equilibrium/EquilibriumQuadrature.hpp"

namespace granlc::solver {

SphericalGrid::SphericalGrid(int nTheta, int nPhi) : nTheta_(nTheta), nPhi_(nPhi) {
  if (nTheta < 1) throw ParameterError("grid nTheta", ">= 1", std::to_string(nTheta));
  if (nPhi < 2 || nPhi % 2 != 0) throw ParameterError("grid nPhi", "an even integer >= 2", std::to_string(nPhi));
  // The project's one Gauss–Legendre rule (EquilibriumQuadrature.hpp: GSL nodes polished
  // in long double, cached), mapped from [0, 1] to [−1, 1] and ordered from x = +1 (θ = 0)
  // down to x = −1; symmetrised so that mirrored rings pair exactly.
  const auto rule = eqdetail::GaussLegendre01::get(nTheta);
  std::vector<std::pair<long double, long double>> nw(static_cast<std::size_t>(nTheta));
  for (int i = 0; i < nTheta; ++i) nw[i] = {2.0L * rule->nodes()[i] - 1.0L, 2.0L * rule->weights()[i]};
  std::sort(nw.begin(), nw.end(), [](auto a, auto b) { return a.first > b.first; });
  x_.resize(nTheta);
  w_.resize(nTheta);
  s_.resize(nTheta);
  for (int i = 0; i < nTheta; ++i) {
    const auto& a = nw[i];
    const auto& b = nw[nTheta - 1 - i];
    x_[i] = static_cast<double>(0.5L * (a.first - b.first));
    w_[i] = static_cast<double>(0.5L * (a.second + b.second));
  }
  for (int i = 0; i < nTheta; ++i) s_[i] = std::sqrt((1.0 - x_[i]) * (1.0 + x_[i]));
}

namespace {
int fftFriendlyEvenAtLeast(int n) {
  for (int k = std::max(n, 2);; ++k) {
    if (k % 2 != 0) continue;
    int r = k;
    for (int p : {2, 3, 5}) {
      while (r % p == 0) r /= p;
    }
    if (r == 1) return k;
  }
}
}  // namespace

SphericalGrid SphericalGrid::forDegree(int degree) {
  const int nTheta = degree / 2 + 1;  // 2 nTheta − 1 >= degree
  const int nPhi = fftFriendlyEvenAtLeast(degree + 2);
  return SphericalGrid(nTheta, nPhi);
}

double SphericalGrid::phi(int j) const { return 2.0 * std::numbers::pi * j / nPhi_; }

double SphericalGrid::area(int i) const { return w_[i] * 2.0 * std::numbers::pi / nPhi_; }

std::array<double, 3> SphericalGrid::point(int i, int j) const {
  const double p = phi(j);
  return {s_[i] * std::cos(p), s_[i] * std::sin(p), x_[i]};
}

double SphericalGrid::integrate(const double* g) const {
  double total = 0.0;
  for (int i = 0; i < nTheta_; ++i) {
    double ring = 0.0;
    for (int j = 0; j < nPhi_; ++j) ring += g[static_cast<std::size_t>(i) * nPhi_ + j];
    total += area(i) * ring;
  }
  return total;
}

}  // namespace granlc::solver
