// Tests of the SUNDIALS wrappers (SundialsContext, CvodeIntegrator, KinsolSolver) against
// analytic solutions. Fast (well under a second in Release).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/Error.hpp"
#include "solver/steady/CvodeIntegrator.hpp"
#include "solver/steady/KinsolSolver.hpp"
#include "solver/model/OdeProblem.hpp"
#include "solver/steady/SundialsContext.hpp"

using granlc::InputError;
using granlc::NumericalError;
using granlc::ParameterError;
using namespace granlc::solver;
using LS = CvodeOptions::LinearSolver;
using KLS = KinsolOptions::LinearSolver;

namespace {

struct MyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::vector<double> logspace(double lo, double hi, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
    v[i] = lo * std::pow(hi / lo, f);
  }
  return v;
}

// y_i' = −k_i y_i, with an exact dense Jacobian and the exact preconditioner
// P = I − γJ = diag(1 + γ k_i) (both optional).
class LinearDecay : public OdeProblem {
 public:
  explicit LinearDecay(std::vector<double> k, bool prec = true, bool jac = true)
      : k_(std::move(k)), pinv_(k_.size(), 1.0), prec_(prec), jac_(jac) {}
  std::size_t size() const override { return k_.size(); }
  void rhs(double t, const double* y, double* ydot) override {
    ++rhs_calls;
    if (throw_in_rhs_after >= 0 && rhs_calls > throw_in_rhs_after) throw MyError("rhs boom");
    for (std::size_t i = 0; i < k_.size(); ++i) ydot[i] = -k_[i] * y[i];
    if (nan_once_after >= 0.0 && t > nan_once_after && !nan_returned) {
      nan_returned = true;
      ydot[0] = std::numeric_limits<double>::quiet_NaN();
    }
    if (nan_always) ydot[0] = std::numeric_limits<double>::infinity();
  }
  bool hasPreconditioner() const override { return prec_; }
  void precSetup(double, const double*, double gamma) override {
    ++prec_setups;
    for (std::size_t i = 0; i < k_.size(); ++i) pinv_[i] = 1.0 / (1.0 + gamma * k_[i]);
  }
  void precSolve(const double* r, double* z) override {
    if (throw_in_psolve) throw MyError("psolve boom");
    for (std::size_t i = 0; i < k_.size(); ++i) z[i] = pinv_[i] * r[i];
  }
  bool hasDenseJacobian() const override { return jac_; }
  void denseJacobian(double, const double*, double* J) override {
    if (throw_in_jac) throw MyError("jac boom");
    const std::size_t n = k_.size();
    for (std::size_t i = 0; i < n; ++i) J[i + i * n] = -k_[i];
  }
  const std::vector<double>& k() const { return k_; }

  long rhs_calls = 0;
  long prec_setups = 0;
  long throw_in_rhs_after = -1;
  bool throw_in_psolve = false;
  bool throw_in_jac = false;
  double nan_once_after = -1.0;
  bool nan_returned = false;
  bool nan_always = false;

 private:
  std::vector<double> k_, pinv_;
  bool prec_, jac_;
};

// y' = −y², y(0) = 1 → y = 1/(1 + t).
class Riccati : public OdeProblem {
 public:
  std::size_t size() const override { return 1; }
  void rhs(double, const double* y, double* ydot) override { ydot[0] = -y[0] * y[0]; }
};

// Robertson's stiff chemical kinetics; y1 + y2 + y3 is an exact linear invariant.
class Robertson : public OdeProblem {
 public:
  explicit Robertson(bool jac) : jac_(jac) {}
  std::size_t size() const override { return 3; }
  void rhs(double, const double* y, double* f) override {
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
  }
  bool hasDenseJacobian() const override { return jac_; }
  void denseJacobian(double, const double* y, double* J) override {
    auto at = [J](int i, int j) -> double& { return J[i + 3 * j]; };
    at(0, 0) = -0.04;
    at(0, 1) = 1e4 * y[2];
    at(0, 2) = 1e4 * y[1];
    at(2, 1) = 6e7 * y[1];
    at(1, 0) = 0.04;
    at(1, 1) = -1e4 * y[2] - 6e7 * y[1];
    at(1, 2) = -1e4 * y[1];
  }

