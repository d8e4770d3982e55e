// Calibration fits (calibration/): GSL least squares, the two-state friction model, the tube
// model of D̃_r and the OACF fit, on synthetic data from known parameters (fixed seeds):
// recovery within 3 reported standard errors, 95 % interval coverage over replicates in
// [90 %, 99 %] for every parameter, and the error paths.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "stats/AutocorrelationFit.hpp"
#include "stats/FitResult.hpp"
#include "stats/NonlinearLeastSquares.hpp"
#include "calibration/TubeModelFit.hpp"
#include "calibration/TwoStateFit.hpp"
#include "core/Error.hpp"
#include "solver/model/RotationalDiffusivity.hpp"
#include "solver/model/TwoStateSwitch.hpp"

namespace {

using namespace granlc::calibration;
using namespace granlc::stats;
using granlc::InputError;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- synthetic data --------------------------------------------------------------------

const std::vector<double> kMu{0.0, 0.001, 0.01, 0.1, 0.4, 1.0, 10.0, 100.0};
const std::map<std::string, double> kTwoStateTruth{{"omega_0", 0.05}, {"omega_inf", 0.6}, {"mu_t", 0.3}, {"k", 1.75}};
constexpr double kTwoStateSigma = 0.02;

std::vector<double> twoStateData(std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, kTwoStateSigma);
  std::vector<double> y;
  for (double m : kMu) y.push_back(TwoStateFit::model(m, 0.05, 0.6, 0.3, 1.75) + noise(rng));
  return y;
}

const std::map<std::string, double> kTubeTruth{{"C_D", 2.0}, {"nu", 2.2}};
constexpr double kTubeLogSigma = 0.05;  // 5 % log-normal

std::vector<TubeModelFit::Point> tubeData(std::mt19937& rng, bool withSigma) {
  std::normal_distribution<double> noise(0.0, kTubeLogSigma);
  std::vector<TubeModelFit::Point> pts;
  for (double alpha : {1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0})
    for (double phi : {0.55, 0.6, 0.65}) {
      TubeModelFit::Point p;
      p.alpha = alpha;
      p.phi = phi;
      p.S2 = alpha < 2.5 ? 0.0 : std::min(0.95, 1.0 - 1.5 / alpha + 0.5 * (phi - 0.6));
      p.dr = TubeModelFit::model(alpha, phi, p.S2, 2.0, 2.2) * std::exp(noise(rng));
      if (withSigma) p.sigma = kTubeLogSigma * p.dr;  // σ_log = σ/D̃_r = 5 %
      pts.push_back(p);
    }
  return pts;
}

const std::map<std::string, double> kOacfTruth{
    {"A_inf", 0.8}, {"gamma_r", 2.0}, {"D_r", AutocorrelationFit::diffusivity(0.8, 2.0)}};
constexpr double kOacfSigma = 0.005;

std::vector<double> oacfLags() {
  std::vector<double> x;
  for (int i = 0; i <= 100; ++i) x.push_back(0.1 * i);  // Δγ ∈ [0, 10]
  return x;
}

std::vector<double> oacfData(std::mt19937& rng, const std::vector<double>& lags) {
  std::normal_distribution<double> noise(0.0, kOacfSigma);
  std::vector<double> y;
  for (double x : lags) y.push_back(AutocorrelationFit::model(x, 0.8, 2.0) + noise(rng));
  return y;
}

// ---- checks ----------------------------------------------------------------------------

void expectRecovered(const FitResult& r, const std::map<std::string, double>& truth) {
  EXPECT_TRUE(r.converged);
  for (const auto& [name, t] : truth) {
    const double v = r.value(name), e = r.error(name);
    EXPECT_GT(e, 0.0) << name;
    EXPECT_LT(std::abs(v - t), 3.0 * e) << name << " = " << v << " ± " << e << ", truth " << t;
    std::printf("  recovery %-10s truth %-9.5g fit %-10.5g ± %-9.3g (%+.2f sigma)\n", name.c_str(), t, v, e,
                (v - t) / e);
  }
}

// Coverage of the 95 % intervals over replicates, for every parameter.
template <class Fit>
void expectCoverage(const char* label, int replicates, const std::map<std::string, double>& truth, Fit fitOnce) {
  std::map<std::string, int> hits;
  int notConverged = 0;
  for (int rep = 0; rep < replicates; ++rep) {
    const FitResult r = fitOnce();
    if (!r.converged) ++notConverged;
    for (const auto& [name, t] : truth) {
      const auto [lo, hi] = r.confidenceInterval(name, 0.95);
      if (lo <= t && t <= hi) ++hits[name];
    }
  }
  EXPECT_EQ(notConverged, 0) << label;
  for (const auto& [name, t] : truth) {
    const double cov = static_cast<double>(hits[name]) / replicates;
    std::printf("  coverage %-22s %-10s %.3f (%d replicates)\n", label, name.c_str(), cov, replicates);
    EXPECT_GE(cov, 0.90) << label << " " << name;
    EXPECT_LE(cov, 0.99) << label << " " << name;
  }
}

