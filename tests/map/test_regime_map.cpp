// The regime map (map/RegimeMap.hpp) on the shipped spheroid table:
//   * grid axes parse as documented and refuse empty, reversed and malformed ranges;
//   * every map point equals a stand-alone solve at the same parameters, L and branch
//     (S2 to 1e-8), so continuation changes the cost, not the answer;
//   * Π is the paper's (the table's grains' ω̃), recomputed here by hand from the point's
//     D̃_r, U2 and S2eq, and Π_axis uses the model's axis rotation;
//   * continuation across the isotropic–nematic coexistence window of a near-equilibrium
//     model (a synthetic table: tiny drive, φ rising with μp through the window) finds both
//     branches: the upward sweep stays paranematic, the downward one nematic, only where the
//     Maier–Saupe / Parsons–Lee theory has both states stable (the drive, a weak ordering
//     field, ends the paranematic branch at a fold before U2 = 5: the window is narrower);
//   * a map stopped after its first row, written and read back as a partial file, resumes
//     without solving the finished row again and ends equal to an uninterrupted map.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

#include "calibration/CalibrationTable.hpp"
#include "core/Error.hpp"
#include "io/H5Output.hpp"
#include "map/MapAxis.hpp"
#include "map/MapFile.hpp"
#include "map/RegimeMap.hpp"
#include "solver/equilibrium/EquilibriumSolver.hpp"
#include "solver/model/ExcludedVolumeKernel.hpp"
#include "solver/SmoluchowskiSolver.hpp"

using namespace granlc::map;
namespace fs = std::filesystem;