 private:
  bool jac_;
};

void expectDecayExact(const LinearDecay& p, const std::vector<double>& y, double t) {
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double exact = std::exp(-p.k()[i] * t);
    EXPECT_NEAR(y[i], exact, 1e-6 * exact + 1e-10) << "k = " << p.k()[i];
  }
}

CvodeStats runDecay(LinearDecay& p, CvodeOptions opt, LS expected) {
  std::vector<double> y(p.size(), 1.0);
  CvodeIntegrator cv(p, 0.0, y, opt);
  EXPECT_EQ(cv.linearSolver(), expected);
  EXPECT_EQ(cv.advance(1.0, y), 0);
  EXPECT_EQ(cv.time(), 1.0);
  expectDecayExact(p, y, 1.0);
  return cv.stats();
}

}  // namespace

// ---------------------------------------------------------------- helpers / context ----

TEST(SundialsCheck, NamesCallAndFlag) {
  EXPECT_NO_THROW(sundials::check(0, "CVode"));
  EXPECT_NO_THROW(sundials::check(1, "CVode"));  // CV_TSTOP_RETURN is not a failure
  try {
    sundials::check(-1, "CVode");
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_TRUE(contains(e.what(), "CVode")) << e.what();
    EXPECT_TRUE(contains(e.what(), "CV_TOO_MUCH_WORK")) << e.what();
  }
  try {
    sundials::check(-5, "KINSol", sundials::Module::Auto, "details here");
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_TRUE(contains(e.what(), "KIN_LINESEARCH_NONCONV")) << e.what();
    EXPECT_TRUE(contains(e.what(), "details here")) << e.what();
  }
  EXPECT_EQ(sundials::moduleOf("CVodeSetLinearSolver"), sundials::Module::CvodeLs);
  EXPECT_EQ(sundials::moduleOf("CVodeGetNumLinSolvSetups"), sundials::Module::Cvode);
  EXPECT_EQ(sundials::moduleOf("KINSetPreconditioner"), sundials::Module::KinsolLs);
  EXPECT_EQ(sundials::moduleOf("SUNLinSol_SPGMR"), sundials::Module::Generic);
  EXPECT_EQ(sundials::flagName(-3, sundials::Module::CvodeLs), "CVLS_ILL_INPUT");
  // Codes that SUNDIALS 6.4's own name functions miss or misspell.
  EXPECT_EQ(sundials::flagName(-14, sundials::Module::Kinsol), "KIN_FIRST_SYSFUNC_ERR");
  EXPECT_EQ(sundials::flagName(-14, sundials::Module::Cvode), "CV_NLS_SETUP_FAIL");
  EXPECT_EQ(sundials::flagName(-15, sundials::Module::Cvode), "CV_CONSTR_FAIL");
  EXPECT_THROW(sundials::checkNotNull(nullptr, "CVodeCreate"), NumericalError);
}

TEST(SundialsContext, CreateMoveFree) {
  SundialsContext a;
  EXPECT_NE(a.get(), nullptr);
  auto* raw = a.get();
  SundialsContext b(std::move(a));
  EXPECT_EQ(b.get(), raw);
  EXPECT_EQ(a.get(), nullptr);  // NOLINT(bugprone-use-after-move): documented state
  SundialsContext c;
  c = std::move(b);
  EXPECT_EQ(c.get(), raw);
}

// ---------------------------------------------------------------- CVODE ----

TEST(Cvode, LinearDecayStiffDenseAnalyticJacobian) {
  LinearDecay p(logspace(1.0, 1e6, 7));
  CvodeOptions opt;
  opt.linear_solver = LS::Dense;
  const CvodeStats s = runDecay(p, opt, LS::Dense);
  EXPECT_GT(s.jacobian_evals, 0);
  EXPECT_EQ(s.linear_iterations, 0);
  EXPECT_LT(s.steps, 2000);
}

