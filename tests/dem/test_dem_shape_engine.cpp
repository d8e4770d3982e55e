// The `granlc dem` protocol with non-spherical grains (docs/dem-shapes.md):
//   * a short sheared run of spheroids (α = 3, constant normal stress): S2 and φ within
//     stated bounds, no Newton failures, bitwise deterministic for a seed and thread count
//     (two 1-thread runs equal, two 2-thread runs equal, compared 300 steps into the shear);
//   * checkpoint/resume of that run in the shear stage (with the warm starts saved) is
//     bitwise equal to the uninterrupted run;
//   * the OVITO dump carries the shape (diameters 2a, 2a, 2c) and the quaternion.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dem/io/Checkpoint.hpp"
#include "dem/DemSimulation.hpp"
#include "dem/io/LammpsDumpWriter.hpp"

using namespace granlc::dem;
namespace fs = std::filesystem;

namespace {

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("granlc-dem-shape-" + std::to_string(::getpid()) + "-" + name)).string();
}

// N = 350 is about the smallest α = 3 system whose dense box is two neighbour cutoffs wide
// in x and z (NeighborList: one image per pair; the box aspect is 1 : 2√2 : 1).
DemConfig shearConfig() {
  DemConfig c;
  c.shape = "spheroid";
  c.alpha = 3.0;
  c.grains = 350;
  c.polydispersity = 0.0;
  c.skin = 0.2;
  c.mode = "stress";
  c.mu = 0.5;
  c.restitution = 0.1;
  c.inertial_number = 0.1;
  c.strain_end = 0.4;
  c.strain_stats = 0.2;
  c.snapshots = 10;
  c.sample_strain = 0.05;
  c.compress_tol = 0.05;
  c.phi_insert = 0.5;  // of the bounding spheres (docs/dem-shapes.md)
  c.barostat_gain = 0.5;  // a fast compression (test time)
  c.barostat_max_rate = 0.5;
  return c;
}

bool bitwiseEqual(const Particles& a, const Particles& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.x[i] != b.x[i] || a.v[i] != b.v[i] || a.omega[i] != b.omega[i] || a.q[i].coeffs() != b.q[i].coeffs())
      return false;
  return true;
}

double lastColumn(const DemSimulation& s, const char* name) {
  return s.timeSeries().columns().at(name).back();
}

}  // namespace

