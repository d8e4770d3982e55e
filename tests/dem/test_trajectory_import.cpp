// The trajectory readers and the import (dem/io/LammpsDumpReader, MercuryDataReader,
// TrajectoryImporter; docs/import.md) on files written here with known content: the axis,
// the strain and ω/γ̇ are computed independently in the test (explicit rotation matrices,
// the tilt history written by the test) and compared with what the import makes of them.
#include <gtest/gtest.h>

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "core/Error.hpp"
#include "dem/Vec3.hpp"
#include "dem/io/LammpsDumpReader.hpp"
#include "dem/io/MercuryDataReader.hpp"
#include "dem/io/TrajectoryImporter.hpp"

namespace fs = std::filesystem;
using namespace granlc::dem;

namespace {

fs::path tempFile(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("granlc_import_{}", ::getpid());
  fs::create_directories(dir);
  return dir / name;
}

void writeText(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

void writeGzip(const fs::path& p, const std::string& s) {
  gzFile f = gzopen(p.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, s.data(), static_cast<unsigned>(s.size())), static_cast<int>(s.size()));
  gzclose(f);
}

// u = R(q) e_k from the explicit rotation matrix of a unit quaternion (w, x, y, z).
Vec3 axisOf(double w, double x, double y, double z, int k) {
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  return {R[0][k], R[1][k], R[2][k]};
}

struct Grain {
  std::int64_t id;
  double q[4];  // w x y z
  double w[3];  // lab angular velocity
};

std::vector<Grain> randomGrains(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Grain> out;
  for (std::size_t i = 0; i < n; ++i) {
    double q[4] = {g(rng), g(rng), g(rng), g(rng)};
    const double nq = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    Grain gr{static_cast<std::int64_t>(10 + 3 * i), {q[0] / nq, q[1] / nq, q[2] / nq, q[3] / nq}, {g(rng), g(rng), g(rng)}};
    out.push_back(gr);
  }
  return out;
}

// A LAMMPS triclinic frame (LAMMPS's bounding-box bounds) with the given atom rows.
std::string lammpsFrame(std::int64_t step, double time, double Lx, double Ly, double Lz, double xy,
                        const std::string& columns, const std::vector<std::string>& rows) {
  std::string s;
  if (std::isfinite(time)) s += fmt::format("ITEM: TIME\n{:.17g}\n", time);
  s += fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n", step, rows.size());
  s += fmt::format("ITEM: BOX BOUNDS xy xz yz pp pp pp\n{:.17g} {:.17g} {:.17g}\n0 {:.17g} 0\n0 {:.17g} 0\n",
                   std::min(0.0, xy), Lx + std::max(0.0, xy), xy, Ly, Lz);
  s += "ITEM: ATOMS " + columns + "\n";
  for (const auto& r : rows) s += r + "\n";
  return s;
}

std::vector<std::string> spheroidRows(const std::vector<Grain>& gs, double shapeScale = 1.0) {
  std::vector<std::string> rows;
  for (auto it = gs.rbegin(); it != gs.rend(); ++it)  // reverse id order: the import sorts
    rows.push_back(fmt::format("{} 1 0.5 0.5 0.5 {:.17g} {:.17g} {:.17g} {:.17g} {} {} {} {:.17g} {:.17g} {:.17g}", it->id,
                               it->q[0], it->q[1], it->q[2], it->q[3], shapeScale, shapeScale, 3 * shapeScale, it->w[0],
                               it->w[1], it->w[2]));
  return rows;
}

const char* kSpheroidCols = "id type x y z quatw quati quatj quatk shapex shapey shapez omegax omegay omegaz";

// Frames k = 0..n−1 at time 0.1 k, shear rate 0.5 (Δγ = 0.05), Lx 5, Ly 10: the tilt grows
// by 0.5 per frame and is reduced into [−2.5, 2.5) as LAMMPS's flips do.
std::string shearedDump(const std::vector<Grain>& gs, int n, bool withTime = true) {
  std::string s;
  for (int k = 0; k < n; ++k) {
    double xy = std::fmod(0.5 * k, 5.0);
    if (xy >= 2.5) xy -= 5.0;
    s += lammpsFrame(100 * k, withTime ? 0.1 * k : NAN, 5.0, 10.0, 4.0, xy, kSpheroidCols, spheroidRows(gs));
  }
  return s;
}

ImportedRun importText(const std::string& text, ImportConfig cfg, const std::string& name = "d.dump") {
  const fs::path p = tempFile(name);
  writeText(p, text);
  return importTrajectory({p.string()}, cfg);
}

std::string errorOf(const std::string& text, ImportConfig cfg, const std::string& name = "bad.dump") {
  try {
    importText(text, cfg, name);
  } catch (const granlc::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LammpsDumpReader, TriclinicBoundsTimeAndColumns) {
  const std::string text = lammpsFrame(7, 1.25, 5.0, 10.0, 4.0, -1.5, "id type c_q[1] v_x", {"3 1 0.5 2e-3", "1 1 -1 7"});
  const fs::path p = tempFile("one.dump");
  writeText(p, text);
  std::vector<TrajectoryFrame> frames;
  const auto rep = LammpsDumpReader::read(p.string(), [&](TrajectoryFrame&& f) { frames.push_back(std::move(f)); });
  ASSERT_EQ(rep.frames, 1u);
  EXPECT_TRUE(rep.truncated.empty());
  const TrajectoryFrame& f = frames[0];
  EXPECT_EQ(f.step, 7);
  EXPECT_EQ(f.time, 1.25);
  EXPECT_TRUE(f.box.triclinic);
  EXPECT_DOUBLE_EQ(f.box.xy, -1.5);
  EXPECT_DOUBLE_EQ(f.box.lo[0], 0.0);  // bounding box −1.5 .. 5 minus the tilt extent
  EXPECT_DOUBLE_EQ(f.box.hi[0], 5.0);
  EXPECT_DOUBLE_EQ(f.box.length(1), 10.0);
  ASSERT_EQ(f.columns.size(), 4u);
  EXPECT_EQ(f.column("c_q[1]"), 2);
  EXPECT_EQ(f.at(0, 3), 2e-3);
  EXPECT_EQ(f.at(1, 2), -1.0);
  EXPECT_EQ(f.firstAtomLine, 12u);  // after TIME, TIMESTEP, NUMBER OF ATOMS (2 lines each), BOX (4), ATOMS
}

TEST(LammpsDumpReader, GzipReadsTheSameAsPlain) {
  const auto gs = randomGrains(5, 1);
  const std::string text = shearedDump(gs, 4);
  const fs::path gz = tempFile("d.dump.gz");
  writeGzip(gz, text);
  const ImportedRun a = importText(text, ImportConfig{});
  const ImportedRun b = importTrajectory({gz.string()}, ImportConfig{});
  EXPECT_EQ(a.snapshots.orientation, b.snapshots.orientation);
  EXPECT_EQ(a.snapshots.strain, b.snapshots.strain);
}

TEST(LammpsDumpReader, TruncatedLastSnapshotIsLeftOutAndNamed) {
  const auto gs = randomGrains(5, 2);
  std::string text = shearedDump(gs, 3);
  text.resize(text.size() - 30);  // the last row cut in the middle
  const ImportedRun r = importText(text, ImportConfig{}, "cut.dump");
  EXPECT_EQ(r.snapshots.frames(), 2u);
  ASSERT_FALSE(r.warnings.empty());
  const std::string& w = r.warnings.front();
  EXPECT_NE(w.find("cut.dump: the snapshot starting at line"), std::string::npos) << w;
  EXPECT_NE(w.find("imported up to timestep 100"), std::string::npos) << w;
  // a header cut short counts the same
  std::string header = shearedDump(gs, 2) + "ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n";
  EXPECT_EQ(importText(header, ImportConfig{}, "cut2.dump").snapshots.frames(), 2u);
}

TEST(LammpsDumpReader, MalformedRowInsideTheFileIsAnErrorNamingTheLine) {
  const auto gs = randomGrains(5, 3);
  std::string text = shearedDump(gs, 3);
  const auto pos = text.find("10 1 0.5");  // grain 10's row of the first frame (its last row)
  text.replace(pos, 8, "10 1 zz5");
  const std::string e = errorOf(text, ImportConfig{}, "mal.dump");
  EXPECT_NE(e.find("mal.dump:16: atom row has a value that is not a number"), std::string::npos) << e;
}

TEST(TrajectoryImport, AxesStrainThroughBoxFlipsAndOmega) {
  const auto gs = randomGrains(6, 4);
  const ImportedRun r = importText(shearedDump(gs, 30), ImportConfig{});
  ASSERT_EQ(r.snapshots.frames(), 30u);
  EXPECT_EQ(r.strainFrom, "tilt");
  for (std::size_t k = 0; k < 30; ++k) EXPECT_NEAR(r.snapshots.strain[k], 0.05 * static_cast<double>(k), 1e-12);
  EXPECT_NEAR(r.shearRate, 0.5, 1e-12);
  EXPECT_EQ(r.shape, "spheroid");
  EXPECT_NEAR(r.alpha, 3.0, 1e-12);
  EXPECT_EQ(r.longAxis, "z");
  ASSERT_EQ(r.ids.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(r.ids[i], gs[i].id);
    EXPECT_DOUBLE_EQ(r.semiAxes[3 * i], 0.5);  // diameters halved
    EXPECT_DOUBLE_EQ(r.semiAxes[3 * i + 2], 1.5);
    const Vec3 u = axisOf(gs[i].q[0], gs[i].q[1], gs[i].q[2], gs[i].q[3], 2);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(r.snapshots.u(7, i)[c], u[c], 1e-7);
      EXPECT_NEAR(r.snapshots.w(7, i)[c], gs[i].w[c] / 0.5, 1e-6 * std::abs(gs[i].w[c] / 0.5) + 1e-7);
    }
  }
  // each snapshot's S2 = (3/2)(λ_max⟨uu⟩ − 1/3) from the test's axes (frame 7)
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const Grain& g : gs) {
    const Vec3 u = axisOf(g.q[0], g.q[1], g.q[2], g.q[3], 2);
    M += u * u.transpose() / static_cast<double>(gs.size());
  }
  const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().maxCoeff();
  EXPECT_NEAR(r.timeSeries.at("S2")[7], 1.5 * (lmax - 1.0 / 3.0), 1e-6);
  // phi = Σ (4/3) π a² c / V
  const double phi = 6 * 4.0 / 3.0 * M_PI * 0.25 * 1.5 / 200.0;
  EXPECT_NEAR(r.timeSeries.at("phi")[3], phi, 1e-12);
  // the stated shear rate and the time give the same strains
  ImportConfig t;
  t.shear_rate = 0.5;
  const ImportedRun rt = importText(shearedDump(gs, 30), t);
  EXPECT_EQ(rt.strainFrom, "time");
  for (std::size_t k = 0; k < 30; ++k) EXPECT_NEAR(rt.snapshots.strain[k], r.snapshots.strain[k], 1e-12);
}

