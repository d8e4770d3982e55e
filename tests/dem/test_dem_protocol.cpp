// Tests of the `granlc dem` protocol (dem/DemSimulation and its parts; docs/model.md §3):
//   * grains: diameters in [1 − δ, 1 + δ] × nominal with number-mean exactly 1, masses and
//     inertia of spheres; insertion: random + push-off leaves no overlap, sequential insertion
//     works at φ = 0.3 and refuses φ = 0.5 with a ParameterError naming phi-insert;
//   * constant normal stress: in steady shear the time-averaged P_yy is within
//     max(1 %, 3 block-averaged standard errors) of P, the measured inertial number
//     I = γ̇ d √(ρ/⟨P_yy⟩) within max(2 %, 3 standard errors) of the target, and the mean
//     velocity profile is linear (R² > 0.99);
//   * constant volume: the compression ends exactly at φ and the box stays fixed;
//   * resume after an interruption (in the compression and in the shear stage) equals the
//     uninterrupted run bit for bit, and periodic checkpoints do not perturb the trajectory.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>

#include "core/Error.hpp"
#include "dem/io/Checkpoint.hpp"
#include "dem/DemSimulation.hpp"
#include "dem/setup/GrainGenerator.hpp"
#include "dem/setup/Insertion.hpp"
#include "dem/integrate/StressBarostat.hpp"
#include "stats/BlockAverage.hpp"

using namespace granlc::dem;
namespace fs = std::filesystem;

namespace {

const int kOneThread = (omp_set_num_threads(1), 1);

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("granlc-dem-protocol-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace

TEST(GrainGenerator, PolydisperseSpheresWithUnitMeanDiameter) {
  std::mt19937_64 rng(5);
  const Particles p = GrainGenerator(5000, 0.2).generate(rng);
  double sum = 0.0, lo = 1e9, hi = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double d = 2.0 * p.radius[i];
    sum += d;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
    EXPECT_NEAR(p.mass[i], M_PI / 6.0 * d * d * d, 1e-14);
    EXPECT_NEAR(p.inertia[i].x(), 0.4 * p.mass[i] * p.radius[i] * p.radius[i], 1e-15);
    EXPECT_EQ(p.id[i], i + 1);
    EXPECT_NEAR(p.q[i].norm(), 1.0, 1e-14);
  }
  std::printf("5000 grains: mean diameter %.15f, range [%.4f, %.4f], max/min %.4f (1.2/0.8 = 1.5)\n", sum / 5000.0,
              lo, hi, hi / lo);
  EXPECT_NEAR(sum / 5000.0, 1.0, 1e-13);
  EXPECT_LE(hi / lo, 1.5 + 1e-12);
  EXPECT_GT(hi / lo, 1.48);
}

TEST(Insertion, RandomWithPushOffAndSequential) {
  std::mt19937_64 rng(9);
  Particles p = GrainGenerator(800, 0.2).generate(rng);
  const LeesEdwardsBox box(Insertion::boxForPackingFraction(p, 0.4), 0.0);
  EXPECT_NEAR(GrainGenerator::solidVolume(p) / box.volume(), 0.4, 1e-12);
  EXPECT_NEAR(box.lengths().y() / box.lengths().x(), 2.0 * std::sqrt(2.0), 1e-12);
  Insertion::random(p, box, rng);
  const Insertion::RelaxResult r = Insertion::relaxOverlaps(p, box);
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[j] - p.x[i];
      box.minimumImage(d);
      worst = std::max(worst, p.radius[i] + p.radius[j] - d.norm());
    }
  std::printf("random insertion at phi 0.4: push-off converged in %zu iterations, largest overlap %.3g\n",
              r.iterations, worst);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(worst, 1e-4);

