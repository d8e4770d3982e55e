// End-to-end tests of `granlc import` (docs/import.md) with files from the real programs:
// a granlc dem run's own dump read back (the same analysis), Debian's `lmp` (a sheared
// box of LAMMPS ellipsoids, quaternions through compute property/atom, angular momenta)
// and `liggghts` (a sheared box of granular spheres with omegas), each dump also parsed
// here, independently, into the orientations, ω̃ and strains the import must give; bad
// input; and calibrate on a mixture of imported and native runs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"

namespace {

namespace fs = std::filesystem;
using granlc::testsupport::CliRun;
using granlc::testsupport::contains;

CliRun runGranlc(const fs::path& dir, const std::string& args) {
  return granlc::testsupport::shell(fmt::format("cd '{}' && '{}' {}", dir.string(), GRANLC_BINARY, args), dir);
}

bool have(const char* program) { return std::system(fmt::format("command -v {} > /dev/null 2>&1", program).c_str()) == 0; }

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

// One frame of a LAMMPS-style dump as the test reads it: header values and the rows by column name.
struct Frame {
  long step = 0;
  double time = NAN, xy = 0, Ly = 0, Lx = 0;
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  double at(std::size_t r, const std::string& c) const {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k] == c) return rows[r][k];
    throw std::runtime_error("no column " + c);
  }
};

std::vector<Frame> parseDump(const fs::path& p) {
  std::ifstream in(p);
  std::vector<Frame> out;
  std::string line;
  Frame f;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    if (line == "ITEM: TIME") {
      std::getline(in, line);
      f.time = std::stod(line);
    } else if (line == "ITEM: TIMESTEP") {
      std::getline(in, line);
      f.step = std::stol(line);
    } else if (line == "ITEM: NUMBER OF ATOMS") {
      std::getline(in, line);
      n = std::stoul(line);
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      const bool tri = contains(line, "xy");
      double b[3][3] = {};
      for (auto& row : b) {
        std::getline(in, line);
        std::istringstream ss(line);
        ss >> row[0] >> row[1];
        if (tri) ss >> row[2];
      }
      f.xy = b[0][2];
      f.Lx = (b[0][1] - std::max(0.0, f.xy)) - (b[0][0] - std::min(0.0, f.xy));
      f.Ly = b[1][1] - b[1][0];
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream hs(line.substr(11));
      for (std::string c; hs >> c;) f.cols.push_back(c);
      for (std::size_t i = 0; i < n; ++i) {
        std::getline(in, line);
        std::istringstream ss(line);
        std::vector<double> r;
        for (double v; ss >> v;) r.push_back(v);
        f.rows.push_back(r);
      }
      out.push_back(f);
      f = Frame{};
    }
  }
  return out;
}

// Strain from the tilt history: Δxy unwrapped by the flips (|Δxy| < Lx/2), over L_y.
std::vector<double> tiltStrain(const std::vector<Frame>& fr) {
  std::vector<double> g{0.0};
  for (std::size_t k = 1; k < fr.size(); ++k) {
    double d = fr[k].xy - fr[k - 1].xy;
    if (d < -0.5 * fr[k].Lx) d += fr[k].Lx;
    if (d > 0.5 * fr[k].Lx) d -= fr[k].Lx;
    g.push_back(g.back() + d / fr[k].Ly);
  }
  return g;
}

// Body axis e_k of the rotation of the unit quaternion (w, x, y, z), and its transpose applied to v.
std::array<double, 3> column(double w, double x, double y, double z, int k) {
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  return {R[0][k], R[1][k], R[2][k]};
}

double observable(const fs::path& f, const std::string& name) {
  return granlc::io::H5Input(f.string()).readDouble("/observables/" + name);
}