namespace {

const std::string kTable = std::string(GRANLC_SOURCE_DIR) + "/data/calibration-spheroids.h5";

MapConfig smallGrid() {
  MapConfig c;
  c.calibration = kTable;
  c.alpha = "2,3";
  c.mu = "0.01,0.3,3";
  return c;
}

RegimeMap makeMap(const MapConfig& c) { return RegimeMap(c, granlc::calibration::CalibrationTable::read(kTable)); }

TEST(MapAxis, RangesListsAndTheirErrors) {
  const auto lin = parseAxis("1:3:5", Spacing::Linear, "alpha");
  ASSERT_EQ(lin.size(), 5u);
  EXPECT_DOUBLE_EQ(lin[1], 1.5);
  EXPECT_DOUBLE_EQ(lin.back(), 3.0);
  const auto lg = parseAxis("0.001:100:6", Spacing::Logarithmic, "mu");
  ASSERT_EQ(lg.size(), 6u);
  EXPECT_NEAR(lg[1], 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(lg.back(), 100.0);
  EXPECT_EQ(parseAxis("0,0.1,10", Spacing::Logarithmic, "mu").size(), 3u);
  for (const char* bad : {"", "3:1:5", "1:1:5", "1:3:0", "1:3:2.5", "1:3", "a:3:4", "1,1,2", "2,1", "1,,2", "1:3:1e12",
                          "1:3:3000000000", "1:3:10001"}) {
    try {
      parseAxis(bad, Spacing::Linear, "alpha");
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const granlc::ParameterError& e) {
      EXPECT_EQ(e.name(), "alpha") << bad;
    }
  }
  EXPECT_THROW(parseAxis("0:1:4", Spacing::Logarithmic, "mu"), granlc::ParameterError);
}

TEST(RegimeMap, RefusesAGridOutsideTheTableAndAnotherShape) {
  MapConfig c = smallGrid();
  c.alpha = "2:5:4";
  try {
    makeMap(c);
    ADD_FAILURE() << "alpha outside the table accepted";
  } catch (const granlc::ParameterError& e) {
    EXPECT_EQ(e.name(), "alpha");
  }
  c = smallGrid();
  c.mu = "0.01:200:3";
  EXPECT_THROW(makeMap(c), granlc::ParameterError);
  c = smallGrid();
  c.shape = "rod";
  try {
    makeMap(c);
    ADD_FAILURE() << "a spheroid table accepted for rods";
  } catch (const granlc::ParameterError& e) {
    EXPECT_EQ(e.name(), "shape");
  }
}

TEST(RegimeMap, PointsEqualStandAloneSolvesAndPiIsThePapers) {
  const RegimeMap map = makeMap(smallGrid());
  std::vector<char> done;
  std::vector<MapPoint> pts;
  ASSERT_TRUE(map.run(done, pts, {}, {}));
  const auto& table = map.table();
  for (const MapPoint& p : pts) {
    SCOPED_TRACE("alpha " + std::to_string(p.alpha) + " mu " + std::to_string(p.mu));
    ASSERT_EQ(p.up.status, "steady");
    ASSERT_TRUE(p.down.solved);
    // The stand-alone solve: the same closures at the point's L, started on its branch.
    granlc::solver::SolveConfig c = map.pointConfig(p.alpha, p.mu);
    c.L = p.up.L;
    c.initial_angle = p.up.eta_deg;
    const auto r = granlc::solver::SmoluchowskiSolver(c).solve();
    EXPECT_NEAR(r.observables.order.S2, p.up.S2, 1e-8);
    EXPECT_NEAR(r.observables.order.eta_deg, p.up.eta_deg, 1e-6);
    // Π by hand: the grains' ω̃ of the two-state law at (α, μp), the model's D̃_r, U2, S2eq.
    const double w = table.grainRotationAt(p.alpha, p.mu);
    EXPECT_DOUBLE_EQ(p.omega_grains, w);
    if (p.up.S2eq > 1e-8) {
      EXPECT_NEAR(p.up.Pi, std::abs(w) / (2.0 * p.up.dr * p.up.U2 * p.up.S2eq), 1e-12 * p.up.Pi);
      EXPECT_NEAR(p.up.Pi_axis, std::abs(p.up.omega_axis) / (2.0 * p.up.dr * p.up.U2 * p.up.S2eq), 1e-12);
    } else {
      EXPECT_TRUE(std::isnan(p.up.Pi));
    }
    EXPECT_GE(p.up.sqrt_jsd, 0.0);
    EXPECT_LE(p.up.sqrt_jsd, 1.0);
  }
  // The grains' rotation exceeds the axis rotation in the gearing regime (log rolling).
  EXPECT_GT(pts.back().omega_grains, pts.back().up.omega_axis);
}

// One aspect ratio (α = 3), a drive ω_z/γ̇ = 10⁻³ sin 2ϑ much slower than diffusion
// (D̃_r ≈ 0.05, tube model C_D = 1, ν = 1), φ from 0.50 (μp → 0) to 0.58 (μp → ∞) through
// the switch S = μp/(μp + 1): the steric strength U2 crosses the coexistence window
// (U2 ≈ 4.5–5, φ ≈ 0.525–0.545 at α = 3) near μp ≈ 1.
granlc::calibration::CalibrationTable bistableTable() {
  granlc::calibration::CalibrationTable t;
  t.shape = "spheroid";
  granlc::calibration::AspectRatioCalibration e;
  e.alpha = 3.0;
  e.muT.value = 1.0;
  e.k.value = 1.0;
  e.omega0.value = e.omegaInf.value = 1e-3;
  for (const auto& n : granlc::calibration::CalibrationTable::coefficientNames()) e.low[n] = e.high[n] = {};
  e.low["s2"].value = e.high["s2"].value = 1e-3;
  e.low["cd"].value = e.high["cd"].value = 1.0;
  e.low["nu"].value = e.high["nu"].value = 1.0;
  t.entries = {e};
  t.phiTable = {{3.0, 1e-4, 0.50, 0.0}, {3.0, 1e4, 0.58, 0.0}};
  return t;
}

TEST(RegimeMap, ContinuationAcrossABistableRegionFindsBothBranches) {
  MapConfig c;
  c.calibration = "(synthetic bistable table)";
  c.alpha = "3";
  c.mu = "0.1:10:15";
  const RegimeMap map(c, bistableTable());
  std::vector<char> done;
  std::vector<MapPoint> pts;
  ASSERT_TRUE(map.run(done, pts, {}, {}));
  int multistable = 0;
  for (const MapPoint& p : pts) {
    const auto U = granlc::solver::ExcludedVolumeKernel(granlc::solver::KernelKind::SpheroidBernePechukas, 3.0, 8)
                       .stericStrengths(p.phi);
    const auto branches = granlc::solver::EquilibriumSolver::solve(U);
    int stable = 0;
    for (const auto& b : branches) stable += b.stable ? 1 : 0;
    std::printf("[ bistable ] mu %.3f phi %.4f U2 %.3f: up S2 %.4f eta %.2f, down S2 %.4f eta %.2f, %s; "
                "equilibrium: %d stable branch(es)\n",
                p.mu, p.phi, U[2], p.up.S2, p.up.eta_deg, p.down.S2, p.down.eta_deg, p.state.c_str(), stable);
    ASSERT_EQ(p.up.status, "steady");
    ASSERT_EQ(p.down.status, "steady");
    if (p.state == "multistable") {
      ++multistable;
      EXPECT_EQ(stable, 2) << "multistable where the equilibrium theory has one stable state";
      EXPECT_LT(p.up.S2, 0.1);    // the upward sweep is still paranematic (ordered by the drive only)
      EXPECT_GT(p.down.S2, 0.4);  // the downward one still nematic
    } else if (stable == 1) {
      EXPECT_NEAR(p.up.S2, p.down.S2, 1e-6);
    }
  }
  EXPECT_GE(multistable, 2);
}

TEST(RegimeMap, AStoppedMapResumesWithoutRecomputingFinishedRows) {
  MapConfig c = smallGrid();
  c.sweep_down = false;
  const RegimeMap map = makeMap(c);
  std::vector<char> full;
  std::vector<MapPoint> reference;
  ASSERT_TRUE(map.run(full, reference, {}, {}));

  // First run: stop as soon as the first row is finished.
  std::vector<char> done;
  std::vector<MapPoint> pts;
  bool stop = false;
  EXPECT_FALSE(map.run(done, pts, [&](std::size_t) { stop = true; }, [&] { return stop; }));
  ASSERT_EQ(done[0], 1);
  ASSERT_EQ(done[1], 0);
  const fs::path dir = fs::temp_directory_path() / ("granlc-map-resume-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string partial = (dir / "m.h5.partial.h5").string();
  {
    granlc::io::H5Output out(partial, "partial");
    writeMap(out, map, pts, done);
    out.commit();
  }
  PartialMap pm = readPartialMap(partial, map);
  ASSERT_EQ(pm.rowDone, done);
  int rowsSolved = 0;
  ASSERT_TRUE(map.run(pm.rowDone, pm.points, [&](std::size_t row) {
    ++rowsSolved;
    EXPECT_EQ(row, 1u);
  }, {}));
  EXPECT_EQ(rowsSolved, 1);
  for (std::size_t k = 0; k < reference.size(); ++k) {
    EXPECT_DOUBLE_EQ(pm.points[k].up.S2, reference[k].up.S2) << k;
    const double a = pm.points[k].up.Pi_axis, b = reference[k].up.Pi_axis;
    EXPECT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << k << ": " << a << " vs " << b;
    EXPECT_EQ(pm.points[k].state, reference[k].state) << k;
  }
  // A partial file made with other settings (here: without the downward sweep) is refused.
  MapConfig swept = c;
  swept.sweep_down = true;
  EXPECT_THROW(readPartialMap(partial, makeMap(swept)), granlc::InputError);
  // A partial file of another grid is refused, naming the file.
  MapConfig other = c;
  other.mu = "0.01,0.3";
  try {
    readPartialMap(partial, makeMap(other));
    ADD_FAILURE() << "a partial map of another grid was accepted";
  } catch (const granlc::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(partial), std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