TEST(TrajectoryImport, FramesMoreThanHalfAFlipApartAreRefused) {
  const auto gs = randomGrains(3, 5);
  std::string s;
  for (int k = 0; k < 3; ++k) s += lammpsFrame(k, 0.1 * k, 5.0, 10.0, 4.0, k == 1 ? -2.0 : 0.0, kSpheroidCols, spheroidRows(gs));
  const std::string e = errorOf(s, ImportConfig{});  // Δxy −2 then +2: the strain goes back
  EXPECT_NE(e.find("the strain does not increase"), std::string::npos) << e;
}

TEST(TrajectoryImport, LiggghtsSuperquadricSemiAxesLongAxisAndBlockiness) {
  const auto gs = randomGrains(4, 6);
  auto dump = [&](double sx, double sz, double n1) {
    std::vector<std::string> rows;
    for (const Grain& g : gs)
      rows.push_back(fmt::format("{} 1 0 0 0 {:.17g} {:.17g} {:.17g} {:.17g} {} 0.5 {} {} 2 0 0 1", g.id, g.q[0], g.q[1],
                                 g.q[2], g.q[3], sx, sz, n1));
    std::string s;
    for (int k = 0; k < 3; ++k)
      s += lammpsFrame(k, 0.1 * k, 5.0, 10.0, 4.0, 0.2 * k,
                       "id type x y z quat1 quat2 quat3 quat4 shapex shapey shapez blockiness1 blockiness2 omegax omegay omegaz",
                       rows);
    return s;
  };
  ImportConfig lig;
  lig.format = "liggghts";
  // long axis along body x, semi-axes as written
  const ImportedRun x = importText(dump(1.5, 0.5, 2.0), lig);
  EXPECT_EQ(x.longAxis, "x");
  EXPECT_EQ(x.shape, "spheroid");
  EXPECT_NEAR(x.alpha, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(x.semiAxes[2], 1.5);
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const Vec3 u = axisOf(gs[i].q[0], gs[i].q[1], gs[i].q[2], gs[i].q[3], 0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(x.snapshots.u(1, i)[c], u[c], 1e-7);
  }
  // along z with blockiness 5: the paper's rod
  const ImportedRun z = importText(dump(0.5, 2.5, 5.0), lig);
  EXPECT_EQ(z.shape, "rod");
  EXPECT_EQ(z.longAxis, "z");
  EXPECT_DOUBLE_EQ(z.n1, 5.0);
  EXPECT_NEAR(z.alpha, 5.0, 1e-12);
  // blockiness refers to body z: a blocky grain long along x is refused
  EXPECT_NE(errorOf(dump(1.5, 0.5, 5.0), lig).find("blockiness1/2 refer to body z"), std::string::npos);
  // LAMMPS's reading of the same columns (diameters, quatw…) finds no quaternion columns
  EXPECT_NE(errorOf(dump(1.5, 0.5, 2.0), ImportConfig{}).find("no orientation columns (quatw quati quatj quatk)"),
            std::string::npos);
}

TEST(TrajectoryImport, ColumnsMapComputeNamesAndTheScalarLastOrder) {
  const auto gs = randomGrains(4, 7);
  std::vector<std::string> rows;
  for (const Grain& g : gs)  // scalar last: c_q[4] = w
    rows.push_back(fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} 1 1 4 0 0 1", g.id, g.q[1], g.q[2], g.q[3], g.q[0]));
  std::string s;
  for (int k = 0; k < 2; ++k)
    s += lammpsFrame(k, 0.1 * k, 5.0, 10.0, 4.0, 0.3 * k,
                     "id type c_q[1] c_q[2] c_q[3] c_q[4] c_s[1] c_s[2] c_s[3] omegax omegay omegaz", rows);
  ImportConfig cfg;
  cfg.columns = "quatw=c_q[1], quati=c_q[2],quatj=c_q[3],quatk=c_q[4],shapex=c_s[1],shapey=c_s[2],shapez=c_s[3]";
  cfg.quaternion_order = "xyzw";
  const ImportedRun r = importText(s, cfg);
  EXPECT_NEAR(r.alpha, 4.0, 1e-12);
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const Vec3 u = axisOf(gs[i].q[0], gs[i].q[1], gs[i].q[2], gs[i].q[3], 2);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.snapshots.u(1, i)[c], u[c], 1e-7);
  }
  EXPECT_EQ(r.columnsUsed.at("quatk"), "c_q[4]");
  ImportConfig bad;
  bad.columns = "quaternion=c_q[1]";
  EXPECT_THROW(bad.validate(), granlc::ParameterError);
}