TEST(Cvode, LinearDecayStiffDenseDifferenceQuotients) {
  LinearDecay p(logspace(1.0, 1e6, 7), false, false);
  CvodeOptions opt;
  opt.linear_solver = LS::Dense;
  std::vector<double> y(p.size(), 1.0);
  CvodeIntegrator cv(p, 0.0, y, opt);
  EXPECT_FALSE(cv.usesProblemJacobian());
  cv.advance(1.0, y);
  expectDecayExact(p, y, 1.0);
  const CvodeStats s = cv.stats();
  // DQ Jacobian columns cost n rhs evaluations each, and they are counted.
  EXPECT_GE(s.rhs_evals, s.jacobian_evals * 7);
  EXPECT_EQ(s.rhs_evals, p.rhs_calls);
}

TEST(Cvode, LinearDecayGmresExactPreconditionerFewIterations) {
  LinearDecay p(logspace(1.0, 1e6, 50));
  CvodeOptions opt;
  opt.linear_solver = LS::Gmres;
  const CvodeStats with = runDecay(p, opt, LS::Gmres);
  EXPECT_GT(with.prec_evals, 0);
  EXPECT_GT(with.prec_solves, 0);
  EXPECT_EQ(with.prec_evals, p.prec_setups);
  // P = I − γ'J with γ' within CVODE's 30 % of the current γ: ~1 Krylov iteration per Newton
  EXPECT_LE(with.linear_iterations, 2 * with.nonlinear_iterations);

  LinearDecay q(logspace(1.0, 1e6, 50), false);
  const CvodeStats without = runDecay(q, opt, LS::Gmres);
  EXPECT_EQ(without.prec_evals, 0);
  EXPECT_GT(without.linear_iterations, with.linear_iterations);
}

TEST(Cvode, AutoPicksDenseOrGmresBySize) {
  LinearDecay p(logspace(1.0, 1e6, 7));
  CvodeOptions opt;  // Auto, dense_max = 400
  runDecay(p, opt, LS::Dense);
  opt.dense_max = 5;
  LinearDecay q(logspace(1.0, 1e6, 7));
  const CvodeStats s = runDecay(q, opt, LS::Gmres);
  EXPECT_GT(s.linear_iterations, 0);
}

TEST(Cvode, VectorAtolAndStepOptions) {
  LinearDecay p(logspace(1.0, 1e3, 4));
  CvodeOptions opt;
  opt.atol_vector = {1e-12, 1e-12, 1e-13, 1e-13};
  opt.max_order = 3;
  opt.initial_step = 1e-6;
  opt.max_step = 0.05;
  std::vector<double> y(p.size(), 1.0);
  CvodeIntegrator cv(p, 0.0, y, opt);
  cv.advance(1.0, y);
  expectDecayExact(p, y, 1.0);
  const CvodeStats s = cv.stats();
  EXPECT_LE(s.last_order, 3);
  EXPECT_LE(s.last_step, 0.05 * (1 + 1e-12));
  EXPECT_GE(s.steps, 20);
}

TEST(Cvode, NonlinearRiccatiMatchesExact) {
  for (LS ls : {LS::Dense, LS::Gmres}) {
    Riccati p;
    CvodeOptions opt;
    opt.linear_solver = ls;
    std::vector<double> y{1.0};
    CvodeIntegrator cv(p, 0.0, y, opt);
    for (double t : {0.5, 1.0, 2.0, 5.0, 10.0, 100.0}) {
      cv.advance(t, y);
      EXPECT_NEAR(y[0], 1.0 / (1.0 + t), 1e-6 / (1.0 + t)) << "t = " << t;
    }
  }
}

TEST(Cvode, RobertsonConservesMassAndMatchesReference) {
  for (bool jac : {true, false}) {
    Robertson p(jac);
    std::vector<double> y{1.0, 0.0, 0.0};
    CvodeIntegrator cv(p, 0.0, y);
    EXPECT_EQ(cv.usesProblemJacobian(), jac);
    cv.advance(40.0, y);
    EXPECT_NEAR(y[0], 0.7158270687, 1e-6);
    EXPECT_NEAR(y[1], 9.185534764e-6, 1e-4 * 9.185534764e-6);
    EXPECT_NEAR(y[2], 0.2841637457, 1e-6);
    for (double t = 400.0; t <= 4e6; t *= 10.0) {
      cv.advance(t, y);
      EXPECT_NEAR(y[0] + y[1] + y[2], 1.0, 1e-8) << "t = " << t;
      for (double v : y) EXPECT_GT(v, -1e-10) << "t = " << t;
    }
  }
}