// One test for the regression, the determinism and the resume (test time: the compression
// dominates, so it is run as few times as possible): run A to 300 steps into the shear
// stage (state P1), then to the end (the regression); run B to the same step must equal P1
// bitwise, B's checkpoint there resumed to the end must equal A bitwise (warm starts saved);
// two 2-thread runs to the same step must equal each other bitwise.
TEST(ShapeProtocol, ShearedSpheroidsRegressionDeterminismResume) {
  omp_set_num_threads(1);
  const DemConfig cfg = shearConfig();
  auto toShear = [](DemSimulation& s) {
    while (s.stage() != DemStage::Shear) s.advance();
    for (int k = 0; k < 300; ++k) s.advance();
  };
  DemSimulation a(cfg);
  toShear(a);
  const Particles p1 = a.engine().particles();
  const std::int64_t step1 = a.steps();
  const double phi1 = a.packingFraction();
  a.run({});
  const double S2 = lastColumn(a, "S2"), phi = a.packingFraction(), pyy = lastColumn(a, "Pyy");
  const double failures = lastColumn(a, "newton_failures");
  std::printf("alpha 3, N 350, I 0.1, mu 0.5, strain 0.4: %ld steps, phi %.4f, S2 %.4f, eta %.2f deg, Pyy %.3f, "
              "coordination %.3f, max overlap %.2e, newton failures %.0f\n",
              static_cast<long>(a.steps()), phi, S2, lastColumn(a, "eta_deg"), pyy, lastColumn(a, "coordination"),
              lastColumn(a, "max_overlap"), failures);
  // Bounds: a dense frictional α = 3 packing under P = 1 (paper: φ ≈ 0.6 at μp = 0.5);
  // random initial orientations (S2 ≈ 0) ordering only partly within γ = 0.4.
  EXPECT_GT(phi, 0.50);
  EXPECT_LT(phi, 0.70);
  EXPECT_GE(S2, 0.0);
  EXPECT_LT(S2, 0.6);
  EXPECT_NEAR(pyy, 1.0, 0.5);
  EXPECT_LT(lastColumn(a, "max_overlap"), 0.02);  // κ = 2150: δ/d ~ 1e-3
  EXPECT_EQ(failures, 0.0);

  DemSimulation b(cfg);
  toShear(b);
  EXPECT_EQ(b.steps(), step1);
  EXPECT_TRUE(bitwiseEqual(b.engine().particles(), p1)) << "1-thread runs differ";
  const std::string path = tempPath("resume.h5");
  b.writeCheckpoint(path);
  const CheckpointData ck = Checkpoint::read(path);
  std::size_t warm = 0, inactive = 0;
  for (const auto& e : ck.contacts) {
    warm += e.warm.valid ? 1u : 0u;
    inactive += e.active ? 0u : 1u;
  }
  DemSimulation resumed(cfg, ck);
  resumed.run({});
  std::printf("checkpoint at step %ld: %zu entries, %zu warm starts (%zu without contact); resumed to step %ld\n",
              static_cast<long>(step1), ck.contacts.size(), warm, inactive, static_cast<long>(resumed.steps()));
  EXPECT_GT(warm, 100u);
  EXPECT_EQ(resumed.steps(), a.steps());
  EXPECT_TRUE(bitwiseEqual(resumed.engine().particles(), a.engine().particles()));
  EXPECT_EQ(resumed.timeSeries().columns().at("S2"), a.timeSeries().columns().at("S2"));
  fs::remove(path);

  omp_set_num_threads(2);
  DemSimulation c(cfg);
  toShear(c);
  DemSimulation d(cfg);
  toShear(d);
  omp_set_num_threads(1);
  EXPECT_TRUE(bitwiseEqual(c.engine().particles(), d.engine().particles())) << "2-thread runs differ";
  std::printf("2 threads at step %ld: phi %.4f (1 thread: %.4f)\n", static_cast<long>(c.steps()), c.packingFraction(),
              phi1);
  EXPECT_NEAR(c.packingFraction(), phi1, 0.02);
}

TEST(ShapeProtocol, DumpHasShapeAndOrientation) {
  omp_set_num_threads(1);
  DemConfig cfg = shearConfig();
  cfg.shear_steps = 5;
  cfg.snapshots = 0;
  cfg.compress_time_max = 1.0;
  cfg.dump = tempPath("dump.txt");
  cfg.dump_every = 1000000;
  DemSimulation sim(cfg);  // writes the initial frame
  std::ifstream in(cfg.dump);
  std::string line;
  int row = -1;
  std::size_t checked = 0;
  const Particles& p = sim.engine().particles();
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      EXPECT_NE(line.find("quatw quati quatj quatk shapex shapey shapez"), std::string::npos);
      row = 0;
      continue;
    }
    if (row < 0) continue;
    std::istringstream ss(line);
    std::uint64_t id;
    int type;
    double x, y, z, qw, qx, qy, qz, sx, sy, sz;
    ss >> id >> type >> x >> y >> z >> qw >> qx >> qy >> qz >> sx >> sy >> sz;
    const std::size_t i = id - 1;  // ids 1..N in index order (no sorting)
    EXPECT_NEAR(sx, 2.0 * p.shape[i].a(), 1e-8);
    EXPECT_NEAR(sz, 2.0 * p.shape[i].c(), 1e-8);
    EXPECT_NEAR(sz / sx, 3.0, 1e-8);
    const Quat q(qw, qx, qy, qz);
    EXPECT_LT((q * Vec3::UnitZ() - p.axis(i)).norm(), 1e-8);
    ++checked;
  }
  EXPECT_EQ(checked, p.size());
  fs::remove(cfg.dump);
}