TEST(TrajectoryImport, AngularMomentumGivesTheAngularVelocity) {
  // A LAMMPS ellipsoid (diameters 1, 1, 3; mass m): L = R I Rᵀ ω with I = m/5 (b² + c², a² + c², a² + b²).
  const auto gs = randomGrains(5, 8);
  const double a = 0.5, c = 1.5, m = 2.0;
  const double I[3] = {m / 5 * (a * a + c * c), m / 5 * (a * a + c * c), m / 5 * (2 * a * a)};
  std::vector<std::string> rows;
  for (const Grain& g : gs) {
    const Vec3 e[3] = {axisOf(g.q[0], g.q[1], g.q[2], g.q[3], 0), axisOf(g.q[0], g.q[1], g.q[2], g.q[3], 1),
                       axisOf(g.q[0], g.q[1], g.q[2], g.q[3], 2)};
    const Vec3 w(g.w[0], g.w[1], g.w[2]);
    Vec3 L = Vec3::Zero();
    for (int k = 0; k < 3; ++k) L += I[k] * e[k].dot(w) * e[k];
    rows.push_back(fmt::format("{} {:.17g} {:.17g} {:.17g} {:.17g} 1 1 3 {} {:.17g} {:.17g} {:.17g}", g.id, g.q[0], g.q[1],
                               g.q[2], g.q[3], m, L.x(), L.y(), L.z()));
  }
  std::string s;
  for (int k = 0; k < 2; ++k)
    s += lammpsFrame(k, 0.1 * k, 5.0, 10.0, 4.0, 0.25 * k,
                     "id quatw quati quatj quatk shapex shapey shapez mass angmomx angmomy angmomz", rows);
  const ImportedRun r = importText(s, ImportConfig{});
  EXPECT_NEAR(r.shearRate, 0.25 / 10.0 / 0.1, 1e-12);
  for (std::size_t i = 0; i < gs.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.snapshots.w(1, i)[k] * r.shearRate, gs[i].w[k], 1e-6 * (1 + std::abs(gs[i].w[k])));
  // without masses the import cannot invert L
  std::string noMass = s;
  for (std::size_t p; (p = noMass.find(" mass ")) != std::string::npos;) noMass.replace(p, 6, " dens ");
  EXPECT_NE(errorOf(noMass, ImportConfig{}).find("angular momenta need the grains' masses"), std::string::npos);
}

