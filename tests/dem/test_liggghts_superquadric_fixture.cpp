// The import of a real LIGGGHTS-PUBLIC 3.8 superquadric dump (tests/data/README.md says how it
// was made: bench/liggghts/in.shear_superquadric, spheroids of α = 3 with 20 % polydispersity
// in 15 templates, blockiness 2 2, sheared in a triclinic box). Everything the import must
// give is computed here independently from the dump text: the shape from the shapex shapey
// shapez / blockiness columns (semi-axes), the long axis as the body axis whose semi-axis
// differs, u = R(q) e_long with the test's own rotation matrix of (quat1 = w, quat2..4), S2 as
// (3/2)(λ_max⟨uu⟩ − 1/3), φ from the volumes and the box, ω/γ̇ from the omega columns.
#include <gtest/gtest.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dem/io/TrajectoryImporter.hpp"

using namespace granlc::dem;

namespace {

const std::string kFixture =
    std::string(GRANLC_SOURCE_DIR) + "/tests/data/liggghts_superquadric_a3_mu0.01.dump.gz";
// the run's shear rate (SETUP shear_rate of the run's log, tests/data/README.md)
constexpr double kShearRate = 0.0865349742184448;
// its time step (SETUP dt): the frames are 0.5 strain apart, more than half a box flip, so the
// strain comes from the time (timestep x step) and not from the tilt
constexpr double kTimestep = 0.000976054795576272;

struct Frame {
  long step = 0;
  double xlo = 0, xhi = 0, xy = 0, ylo = 0, yhi = 0, zlo = 0, zhi = 0;
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& c) const {
    const auto it = std::find(cols.begin(), cols.end(), c);
    if (it == cols.end()) throw std::runtime_error("no column " + c);
    return static_cast<std::size_t>(it - cols.begin());
  }
};

std::vector<std::string> gzLines(const std::string& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> lines;
  std::string cur;
  char buf[1 << 16];
  int n;
  while ((n = gzread(f, buf, sizeof buf)) > 0)
    for (int i = 0; i < n; ++i) {
      if (buf[i] == '\n') {
        lines.push_back(cur);
        cur.clear();
      } else {
        cur += buf[i];
      }
    }
  gzclose(f);
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::vector<Frame> parse(const std::string& path) {
  const auto lines = gzLines(path);
  std::vector<Frame> out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (lines[i] != "ITEM: TIMESTEP") continue;
    Frame f;
    f.step = std::stol(lines[i + 1]);
    const std::size_t n = std::stoul(lines[i + 3]);
    EXPECT_EQ(lines[i + 4].rfind("ITEM: BOX BOUNDS xy xz yz", 0), 0u) << lines[i + 4];
    double xz, yz;
    std::istringstream(lines[i + 5]) >> f.xlo >> f.xhi >> f.xy;
    std::istringstream(lines[i + 6]) >> f.ylo >> f.yhi >> xz;
    std::istringstream(lines[i + 7]) >> f.zlo >> f.zhi >> yz;
    std::istringstream h(lines[i + 8].substr(std::string("ITEM: ATOMS ").size()));
    for (std::string c; h >> c;) f.cols.push_back(c);
    for (std::size_t r = 0; r < n; ++r) {
      std::istringstream row(lines[i + 9 + r]);
      std::vector<double> v;
      for (double x; row >> x;) v.push_back(x);
      EXPECT_EQ(v.size(), f.cols.size());
      f.rows.push_back(v);
    }
    out.push_back(std::move(f));
    i += 8 + n;
  }
  return out;
}

// R(q) e_k for a unit quaternion (w, x, y, z), body → lab.
Eigen::Vector3d axisOf(double w, double x, double y, double z, int k) {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  return {R[0][k], R[1][k], R[2][k]};
}

}  // namespace