TEST(Cvode, StepMonitoringIsMonotoneAndReachesLimit) {
  LinearDecay p({1.0});
  std::vector<double> y{1.0};
  CvodeIntegrator cv(p, 0.0, y);
  double t = 0.0, tprev = 0.0;
  long calls = 0;
  bool reached = false;
  while (!reached) {
    reached = cv.step(2.0, t, y);
    ++calls;
    EXPECT_GT(t, tprev);
    EXPECT_LE(t, 2.0);
    tprev = t;
    ASSERT_LT(calls, 10000);
  }
  EXPECT_EQ(t, 2.0);
  EXPECT_EQ(cv.time(), 2.0);
  EXPECT_NEAR(y[0], std::exp(-2.0), 1e-6 * std::exp(-2.0));
  EXPECT_EQ(cv.stats().steps, calls);
  EXPECT_TRUE(cv.step(2.0, t, y));  // already there: no step
  EXPECT_EQ(cv.stats().steps, calls);
  EXPECT_THROW(cv.step(1.0, t, y), InputError);
}

TEST(Cvode, StepSteadyStateDetectionByCaller) {
  LinearDecay p({1.0, 3.0});
  std::vector<double> y{1.0, 1.0}, dydt(2);
  CvodeIntegrator cv(p, 0.0, y);
  double t = 0.0;
  double norm = 1.0;
  while (norm > 1e-6) {
    ASSERT_FALSE(cv.step(1e3, t, y)) << "steady state not detected";
    p.rhs(t, y.data(), dydt.data());
    norm = std::max(std::abs(dydt[0]), std::abs(dydt[1]));
  }
  // |dy/dt| = e^{−t} for the slowest mode: 1e-6 first at t = ln 1e6 ≈ 13.8
  EXPECT_GT(t, 13.0);
  EXPECT_LT(t, 16.0);
}

TEST(Cvode, StepThenAdvanceIgnoresStaleStopTime) {
  LinearDecay p({1.0});
  std::vector<double> y{1.0};
  CvodeIntegrator cv(p, 0.0, y);
  double t = 0.0;
  ASSERT_FALSE(cv.step(0.3, t, y));  // first internal step is tiny: 0.3 not reached
  EXPECT_EQ(cv.advance(1.0, y) >= 0, true);
  EXPECT_EQ(cv.time(), 1.0);
  EXPECT_NEAR(y[0], std::exp(-1.0), 1e-6 * std::exp(-1.0));
  cv.advance(1.2, y);  // CV_NORMAL may leave the internal time beyond 1.2
  while (!cv.step(1.25, t, y)) {
  }
  EXPECT_EQ(t, 1.25);
  EXPECT_NEAR(y[0], std::exp(-1.25), 1e-6 * std::exp(-1.25));
  cv.advance(3.0, y);
  EXPECT_NEAR(y[0], std::exp(-3.0), 1e-6 * std::exp(-3.0));
}

TEST(Cvode, ReinitRestartsAndResetsStats) {
  LinearDecay p({2.0});
  std::vector<double> y{1.0};
  CvodeIntegrator cv(p, 0.0, y);
  cv.advance(1.0, y);
  const long steps1 = cv.stats().steps;
  std::vector<double> y0{3.0};
  cv.reinit(5.0, y0);
  EXPECT_EQ(cv.time(), 5.0);
  EXPECT_EQ(cv.stats().steps, 0);
  cv.advance(6.0, y);
  EXPECT_NEAR(y[0], 3.0 * std::exp(-2.0), 1e-6 * 3.0 * std::exp(-2.0));
  EXPECT_NEAR(static_cast<double>(cv.stats().steps), static_cast<double>(steps1),
              0.5 * static_cast<double>(steps1));
}