TEST(TrajectoryImport, RefusalsNameTheFileLineAndQuantity) {
  const auto gs = randomGrains(4, 9);
  // a quaternion 1e-5 off unit
  std::string text = shearedDump(gs, 2);
  auto rows = spheroidRows(gs);
  std::vector<Grain> off = gs;
  for (double& q : off[0].q) q *= 1.0 + 1e-5;
  text += lammpsFrame(300, 0.3, 5, 10, 4, 1.0, kSpheroidCols, spheroidRows(off));
  std::string e = errorOf(text, ImportConfig{}, "q.dump");
  EXPECT_NE(e.find("q.dump:"), std::string::npos) << e;
  EXPECT_NE(e.find("the quaternion of grain 10 has norm"), std::string::npos) << e;
  EXPECT_NE(e.find("within 1e-06"), std::string::npos) << e;
  // a snapshot out of time order
  text = shearedDump(gs, 2) + lammpsFrame(50, 0.05, 5, 10, 4, 0.0, kSpheroidCols, spheroidRows(gs));
  e = errorOf(text, ImportConfig{}, "t.dump");
  EXPECT_NE(e.find("t.dump:31: the snapshot at time 0.05 is out of time order (it follows time 0.1 of "), std::string::npos)
      << e;
  // the same timestep twice (a restart's overlap) without a time
  std::string noTime = shearedDump(gs, 2, false) + lammpsFrame(100, NAN, 5, 10, 4, 1.0, kSpheroidCols, spheroidRows(gs));
  e = errorOf(noTime, ImportConfig{}, "t2.dump");
  EXPECT_NE(e.find("t2.dump:27: the snapshot at timestep 100 is out of time order (it follows timestep 100"), std::string::npos)
      << e;
  // a missing column of a group
  std::string cols = kSpheroidCols;
  cols.replace(cols.find("quatk"), 5, "qk");
  e = errorOf(lammpsFrame(0, 0, 5, 10, 4, 0, cols, spheroidRows(gs)), ImportConfig{});
  EXPECT_NE(e.find("has the columns quatw quati quatj but not quatk"), std::string::npos) << e;
  // other grains in a later snapshot
  std::vector<Grain> fewer(gs.begin(), gs.end() - 1);
  e = errorOf(shearedDump(gs, 1) + lammpsFrame(100, 0.1, 5, 10, 4, 0.5, kSpheroidCols, spheroidRows(fewer)), ImportConfig{});
  EXPECT_NE(e.find("holds other grains (3) than the first (4"), std::string::npos) << e;
  // an oblate grain
  std::string ob = shearedDump(gs, 2);
  for (std::size_t p; (p = ob.find(" 1 1 3 ")) != std::string::npos;) ob.replace(p, 7, " 3 3 1 ");
  EXPECT_NE(errorOf(ob, ImportConfig{}).find("is oblate"), std::string::npos);
  // a stated shape the grains contradict
  ImportConfig sphere;
  sphere.shape = "sphere";
  try {
    importText(shearedDump(gs, 2), sphere);
    ADD_FAILURE() << "shape sphere accepted for alpha 3";
  } catch (const granlc::ParameterError& p) {
    EXPECT_EQ(p.name(), "shape");
  }
  // no tilt and no shear rate: no strain
  std::string flat;
  for (int k = 0; k < 2; ++k)
    flat += fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 5\n0 10\n0 4\nITEM: ATOMS id radius omegax omegay omegaz\n1 0.5 0 0 0.1\n", k);
  e = errorOf(flat, ImportConfig{});
  EXPECT_NE(e.find("no strain history: the box has no tilt; give --shear-rate and --timestep"), std::string::npos) << e;
}