template <class F>
void expectInputError(F f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << fragment << "')";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(fragment));
  }
}

// ---- generic machinery -----------------------------------------------------------------

TEST(CalibrationNlls, AnalyticAndFiniteDifferenceJacobiansAgree) {
  // y = a e^(−b x) + c, noisy, no σ (errors from residuals).
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(0.25 * i);
    y.push_back(1.5 * std::exp(-0.7 * x.back()) + 0.2 + noise(rng));
  }
  auto model = [](double t, const Eigen::VectorXd& p) { return p(0) * std::exp(-p(1) * t) + p(2); };
  auto grad = [](double t, const Eigen::VectorXd& p, Eigen::Ref<Eigen::VectorXd> d) {
    const double e = std::exp(-p(1) * t);
    d << e, -p(0) * t * e, 1.0;
  };
  Eigen::VectorXd p0(3);
  p0 << 1.0, 1.0, 0.0;
  const FitResult a = NonlinearLeastSquares({"a", "b", "c"}, model, grad).fit(x, y, {}, p0);
  NonlinearLeastSquares::Options central;
  central.centralDifferences = true;
  const FitResult f = NonlinearLeastSquares({"a", "b", "c"}, model, {}, central).fit(x, y, {}, p0);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(f.converged);
  EXPECT_TRUE(a.errorsScaled);
  EXPECT_EQ(a.dof, 37);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_NEAR(a.values(j), f.values(j), 1e-7);
    EXPECT_NEAR(a.errors(j), f.errors(j), 1e-4 * a.errors(j));
  }
  expectRecovered(a, {{"a", 1.5}, {"b", 0.7}, {"c", 0.2}});
  // σ estimated from the residuals ≈ the true 0.01.
  EXPECT_NEAR(std::sqrt(a.reducedChi2()), 0.01, 0.003);
}

TEST(CalibrationNlls, QuantileIsStudentTWhenScaledNormalWhenSigmaKnown) {
  FitResult r;
  r.dof = 4;
  r.errorsScaled = true;
  EXPECT_NEAR(r.intervalQuantile(0.95), 2.7764451, 1e-6);
  r.errorsScaled = false;
  EXPECT_NEAR(r.intervalQuantile(0.95), 1.9599640, 1e-6);
  EXPECT_THROW(r.intervalQuantile(1.5), InputError);
  EXPECT_THROW(r.index("nope"), InputError);
}

TEST(CalibrationNlls, SigmaGivenLeavesCovarianceUnscaled) {
  // Straight line y = 1 + 2x with σ = 0.1: the covariance is (XᵀWX)⁻¹ whatever the χ².
  std::vector<double> x{0, 1, 2, 3, 4}, y{1.05, 2.9, 5.1, 7.0, 8.95}, s(5, 0.1);
  auto model = [](double t, const Eigen::VectorXd& p) { return p(0) + p(1) * t; };
  const FitResult r = NonlinearLeastSquares({"a", "b"}, model).fit(x, y, s, Eigen::Vector2d(0, 0));
  // (XᵀX)⁻¹ σ² for x = 0..4: var(b) = σ²/Σ(x − x̄)² = 0.01/10.
  EXPECT_NEAR(r.error("b"), std::sqrt(0.001), 1e-6);
  EXPECT_FALSE(r.errorsScaled);
  EXPECT_GT(r.chi2, 0.0);
}

TEST(CalibrationNlls, ExactDataAndIterationLimit) {
  // Noise-free data, started at the solution: GSL reports no progress, which is convergence.
  std::vector<double> x{0, 1, 2, 3, 4}, y{1, 3, 5, 7, 9};
  auto model = [](double t, const Eigen::VectorXd& p) { return p(0) + p(1) * t; };
  const FitResult r = NonlinearLeastSquares({"a", "b"}, model).fit(x, y, {}, Eigen::Vector2d(1, 2));
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(r.value("b"), 2.0, 1e-12);
  // A nonlinear fit stopped after one iteration far from the minimum is not converged.
  std::vector<double> ye;
  for (double t : x) ye.push_back(std::exp(-0.5 * t));
  auto expo = [](double t, const Eigen::VectorXd& p) { return p(0) * std::exp(-p(1) * t); };
  NonlinearLeastSquares::Options one;
  one.maxIterations = 1;
  const FitResult s = NonlinearLeastSquares({"a", "b"}, expo, {}, one).fit(x, ye, {}, Eigen::Vector2d(5, 3));
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.iterations, 1);
}