TEST(Cvode, MovedIntegratorKeepsWorkingAndContextCanBeShared) {
  auto ctx = std::make_shared<SundialsContext>();
  LinearDecay p({1.0});
  std::vector<double> y{1.0};
  CvodeIntegrator a(p, 0.0, y, {}, ctx);
  a.advance(0.5, y);
  CvodeIntegrator b(std::move(a));
  b.advance(1.0, y);
  EXPECT_NEAR(y[0], std::exp(-1.0), 1e-6);
  CvodeIntegrator c(p, 0.0, std::vector<double>{2.0}, {}, ctx);
  c = std::move(b);
  EXPECT_EQ(c.time(), 1.0);
}

TEST(Cvode, ExceptionInRhsPropagatesWithOriginalType) {
  LinearDecay p({1.0, 10.0});
  p.throw_in_rhs_after = 20;
  std::vector<double> y{1.0, 1.0};
  CvodeIntegrator cv(p, 0.0, y);
  EXPECT_THROW(cv.advance(10.0, y), MyError);
  // The integrator is still usable after reinit.
  p.throw_in_rhs_after = -1;
  cv.reinit(0.0, std::vector<double>{1.0, 1.0});
  cv.advance(1.0, y);
  expectDecayExact(p, y, 1.0);
}

TEST(Cvode, ExceptionInPreconditionerAndJacobianPropagates) {
  {
    LinearDecay p({1.0, 1e4});
    p.throw_in_psolve = true;
    CvodeOptions opt;
    opt.linear_solver = LS::Gmres;
    std::vector<double> y{1.0, 1.0};
    CvodeIntegrator cv(p, 0.0, y, opt);
    EXPECT_THROW(cv.advance(1.0, y), MyError);
  }
  {
    LinearDecay p({1.0, 1e4});
    p.throw_in_jac = true;
    CvodeOptions opt;
    opt.linear_solver = LS::Dense;
    std::vector<double> y{1.0, 1.0};
    CvodeIntegrator cv(p, 0.0, y, opt);
    EXPECT_THROW(cv.advance(1.0, y), MyError);
  }
}

TEST(Cvode, NonFiniteRhsIsRecoverable) {
  LinearDecay p({1.0, 50.0});
  p.nan_once_after = 0.5;
  std::vector<double> y{1.0, 1.0};
  CvodeIntegrator cv(p, 0.0, y);
  cv.advance(1.0, y);
  EXPECT_TRUE(p.nan_returned);
  expectDecayExact(p, y, 1.0);
}

TEST(Cvode, NonFiniteRhsAtStartThrowsNumericalError) {
  LinearDecay p({1.0});
  p.nan_always = true;
  std::vector<double> y{1.0};
  CvodeIntegrator cv(p, 0.0, y);
  try {
    cv.advance(1.0, y);
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    EXPECT_TRUE(contains(e.what(), "CV_FIRST_RHSFUNC_ERR")) << e.what();
  }
}

TEST(Cvode, TooMuchWorkThrowsNumericalErrorNamingFlag) {
  LinearDecay p({1.0, 100.0});
  CvodeOptions opt;
  opt.max_steps = 5;
  std::vector<double> y{1.0, 1.0};
  CvodeIntegrator cv(p, 0.0, y, opt);
  try {
    cv.advance(1000.0, y);
    FAIL() << "no throw";
  } catch (const NumericalError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(contains(m, "CVode")) << m;
    EXPECT_TRUE(contains(m, "CV_TOO_MUCH_WORK")) << m;
  }
  EXPECT_GT(cv.time(), 0.0);  // stays at the last successful step
  EXPECT_LT(cv.time(), 1000.0);
}

TEST(Cvode, InvalidOptionsThrowParameterError) {
  LinearDecay p({1.0, 2.0});
  std::vector<double> y{1.0, 1.0};
  CvodeOptions opt;
  opt.rtol = -1.0;
  EXPECT_THROW(CvodeIntegrator(p, 0.0, y, opt), ParameterError);
  opt = {};
  opt.atol_vector = {1e-10};
  EXPECT_THROW(CvodeIntegrator(p, 0.0, y, opt), ParameterError);
  opt = {};
  opt.max_order = 6;
  EXPECT_THROW(CvodeIntegrator(p, 0.0, y, opt), ParameterError);
  EXPECT_THROW(CvodeIntegrator(p, 0.0, std::vector<double>{1.0}), ParameterError);
}