TEST(TrajectoryImport, SpheresWithoutOrientationsAndRunsWithoutOmegaWarn) {
  std::string s;
  for (int k = 0; k < 3; ++k)
    s += fmt::format("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 5\n0 10\n0 4\n"
                     "ITEM: ATOMS id radius\n1 0.5\n2 0.25\n", 10 * k);
  ImportConfig cfg;
  cfg.shear_rate = 2.0;
  cfg.timestep = 0.01;
  const ImportedRun r = importText(s, cfg);
  EXPECT_EQ(r.shape, "sphere");
  EXPECT_EQ(r.strainFrom, "time");
  EXPECT_NEAR(r.snapshots.strain[2], 2.0 * 0.01 * 20, 1e-12);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("no angular velocities"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("no orientations"), std::string::npos);
  EXPECT_TRUE(std::isnan(r.snapshots.w(0, 0)[2]));
  EXPECT_NEAR(r.timeSeries.at("phi")[0], 4.0 / 3.0 * M_PI * (0.125 + 0.015625) / 200.0, 1e-12);
}

TEST(MercuryDataReader, EulerAnglesTimeAndDomain) {
  // R = Rz(yaw) Ry(pitch) Rx(roll): the axis R e_z from the explicit matrices.
  auto axisZ = [](double r, double p, double y) {
    const double cr = std::cos(r), sr = std::sin(r), cp = std::cos(p), sp = std::sin(p), cy = std::cos(y), sy = std::sin(y);
    return Vec3(cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr);
  };
  std::string s;
  const double e[2][3] = {{0.3, -0.7, 1.9}, {-1.2, 0.4, -2.5}};
  for (int k = 0; k < 3; ++k) {
    s += fmt::format("2 {} 0 0 0 5 10 4\n", 0.5 * k);
    for (int i = 0; i < 2; ++i)
      s += fmt::format("1 2 3 0 0 0 0.5 {} {} {} 0 0 {} 0\n", e[i][0], e[i][1], e[i][2], 0.1 * (i + 1));
  }
  ImportConfig cfg;
  cfg.format = "mercurydpm";
  cfg.semi_axes = {0.5, 0.5, 1.0};
  EXPECT_NE(errorOf(s, cfg, "m.data").find("give --shear-rate"), std::string::npos);
  cfg.shear_rate = 0.2;
  const ImportedRun r = importText(s, cfg, "m.data");
  ASSERT_EQ(r.snapshots.frames(), 3u);
  EXPECT_NEAR(r.snapshots.strain[2], 0.2 * 1.0, 1e-12);
  EXPECT_EQ(r.ids, (std::vector<std::int64_t>{1, 2}));
  for (int i = 0; i < 2; ++i) {
    const Vec3 u = axisZ(e[i][0], e[i][1], e[i][2]);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.snapshots.u(1, static_cast<std::size_t>(i))[c], u[c], 1e-7);
    EXPECT_NEAR(r.snapshots.w(1, static_cast<std::size_t>(i))[2], 0.1 * (i + 1) / 0.2, 1e-6);
  }
  EXPECT_NEAR(r.timeSeries.at("phi")[0], 2 * 4.0 / 3.0 * M_PI * 0.25 / 200.0, 1e-12);
  // a 2D file
  EXPECT_NE(errorOf("2 0 0 0 5 10\n1 2 0 0 0.5 0 0 0\n", cfg, "m2.data").find("a 2D MercuryDPM data file"), std::string::npos);
}