TEST(CalibrationNlls, BadInputThrows) {
  auto model = [](double t, const Eigen::VectorXd& p) { return p(0) + p(1) * t; };
  const NonlinearLeastSquares line({"a", "b"}, model);
  const Eigen::Vector2d p0(0, 0);
  expectInputError([&] { line.fit({0, 1}, {0, 1}, {}, p0); }, "too few points");
  expectInputError([&] { line.fit({0, 1, 2}, {0, kNaN, 1}, {}, p0); }, "y[1] is not finite");
  expectInputError([&] { line.fit({0, 1, 2}, {0, 1}, {}, p0); }, "different lengths");
  expectInputError([&] { line.fit({0, 1, 2}, {0, 1, 2}, {0.1, 0.0, 0.1}, p0); }, "sigma[1] must be > 0");
  expectInputError([&] { line.fit({0, 1, 2}, {0, 1, 2}, {0.1, -1.0, 0.1}, p0); }, "sigma[1]");
}

// ---- two-state ---------------------------------------------------------------------

TEST(CalibrationTwoState, ModelMatchesSolverSwitch) {
  const granlc::solver::TwoStateSwitch sw{0.3, 1.75};
  for (double m : kMu) EXPECT_NEAR(TwoStateFit::model(m, 0.05, 0.6, 0.3, 1.75), sw.interpolate(0.05, 0.6, m), 1e-14);
  EXPECT_EQ(TwoStateFit::weight(0.0, 0.3, 1.75), 0.0);
  EXPECT_NEAR(TwoStateFit::weight(1e300, 0.3, 1.75), 1.0, 1e-15);
}

TEST(CalibrationTwoState, RecoversPaperParameters) {
  std::mt19937 rng(20240601);
  const std::vector<double> y = twoStateData(rng);
  std::printf("two-state, sigma = 0.02 given:\n");
  const FitResult r = TwoStateFit::fit(kMu, y, std::vector<double>(kMu.size(), kTwoStateSigma));
  EXPECT_EQ(r.dof, 4);
  EXPECT_FALSE(r.errorsScaled);
  expectRecovered(r, kTwoStateTruth);
  std::printf("two-state, no sigma (errors from residuals):\n");
  expectRecovered(TwoStateFit::fit(kMu, y), kTwoStateTruth);
}

TEST(CalibrationTwoState, ConfidenceIntervalCoverage) {
  std::mt19937 rng(11);
  const std::vector<double> s(kMu.size(), kTwoStateSigma);
  expectCoverage("two-state sigma given", 2000, kTwoStateTruth, [&] { return TwoStateFit::fit(kMu, twoStateData(rng), s); });
  expectCoverage("two-state no sigma", 2000, kTwoStateTruth, [&] { return TwoStateFit::fit(kMu, twoStateData(rng)); });
}

TEST(CalibrationTwoState, BadInputThrows) {
  const std::vector<double> y{0.05, 0.05, 0.06, 0.12, 0.37, 0.5, 0.6, 0.6};
  expectInputError([&] { TwoStateFit::fit({0, 0.1, 1, 10}, {0.05, 0.1, 0.5, 0.6}); }, "too few friction values");
  // Five points but only four distinct μp.
  expectInputError([&] { TwoStateFit::fit({0, 0.1, 1, 10, 10}, {0.05, 0.1, 0.5, 0.6, 0.6}); }, "4 distinct mu_p");
  auto yNaN = y;
  yNaN[3] = kNaN;
  expectInputError([&] { TwoStateFit::fit(kMu, yNaN); }, "omega[3] is not finite");
  auto muNeg = kMu;
  muNeg[2] = -0.01;
  expectInputError([&] { TwoStateFit::fit(muNeg, y); }, "mu_p[2] must be >= 0");
  auto muInf = kMu;
  muInf[7] = std::numeric_limits<double>::infinity();
  expectInputError([&] { TwoStateFit::fit(muInf, y); }, "mu_p[7] is not finite");
  expectInputError([&] { TwoStateFit::fit(kMu, y, std::vector<double>(8, 0.0)); }, "sigma[0] must be > 0");
  expectInputError([&] { TwoStateFit::fit(kMu, {0.1, 0.2}); }, "different lengths");
}

// ---- tube model --------------------------------------------------------------------

TEST(CalibrationTube, ModelMatchesSolverDiffusivity) {
  for (double alpha : {1.5, 3.0, 7.0})
    for (double S2 : {0.0, 0.5, 0.9}) {
      const auto d = granlc::solver::RotationalDiffusivity::tube(2.0, 2.2, alpha, 0.6);
      EXPECT_NEAR(TubeModelFit::model(alpha, 0.6, S2, 2.0, 2.2), d.value(S2), 1e-12 * d.value(S2));
    }
}