  Particles s = GrainGenerator(800, 0.2).generate(rng);
  const LeesEdwardsBox box3(Insertion::boxForPackingFraction(s, 0.3), 0.0);
  EXPECT_NO_THROW(Insertion::sequential(s, box3, rng));
  Particles t = GrainGenerator(800, 0.2).generate(rng);
  const LeesEdwardsBox box5(Insertion::boxForPackingFraction(t, 0.5), 0.0);
  try {
    Insertion::sequential(t, box5, rng, 2000);
    ADD_FAILURE() << "sequential insertion at phi 0.5 must be refused";
  } catch (const granlc::ParameterError& e) {
    std::printf("phi 0.5: %s\n", e.what());
    EXPECT_EQ(e.name(), "phi-insert");
  }
}

namespace {

struct ShearResult {
  std::vector<double> pyy, inertial;
  std::vector<double> profileY, profileV;
  double shearRate = 0, slope = 0, r2 = 0;
};

// One reduced constant-stress run, shared by the tests below.
const ShearResult& constantStressRun() {
  static const ShearResult result = [] {
    DemConfig c;
    c.grains = 400;
    c.strain_end = 6.0;
    c.strain_stats = 2.0;
    c.snapshots = 20;
    DemSimulation sim(c);
    ShearResult r;
    r.shearRate = sim.shearRate();
    const int bins = 10;
    std::vector<double> sumV(bins, 0.0), count(bins, 0.0);
    std::int64_t shearSteps = 0;
    while (!sim.finished()) {
      sim.advance();
      if (sim.stage() != DemStage::Shear || sim.strain() < 1.0) continue;
      if (++shearSteps % 50 != 0) continue;
      const Particles& p = sim.engine().particles();
      const double Ly = sim.engine().box().lengths().y();
      for (std::size_t i = 0; i < p.size(); ++i) {
        const int b = std::min(bins - 1, static_cast<int>(p.x[i].y() / Ly * bins));
        sumV[static_cast<std::size_t>(b)] += p.v[i].x();
        count[static_cast<std::size_t>(b)] += 1.0;
      }
    }
    const double Ly = sim.engine().box().lengths().y();
    for (int b = 0; b < bins; ++b) {
      r.profileY.push_back((b + 0.5) / bins * Ly);
      r.profileV.push_back(sumV[static_cast<std::size_t>(b)] / count[static_cast<std::size_t>(b)]);
    }
    // Least-squares line and R².
    const double n = bins;
    const double my = std::accumulate(r.profileY.begin(), r.profileY.end(), 0.0) / n;
    const double mv = std::accumulate(r.profileV.begin(), r.profileV.end(), 0.0) / n;
    double sxy = 0, sxx = 0, syy = 0;
    for (int b = 0; b < bins; ++b) {
      const double dy = r.profileY[static_cast<std::size_t>(b)] - my, dv = r.profileV[static_cast<std::size_t>(b)] - mv;
      sxy += dy * dv;
      sxx += dy * dy;
      syy += dv * dv;
    }
    r.slope = sxy / sxx;
    r.r2 = sxy * sxy / (sxx * syy);
    const TimeSeries& ts = sim.timeSeries();
    for (std::size_t k = 0; k < ts.size(); ++k) {
      if (ts["stage"][k] != 2.0 || ts["strain"][k] < c.strain_stats) continue;
      r.pyy.push_back(ts["Pyy"][k]);
      r.inertial.push_back(sim.shearRate() * sim.diameter() * std::sqrt(1.0 / ts["Pyy"][k]));
    }
    return r;
  }();
  return result;
}

}  // namespace