// ---------------------------------------------------------------- KINSOL ----

namespace {

// F_i = x_i² − c_i with c_i = 1 + 0.37 i; Jacobian diag(2x) (dense and preconditioner).
class SqrtSystem : public NonlinearProblem {
 public:
  explicit SqrtSystem(std::size_t n, bool prec = true, bool jac = true, double shift = 0.0)
      : c_(n), d_(n, 1.0), prec_(prec), jac_(jac) {
    for (std::size_t i = 0; i < n; ++i) c_[i] = 1.0 + 0.37 * static_cast<double>(i) + shift;
  }
  std::size_t size() const override { return c_.size(); }
  void residual(const double* x, double* F) override {
    if (throw_in_residual) throw MyError("residual boom");
    for (std::size_t i = 0; i < c_.size(); ++i) F[i] = x[i] * x[i] - c_[i];
    if (nan_residual) F[0] = std::numeric_limits<double>::quiet_NaN();
  }
  bool hasPreconditioner() const override { return prec_; }
  void precSetup(const double* x) override {
    for (std::size_t i = 0; i < c_.size(); ++i) d_[i] = 2.0 * x[i];
  }
  void precSolve(const double* r, double* z) override {
    if (throw_in_psolve) throw MyError("psolve boom");
    for (std::size_t i = 0; i < c_.size(); ++i) z[i] = r[i] / d_[i];
  }
  bool hasDenseJacobian() const override { return jac_; }
  void denseJacobian(const double* x, double* J) override {
    const std::size_t n = c_.size();
    for (std::size_t i = 0; i < n; ++i) J[i + i * n] = 2.0 * x[i];
  }
  const std::vector<double>& c() const { return c_; }

  bool throw_in_residual = false;
  bool throw_in_psolve = false;
  bool nan_residual = false;

 private:
  std::vector<double> c_, d_;
  bool prec_, jac_;
};

struct KinCase {
  KLS ls;
  bool prec;
  bool jac;
};

}  // namespace

TEST(Kinsol, SqrtComponentwiseDenseAndKrylov) {
  for (KinCase kc : {KinCase{KLS::Dense, false, true}, KinCase{KLS::Dense, false, false},
                     KinCase{KLS::Gmres, true, false}, KinCase{KLS::Gmres, false, false}}) {
    SqrtSystem p(50, kc.prec, kc.jac);
    KinsolOptions opt;
    opt.linear_solver = kc.ls;
    opt.fnormtol = 1e-13;
    KinsolSolver kin(p, opt);
    EXPECT_EQ(kin.linearSolver(), kc.ls);
    EXPECT_EQ(kin.usesPreconditioner(), kc.prec);
    EXPECT_EQ(kin.usesProblemJacobian(), kc.jac);
    std::vector<double> x(50, 1.0);
    const KinsolResult r = kin.solve(x);
    SCOPED_TRACE("ls " + std::to_string(static_cast<int>(kc.ls)) + " prec " +
                 std::to_string(kc.prec) + " jac " + std::to_string(kc.jac));
    EXPECT_TRUE(r.converged) << r.flag_name << " " << r.message;
    EXPECT_EQ(r.flag_name, "KIN_SUCCESS");
    EXPECT_GT(r.iterations, 0);
    EXPECT_LT(r.iterations, 100);
    EXPECT_GE(r.residual_evals, r.iterations);
    EXPECT_LT(r.fnorm, 1e-12);
    for (std::size_t i = 0; i < x.size(); ++i) {
      EXPECT_NEAR(x[i], std::sqrt(p.c()[i]), 1e-12) << "i = " << i;
    }
    if (kc.ls == KLS::Gmres) {
      EXPECT_GT(r.linear_iterations, 0);
      if (kc.prec) {
        EXPECT_GT(r.prec_solves, 0);
        EXPECT_GT(r.prec_evals, 0);
      }
    } else {
      EXPECT_EQ(r.linear_iterations, 0);
      EXPECT_GT(r.jacobian_evals, 0);
    }
  }
}