TEST(CalibrationTube, RecoversParameters) {
  std::mt19937 rng(5);
  std::printf("tube model, 5%% sigma given:\n");
  const FitResult r = TubeModelFit::fit(tubeData(rng, true));
  EXPECT_EQ(r.dof, 19);
  expectRecovered(r, kTubeTruth);
  std::printf("tube model, no sigma:\n");
  expectRecovered(TubeModelFit::fit(tubeData(rng, false)), kTubeTruth);
}

TEST(CalibrationTube, ConfidenceIntervalCoverage) {
  std::mt19937 rng(13);
  expectCoverage("tube sigma given", 2000, kTubeTruth, [&] { return TubeModelFit::fit(tubeData(rng, true)); });
  expectCoverage("tube no sigma", 2000, kTubeTruth, [&] { return TubeModelFit::fit(tubeData(rng, false)); });
}

TEST(CalibrationTube, BadInputThrows) {
  std::mt19937 rng(1);
  auto pts = tubeData(rng, false);
  expectInputError([&] { TubeModelFit::fit({pts[0], pts[1]}); }, "too few points");
  auto bad = pts;
  bad[4].S2 = kNaN;
  expectInputError([&] { TubeModelFit::fit(bad); }, "point 4: S2");
  bad = pts;
  bad[2].dr = -1.0;
  expectInputError([&] { TubeModelFit::fit(bad); }, "point 2: D_r");
  bad = pts;
  bad[1].phi = 1.2;
  expectInputError([&] { TubeModelFit::fit(bad); }, "point 1: phi");
  bad = pts;
  bad[3].sigma = 0.01;
  expectInputError([&] { TubeModelFit::fit(bad); }, "for all points or for none");
  bad = {pts[0], pts[0], pts[0]};
  expectInputError([&] { TubeModelFit::fit(bad); }, "same crowding");
}

// ---- OACF --------------------------------------------------------------------------

TEST(CalibrationOacf, RecoversParameters) {
  std::mt19937 rng(3);
  const auto lags = oacfLags();
  const auto c = oacfData(rng, lags);
  std::printf("OACF, sigma = 0.005 given:\n");
  const FitResult r = AutocorrelationFit::fit(lags, c, std::vector<double>(lags.size(), kOacfSigma));
  EXPECT_EQ(r.dof, 99);
  expectRecovered(r, kOacfTruth);
  EXPECT_NEAR(r.value("D_r"), AutocorrelationFit::diffusivity(r.value("A_inf"), r.value("gamma_r")), 1e-15);
  std::printf("OACF, no sigma:\n");
  expectRecovered(AutocorrelationFit::fit(lags, c), kOacfTruth);
}

TEST(CalibrationOacf, ConfidenceIntervalCoverage) {
  std::mt19937 rng(17);
  const auto lags = oacfLags();
  const std::vector<double> s(lags.size(), kOacfSigma);
  expectCoverage("OACF sigma given", 2000, kOacfTruth, [&] { return AutocorrelationFit::fit(lags, oacfData(rng, lags), s); });
  expectCoverage("OACF no sigma", 2000, kOacfTruth, [&] { return AutocorrelationFit::fit(lags, oacfData(rng, lags)); });
}

TEST(CalibrationOacf, DiffusivityErrorIsDeltaMethod) {
  std::mt19937 rng(3);
  const auto lags = oacfLags();
  const FitResult r = AutocorrelationFit::fit(lags, oacfData(rng, lags));
  const double a = r.value("A_inf"), g = r.value("gamma_r");
  const Eigen::Vector2d grad(-1.0 / (4 * g), -(1 - a) / (4 * g * g));
  const Eigen::Matrix2d c2 = r.covariance.topLeftCorner(2, 2);
  EXPECT_NEAR(r.error("D_r"), std::sqrt(grad.dot(c2 * grad)), 1e-12);
}

TEST(CalibrationOacf, BadInputThrows) {
  expectInputError([] { AutocorrelationFit::fit({0, 1, 2}, {1, 0.9, 0.85}); }, "too few points");
  expectInputError([] { AutocorrelationFit::fit({0, 1, 2, 3}, {1, kNaN, 0.85, 0.82}); }, "C[1] is not finite");
  expectInputError([] { AutocorrelationFit::fit({0, -1, 2, 3}, {1, 0.9, 0.85, 0.82}); }, "lag[1] must be >= 0");
  expectInputError([] { AutocorrelationFit::fit({0, 1, 2, 3}, {1, 0.9, 0.85, 0.82}, {0.01, 0.01, 0.0, 0.01}); },
                   "sigma[2] must be > 0");
}

}  // namespace