TEST(ConstantStress, TimeAveragedNormalStressAndInertialNumber) {
  const ShearResult& r = constantStressRun();
  const auto p = granlc::stats::BlockAverage::compute(r.pyy);
  // The measured inertial number of the run, from the time-averaged normal stress:
  // I = γ̇ d √(ρ/⟨P_yy⟩), error by propagation, δI = (I/2) δP/P. (The mean of the per-sample
  // γ̇ d √(ρ/P_yy) is biased upward by ≈ (3/8) var(P_yy)/P² — printed for comparison.)
  const double I = r.shearRate * std::sqrt(1.0 / p.mean);
  const double Ierr = 0.5 * I * p.error / p.mean;
  const auto Is = granlc::stats::BlockAverage::compute(r.inertial);
  std::printf("steady shear (strain 2-6, %zu samples): <P_yy> = %.4f +- %.4f (target 1; blocking %s), "
              "I = %.5f +- %.5f (target 0.1); mean of per-sample I %.5f +- %.5f\n",
              r.pyy.size(), p.mean, p.error, p.converged ? "converged" : "not converged", I, Ierr, Is.mean, Is.error);
  EXPECT_LE(std::abs(p.mean - 1.0), std::max(0.01, 3.0 * p.error));
  EXPECT_LE(std::abs(I - 0.1), std::max(0.002, 3.0 * Ierr));
  EXPECT_LT(p.error, 0.05);  // the window must be long enough to make the test meaningful
}

TEST(ConstantStress, LinearVelocityProfile) {
  const ShearResult& r = constantStressRun();
  for (std::size_t b = 0; b < r.profileY.size(); ++b) std::printf("  y %.3f  <v_x> %+.5f\n", r.profileY[b], r.profileV[b]);
  std::printf("velocity profile: slope %.5f (shear rate %.5f), R^2 = %.6f\n", r.slope, r.shearRate, r.r2);
  EXPECT_GT(r.r2, 0.99);
  EXPECT_NEAR(r.slope / r.shearRate, 1.0, 0.15);
}

TEST(ConstantVolume, CompressesExactlyToPhiAndKeepsTheBox) {
  DemConfig c;
  c.grains = 200;
  c.mode = "volume";
  c.phi = 0.55;
  c.compress_rate = 0.1;
  c.strain_end = 0.2;
  c.strain_stats = 0.1;
  c.snapshots = 5;
  DemSimulation sim(c);
  while (sim.stage() != DemStage::Shear) sim.advance();
  const Vec3 L = sim.engine().box().lengths();
  std::printf("volume mode: phi after compression %.15f (target 0.55)\n", sim.packingFraction());
  EXPECT_NEAR(sim.packingFraction(), 0.55, 1e-12);
  sim.run(DemRunControl{});
  EXPECT_EQ(sim.engine().box().lengths(), L);
  EXPECT_EQ(sim.snapshots().frames(), 5u);
}

namespace {

DemConfig resumeConfig() {
  DemConfig c;
  c.grains = 200;
  c.strain_end = 0.4;
  c.strain_stats = 0.2;
  c.snapshots = 10;
  c.compress_tol = 0.05;
  return c;
}

void expectSameState(const DemSimulation& a, const DemSimulation& b) {
  ASSERT_EQ(a.steps(), b.steps());
  const Particles& p = a.engine().particles();
  const Particles& q = b.engine().particles();
  std::size_t differ = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] != q.x[i] || p.v[i] != q.v[i] || p.omega[i] != q.omega[i] || p.q[i].coeffs() != q.q[i].coeffs()) ++differ;
    worst = std::max(worst, (p.x[i] - q.x[i]).norm());
  }
  std::printf("  %zu of %zu grains differ, largest position difference %.3g\n", differ, p.size(), worst);
  EXPECT_EQ(differ, 0u);
  EXPECT_EQ(a.engine().box().lengths(), b.engine().box().lengths());
  EXPECT_EQ(a.engine().box().offset(), b.engine().box().offset());
  for (std::size_t c = 0; c < TimeSeries::kColumns; ++c) EXPECT_EQ(a.timeSeries().at(c), b.timeSeries().at(c)) << TimeSeries::names()[c];
  EXPECT_EQ(a.snapshots().strain, b.snapshots().strain);
  EXPECT_EQ(a.snapshots().orientation, b.snapshots().orientation);
  EXPECT_EQ(a.snapshots().omega, b.snapshots().omega);
}

}  // namespace