const char* kLammpsDeck = R"(units lj
atom_style ellipsoid
boundary p p p
lattice sc 0.02
region box prism 0 4 0 4 0 4 0 0 0
create_box 1 box
create_atoms 1 box
set type 1 mass 1.5
set type 1 shape 1 1 3
set group all quat/random 18238
velocity all create 1.0 87287 loop geom
pair_style gayberne 1.0 3.0 1.0 4.0
pair_coeff 1 1 1.0 1.0 1 1 3 1 1 3
neighbor 0.8 bin
timestep 0.002
fix 1 all nve/asphere
fix 2 all deform 1 xy erate 0.5 remap v flip yes
compute q all property/atom quatw quati quatj quatk
compute s all property/atom shapex shapey shapez
dump 1 all custom 25 dump.ell id type x y z c_q[1] c_q[2] c_q[3] c_q[4] c_s[1] c_s[2] c_s[3] angmomx angmomy angmomz mass
dump_modify 1 sort id format float %.17g time yes
run 1200
)";

const char* kLiggghtsDeck = R"(atom_style granular
atom_modify map array
boundary p p p
newton off
communicate single vel yes
units si
read_data in.data
neighbor 0.0004 bin
neigh_modify delay 0
soft_particles yes
fix m1 all property/global youngsModulus peratomtype 1e6
fix m2 all property/global poissonsRatio peratomtype 0.3
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.5
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 1e-5
fix integr all nve/sphere
velocity all ramp vx 0.0 0.055 y 0.0 0.011
fix def all deform 1 xy erate 5.0 remap v flip no
dump d all custom 100 dump.lig id type x y z vx vy vz omegax omegay omegaz radius
dump_modify d sort id
run 2400
)";

// 110 non-overlapping spheres (d ≈ 2 mm) in a 11 mm triclinic box, LIGGGHTS data format.
void writeLiggghtsData(const fs::path& p) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double L = 0.011;
  std::vector<std::array<double, 4>> pts;
  while (pts.size() < 110) {
    const std::array<double, 4> c{u(rng) * L, u(rng) * L, u(rng) * L, 0.002 * (1 + 0.05 * (u(rng) - 0.5))};
    bool ok = true;
    for (const auto& q : pts) {
      double s = 0;
      for (int k = 0; k < 3; ++k) {
        double d = std::abs(c[k] - q[k]);
        d = std::min(d, L - d);
        s += d * d;
      }
      ok = ok && std::sqrt(s) >= 0.51 * (c[3] + q[3]);
    }
    if (ok) pts.push_back(c);
  }
  std::ofstream o(p);
  o << "granlc test: granular spheres\n\n" << pts.size() << " atoms\n1 atom types\n\n";
  o << fmt::format("0 {} xlo xhi\n0 {} ylo yhi\n0 {} zlo zhi\n0 0 0 xy xz yz\n\nAtoms\n\n", L, L, L);
  for (std::size_t i = 0; i < pts.size(); ++i)
    o << fmt::format("{} 1 {:.9g} 2500 {:.9g} {:.9g} {:.9g}\n", i + 1, pts[i][3], pts[i][0], pts[i][1], pts[i][2]);
}

class ImportCliTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = granlc::testsupport::makeTempDir("granlc-import"); }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

}  // namespace

