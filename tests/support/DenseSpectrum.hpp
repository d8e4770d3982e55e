#pragma once
// The largest real part of the spectrum of the Jacobian of SmoluchowskiProblem::rhs at y,
// from a dense central-difference Jacobian on the subspace of fixed f_00 (its equation is
// identically zero) and Eigen's dense eigenvalues: an independent reference for the
// stability checks. Negative: y is linearly stable; positive: a saddle. Test code only.
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "solver/model/SmoluchowskiProblem.hpp"

namespace granlc::testsupport {

inline double rightmostEigenvalue(solver::SmoluchowskiProblem& p, const std::vector<double>& y) {
  const std::size_t n = p.size();
  const double h = 1e-7;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(n - 1), static_cast<Eigen::Index>(n - 1));
  std::vector<double> yp = y, ym = y, fp(n), fm(n);
  for (std::size_t k = 1; k < n; ++k) {
    yp[k] = y[k] + h;
    ym[k] = y[k] - h;
    p.rhs(0.0, yp.data(), fp.data());
    p.rhs(0.0, ym.data(), fm.data());
    yp[k] = ym[k] = y[k];
    for (std::size_t i = 1; i < n; ++i)
      A(static_cast<Eigen::Index>(i - 1), static_cast<Eigen::Index>(k - 1)) = (fp[i] - fm[i]) / (2.0 * h);
  }
  const Eigen::VectorXcd ev = A.eigenvalues();
  double m = -INFINITY;
  for (Eigen::Index i = 0; i < ev.size(); ++i) m = std::max(m, ev(i).real());
  return m;
}

}  // namespace granlc::testsupport