TEST(Resume, InterruptedRunEqualsTheUninterruptedOne) {
  const DemConfig c = resumeConfig();
  DemSimulation full(c);
  full.run(DemRunControl{});
  const std::int64_t K = full.steps();
  std::int64_t compressSteps = 0;
  for (std::size_t k = 0; k < full.timeSeries().size(); ++k)
    if (full.timeSeries()["stage"][k] == 1.0) compressSteps = static_cast<std::int64_t>(full.timeSeries()["time"][k] / full.dt() + 0.5);
  std::printf("uninterrupted: %lld steps (compression ~%lld), %zu snapshots, %zu contacts at the end\n",
              static_cast<long long>(K), static_cast<long long>(compressSteps), full.snapshots().frames(),
              full.engine().forces().statistics().contacts);
  ASSERT_GT(K - compressSteps, 2000);

  // Stop at K/2 (compression) and 1000 steps before the end (shear, statistics window),
  // each time through a checkpoint file, then finish.
  const std::string path = tempPath("resume.h5");
  DemRunControl stop1;
  stop1.checkpointPath = path;
  stop1.stopAfterSteps = K / 2;
  DemSimulation first(c);
  ASSERT_EQ(first.run(stop1), DemSimulation::Outcome::Stopped);
  EXPECT_EQ(first.steps(), K / 2);
  DemSimulation second(c, Checkpoint::read(path));
  DemRunControl stop2;
  stop2.checkpointPath = path;
  stop2.stopAfterSteps = K - 1000 - K / 2;
  ASSERT_EQ(second.run(stop2), DemSimulation::Outcome::Stopped);
  EXPECT_EQ(second.stage(), DemStage::Shear);
  EXPECT_GT(second.snapshots().frames(), 0u);
  DemSimulation third(c, Checkpoint::read(path));
  ASSERT_EQ(third.run(DemRunControl{}), DemSimulation::Outcome::Finished);
  std::printf("resumed twice (at step %lld and %lld):\n", static_cast<long long>(K / 2),
              static_cast<long long>(K - 1000));
  expectSameState(full, third);
  fs::remove(path);

  // A different configuration is refused.
  DemSimulation again(c);
  DemRunControl stop3;
  stop3.checkpointPath = path;
  stop3.stopAfterSteps = 10;
  again.run(stop3);
  DemConfig other = c;
  other.mu = 0.3;
  EXPECT_THROW(DemSimulation(other, Checkpoint::read(path)), granlc::InputError);
  DemConfig control = c;
  control.checkpoint_interval = 5;  // a run-control key may differ
  EXPECT_NO_THROW(DemSimulation(control, Checkpoint::read(path)));
  fs::remove(path);
}

TEST(Resume, PeriodicCheckpointsDoNotPerturbTheTrajectory) {
  const DemConfig c = resumeConfig();
  DemSimulation plain(c);
  plain.run(DemRunControl{});
  const std::string path = tempPath("periodic.h5");
  DemRunControl periodic;
  periodic.checkpointPath = path;
  periodic.checkpointInterval = 0.2;  // wall seconds
  DemSimulation checked(c);
  checked.run(periodic);
  EXPECT_TRUE(fs::exists(path));
  std::printf("with periodic checkpoints:\n");
  expectSameState(plain, checked);
  fs::remove(path);
}

TEST(StressBarostat, ExpandsAboveTheTargetAndIsRateLimited) {
  const StressBarostat b(1.0, 0.02, 0.05);
  EXPECT_DOUBLE_EQ(b.rate(1.0), 0.0);
  EXPECT_DOUBLE_EQ(b.rate(1.5), 0.02 * 0.5);   // P > P0: the box grows
  EXPECT_DOUBLE_EQ(b.rate(0.5), -0.02 * 0.5);  // P < P0: it shrinks
  EXPECT_DOUBLE_EQ(b.rate(100.0), 0.05);       // clamped
  EXPECT_DOUBLE_EQ(b.rate(-100.0), -0.05);
  EXPECT_DOUBLE_EQ(b.scale(1.5, 0.1), 1.0 + 0.001);
  EXPECT_THROW(StressBarostat(0.0, 0.02, 0.05), granlc::ParameterError);
  EXPECT_THROW(StressBarostat(1.0, -1.0, 0.05), granlc::ParameterError);
}
