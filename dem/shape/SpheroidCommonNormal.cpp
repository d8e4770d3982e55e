#include "dem/shape/SpheroidCommonNormal.hpp"

namespace granlc::dem {

NewtonOutcome SpheroidCommonNormal::solve(Point& c, int maxIterations, double tolLength,
                                          int& iterations, bool evaluated) const {
  const auto evaluatePoint = [this](Point& p) { evaluate(p); };
  // W_I + W_J in the tangent basis (header: W_t)
  const auto tangentMatrix = [this](const Point& p, const Vec3& e1, const Vec3& e2, double& m11, double& m22,
                                    double& m12) {
    const double w1I = e1.dot(uI_), w2I = e2.dot(uI_), w1J = e1.dot(uJ_), w2J = e2.dot(uJ_);
    const double sI = aI2_ / p.hI, tI = sI * kI_ / (p.hI * p.hI);
    const double sJ = aJ2_ / p.hJ, tJ = sJ * kJ_ / (p.hJ * p.hJ);
    m11 = sI + tI * w1I * w1I + sJ + tJ * w1J * w1J;
    m22 = sI + tI * w2I * w2I + sJ + tJ * w2J * w2J;
    m12 = tI * w1I * w2I + tJ * w1J * w2J;
  };
  return solveTangentNewton(c, maxIterations, tolLength, iterations, evaluated, evaluatePoint, tangentMatrix);
}

}  // namespace granlc::dem