TEST_F(ImportCliTest, LammpsEllipsoidDumpGivesTheDumpsOrientationsOmegaAndStrain) {
  if (!have("lmp")) GTEST_SKIP() << "lmp (Debian package lammps) is not installed: scripts/install-deps.sh installs it";
  std::ofstream(dir_ / "in.ell") << kLammpsDeck;
  ASSERT_EQ(std::system(fmt::format("cd '{}' && OMP_NUM_THREADS=1 timeout 120 lmp -in in.ell -log none > lmp.out 2>&1",
                                    dir_.string()).c_str()), 0)
      << "lmp failed: " << granlc::testsupport::slurp(dir_ / "lmp.out");
  const CliRun r = runGranlc(dir_, "import dump.ell --columns 'quatw=c_q[1],quati=c_q[2],quatj=c_q[3],quatk=c_q[4],"
                                "shapex=c_s[1],shapey=c_s[2],shapez=c_s[3]' --mu 0 --out ell.h5 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  // independently from the dump text
  const auto fr = parseDump(dir_ / "dump.ell");
  ASSERT_GE(fr.size(), 40u);
  const auto g = tiltStrain(fr);
  ASSERT_GT(g.back(), 0.6);  // past a flip (LAMMPS flips at xy = Lx/2, strain 0.5)
  const double rate = 0.5;
  granlc::io::H5Input in((dir_ / "ell.h5").string());
  const auto strain = in.readDoubles("/snapshots/strain");
  const auto u = in.readDoubles("/snapshots/orientation");
  ASSERT_EQ(strain.size(), fr.size());
  EXPECT_NEAR(in.readDouble("/run/shear_rate"), rate, 1e-9);
  const std::size_t n = fr[0].rows.size();
  double wz = 0.0;
  for (std::size_t k = 0; k < fr.size(); ++k) {
    EXPECT_NEAR(strain[k], g[k], 1e-12);
    EXPECT_NEAR(strain[k], rate * fr[k].time, 1e-9);  // the deform rate
    for (std::size_t i = 0; i < n; ++i) {
      const double w = fr[k].at(i, "c_q[1]"), x = fr[k].at(i, "c_q[2]"), y = fr[k].at(i, "c_q[3]"), z = fr[k].at(i, "c_q[4]");
      const auto e = std::array{column(w, x, y, z, 0), column(w, x, y, z, 1), column(w, x, y, z, 2)};
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(u[(k * n + i) * 3 + static_cast<std::size_t>(c)], e[2][static_cast<std::size_t>(c)], 1e-6);
      // ω = Σ_k (e_k · L / I_k) e_k, I = m/5 (b² + c², a² + c², a² + b²) with semi-axes 0.5, 0.5, 1.5
      const double m = fr[k].at(i, "mass"), I[3] = {m / 5 * 2.5, m / 5 * 2.5, m / 5 * 0.5};
      const double L[3] = {fr[k].at(i, "angmomx"), fr[k].at(i, "angmomy"), fr[k].at(i, "angmomz")};
      for (int a = 0; a < 3; ++a)
        wz += (e[a][0] * L[0] + e[a][1] * L[1] + e[a][2] * L[2]) / I[a] * e[a][2];
    }
  }
  const double omegaTilde = -2.0 * wz / static_cast<double>(fr.size() * n) / rate;
  EXPECT_LT(rel(observable(dir_ / "ell.h5", "omega_tilde"), omegaTilde), 1e-6)
      << observable(dir_ / "ell.h5", "omega_tilde") << " vs " << omegaTilde;
  EXPECT_NEAR(in.attributeDouble("/source", "alpha"), 3.0, 1e-12);
  EXPECT_EQ(in.attributeString("/source", "long_axis"), "z");
  // analyze takes the imported run as it takes a dem run
  const CliRun a = runGranlc(dir_, "analyze ell.h5 --out an.h5 --quiet");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(observable(dir_ / "an.h5", "S2"), observable(dir_ / "ell.h5", "S2"));
}

TEST_F(ImportCliTest, LiggghtsSphereDumpGivesTheDumpsOmegaAndStrain) {
  if (!have("liggghts")) GTEST_SKIP() << "liggghts (Debian package liggghts) is not installed: scripts/install-deps.sh installs it";
  writeLiggghtsData(dir_ / "in.data");
  std::ofstream(dir_ / "in.lig") << kLiggghtsDeck;
  ASSERT_EQ(std::system(fmt::format("cd '{}' && timeout 120 liggghts -in in.lig -log none > lig.out 2>&1", dir_.string()).c_str()), 0)
      << "liggghts failed: " << granlc::testsupport::slurp(dir_ / "lig.out");
  const CliRun r = runGranlc(dir_, "import dump.lig --format liggghts --timestep 1e-5 --mu 0.5 --out lig.h5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto fr = parseDump(dir_ / "dump.lig");
  ASSERT_EQ(fr.size(), 25u);
  const auto g = tiltStrain(fr);
  granlc::io::H5Input in((dir_ / "lig.h5").string());
  const auto strain = in.readDoubles("/snapshots/strain");
  ASSERT_EQ(strain.size(), fr.size());
  for (std::size_t k = 0; k < fr.size(); ++k) EXPECT_NEAR(strain[k], g[k], 1e-12);
  // γ̇ = the slope of strain against time = step × 1e-5 (least squares, as the import)
  double tm = 0, gm = 0, stg = 0, stt = 0;
  for (std::size_t k = 0; k < fr.size(); ++k) tm += 1e-5 * static_cast<double>(fr[k].step) / 25.0, gm += g[k] / 25.0;
  for (std::size_t k = 0; k < fr.size(); ++k) {
    const double t = 1e-5 * static_cast<double>(fr[k].step);
    stg += (t - tm) * (g[k] - gm);
    stt += (t - tm) * (t - tm);
  }
  const double rate = stg / stt;
  EXPECT_NEAR(rate, 5.0, 5e-5);  // the deform rate, to the dump's six digits
  EXPECT_LT(rel(in.readDouble("/run/shear_rate"), rate), 1e-12);
  double wz = 0;
  std::size_t count = 0;
  for (const Frame& f : fr)
    for (std::size_t i = 0; i < f.rows.size(); ++i, ++count) wz += f.at(i, "omegaz");
  const double omegaTilde = -2.0 * wz / static_cast<double>(count) / rate;
  ASSERT_NE(omegaTilde, 0.0);  // the grains collide and spin
  EXPECT_LT(rel(observable(dir_ / "lig.h5", "omega_tilde"), omegaTilde), 1e-6);
  EXPECT_EQ(in.attributeString("/source", "shape"), "sphere");
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(contains(j["warnings"].dump(), "no orientations"));  // spheres: S2 describes nothing
}

TEST_F(ImportCliTest, BadInputIsOneLineNamingTheProblemAndLeavesNoFile) {
  const std::string head = "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 5 {}\n0 10 0\n0 4 0\n";
  auto frame = [&](int step, double xy, const std::string& cols, const std::string& rows) {
    return fmt::format(fmt::runtime(head), step, xy) + "ITEM: ATOMS " + cols + "\n" + rows;
  };
  const std::string cols = "id quatw quati quatj quatk shapex shapey shapez omegax omegay omegaz";
  const std::string rows = "1 1 0 0 0 1 1 3 0 0 1\n2 0 1 0 0 1 1 3 0 0 -1\n";
  struct Case {
    std::string name, text, expect;
  };
  const std::vector<Case> cases = {
      {"missing", frame(0, 0, "id quatw quati quatj shapex shapey shapez", "1 1 0 0 1 1 3\n2 1 0 0 1 1 3\n") + frame(1, 0.5, "id quatw quati quatj shapex shapey shapez", "1 1 0 0 1 1 3\n2 1 0 0 1 1 3\n"),
       "missing.dump:1: the snapshot has the columns quatw quati quatj but not quatk"},
      {"nonunit", frame(0, 0, cols, rows) + frame(1, 0.5, cols, "1 1 0 0 0 1 1 3 0 0 1\n2 0 1.00001 0 0 1 1 3 0 0 -1\n"),
       "nonunit.dump:22: the quaternion of grain 2 has norm 1.00001"},
      {"order", frame(5, 0, cols, rows) + frame(3, 0.5, cols, rows),
       "order.dump:12: the snapshot at timestep 3 is out of time order (it follows timestep 5"},
  };
  for (const Case& c : cases) {
    std::ofstream(dir_ / (c.name + ".dump")) << c.text;
    const CliRun r = runGranlc(dir_, fmt::format("import {}.dump --out {}.h5", c.name, c.name));
    EXPECT_EQ(r.code, 2) << c.name;
    EXPECT_TRUE(contains(r.err, c.expect)) << c.name << ": " << r.err;
    EXPECT_EQ(granlc::testsupport::lines(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(fs::exists(dir_ / (c.name + ".h5"))) << c.name;
  }
  // a truncated last snapshot: imported up to the last complete one, with a warning naming it
  std::string cut = frame(0, 0, cols, rows) + frame(1, 0.5, cols, rows) + frame(2, 1.0, cols, rows);
  cut.resize(cut.size() - 8);
  std::ofstream(dir_ / "cut.dump") << cut;
  const CliRun r = runGranlc(dir_, "import cut.dump --timestep 0.01 --out cut.h5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.err, "cut.dump: the snapshot starting at line 23 is incomplete")) << r.err;
  EXPECT_TRUE(contains(r.err, "imported up to timestep 1")) << r.err;
  EXPECT_EQ(granlc::io::H5Input((dir_ / "cut.h5").string()).readDoubles("/snapshots/strain").size(), 2u);
  // no angular velocities: imported with a warning, omega_tilde NaN, and calibrate names it
  std::string still;
  for (int k = 0; k < 12; ++k)
    still += frame(10 * k, 0.25 * k, "id quatw quati quatj quatk shapex shapey shapez",
                   "1 1 0 0 0 1 1 3\n2 0 1 0 0 1 1 3\n");
  std::ofstream(dir_ / "still.dump") << still;
  const CliRun w = runGranlc(dir_, "import still.dump --timestep 0.01 --mu 0.1 --out still.h5 --json");
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_TRUE(contains(w.err, "omega_tilde not measured: the run has no angular velocities")) << w.err;
  EXPECT_TRUE(std::isnan(observable(dir_ / "still.h5", "omega_tilde")));
  EXPECT_NEAR(granlc::io::H5Input((dir_ / "still.h5").string()).readDouble("/observables/S2"), 1.0, 1e-12);
  const CliRun cal = runGranlc(dir_, "calibrate still.h5 --out x.h5");
  EXPECT_EQ(cal.code, 2);
  EXPECT_TRUE(contains(cal.err, "still.h5: omega_tilde was not measured (the run has no angular velocities)")) << cal.err;
  // bad flags name the parameter
  const CliRun f = runGranlc(dir_, "import cut.dump --format vtk --out x.h5");
  EXPECT_EQ(f.code, 2);
  EXPECT_TRUE(contains(f.err, "format")) << f.err;
  const CliRun s = runGranlc(dir_, "import cut.dump --semi-axes 1,2 --out x.h5");
  EXPECT_EQ(s.code, 2);
  EXPECT_TRUE(contains(s.err, "semi-axes: must be empty or three positive lengths")) << s.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
}

namespace {

void roundTrip(const fs::path& dir_) {
  const double rate = granlc::io::H5Input((dir_ / "r0.2.h5").string()).readDouble("/run/shear_rate");
  const CliRun r = runGranlc(dir_, fmt::format("import d0.2.dump --mu 0.2 --shear-rate {:.17g} --out i0.2.h5 --quiet", rate));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* q : {"S2", "eta_deg", "omega_tilde", "omega_tilde_axis", "dr"})
    EXPECT_LT(rel(observable(dir_ / "i0.2.h5", q), observable(dir_ / "r0.2.h5", q)), 1e-6)
        << q << ": " << observable(dir_ / "i0.2.h5", q) << " vs " << observable(dir_ / "r0.2.h5", q);
  granlc::io::H5Input a((dir_ / "r0.2.h5").string()), b((dir_ / "i0.2.h5").string());
  EXPECT_EQ(a.readDoubles("/snapshots/orientation"), b.readDoubles("/snapshots/orientation"));
  EXPECT_EQ(a.readDoubles("/snapshots/omega"), b.readDoubles("/snapshots/omega"));
}

void mixedCalibration(const fs::path& dir_, const std::vector<std::string>& mus) {
  std::string native, mixed;
  for (std::size_t i = 0; i < mus.size(); ++i) {
    native += fmt::format(" r{}.h5", mus[i]);
    if (i % 2 == 1) {
      const CliRun r = runGranlc(dir_, fmt::format("import d{0}.dump --mu {0} --shear-rate 0.1 --out i{0}.h5 --quiet", mus[i]));
      ASSERT_EQ(r.code, 0) << r.err;
      mixed += fmt::format(" i{}.h5", mus[i]);
    } else {
      mixed += fmt::format(" r{}.h5", mus[i]);
    }
  }
  const std::string opts = " --kernel none --L 24 --compare-model false --quiet";
  ASSERT_EQ(runGranlc(dir_, "calibrate" + native + opts + " --out cal-native.h5").code, 0);
  const CliRun m = runGranlc(dir_, "calibrate" + mixed + opts + " --out cal-mixed.h5");
  ASSERT_EQ(m.code, 0) << m.err;
  // The imported runs carry the native runs' data (orientations and ω bit for bit, strains
  // to 1e-15): the measured scalars are the same, the fits that use D_r agree to its
  // reproducibility, and the tube-model fits (ill-conditioned on these short gas runs)
  // move by a small fraction of their own 95 % intervals.
  granlc::io::H5Input a((dir_ / "cal-native.h5").string()), b((dir_ / "cal-mixed.h5").string());
  auto same = [&](const std::string& d, double tol) {
    ASSERT_TRUE(a.isDataset(d) && b.isDataset(d)) << d;
    const auto x = a.readDoubles(d), y = b.readDoubles(d);
    ASSERT_EQ(x.size(), y.size()) << d;
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(x[i], y[i], tol * (1 + std::abs(x[i]))) << d << "[" << i << "]";
  };
  for (std::size_t i = 0; i < mus.size(); ++i) {
    const std::string run = fmt::format("/calibration/runs/{:03d}/", i);
    for (const char* q : {"S2", "eta_deg", "omega_tilde", "phi"}) same(run + q, 1e-9);
    // D_r (the initial rate) reproduces to round-off, the drive fits that use it to their tolerance
    for (const char* q : {"dr", "c0", "c2", "s2"}) same(run + q, 1e-6);
  }
  for (const char* q : {"c0_low", "c0_high", "c2_low", "c2_high", "s2_low", "s2_high"}) same(std::string("/calibration/closures/") + q, 1e-6);
  for (const char* q : {"cd_low", "cd_high", "nu_low", "nu_high"}) {
    const std::string c = std::string("/calibration/closures/") + q;
    const double width = a.readDouble(c + "_hi") - a.readDouble(c + "_lo");
    ASSERT_GT(width, 0.0) << c;
    EXPECT_LE(std::abs(a.readDouble(c) - b.readDouble(c)), 0.01 * width) << c;
  }
  // mixed diameter conventions and unstated friction are refused with one line
  ASSERT_EQ(runGranlc(dir_, "import d1.dump --mu 1 --shear-rate 0.1 --diameter-convention authors --out a1.h5 --quiet").code, 0);
  const CliRun dc = runGranlc(dir_, "calibrate r0.h5 r0.2.h5 a1.h5 r3.h5 r10.h5" + opts + " --out x.h5");
  EXPECT_EQ(dc.code, 2);
  EXPECT_TRUE(contains(dc.err, "runs with mismatched diameter conventions")) << dc.err;
  ASSERT_EQ(runGranlc(dir_, "import d1.dump --shear-rate 0.1 --out nomu.h5 --quiet").code, 0);
  const CliRun nm = runGranlc(dir_, "calibrate r0.h5 nomu.h5" + opts + " --out x.h5");
  EXPECT_EQ(nm.code, 2);
  EXPECT_TRUE(contains(nm.err, "nomu.h5: the run's friction coefficient is not stated (import it with --mu)")) << nm.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
}

}  // namespace

// granlc dem runs (a dilute spheroid gas, a few seconds each) with a dump at every snapshot:
// one test, so that ctest (a process per test) makes the eight runs once.
TEST_F(ImportCliTest, DemRunsImportToTheirOwnAnalysisAndCalibrateInAMixture) {
  const std::vector<std::string> mus{"0", "0.01", "0.05", "0.2", "1", "3", "10", "100"};
  for (const std::string& mu : mus) {
    const CliRun r = runGranlc(dir_, fmt::format("dem --shape spheroid --alpha 2 --grains 250 --mode volume --phi 0.3 "
                                              "--phi-insert 0.3 --strain-end 3 --strain-stats 1 --snapshots 100 --mu {} "
                                              "--seed 2 --threads 1 --dump d{}.dump --dump-every 0 --out r{}.h5 --quiet",
                                              mu, mu, mu));
    ASSERT_EQ(r.code, 0) << r.err;
  }
  roundTrip(dir_);
  mixedCalibration(dir_, mus);
}
