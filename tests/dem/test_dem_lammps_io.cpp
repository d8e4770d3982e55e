// LAMMPS interoperability of the DEM engine: dem/io/LammpsDataReader (atom style sphere data
// files, as `write_data` writes them) and dem/io/LammpsDumpWriter (OVITO-readable dumps).
// Expected values are computed independently in the test (the file the test writes, the
// formula m = ρ π d³/6, LAMMPS's own `velocity create` temperature), never taken from
// the code under test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <unistd.h>

#include "core/Error.hpp"
#include "dem/io/LammpsDataReader.hpp"
#include "dem/io/LammpsDumpWriter.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/contact/NormalDamping.hpp"
#include "dem/Particles.hpp"

namespace fs = std::filesystem;
using granlc::InputError;
using granlc::dem::LammpsData;
using granlc::dem::LammpsDataReader;
using granlc::dem::LammpsDumpWriter;
using granlc::dem::LeesEdwardsBox;
using granlc::dem::Particles;
using granlc::dem::Quat;
using granlc::dem::Vec3;

namespace {

struct Atom {
  long id;
  int type;
  double d, rho;
  Vec3 x, v, w;
  int ix, iy, iz;
};

// A data file in exactly the layout LAMMPS 29 Sep 2021 `write_data` produces for atom
// style sphere (shortest round-trip numbers, "Atoms # sphere", image flags, Velocities).
std::string lammpsDataFile(const std::vector<Atom>& atoms, const Vec3& lo, const Vec3& hi, double xy,
                           int types = 2) {
  std::string s = "LAMMPS data file via write_data, version 29 Sep 2021, timestep = 0\n\n";
  s += fmt::format("{} atoms\n{} atom types\n\n", atoms.size(), types);
  s += fmt::format("{} {} xlo xhi\n{} {} ylo yhi\n{} {} zlo zhi\n{} 0 0 xy xz yz\n\n", lo.x(), hi.x(), lo.y(),
                   hi.y(), lo.z(), hi.z(), xy);
  s += "Atoms # sphere\n\n";
  for (const Atom& a : atoms)
    s += fmt::format("{} {} {} {} {} {} {} {} {} {}\n", a.id, a.type, a.d, a.rho, a.x.x(), a.x.y(), a.x.z(), a.ix,
                     a.iy, a.iz);
  s += "\nVelocities\n\n";
  for (const Atom& a : atoms)
    s += fmt::format("{} {} {} {} {} {} {}\n", a.id, a.v.x(), a.v.y(), a.v.z(), a.w.x(), a.w.y(), a.w.z());
  return s;
}

LammpsData parseString(const std::string& text) {
  std::istringstream in(text);
  return LammpsDataReader::parse(in, "test.data", LammpsDataReader::Options{});
}

std::vector<Atom> randomAtoms(std::size_t n, const Vec3& lo, const Vec3& L, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Atom> atoms;
  for (std::size_t k = 0; k < n; ++k) {
    Atom a;
    a.id = static_cast<long>(3 * k + 7);  // non-contiguous ids
    a.type = 1 + static_cast<int>(k % 2);
    a.d = 0.8 + 0.4 * u(rng);
    a.rho = 0.5 + u(rng);
    a.x = lo + Vec3(u(rng) * L.x(), u(rng) * L.y(), u(rng) * L.z());
    a.v = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
    a.w = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 3.0;
    a.ix = static_cast<int>(k % 3) - 1;
    a.iy = 0;
    a.iz = 2;
    atoms.push_back(a);
  }
  std::shuffle(atoms.begin(), atoms.end(), rng);  // the reader must sort by id
  return atoms;
}

// The InputError message of parsing `text`, or "" if it parsed.
std::string errorOf(const std::string& text) {
  try {
    parseString(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(LammpsDataReader, RoundTripEveryValue) {
  std::mt19937_64 rng(11);
  const Vec3 lo(-1.5, 2.0, 0.25), L(9.5, 26.0, 9.25);
  const auto atoms = randomAtoms(64, lo, L, rng);
  const LammpsData d = parseString(lammpsDataFile(atoms, lo, lo + L, 0.0));

  ASSERT_EQ(d.particles.size(), atoms.size());
  EXPECT_EQ(d.atomTypes, 2);
  EXPECT_TRUE(d.hasVelocities);
  EXPECT_EQ(d.tiltXY, 0.0);
  EXPECT_EQ(d.offset, 0.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(d.origin[c], lo[c]);
    EXPECT_NEAR(d.lengths[c], L[c], 1e-14 * L[c]);
  }
  EXPECT_NE(d.title.find("write_data"), std::string::npos);

  std::map<long, Atom> byId;
  for (const Atom& a : atoms) byId[a.id] = a;
  const Particles& p = d.particles;
  std::size_t k = 0;
  for (const auto& [id, a] : byId) {  // id order
    SCOPED_TRACE(fmt::format("atom id {}", id));
    ASSERT_EQ(p.id[k], static_cast<std::uint64_t>(id));
    EXPECT_EQ(d.type[k], a.type);
    const double r = a.d / 2, m = a.rho * std::numbers::pi * a.d * a.d * a.d / 6;
    EXPECT_DOUBLE_EQ(p.radius[k], r);
    for (int c = 0; c < 3; ++c) {
      EXPECT_DOUBLE_EQ(p.semiAxes[k][c], r);
      EXPECT_NEAR(p.mass[k], m, 1e-15 * m);
      EXPECT_NEAR(p.inertia[k][c], 0.4 * m * r * r, 1e-15 * m);
      EXPECT_NEAR(p.x[k][c], a.x[c] - lo[c], 1e-13);  // relative to the box origin
      EXPECT_EQ(p.v[k][c], a.v[c]);                   // bit-exact: shortest round-trip text
      EXPECT_EQ(p.omega[k][c], a.w[c]);
      EXPECT_EQ(p.force[k][c], 0.0);
      EXPECT_EQ(p.torque[k][c], 0.0);
    }
    EXPECT_EQ(p.q[k].coeffs(), Quat::Identity().coeffs());
    ++k;
  }
}

TEST(LammpsDataReader, XyTiltBecomesLeesEdwardsOffset) {
  const Vec3 lo(0, 0, 0), hi(10, 20, 5);
  // grains inside the tilted cell (x ∈ [xy y/Ly, xy y/Ly + Lx)) and one above the box
  std::vector<Atom> atoms = {
      {1, 1, 1.0, 1.0, Vec3(12.0, 19.0, 1.0), Vec3(0.5, 0, 0), Vec3::Zero(), 0, 0, 0},   // in cell (left = 2.85)
      {2, 1, 1.0, 1.0, Vec3(1.0, 10.0, 1.0), Vec3::Zero(), Vec3::Zero(), 0, 0, 0},      // outside the tilted cell
      {3, 1, 1.0, 1.0, Vec3(4.0, 20.5, 6.0), Vec3(1, 2, 3), Vec3::Zero(), 0, 0, 0},      // above, and beyond zhi
  };
  for (double xy : {3.0, -2.0}) {
    SCOPED_TRACE(fmt::format("xy = {}", xy));
    const LammpsData d = parseString(lammpsDataFile(atoms, lo, hi, xy, 1));
    EXPECT_EQ(d.tiltXY, xy);
    EXPECT_DOUBLE_EQ(d.offset, xy > 0 ? xy : xy + 10.0);
    bool noted = false;
    for (const auto& n : d.notes) noted = noted || n.find("Lees") != std::string::npos;
    EXPECT_TRUE(noted) << "the reader must say that the tilt became the LE offset";
    const Particles& p = d.particles;
    // grain 1: x = 12 → 2 (plain period in x)
    EXPECT_NEAR(p.x[0].x(), 2.0, 1e-12);
    EXPECT_NEAR(p.x[0].y(), 19.0, 1e-12);
    EXPECT_NEAR(p.x[1].x(), 1.0, 1e-12);
    // grain 3: y = 20.5 is the image above: y → 0.5, x → 4 − xy (mod 10), z → 1
    EXPECT_NEAR(p.x[2].y(), 0.5, 1e-12);
    EXPECT_NEAR(p.x[2].x(), std::fmod(4.0 - xy + 10.0, 10.0), 1e-12);
    EXPECT_NEAR(p.x[2].z(), 1.0, 1e-12);
    EXPECT_EQ(p.v[2], Vec3(1, 2, 3));  // velocities as given
    for (std::size_t k = 0; k < p.size(); ++k)
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(p.x[k][c], 0.0);
        EXPECT_LT(p.x[k][c], d.lengths[c]);
      }
    // the offset is the LE convention: LeesEdwardsBox takes it unchanged
    const LeesEdwardsBox box(d.lengths, 0.0, d.offset);
    EXPECT_DOUBLE_EQ(box.offset(), d.offset);
  }
}

TEST(LammpsDataReader, MalformedFilesNameTheLine) {
  std::mt19937_64 rng(5);
  const Vec3 lo(0, 0, 0), L(6, 6, 6);
  const auto atoms = randomAtoms(4, lo, L, rng);
  const std::string good = lammpsDataFile(atoms, lo, lo + L, 0.0);
  ASSERT_EQ(errorOf(good), "");
  // line numbers of the layout above: 1 title, 3 atoms, 4 types, 6-8 bounds, 9 tilt,
  // 11 "Atoms # sphere", 13-16 atoms, 18 Velocities, 20-23 velocities
  auto replaceLine = [&](std::size_t line, const std::string& text) {
    std::istringstream in(good);
    std::string out, l;
    for (std::size_t n = 1; std::getline(in, l); ++n) out += (n == line ? text : l) + "\n";
    return out;
  };
  auto dropFrom = [&](const std::string& marker) { return good.substr(0, good.find(marker)); };

  struct Case {
    std::string name, text, where, what;
  };
  const std::vector<Case> cases = {
      {"other atom style", replaceLine(11, "Atoms # atomic"), "test.data:11:", "atomic"},
      {"xz tilt", replaceLine(9, "0.5 0.25 0 xy xz yz"), "test.data:9:", "xz"},
      {"yz tilt", replaceLine(9, "0 0 1 xy xz yz"), "test.data:9:", "yz"},
      {"bad number", replaceLine(14, "99 1 0.9 1 0.5 abc 0.5 0 0 0"), "test.data:14:", "abc"},
      {"column count", replaceLine(15, "98 1 0.9 1 0.5 0.5"), "test.data:15:", "columns"},
      {"zero diameter", replaceLine(13, "97 1 0 1 0.5 0.5 0.5 0 0 0"), "test.data:13:", "diameter"},
      {"negative density", replaceLine(13, "97 1 1 -1 0.5 0.5 0.5 0 0 0"), "test.data:13:", "density"},
      {"type out of range", replaceLine(13, "97 3 1 1 0.5 0.5 0.5 0 0 0"), "test.data:13:", "type"},
      {"inverted bounds", replaceLine(7, "6 0 ylo yhi"), "test.data:7:", "yhi"},
      {"bad velocity", replaceLine(21, "1 0 0 nan 0 0 0"), "test.data:21:", "velocity"},
      {"unknown section", replaceLine(18, "Speeds"), "test.data:18:", "Speeds"},
      {"bonds", replaceLine(4, "2 bonds"), "test.data:4:", "bonds"},
      {"ellipsoid section", replaceLine(18, "Ellipsoids"), "test.data:18:", "Ellipsoids"},
      {"unsupported header", replaceLine(4, "1 atom colours"), "test.data:4:", "header"},
      {"missing velocities", dropFrom("\nVelocities"), "test.data:", "Velocities"},
      {"missing atoms", dropFrom("Atoms # sphere"), "test.data:", "Atoms"},
      {"atom count", replaceLine(3, "5 atoms"), "test.data:11:", "5 atoms"},
      {"missing box", replaceLine(8, ""), "test.data:", "zlo zhi"},
      {"empty", "", "test.data:", "empty"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string msg = errorOf(c.text);
    ASSERT_NE(msg, "") << "no InputError";
    EXPECT_EQ(msg.rfind(c.where, 0), 0u) << msg;
    EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
    std::printf("  %-20s -> %s\n", c.name.c_str(), msg.c_str());
  }
  // duplicate id: two lines with the same id
  {
    std::istringstream in(good);
    std::string line13;
    for (int line = 1; line <= 13; ++line) std::getline(in, line13);
    const std::string dup = replaceLine(14, line13);
    const std::string msg = errorOf(dup);
    EXPECT_NE(msg.find("test.data:14:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
  }
  // a file that does not exist
  try {
    LammpsDataReader::read("/nonexistent/dir/initial.data");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/initial.data"), std::string::npos);
  }
  // without Velocities, when allowed: zero velocities
  {
    std::istringstream in(dropFrom("\nVelocities"));
    LammpsDataReader::Options o;
    o.requireVelocities = false;
    const LammpsData d = LammpsDataReader::parse(in, "test.data", o);
    EXPECT_FALSE(d.hasVelocities);
    for (std::size_t k = 0; k < d.particles.size(); ++k) EXPECT_EQ(d.particles.v[k], Vec3::Zero());
  }
}

// The file LAMMPS itself writes: the benchmark's initial.data (2048 spheres, fcc at number
// density 1.10, diameters uniform in [0.8, 1.2], `velocity create 0.01`).
TEST(LammpsDataReader, RealLammpsInitialData) {
  if (std::system("command -v lmp > /dev/null 2>&1") != 0) GTEST_SKIP() << "lmp (Debian package lammps) not installed";
  const fs::path input = fs::path(GRANLC_SOURCE_DIR) / ".." / "shared" / "bench" / "lammps" / "in.shear_spheres";
  if (!fs::exists(input)) GTEST_SKIP() << "no " << input;
  const fs::path dir = fs::temp_directory_path() / fmt::format("granlc_lmp_{}", ::getpid());
  fs::create_directories(dir);
  const std::string cmd = fmt::format("cd '{}' && OMP_NUM_THREADS=1 lmp -in '{}' -var steps 0 -log none > lmp.out 2>&1",
                                      dir.string(), fs::absolute(input).string());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "lmp failed, see " << dir / "lmp.out";
  const LammpsData d = LammpsDataReader::read((dir / "initial.data").string());
  fs::remove_all(dir);

  const Particles& p = d.particles;
  ASSERT_EQ(p.size(), 2048u);
  const double a = std::cbrt(4.0 / 1.10);  // fcc lattice constant at number density 1.10
  double volume = 0, mv2 = 0, dmin = 10, dmax = 0;
  Vec3 momentum = Vec3::Zero();
  for (std::size_t k = 0; k < p.size(); ++k) {
    EXPECT_EQ(p.id[k], k + 1);
    const double dk = 2 * p.radius[k];
    dmin = std::min(dmin, dk);
    dmax = std::max(dmax, dk);
    EXPECT_NEAR(p.mass[k], std::numbers::pi * dk * dk * dk / 6, 1e-12);  // density 1
    volume += std::numbers::pi * dk * dk * dk / 6;
    mv2 += p.mass[k] * p.v[k].squaredNorm();
    momentum += p.mass[k] * p.v[k];
    EXPECT_EQ(p.omega[k], Vec3::Zero());
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(d.lengths[c], 8 * a, 1e-10);
  EXPECT_EQ(d.offset, 0.0);
  EXPECT_GE(dmin, 0.8);
  EXPECT_LE(dmax, 1.2);
  const double phi = volume / (d.lengths.prod());
  const double phiExpected = 1.10 * std::numbers::pi / 6 * 1.04;  // <d³> = 1.04 for d ~ U[0.8, 1.2]
  // LAMMPS's velocity create: T = Σ m v² / (3N − 3) = 0.01 exactly, zero total momentum
  const double T = mv2 / (3.0 * 2048 - 3);
  std::printf("  initial.data: L = %.12f, phi = %.4f (expected %.4f +- 2%%), d in [%.4f, %.4f], T = %.10f\n",
              d.lengths.x(), phi, phiExpected, dmin, dmax, T);
  EXPECT_NEAR(phi, phiExpected, 0.02 * phiExpected);
  EXPECT_NEAR(T, 0.01, 1e-9);
  EXPECT_LT(momentum.norm(), 1e-12);
}

namespace {

struct DumpFrame {
  double time = 0;
  long step = 0;
  std::size_t n = 0;
  std::string boxHeader, atomsHeader;
  double bounds[3][3] = {};
  std::vector<std::vector<double>> rows;
};

// Parses the documented layout of LammpsDumpWriter.hpp, checking every ITEM line.
std::vector<DumpFrame> parseDump(const std::string& path) {
  std::ifstream in(path);
  std::vector<DumpFrame> frames;
  std::string line;
  auto expect = [&](const std::string& item) {
    if (!std::getline(in, line) || line != item) throw std::runtime_error("expected '" + item + "', got '" + line + "'");
  };
  while (std::getline(in, line)) {
    DumpFrame f;
    if (line != "ITEM: TIME") throw std::runtime_error("expected ITEM: TIME, got " + line);
    in >> f.time >> std::ws;
    expect("ITEM: TIMESTEP");
    in >> f.step >> std::ws;
    expect("ITEM: NUMBER OF ATOMS");
    in >> f.n >> std::ws;
    std::getline(in, f.boxHeader);
    for (auto& b : f.bounds) in >> b[0] >> b[1] >> b[2];
    in >> std::ws;
    std::getline(in, f.atomsHeader);
    for (std::size_t k = 0; k < f.n; ++k) {
      std::getline(in, line);
      std::istringstream ls(line);
      std::vector<double> row;
      double v;
      while (ls >> v) row.push_back(v);
      f.rows.push_back(row);
    }
    frames.push_back(f);
  }
  return frames;
}

}  // namespace

TEST(LammpsDumpWriter, FramesParseBackWithTheDocumentedLayout) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 L(10.0, 28.0, 10.0);
  const std::size_t n = 40;
  Particles p;
  p.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.id[k] = 100 - k;  // reverse order: the writer sorts by id
    p.x[k] = Vec3(u(rng) * L.x(), u(rng) * L.y(), u(rng) * L.z());
    p.v[k] = Vec3(u(rng), u(rng), u(rng)) - Vec3::Constant(0.5);
    p.omega[k] = Vec3(u(rng), u(rng), u(rng)) - Vec3::Constant(0.5);
    p.q[k] = Quat(Eigen::AngleAxisd(6 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    p.semiAxes[k] = Vec3(0.4, 0.4, 0.4 * (1 + 4 * u(rng)));
  }
  const LeesEdwardsBox box(L, 0.1, 7.0);  // offset 7 ≡ tilt −3 in [−Lx/2, Lx/2)
  const fs::path path = fs::temp_directory_path() / fmt::format("granlc_dump_{}.lammpstrj", ::getpid());
  {
    LammpsDumpWriter w(path.string());
    w.writeFrame(0, 0.0, p, box);
    w.writeFrame(500, 0.25, p, box);
    EXPECT_EQ(w.framesWritten(), 2u);
  }
  {
    LammpsDumpWriter resumed(path.string(), /*append=*/true);
    resumed.writeFrame(1000, 0.5, p, box);
  }
  const auto frames = parseDump(path.string());
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1].step, 500);
  EXPECT_DOUBLE_EQ(frames[2].time, 0.5);
  const double xy = -3.0;
  for (const DumpFrame& f : frames) {
    EXPECT_EQ(f.n, n);
    EXPECT_EQ(f.boxHeader, "ITEM: BOX BOUNDS xy xz yz pp pp pp");
    EXPECT_EQ(f.atomsHeader,
              "ITEM: ATOMS id type x y z quatw quati quatj quatk shapex shapey shapez vx vy vz omegax omegay omegaz");
    // LAMMPS triclinic bounds: xlo_bound = xlo + min(0, xy), xhi_bound = xhi + max(0, xy)
    EXPECT_NEAR(f.bounds[0][0], std::min(0.0, xy), 1e-12);
    EXPECT_NEAR(f.bounds[0][1], L.x() + std::max(0.0, xy), 1e-12);
    EXPECT_NEAR(f.bounds[0][2], xy, 1e-12);
    EXPECT_EQ(f.bounds[1][0], 0.0);
    EXPECT_EQ(f.bounds[1][1], L.y());
    EXPECT_EQ(f.bounds[2][1], L.z());
    EXPECT_EQ(f.bounds[1][2], 0.0);
    EXPECT_EQ(f.bounds[2][2], 0.0);
    for (std::size_t r = 0; r < n; ++r) {
      const auto& row = f.rows[r];
      ASSERT_EQ(row.size(), 18u);
      const std::size_t k = n - 1 - r;  // ids ascending = reverse of storage
      EXPECT_EQ(row[0], static_cast<double>(p.id[k]));
      EXPECT_EQ(row[1], 1.0);
      // x lies in the tilted cell at its height and is the same point modulo Lx
      const double left = xy * row[3] / L.y();
      EXPECT_GE(row[2], left - 1e-9);
      EXPECT_LT(row[2], left + L.x() + 1e-9);
      const double dx = std::remainder(row[2] - p.x[k].x(), L.x());
      EXPECT_NEAR(dx, 0.0, 1e-8);
      EXPECT_NEAR(row[3], p.x[k].y(), 1e-8);
      EXPECT_NEAR(row[4], p.x[k].z(), 1e-8);
      const Quat& q = p.q[k];
      EXPECT_EQ(row[5], q.w());
      EXPECT_EQ(row[6], q.x());
      EXPECT_EQ(row[7], q.y());
      EXPECT_EQ(row[8], q.z());
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(row[static_cast<std::size_t>(9 + c)], 2 * p.semiAxes[k][c], 1e-9);  // diameters
        EXPECT_NEAR(row[static_cast<std::size_t>(12 + c)], p.v[k][c], 1e-9);
        EXPECT_EQ(row[static_cast<std::size_t>(15 + c)], p.omega[k][c]);  // 17 digits: exact
      }
    }
  }
  // a new writer without append truncates
  {
    LammpsDumpWriter w(path.string());
    w.writeFrame(7, 1.0, p, box);
  }
  EXPECT_EQ(parseDump(path.string()).size(), 1u);
  fs::remove(path);
  EXPECT_THROW(LammpsDumpWriter("/nonexistent/dir/x.dump"), InputError);
}

// A dump written from particles read from a data file with a tilt gives back the tilt as
// the box's xy (reduced into [−Lx/2, Lx/2)) and the same grains.
TEST(LammpsDumpWriter, DataFileTiltSurvivesTheDump) {
  const Vec3 lo(0, 0, 0), hi(8, 16, 8);
  std::vector<Atom> atoms = {{1, 1, 1.0, 1.0, Vec3(1, 2, 3), Vec3::Zero(), Vec3::Zero(), 0, 0, 0},
                             {2, 1, 1.2, 1.0, Vec3(9.5, 15, 3), Vec3::Zero(), Vec3::Zero(), 0, 0, 0}};
  const LammpsData d = parseString(lammpsDataFile(atoms, lo, hi, 2.5, 1));
  const LeesEdwardsBox box(d.lengths, 0.1, d.offset);
  EXPECT_DOUBLE_EQ(LammpsDumpWriter::tilt(box), 2.5);
  const fs::path path = fs::temp_directory_path() / fmt::format("granlc_dump2_{}.lammpstrj", ::getpid());
  LammpsDumpWriter(path.string()).writeFrame(0, 0.0, d.particles, box, d.type);
  const auto frames = parseDump(path.string());
  fs::remove(path);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_NEAR(frames[0].bounds[0][2], 2.5, 1e-12);
  // grain 2 at (9.5, 15) lies in the tilted cell [2.34, 10.34): written unchanged
  EXPECT_NEAR(frames[0].rows[1][2], 9.5, 1e-9);
  EXPECT_NEAR(frames[0].rows[1][9], 1.2, 1e-12);
}

// LAMMPS's `damping tsuji` (pair granular): η_n = α(e) √(m* k_n a), with k_n a = (4/3) E* √(R* δ)
// and Tsuji's polynomial α(e). In the dimensionless Hertz impact (NormalDamping.hpp,
// x'' = −(x^{3/2} + b x^{1/4} x')) this is b = α, i.e. granlc's prefactor C = α √(2/3).
// The restitution it really gives is computed three ways — granlc's NormalDamping, an
// RK4 integration in this test, and (if lmp is installed) a LAMMPS two-sphere collision —
// and compared with the e LAMMPS was asked for (docs/lammps.md).
namespace {
double tsujiAlpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}
// Rebound speed / impact speed of x'' = −(x^{3/2} + b x^{1/4} x'), x(0) = 0, x'(0) = 1, tensile
// force kept; classical RK4, the end of contact (x = 0) located by linear interpolation.
double rk4Restitution(double b) {
  auto acc = [b](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -(std::pow(xp, 1.5) + b * std::pow(xp, 0.25) * v);
  };
  const double h = 2e-5;
  double x = 0, v = 1;
  for (int step = 0; step < 50'000'000; ++step) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (step > 10 && xn <= 0.0) {
      const double s = x / (x - xn);
      return -(v + s * (vn - v));
    }
    x = xn;
    v = vn;
  }
  return std::nan("");
}
}  // namespace

TEST(LammpsTsujiDamping, RestitutionItReallyGives) {
  struct Row {
    double requested, alpha, granlc, rk4, lammps, cCalibrated;
  };
  std::vector<Row> rows;
  const bool haveLmp = std::system("command -v lmp > /dev/null 2>&1") == 0;
  const fs::path dir = fs::temp_directory_path() / fmt::format("granlc_lmp_two_{}", ::getpid());
  if (haveLmp) {
    fs::create_directories(dir);
    std::ofstream(dir / "in.two") << R"(units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single -0.51 0 0
create_atoms 1 single 0.51 0 0
set group all diameter 1.0
set group all density 1.0
group a id 1
group b id 2
velocity a set 0.5 0 0
velocity b set -0.5 0 0
pair_style granular
pair_coeff * * hertz/material 89443 ${e} 0.3 tangential mindlin NULL 0.0 0.5 damping tsuji
neighbor 0.2 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
timestep 0.00001
variable dv equal vx[2]-vx[1]
thermo_style custom step v_dv
thermo_modify format float %.12g
thermo 60000
run 60000
)";
  }
  for (double e : {0.1, 0.5, 0.9}) {
    Row r{e, tsujiAlpha(e), 0, 0, std::nan(""), 0};
    const double C = r.alpha * std::sqrt(2.0 / 3.0);
    r.granlc = granlc::dem::NormalDamping::dimensionlessImpact(C, granlc::dem::TensileMode::Keep).restitution;
    r.rk4 = rk4Restitution(r.alpha);
    r.cCalibrated = granlc::dem::NormalDamping::calibrate(e, granlc::dem::TensileMode::Keep);
    if (haveLmp) {
      const std::string cmd = fmt::format("cd '{}' && lmp -in in.two -var e {} -log none > two.out 2>&1", dir.string(), e);
      ASSERT_EQ(std::system(cmd.c_str()), 0);
      std::ifstream out(dir / "two.out");
      std::string line;
      while (std::getline(out, line)) {
        long step;
        double dv;
        if (std::sscanf(line.c_str(), "%ld %lf", &step, &dv) == 2 && step == 60000) r.lammps = dv / 1.0;  // v0 = 1
      }
    }
    rows.push_back(r);
  }
  if (haveLmp) fs::remove_all(dir);
  std::printf("  e asked | Tsuji alpha | e from alpha: granlc  RK4      LAMMPS   | C_granlc(e)  C_lammps=alpha*sqrt(2/3)  ratio\n");
  for (const Row& r : rows) {
    const double cl = r.alpha * std::sqrt(2.0 / 3.0);
    std::printf("  %7.2f | %11.6f | %20.6f %8.6f %8.6f | %11.6f  %11.6f  %19.4f\n", r.requested, r.alpha, r.granlc,
                r.rk4, r.lammps, r.cCalibrated, cl, cl / r.cCalibrated);
    EXPECT_NEAR(r.granlc, r.rk4, 1e-5);  // granlc's impact integration vs this test's RK4
    if (!std::isnan(r.lammps)) {
      EXPECT_NEAR(r.lammps, r.rk4, 2e-3);  // LAMMPS at dt = 1e-5 (~ 300 steps per contact)
    }
    EXPECT_NEAR(granlc::dem::NormalDamping::dimensionlessImpact(r.cCalibrated, granlc::dem::TensileMode::Keep).restitution,
                r.requested, 1e-6);
  }
  if (!haveLmp) GTEST_SKIP() << "lmp not installed: LAMMPS column not measured (granlc vs RK4 checked)";
}