TEST(Kinsol, ExactNewtonConvergesQuadratically) {
  SqrtSystem p(50);
  KinsolOptions opt;
  opt.linear_solver = KLS::Dense;
  opt.max_setup_calls = 1;
  opt.fnormtol = 1e-13;
  KinsolSolver kin(p, opt);
  std::vector<double> x(50, 1.0);
  const KinsolResult r = kin.solve(x);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.iterations, 10);  // Newton from 1 to √19.13: quadratic after a few steps
}

TEST(Kinsol, InitialGuessAlreadySolution) {
  SqrtSystem p(5);
  KinsolSolver kin(p);
  std::vector<double> x(5);
  for (std::size_t i = 0; i < 5; ++i) x[i] = std::sqrt(p.c()[i]);
  const KinsolResult r = kin.solve(x);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.flag_name, "KIN_INITIAL_GUESS_OK");
  EXPECT_EQ(r.iterations, 0);
}

TEST(Kinsol, NoRealRootReportsNonConvergenceWithoutThrowing) {
  // F = x² + 1: Newton (with line search) cannot converge.
  for (KLS ls : {KLS::Dense, KLS::Gmres}) {
    SqrtSystem p(8, true, true, -100.0);  // c_i = −99 + 0.37 i < 0
    KinsolOptions opt;
    opt.linear_solver = ls;
    KinsolSolver kin(p, opt);
    std::vector<double> x(8, 1.0);
    KinsolResult r;
    EXPECT_NO_THROW(r = kin.solve(x));
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.flag, 0);
    EXPECT_EQ(r.flag_name.rfind("KIN_", 0), 0u) << r.flag_name;
    EXPECT_GT(r.fnorm, 1.0);
  }
}

TEST(Kinsol, NonFiniteInitialResidualReported) {
  SqrtSystem p(4);
  p.nan_residual = true;
  KinsolSolver kin(p);
  std::vector<double> x(4, 1.0);
  const KinsolResult r = kin.solve(x);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.flag_name, "KIN_FIRST_SYSFUNC_ERR");
}

TEST(Kinsol, ExceptionsInCallbacksPropagateWithOriginalType) {
  {
    SqrtSystem p(10);
    p.throw_in_residual = true;
    KinsolSolver kin(p);
    std::vector<double> x(10, 1.0);
    EXPECT_THROW(kin.solve(x), MyError);
    p.throw_in_residual = false;  // usable afterwards
    const KinsolResult r = kin.solve(x);
    EXPECT_TRUE(r.converged);
  }
  {
    SqrtSystem p(10);
    p.throw_in_psolve = true;
    KinsolOptions opt;
    opt.linear_solver = KLS::Gmres;
    KinsolSolver kin(p, opt);
    std::vector<double> x(10, 1.0);
    EXPECT_THROW(kin.solve(x), MyError);
  }
}

TEST(Kinsol, ScalingConstraintsAndValidation) {
  SqrtSystem p(6);
  KinsolOptions opt;
  opt.u_scale.assign(6, 2.0);
  opt.f_scale.assign(6, 0.5);
  opt.constraints.assign(6, 2.0);  // x > 0
  opt.fnormtol = 1e-13;
  KinsolSolver kin(p, opt);
  std::vector<double> x(6, 0.1);
  const KinsolResult r = kin.solve(x);
  EXPECT_TRUE(r.converged) << r.flag_name;
  for (std::size_t i = 0; i < 6; ++i) EXPECT_NEAR(x[i], std::sqrt(p.c()[i]), 1e-12);

  KinsolOptions bad;
  bad.u_scale.assign(5, 1.0);
  EXPECT_THROW(KinsolSolver(p, bad), ParameterError);
  bad = {};
  bad.f_scale.assign(6, 0.0);
  EXPECT_THROW(KinsolSolver(p, bad), ParameterError);
  bad = {};
  bad.constraints.assign(6, 3.0);
  EXPECT_THROW(KinsolSolver(p, bad), ParameterError);
  std::vector<double> wrong(5, 1.0);
  EXPECT_THROW(kin.solve(wrong), ParameterError);
}