TEST(LammpsDumpReader, ACutLastLineIsATruncationAndACompleteBadRowAnError) {
  const auto gs = randomGrains(5, 10);
  const std::string full = shearedDump(gs, 3);
  // the last three bytes gone: the last row still parses ("…-0.123" → "…-0.1") but has no end-of-line
  const ImportedRun r = importText(full.substr(0, full.size() - 3), ImportConfig{}, "cut3.dump");
  EXPECT_EQ(r.snapshots.frames(), 2u);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("incomplete"), std::string::npos);
  // a complete last row with one value too many, or a word, is not a truncation
  std::string extra = full;
  extra.insert(extra.size() - 1, " 7");
  EXPECT_NE(errorOf(extra, ImportConfig{}, "extra.dump").find("atom row has 16 values, ITEM: ATOMS names 15 columns"),
            std::string::npos);
  std::string word = full;
  const auto last = word.rfind(' ') + 1;  // the last value of the last row
  word.replace(last, word.size() - 1 - last, "abc");
  EXPECT_NE(errorOf(word, ImportConfig{}, "word.dump").find("not a number: 'abc'"), std::string::npos);
}

TEST(LammpsDumpReader, ACorruptAtomCountIsRefusedWithoutAllocating) {
  const std::string head = "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp pp\n0 5\n0 10\n0 4\n"
                           "ITEM: ATOMS id radius omegax omegay omegaz\n1 0.5 0 0 1\n";
  std::string e = errorOf(fmt::format(fmt::runtime(head), "2305843009213693952"), ImportConfig{}, "huge.dump");
  EXPECT_NE(e.find("huge.dump:4: number of atoms 2305843009213693952 is not in [0, 1000000000]"), std::string::npos) << e;
  // a count far above the rows present: one truncated snapshot, named in the refusal
  e = errorOf(fmt::format(fmt::runtime(head), "10000000"), ImportConfig{}, "short.dump");
  EXPECT_NE(e.find("short.dump: no complete snapshot (") , std::string::npos) << e;
  EXPECT_NE(e.find("is incomplete"), std::string::npos) << e;
  ImportConfig m;
  m.format = "mercurydpm";
  e = errorOf("1e300 0 0 0 0 5 10 4\n", m, "huge.data");
  EXPECT_NE(e.find("huge.data:1: particle count '1e300' is not an integer in [0, 1000000000]"), std::string::npos) << e;
}

