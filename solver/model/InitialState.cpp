#include "solver/model/InitialState.hpp"

#include <cmath>
#include <numbers>

namespace granlc::solver {

std::vector<double> projectFunction(SphericalTransform& t,
                                    const std::function<double(const std::array<double, 3>&)>& f) {
  std::vector<double> g(t.gridSize()), c(t.basis().size());
  const int nPhi = t.nPhi();
  for (int r = 0; r < t.rings(); ++r)
    for (int j = 0; j < nPhi; ++j) g[static_cast<std::size_t>(r) * nPhi + j] = f(t.grid().point(r, j));
  t.analyze(g.data(), c.data());
  return c;
}

std::vector<double> isotropicState(const SphericalHarmonicBasis& b) {
  std::vector<double> c(b.size(), 0.0);
  c[0] = 0.5 / std::sqrt(std::numbers::pi);
  return c;
}

std::vector<double> perturbedState(const SphericalHarmonicBasis& b, double amplitude, double angle_deg) {
  std::vector<double> c = isotropicState(b);
  if (b.lmax() < 2) return c;
  // Y_22 ∝ x² − y², Y_2,−2 ∝ xy: a quadrupole along angle a is cos 2a Y_22 + sin 2a Y_2,−2.
  const double a = 2.0 * angle_deg * std::numbers::pi / 180.0;
  c[b.index(2, 2)] = amplitude * c[0] * std::cos(a);
  c[b.index(2, -2)] = amplitude * c[0] * std::sin(a);
  return c;
}

std::vector<double> nematicState(SphericalTransform& t, double strength, const std::array<double, 3>& n) {
  auto raw = [&](const std::array<double, 3>& u) {
    const double x = u[0] * n[0] + u[1] * n[1] + u[2] * n[2];
    return std::exp(strength * (0.5 * (3.0 * x * x - 1.0) - 1.0));
  };
  std::vector<double> c = projectFunction(t, raw);
  const double target = 0.5 / std::sqrt(std::numbers::pi);
  const double s = target / c[0];
  for (double& v : c) v *= s;
  return c;
}

std::vector<double> nematicState(SphericalTransform& t, double strength, double angle_deg) {
  const double a = angle_deg * std::numbers::pi / 180.0;
  return nematicState(t, strength, {std::cos(a), std::sin(a), 0.0});
}

}  // namespace granlc::solver
