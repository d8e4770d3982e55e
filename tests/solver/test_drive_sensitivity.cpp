// Drive sensitivities by the implicit function theorem (solver/model/DriveSensitivity.hpp)
// against an independent computation: central differences of full steady solves at
// perturbed drive coefficients. Two states: a strong drive (well-conditioned) and a weak
// drive near the soft director mode (large ∂η/∂c, where re-solving is slow).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/Error.hpp"
#include "solver/model/DriveSensitivity.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "stats/NematicTensor.hpp"

using granlc::solver::DriveSensitivity;
using granlc::solver::SolveConfig;
using granlc::solver::SolveResult;

namespace {

SolveConfig base(double c0, double c2, double s2) {
  SolveConfig c;
  c.shape = "spheroid";
  c.alpha = 3.0;
  c.phi = 0.5;
  c.diffusivity = "constant";
  c.dr = 0.05;
  c.L = 24;
  c.tail_tol = 1e-3;
  c.drive = "empirical";
  c.c0 = c0;
  c.c2 = c2;
  c.s2 = s2;
  c.profile_bins = 15;
  c.steady_tol = 1e-11;  // the reference differences need accurate solves
  return c;
}

std::vector<double> fitObservables(const SolveResult& r) {
  std::vector<double> o = r.observables.profile_omega;
  o.push_back(r.observables.order.S2);
  o.push_back(r.observables.order.eta_deg);
  return o;
}

SolveResult solveAt(SolveConfig c, const SolveResult* warm) {
  if (warm) {
    c.initial = "file";
    c.initial_file = "(test warm start)";
  }
  granlc::solver::SmoluchowskiSolver s(c);
  if (warm) s.setInitialCoefficients(warm->degree, warm->order, warm->coeffs);
  SolveResult r = s.solve();
  EXPECT_EQ(r.steady.status, granlc::solver::SteadyStatus::Steady);
  return r;
}

// max over observables of |implicit − differences| / max|differences| per coefficient.
void compareWithDifferences(const SolveConfig& c, double h, double tol) {
  const SolveResult r0 = solveAt(c, nullptr);
  ASSERT_EQ(r0.steady.status, granlc::solver::SteadyStatus::Steady);
  const auto d = DriveSensitivity(c, r0).derivatives();
  for (int j = 0; j < 3; ++j) {
    SolveConfig up = c, down = c;
    double* pu[3] = {&up.c0, &up.c2, &up.s2};
    double* pd[3] = {&down.c0, &down.c2, &down.s2};
    *pu[j] += h;
    *pd[j] -= h;
    const auto op = fitObservables(solveAt(up, &r0)), om = fitObservables(solveAt(down, &r0));
    std::vector<double> fd(op.size());
    for (std::size_t i = 0; i < op.size(); ++i) fd[i] = (op[i] - om[i]) / (2.0 * h);
    std::vector<double> im = d.profile[static_cast<std::size_t>(j)];
    im.push_back(d.S2[static_cast<std::size_t>(j)]);
    im.push_back(d.eta_deg[static_cast<std::size_t>(j)]);
    ASSERT_EQ(im.size(), fd.size());
    // each block (profile, S2, η) on its own scale
    auto check = [&](std::size_t from, std::size_t to, const char* what) {
      double scale = 0.0, err = 0.0;
      for (std::size_t i = from; i < to; ++i) {
        scale = std::max(scale, std::abs(fd[i]));
        err = std::max(err, std::abs(im[i] - fd[i]));
      }
      ASSERT_GT(scale, 0.0) << what << " j=" << j;
      EXPECT_LT(err / scale, tol) << what << " derivative by c_" << j << ": implicit vs differences, scale " << scale;
    };
    check(0, fd.size() - 2, "profile");
    check(fd.size() - 2, fd.size() - 1, "S2");
    check(fd.size() - 1, fd.size(), "eta");
  }
}

}  // namespace

TEST(DriveSensitivity, MatchesDifferencesOfSteadySolvesForAStrongDrive) {
  compareWithDifferences(base(-0.30, 0.40, 0.05), 1e-4, 1e-5);
}

TEST(DriveSensitivity, MatchesDifferencesOfSteadySolvesNearTheSoftDirectorMode) {
  // A drive two orders weaker: η moves by degrees per 1e-3 of c0.
  const SolveConfig c = base(-0.003, 0.004, 0.001);
  const SolveResult r = solveAt(c, nullptr);
  const auto d = DriveSensitivity(c, r).derivatives();
  EXPECT_GT(std::abs(d.eta_deg[0]), 100.0) << "not near the soft mode: d eta / d c0 = " << d.eta_deg[0];
  compareWithDifferences(c, 2e-6, 1e-4);
}

TEST(DriveSensitivity, TangentSolvesTheLinearisedSteadyEquation) {
  // A t_j = −∂F/∂c_j checked through the residual of the perturbed problem: F(f + ε t; c + ε e_j) = O(ε²).
  const SolveConfig c = base(-0.30, 0.40, 0.05);
  const SolveResult r = solveAt(c, nullptr);
  const auto d = DriveSensitivity(c, r).derivatives();
  for (int j = 0; j < 3; ++j) {
    const auto& t = d.tangent[static_cast<std::size_t>(j)];
    ASSERT_EQ(t.size(), r.coeffs.size());
    EXPECT_EQ(t[0], 0.0) << "the normalisation fixes f_00";
    double prev = 0.0;
    for (double eps : {1e-3, 5e-4}) {
      SolveConfig p = c;
      double* pc[3] = {&p.c0, &p.c2, &p.s2};
      *pc[j] += eps;
      granlc::solver::SmoluchowskiProblem prob(p.model(r.L), r.L, r.symmetry);
      std::vector<double> f(r.coeffs), F(f.size());
      for (std::size_t i = 0; i < f.size(); ++i) f[i] += eps * t[i];
      prob.rhs(0.0, f.data(), F.data());
      double m = 0.0;
      for (double v : F) m = std::max(m, std::abs(v));
      if (prev > 0.0) { EXPECT_NEAR(prev / m, 4.0, 0.6) << "residual not second order in eps (c_" << j << ")"; }
      prev = m;
    }
  }
}

TEST(DriveSensitivity, RejectsStatesItCannotDifferentiate) {
  SolveConfig c = base(-0.30, 0.40, 0.05);
  SolveResult r = solveAt(c, nullptr);
  SolveResult notSteady = r;
  notSteady.steady.status = granlc::solver::SteadyStatus::Tumbling;
  EXPECT_THROW(DriveSensitivity(c, notSteady), granlc::InputError);
  SolveConfig jeffery = c;
  jeffery.drive = "jeffery";
  EXPECT_THROW(DriveSensitivity(jeffery, r), granlc::InputError);
  SolveResult wrongSize = r;
  wrongSize.coeffs.pop_back();
  EXPECT_THROW(DriveSensitivity(c, wrongSize).derivatives(), granlc::InputError);
}