TEST(TrajectoryImport, NonFiniteValuesAndBadMassesNameTheLineAndColumn) {
  const auto gs = randomGrains(4, 11);
  std::string text = shearedDump(gs, 2);
  const auto at = text.rfind(" 1 1 3 ");  // the last row: its omegax follows the shape
  const auto sp = text.find(' ', at + 7);
  text.replace(at + 7, sp - (at + 7), "nan");
  std::string e = errorOf(text, ImportConfig{}, "nan.dump");
  EXPECT_NE(e.find("nan.dump:30: omegax = nan is not a finite number"), std::string::npos) << e;
  // a fractional id
  std::string id = shearedDump(gs, 1);
  id.replace(id.find("\n10 1 "), 7, "\n10.5 1 ");
  EXPECT_NE(errorOf(id, ImportConfig{}, "id.dump").find("id = 10.5 is not an integer id"), std::string::npos);
}

TEST(TrajectoryImport, AStatedShapeMustBeTheGrainsOwn) {
  const auto gs = randomGrains(3, 12);
  ImportConfig rod;
  rod.shape = "rod";  // blockiness 2 (none given): a spheroid
  try {
    importText(shearedDump(gs, 2), rod);
    ADD_FAILURE() << "shape rod accepted for spheroids";
  } catch (const granlc::ParameterError& p) {
    EXPECT_EQ(p.name(), "shape");
    EXPECT_NE(std::string(p.what()).find("must be spheroid"), std::string::npos) << p.what();
  }
}

TEST(MercuryDataReader, OneFilePerSnapshotContinuesTheTrajectory) {
  ImportConfig cfg;
  cfg.format = "mercurydpm";
  cfg.shear_rate = 0.5;
  std::vector<std::string> files;
  for (int k = 0; k < 3; ++k) {
    const fs::path p = tempFile(fmt::format("m.data.{}", k));
    writeText(p, fmt::format("1 {} 0 0 0 5 10 4\n1 2 3 0 0 0 0.5 0 0 0 0 0 0.25 0\n", 0.2 * k));
    files.push_back(p.string());
  }
  const ImportedRun r = importTrajectory(files, cfg);
  ASSERT_EQ(r.snapshots.frames(), 3u);
  EXPECT_NEAR(r.snapshots.strain[2], 0.5 * 0.4, 1e-12);
  EXPECT_NEAR(r.snapshots.w(2, 0)[2], 0.25 / 0.5, 1e-7);
}

