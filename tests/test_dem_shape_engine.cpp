// The `granlc dem` protocol with non-spherical grains (docs/dem-shapes.md):
//   * a short sheared run of spheroids (α = 3, constant normal stress): S2 and φ within
//     stated bounds, no Newton failures, bitwise deterministic for a seed and thread count
//     (two 1-thread runs equal, two 2-thread runs equal);
//   * checkpoint/resume of a spheroid run (with the warm starts saved) is bitwise equal to
//     the uninterrupted run;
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

#include "dem/Checkpoint.hpp"
#include "dem/DemSimulation.hpp"
#include "dem/LammpsDumpWriter.hpp"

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

TEST(ShapeProtocol, ShearedSpheroidsRegressionAndDeterminism) {
  omp_set_num_threads(1);
  DemSimulation a(shearConfig());
  a.run({});
  DemSimulation b(shearConfig());
  b.run({});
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
  EXPECT_TRUE(bitwiseEqual(a.engine().particles(), b.engine().particles())) << "1-thread runs differ";

  omp_set_num_threads(2);
  DemSimulation c(shearConfig());
  c.run({});
  DemSimulation d(shearConfig());
  d.run({});
  omp_set_num_threads(1);
  EXPECT_TRUE(bitwiseEqual(c.engine().particles(), d.engine().particles())) << "2-thread runs differ";
  std::printf("2 threads: phi %.4f, S2 %.4f (1 thread: %.4f, %.4f)\n", c.packingFraction(), lastColumn(c, "S2"), phi,
              S2);
  EXPECT_NEAR(c.packingFraction(), phi, 0.02);
}

TEST(ShapeProtocol, SpheroidCheckpointResumeIsBitwise) {
  omp_set_num_threads(1);
  DemConfig cfg = shearConfig();
  cfg.grains = 350;
  cfg.strain_end = 0.15;
  cfg.strain_stats = 0.05;
  DemSimulation full(cfg);
  full.run({});

  DemSimulation first(cfg);
  // stop in the shear stage
  while (first.stage() != DemStage::Shear) first.advance();
  for (int s = 0; s < 300; ++s) first.advance();
  const std::string path = tempPath("resume.h5");
  first.writeCheckpoint(path);
  const CheckpointData ck = Checkpoint::read(path);
  std::size_t warm = 0, inactive = 0;
  for (const auto& e : ck.contacts) {
    warm += e.warm.valid ? 1u : 0u;
    inactive += e.active ? 0u : 1u;
  }
  DemSimulation resumed(cfg, ck);
  resumed.run({});
  std::printf("checkpoint at step %ld: %zu entries, %zu warm starts (%zu without contact); resumed to step %ld\n",
              static_cast<long>(first.steps()), ck.contacts.size(), warm, inactive, static_cast<long>(resumed.steps()));
  EXPECT_GT(warm, 100u);
  EXPECT_EQ(resumed.steps(), full.steps());
  EXPECT_TRUE(bitwiseEqual(resumed.engine().particles(), full.engine().particles()));
  EXPECT_EQ(resumed.timeSeries().columns().at("S2"), full.timeSeries().columns().at("S2"));
  fs::remove(path);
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