TEST(LiggghtsSuperquadricFixture, ShapeAxisS2PhiAndOmegaFromTheDumpItself) {
  const std::vector<Frame> frames = parse(kFixture);
  ASSERT_GE(frames.size(), 2u);
  const Frame& f0 = frames[0];
  const std::size_t N = f0.rows.size();
  ASSERT_GT(N, 10u);

  // the dump's own shape: semi-axes, the odd one out is the long axis, α = c/a, blockiness
  const std::size_t sx = f0.col("shapex"), sy = f0.col("shapey"), sz = f0.col("shapez");
  const std::size_t b1 = f0.col("blockiness1"), b2 = f0.col("blockiness2"), idc = f0.col("id");
  int longAxis = -1;
  double alphaMin = 1e300, alphaMax = 0, smin = 1e300, smax = 0;
  std::map<long, std::vector<double>> shapeOf;
  for (const auto& r : f0.rows) {
    const double s[3] = {r[sx], r[sy], r[sz]};
    int odd = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(s[(k + 1) % 3] - s[(k + 2) % 3]) < 1e-9 * s[k] && std::abs(s[k] - s[(k + 1) % 3]) > 1e-6 * s[k])
        odd = k;
    ASSERT_GE(odd, 0) << "grain " << r[idc] << " is not axisymmetric";
    if (longAxis < 0) longAxis = odd;
    EXPECT_EQ(odd, longAxis);
    const double a = s[(odd + 1) % 3], c = s[odd];
    alphaMin = std::min(alphaMin, c / a);
    alphaMax = std::max(alphaMax, c / a);
    smin = std::min(smin, a);
    smax = std::max(smax, a);
    EXPECT_EQ(r[b1], 2.0);
    EXPECT_EQ(r[b2], 2.0);
    shapeOf[static_cast<long>(r[idc])] = {a, c};
  }
  EXPECT_EQ(longAxis, 2);                 // the deck's templates are a a c: body z
  EXPECT_NEAR(alphaMax, alphaMin, 1e-6);  // polydisperse at fixed α
  EXPECT_GT(smax / smin, 1.3);            // 0.8 … 1.2 (15 bins, midpoints 0.813 … 1.187)

  ImportConfig cfg;
  cfg.format = "liggghts";
  cfg.shear_rate = kShearRate;
  cfg.timestep = kTimestep;
  const ImportedRun run = importTrajectory({kFixture}, cfg);
  ASSERT_EQ(run.snapshots.frames(), frames.size());
  EXPECT_EQ(run.strainFrom, "time");
  for (std::size_t k = 0; k < frames.size(); ++k)
    EXPECT_NEAR(run.snapshots.strain[k], kShearRate * kTimestep * static_cast<double>(frames[k].step - frames[0].step), 1e-9);
  EXPECT_EQ(run.shape, "spheroid");
  EXPECT_EQ(run.longAxis, "z");
  EXPECT_NEAR(run.alpha, 0.5 * (alphaMin + alphaMax), 1e-9);
  EXPECT_NEAR(run.alpha, 3.0, 1e-6);
  EXPECT_EQ(run.n1, 2.0);
  EXPECT_EQ(run.n2, 2.0);
  ASSERT_EQ(run.ids.size(), N);
  for (std::size_t i = 0; i < N; ++i) {
    const auto& s = shapeOf.at(static_cast<long>(run.ids[i]));
    EXPECT_NEAR(run.semiAxes[3 * i], s[0], 1e-12 * s[0]);
    EXPECT_NEAR(run.semiAxes[3 * i + 1], s[0], 1e-12 * s[0]);
    EXPECT_NEAR(run.semiAxes[3 * i + 2], s[1], 1e-12 * s[1]);
  }

  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    const std::size_t q1 = f.col("quat1"), q2 = f.col("quat2"), q3 = f.col("quat3"), q4 = f.col("quat4");
    const std::size_t wx = f.col("omegax"), wz = f.col("omegaz");
    std::map<long, std::size_t> rowOf;
    for (std::size_t r = 0; r < f.rows.size(); ++r) rowOf[static_cast<long>(f.rows[r][f.col("id")])] = r;
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    double volume = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const auto& r = f.rows[rowOf.at(static_cast<long>(run.ids[i]))];
      const Eigen::Vector3d u = axisOf(r[q1], r[q2], r[q3], r[q4], longAxis);
      M += u * u.transpose() / static_cast<double>(N);
      const float* ui = run.snapshots.u(k, i);  // float32: u up to sign (u and −u are one axis)
      EXPECT_NEAR(std::abs(ui[0] * u[0] + ui[1] * u[1] + ui[2] * u[2]), 1.0, 1e-6);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(run.snapshots.w(k, i)[c], r[wx + c] / kShearRate, 1e-5 * std::abs(r[wx + c] / kShearRate) + 1e-5);
      }
      (void)wz;
      const auto& s = shapeOf.at(static_cast<long>(run.ids[i]));
      volume += 4.0 / 3.0 * M_PI * s[0] * s[0] * s[1];
    }
    const double lmax = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().maxCoeff();
    const double S2 = 1.5 * (lmax - 1.0 / 3.0);
    EXPECT_NEAR(run.timeSeries.at("S2")[k], S2, 1e-6) << "frame " << k;
    EXPECT_GT(S2, 0.0);
    // LAMMPS's triclinic dump bounds: Lx = (xhi − xlo) − (max(0, xy) − min(0, xy))
    const double Lx = (f.xhi - f.xlo) - (std::max(0.0, f.xy) - std::min(0.0, f.xy));
    const double V = Lx * (f.yhi - f.ylo) * (f.zhi - f.zlo);
    EXPECT_NEAR(run.timeSeries.at("phi")[k], volume / V, 1e-9) << "frame " << k;
  }
}
