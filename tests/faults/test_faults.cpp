// Fault injection: the seventeen ways granlc once broke its contract (README.md "Contract"),
// each reproduced against the binary and kept fixed. Test names carry the case number.
//
//  1 special files at --out     7 concurrent writers          13 messages name the flag
//  2 blown-up DEM state         8 checkpoint path checked     14 directory as --config
//  3 checkpoint integrity       9 tiny values / cost limit    15 resumed-from checkpoint removed
//  4 dem-args vs grid keys     10 plot --out checked early    16 temporaries on SIGTERM / stale
//  5 stale sweep runs          11 equilibrium --u 1e308       17 decimal numbers only
//  6 input overwritten         12 sweep child input error
//
// The unit-level parts (Lees–Edwards wrap of a huge coordinate, the state check) are tested
// on the library; everything else through the granlc binary (tests/support/Subprocess.hpp).
#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/Error.hpp"
#include "dem/LeesEdwardsBox.hpp"
#include "dem/Particles.hpp"
#include "dem/integrate/StateCheck.hpp"
#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"
#include "tests/support/Subprocess.hpp"

namespace {

namespace fs = std::filesystem;
using granlc::testsupport::ChildProcess;

// The binary under test: GRANLC_TEST_BINARY if set (to show a case failing on another build),
// else the one of this build.
std::string binary() {
  const char* other = std::getenv("GRANLC_TEST_BINARY");
  return other != nullptr && *other != '\0' ? std::string(other) : std::string(GRANLC_BINARY);
}
using granlc::testsupport::ProcessResult;
using granlc::testsupport::RunOptions;

// A small sphere run that finishes in well under a second.
const std::vector<std::string> kSmallDem = {"dem", "--grains", "100", "--strain-end", "0.2", "--strain-stats", "0",
                                            "--snapshots", "5", "--quiet"};
// The same grains sheared for long enough (minutes) to be stopped or raced against.
const std::vector<std::string> kLongDem = {"dem", "--grains", "100", "--strain-end", "500", "--strain-stats", "0",
                                           "--snapshots", "5", "--quiet", "--checkpoint-interval", "0.2"};

class Faults : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = granlc::testsupport::makeTempDir("granlc-faults"); }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  ProcessResult run(std::vector<std::string> args, double timeout = 120) const {
    args.insert(args.begin(), binary());
    RunOptions o;
    o.cwd = dir_;
    o.timeoutSeconds = timeout;
    return granlc::testsupport::runProcess(args, o);
  }
  static std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }
  // Nothing but `keep` in the test directory's top level whose name starts with `stem`.
  std::vector<std::string> entries(const std::string& stem) const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string n = e.path().filename().string();
      if (n.rfind(stem, 0) == 0) names.push_back(n);
    }
    return names;
  }
  static std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }
  static std::string bytes(const std::string& file) { return granlc::testsupport::slurp(file); }

  // A checkpoint of a small run stopped after 300 steps.
  std::string makeCheckpoint(const std::string& out) const {
    const ProcessResult r = run(with(kSmallDem, {"--stop-after-steps", "300", "--out", out}));
    EXPECT_EQ(r.exitCode, 130) << r.err;
    const std::string ck = out + ".checkpoint.h5";
    EXPECT_TRUE(fs::exists(path(ck))) << r.err;
    return ck;
  }

  fs::path dir_;
};

// Overwrites `count` doubles of a dataset in place (the HDF5 C API, as a user's h5py would).
void overwriteDoubles(const std::string& file, const std::string& dataset, double value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t s = H5Dget_space(d);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(s));
  std::vector<double> v(n, value);
  ASSERT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
}

// The file offsets of every object header and every contiguous dataset's data in `file`.
struct Boundaries {
  std::vector<haddr_t> at;
};

herr_t collect(hid_t obj, const char* name, const H5O_info_t* info, void* data) {
  auto* b = static_cast<Boundaries*>(data);
  b->at.push_back(info->addr);
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
    if (d >= 0) {
      const haddr_t off = H5Dget_offset(d);
      if (off != HADDR_UNDEF) b->at.push_back(off);
      H5Dclose(d);
    }
  }
  return 0;
}

std::vector<haddr_t> objectBoundaries(const std::string& file) {
  Boundaries b;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return {};
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, collect, &b);
  H5Fclose(f);
  return b.at;
}

// ---------------------------------------------------------------- 1

TEST_F(Faults, Case01SpecialFilesAtOutAreNeverReplaced) {
  const std::string fifo = path("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string target = path("target.h5");
  std::ofstream(target) << "keep";
  const std::string link = path("link.h5");
  fs::create_symlink(target, link);
  fs::create_directory(path("adir"));
  std::vector<std::string> specials = {fifo, link, path("adir")};
  if (::geteuid() == 0) {
    const std::string dev = path("null");
    ASSERT_EQ(::mknod(dev.c_str(), S_IFCHR | 0644, makedev(1, 3)), 0);
    specials.push_back(dev);
  }
  for (const std::string& out : specials) {
    for (const std::vector<std::string>& cmd : {std::vector<std::string>{"equilibrium", "--alpha", "2"},
                                                 std::vector<std::string>{"solve", "--alpha", "2", "--L", "8"}}) {
      struct stat before {};
      ASSERT_EQ(::lstat(out.c_str(), &before), 0);
      const ProcessResult r = run(with(cmd, {"--quiet", "--out", out}));
      EXPECT_EQ(r.exitCode, 2) << out << ": " << r.err;
      EXPECT_NE(r.err.find("out: cannot write"), std::string::npos) << r.err;
      struct stat after {};
      ASSERT_EQ(::lstat(out.c_str(), &after), 0);
      EXPECT_EQ(before.st_mode, after.st_mode) << out << " changed type";
      EXPECT_EQ(before.st_ino, after.st_ino) << out << " was replaced";
    }
  }
  EXPECT_EQ(bytes(target), "keep");  // never written through the link
  // Nor through a link at the output's lock file.
  fs::create_symlink(target, path("new.h5.lock"));
  const ProcessResult viaLock = run({"equilibrium", "--quiet", "--out", "new.h5"});
  EXPECT_EQ(viaLock.exitCode, 2) << viaLock.err;
  EXPECT_EQ(bytes(target), "keep");
  // (The system's /dev/null is not used here: a broken build under test would replace it.)
}

// ---------------------------------------------------------------- 2

TEST_F(Faults, Case02HugeTimeStepsAreRefusedBeforeTheRun) {
  for (const char* dt : {"1", "100", "1e20", "1e308"}) {
    const ProcessResult r = run(with(kSmallDem, {"--dt", dt, "--out", "x.h5"}), 30);
    EXPECT_EQ(r.exitCode, 2) << dt << ": " << r.describe() << " " << r.err;
    EXPECT_EQ(firstLine(r.err).rfind("granlc dem: error: dt: must be 0 (automatic) or <=", 0), 0u) << r.err;
    EXPECT_LT(r.seconds, 10.0);
  }
  EXPECT_TRUE(entries("x.h5").empty());
}

TEST_F(Faults, Case02ABlownUpRunStopsWithExit3AndKeepsTheLastGoodCheckpoint) {
  // Compressing 200 spheres to phi 0.99 within one step: the overlaps throw grains across the
  // box in the next step (an accepted but unphysical configuration, as a user could give).
  const std::vector<std::string> violent = {"dem", "--grains", "200", "--strain-end", "1", "--strain-stats", "0",
                                            "--snapshots", "5", "--mode", "volume", "--phi", "0.99",
                                            "--compress-rate", "100", "--dt-fraction", "0.49", "--quiet",
                                            "--out", "b.h5"};
  const ProcessResult first = run(with(violent, {"--stop-after-steps", "1"}), 60);
  ASSERT_EQ(first.exitCode, 130) << first.err;
  const std::string ck = bytes(path("b.h5.checkpoint.h5"));
  const ProcessResult blown = run(with(violent, {"--resume", "b.h5.checkpoint.h5"}), 60);
  EXPECT_EQ(blown.exitCode, 3) << blown.describe() << " " << blown.err;
  EXPECT_NE(blown.err.find("the state blew up"), std::string::npos) << blown.err;
  EXPECT_NE(blown.err.find("the last good checkpoint b.h5.checkpoint.h5 is kept"), std::string::npos) << blown.err;
  EXPECT_FALSE(fs::exists(path("b.h5")));
  EXPECT_EQ(bytes(path("b.h5.checkpoint.h5")), ck);
  EXPECT_TRUE(entries("b.h5.tmp").empty());
}

TEST(FaultsUnit, Case02WrapOfAHugeOrInfiniteCoordinateEnds) {
  using granlc::dem::Vec3;
  const granlc::dem::LeesEdwardsBox box(Vec3(4.0, 8.0, 4.0), 0.1, 1.3);
  for (const double y : {1e20, -1e20, 1e300, -1e308}) {
    Vec3 x(1.0, y, 1.0), v(0.0, 0.0, 0.0);
    box.wrap(x, v);  // returns (an endless loop before)
    EXPECT_TRUE(std::isfinite(x.y()) || std::isnan(x.x()));
  }
  // Box heights that are not powers of two, where y - floor(y/L) L is not exact.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> height(3.0, 30.0), exponent(20.0, 308.0);
  for (int k = 0; k < 2000; ++k) {
    const granlc::dem::LeesEdwardsBox b(Vec3(4.0, height(rng), 4.0), 0.1, 1.3);
    Vec3 x(1.0, (k % 2 ? -1.0 : 1.0) * std::pow(10.0, exponent(rng)), 1.0), v(0.0, 0.0, 0.0);
    b.wrap(x, v);
    EXPECT_GE(x.y(), 0.0);
    EXPECT_LE(x.y(), b.lengths().y());
  }
  Vec3 x(1.0, std::numeric_limits<double>::infinity(), 1.0), v(0.0, 0.0, 0.0);
  box.wrap(x, v);
  Vec3 n(std::nan(""), std::nan(""), std::nan("")), w(0.0, 0.0, 0.0);
  box.wrap(n, w);
  // An ordinary coordinate is wrapped exactly as before: one box height down, offset back.
  Vec3 y(1.0, 8.5, 1.0), u(0.0, 0.0, 0.0);
  box.wrap(y, u);
  EXPECT_DOUBLE_EQ(y.y(), 0.5);
  EXPECT_DOUBLE_EQ(y.x(), 4.0 + 1.0 - 1.3);
  EXPECT_DOUBLE_EQ(u.x(), -0.1 * 8.0);
}

TEST(FaultsUnit, Case02StateCheckCatchesNonFiniteAndRunawayGrains) {
  using granlc::dem::Vec3;
  granlc::dem::Particles p;
  p.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    p.id[i] = i + 1;
    p.x[i] = Vec3(1.0 + static_cast<double>(i), 1.0, 1.0);
    p.v[i] = Vec3::Zero();
    p.omega[i] = Vec3::Zero();
    p.q[i] = granlc::dem::Quat::Identity();
  }
  const granlc::dem::LeesEdwardsBox box(Vec3(8.0, 8.0, 8.0), 0.0);
  const double dt = 1e-3, skin = 0.3;
  EXPECT_NO_THROW(granlc::dem::StateCheck::require(p, box, dt, skin));
  p.v[1] = Vec3(0.0, 0.49 * skin / dt, 0.0);  // just under half the skin per step
  EXPECT_NO_THROW(granlc::dem::StateCheck::require(p, box, dt, skin));
  p.v[1] = Vec3(0.0, 0.51 * skin / dt, 0.0);
  EXPECT_THROW(granlc::dem::StateCheck::require(p, box, dt, skin), granlc::NumericalError);
  p.v[1] = Vec3::Zero();
  p.x[2].z() = std::nan("");
  EXPECT_THROW(granlc::dem::StateCheck::require(p, box, dt, skin), granlc::NumericalError);
  p.x[2].z() = 1.0;
  p.omega[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(granlc::dem::StateCheck::require(p, box, dt, skin), granlc::NumericalError);
}

// ---------------------------------------------------------------- 3

TEST_F(Faults, Case03TamperedCheckpointsAreRefused) {
  const std::string ck = makeCheckpoint("run.h5");
  const std::string pristine = bytes(path(ck));
  const auto restore = [&] { std::ofstream(path(ck), std::ios::binary) << pristine; };
  const auto resume = [&] { return run(with(kSmallDem, {"--resume", ck, "--out", "run.h5"}), 60); };
  // NaN, a finite change and garbage in the state and in the stored time series.
  for (const auto& [dataset, value] : std::vector<std::pair<std::string, double>>{
           {"/particles/x", std::nan("")}, {"/particles/x", 1e300}, {"/particles/v", 0.5},
           {"/timeseries/Pyy", 1234.5}, {"/box/offset", std::nan("")}}) {
    restore();
    overwriteDoubles(path(ck), dataset, value);
    const ProcessResult r = resume();
    EXPECT_EQ(r.exitCode, 2) << dataset << " = " << value << ": " << r.describe() << " " << r.err;
    EXPECT_NE(r.err.find("checksum mismatch"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("run.h5")));
  }
  // Random bytes over the file's middle.
  restore();
  {
    std::fstream f(path(ck), std::ios::in | std::ios::out | std::ios::binary);
    std::mt19937 rng(7);
    f.seekp(static_cast<std::streamoff>(pristine.size() / 2));
    for (int i = 0; i < 512; ++i) f.put(static_cast<char>(rng() & 0xff));
  }
  const ProcessResult garbage = resume();
  EXPECT_EQ(garbage.exitCode, 2) << garbage.describe() << " " << garbage.err;
  EXPECT_FALSE(fs::exists(path("run.h5")));
  // The untouched checkpoint still resumes.
  restore();
  const ProcessResult ok = resume();
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
}

TEST_F(Faults, Case03CheckpointsTruncatedAtEveryObjectBoundaryAreRefused) {
  const std::string ck = makeCheckpoint("run.h5");
  const std::string pristine = bytes(path(ck));
  std::vector<haddr_t> cuts = objectBoundaries(path(ck));
  ASSERT_GT(cuts.size(), 20u);
  cuts.push_back(0);
  cuts.push_back(pristine.size() - 1);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  int refused = 0;
  for (const haddr_t cut : cuts) {
    if (cut >= pristine.size()) continue;
    for (const haddr_t at : {cut, cut + 1}) {
      if (at >= pristine.size()) continue;
      std::ofstream(path(ck), std::ios::binary | std::ios::trunc) << pristine.substr(0, at);
      const ProcessResult r = run(with(kSmallDem, {"--resume", ck, "--out", "run.h5"}), 60);
      EXPECT_EQ(r.exitCode, 2) << "truncated at " << at << " of " << pristine.size() << ": " << r.describe() << " "
                               << r.err;
      EXPECT_FALSE(fs::exists(path("run.h5")));
      refused += r.exitCode == 2;
    }
  }
  std::cout << "truncated checkpoints refused: " << refused << " cuts at object boundaries\n";
}

// ---------------------------------------------------------------- 4, 5, 12

const std::vector<std::string> kSweep = {"sweep", "--alphas", "1", "--mus", "0,0.5", "--grains", "100",
                                         "--strain-end", "0.2", "--strain-stats", "0", "--snapshots", "5",
                                         "--calibrate", "false", "--quiet"};

TEST_F(Faults, Case04DemArgsMayNotOverrideGridKeys) {
  for (const char* args : {"--mu 0.3", "--alpha 2", "--grains 50", "--seed 4", "--shape rod", "--out x.h5",
                           "--resume a.h5", "--mu=0.3"}) {
    const ProcessResult r = run(with(kSweep, {"--dem-args", args, "--dir", "d"}));
    EXPECT_EQ(r.exitCode, 2) << args << ": " << r.err;
    EXPECT_EQ(firstLine(r.err).rfind("granlc sweep: error: dem-args: --", 0), 0u) << r.err;
    EXPECT_FALSE(fs::exists(path("d/alpha1_mu0.h5"))) << args;
  }
  const ProcessResult ok = run(with(kSweep, {"--dem-args", "--restitution 0.2", "--dir", "d"}));
  ASSERT_EQ(ok.exitCode, 0) << ok.err;
  const granlc::io::H5Input in(path("d/alpha1_mu0.5.h5"));
  EXPECT_EQ(in.attributeDouble("/config", "mu"), 0.5);
  EXPECT_EQ(in.attributeDouble("/config", "restitution"), 0.2);
}

TEST_F(Faults, Case05SweepRestartNeverReusesOrReplacesARunOfOtherParameters) {
  ASSERT_EQ(run(with(kSweep, {"--dir", "d"})).exitCode, 0);
  const std::string before = bytes(path("d/alpha1_mu0.h5"));
  const ProcessResult changed = run(with(kSweep, {"--dir", "d", "--grains", "150"}));
  EXPECT_EQ(changed.exitCode, 2) << changed.err;
  EXPECT_NE(changed.err.find("grains: recorded 100, this sweep 150"), std::string::npos) << changed.err;
  EXPECT_EQ(bytes(path("d/alpha1_mu0.h5")), before);
  const ProcessResult dem = run(with(kSweep, {"--dir", "d", "--dem-args", "--restitution 0.3"}));
  EXPECT_EQ(dem.exitCode, 2) << dem.err;
  // The same sweep again: both points skipped.
  const ProcessResult same = run(with(kSweep, {"--dir", "d", "--json"}));
  ASSERT_EQ(same.exitCode, 0) << same.err;
  EXPECT_NE(same.out.find("\"skipped\":2"), std::string::npos) << same.out;
}

TEST_F(Faults, Case05SweepResumesAnUnfinishedPointFromItsCheckpoint) {
  // A checkpoint of point 1 (mu 0.5, seed 2) as the sweep would have left it when killed.
  const std::vector<std::string> point = {"dem", "--shape", "sphere", "--mu", "0.5", "--grains", "100",
                                          "--strain-end", "0.2", "--strain-stats", "0", "--snapshots", "5",
                                          "--seed", "2", "--quiet"};
  fs::create_directory(path("d"));
  const ProcessResult stop = run(with(point, {"--stop-after-steps", "200", "--out", "d/alpha1_mu0.5.h5"}));
  ASSERT_EQ(stop.exitCode, 130) << stop.err;
  const ProcessResult ref = run(with(point, {"--out", "ref.h5"}));
  ASSERT_EQ(ref.exitCode, 0) << ref.err;
  const ProcessResult sweep = run(with(kSweep, {"--dir", "d"}));
  ASSERT_EQ(sweep.exitCode, 0) << sweep.err;
  EXPECT_FALSE(fs::exists(path("d/alpha1_mu0.5.h5.checkpoint.h5")));
  const granlc::io::H5Input a(path("d/alpha1_mu0.5.h5")), b(path("ref.h5"));
  EXPECT_EQ(a.readDoubles("/timeseries/Pyy"), b.readDoubles("/timeseries/Pyy"));  // resumed bitwise
  EXPECT_EQ(a.readDoubles("/snapshots/orientation"), b.readDoubles("/snapshots/orientation"));
  // A checkpoint of another configuration is refused, not overwritten.
  fs::remove(path("d/alpha1_mu0.h5"));
  const ProcessResult other = run(with(point, {"--mu", "0", "--seed", "9", "--stop-after-steps", "100", "--out",
                                               "d/alpha1_mu0.h5"}));
  ASSERT_EQ(other.exitCode, 130) << other.err;
  const std::string ck = bytes(path("d/alpha1_mu0.h5.checkpoint.h5"));
  const ProcessResult refused = run(with(kSweep, {"--dir", "d"}));
  EXPECT_EQ(refused.exitCode, 2) << refused.err;
  EXPECT_NE(refused.err.find("seed: recorded 9, this sweep 1"), std::string::npos) << refused.err;
  EXPECT_EQ(bytes(path("d/alpha1_mu0.h5.checkpoint.h5")), ck);
}

TEST_F(Faults, Case05ASweepStoppedBySigtermContinuesFromTheCheckpoint) {
  const std::vector<std::string> sweep = {"sweep", "--alphas", "1", "--mus", "0.2", "--grains", "100",
                                          "--strain-end", "8", "--strain-stats", "0", "--snapshots", "20",
                                          "--calibrate", "false", "--quiet", "--dir", "d"};
  ChildProcess child;
  RunOptions o;
  o.cwd = dir_;
  child.start(with({binary()}, sweep), o);
  // Wait until the point runs (its lock exists), then a little into its shear.
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(path("d/alpha1_mu0.2.h5.lock")) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(child.sendSignal(SIGTERM)) << "the sweep ended before it could be stopped";
  const ProcessResult stopped = child.wait();
  EXPECT_EQ(stopped.exitCode, 130) << stopped.describe() << " " << stopped.err;
  EXPECT_NE(stopped.err.find("run the same sweep command again"), std::string::npos) << stopped.err;
  ASSERT_TRUE(fs::exists(path("d/alpha1_mu0.2.h5.checkpoint.h5"))) << "the point's checkpoint was not written";
  EXPECT_FALSE(fs::exists(path("d/alpha1_mu0.2.h5")));
  const ProcessResult resumed = run(sweep);
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const ProcessResult ref = run({"dem", "--shape", "sphere", "--mu", "0.2", "--grains", "100", "--strain-end", "8",
                                 "--strain-stats", "0", "--snapshots", "20", "--seed", "1", "--quiet", "--out",
                                 "ref.h5"});
  ASSERT_EQ(ref.exitCode, 0) << ref.err;
  const granlc::io::H5Input a(path("d/alpha1_mu0.2.h5")), b(path("ref.h5"));
  EXPECT_EQ(a.readDoubles("/timeseries/sigma_xy"), b.readDoubles("/timeseries/sigma_xy"));
  EXPECT_EQ(a.readDoubles("/snapshots/orientation"), b.readDoubles("/snapshots/orientation"));
}

TEST_F(Faults, Case12ABadDemArgIsAnInputErrorBeforeAnyRun) {
  for (const char* args : {"--bogus 1", "--restitution 7", "--restitution", "restitution 0.2", "--dt abc"}) {
    const ProcessResult r = run(with(kSweep, {"--dem-args", args, "--dir", "d"}));
    EXPECT_EQ(r.exitCode, 2) << args << ": " << r.err;
    EXPECT_NE(firstLine(r.err).find("dem-args"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(path("d/alpha1_mu0.h5")));
  }
}

// ---------------------------------------------------------------- 6

TEST_F(Faults, Case06AnOutputNeverReplacesAnInput) {
  ASSERT_EQ(run(with(kSmallDem, {"--out", "run.h5"})).exitCode, 0);
  const std::string before = bytes(path("run.h5"));
  fs::create_hard_link(path("run.h5"), path("alias.h5"));
  for (const char* out : {"run.h5", "alias.h5", "./run.h5"}) {
    const ProcessResult r = run({"analyze", "run.h5", "--quiet", "--out", out});
    EXPECT_EQ(r.exitCode, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find("it is the input file"), std::string::npos) << r.err;
    EXPECT_EQ(bytes(path("run.h5")), before);
  }
  const ProcessResult jsd = run({"jsd", "run.h5", "run.h5", "--quiet", "--out", "run.h5"});
  EXPECT_EQ(jsd.exitCode, 2) << jsd.err;
  const ProcessResult resume = run(with(kSmallDem, {"--resume", "run.h5", "--out", "run.h5"}));
  EXPECT_EQ(resume.exitCode, 2) << resume.err;
  // The config file is an input too.
  std::ofstream(path("c.toml")) << "alpha = 2.0\n";
  const ProcessResult cfg = run({"equilibrium", "--config", "c.toml", "--quiet", "--out", "c.toml"});
  EXPECT_EQ(cfg.exitCode, 2) << cfg.err;
  EXPECT_EQ(bytes(path("c.toml")), "alpha = 2.0\n");
  // Two outputs of one run that are one file.
  const ProcessResult same = run(with(kSmallDem, {"--checkpoint", "./new.h5", "--out", "new.h5"}));
  EXPECT_EQ(same.exitCode, 2) << same.err;
  EXPECT_NE(same.err.find("checkpoint: './new.h5' is also the out file of this run"), std::string::npos) << same.err;
  EXPECT_EQ(bytes(path("run.h5")), before);
}

// ---------------------------------------------------------------- 7, 8

TEST_F(Faults, Case07ASecondWriterOfTheSameOutputIsRefused) {
  ChildProcess first;
  RunOptions o;
  o.cwd = dir_;
  first.start(with(with({binary()}, kLongDem), {"--seed", "1", "--out", "run.h5"}), o);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(path("run.h5.checkpoint.h5")) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(path("run.h5.checkpoint.h5")));
  const ProcessResult second = run(with(kLongDem, {"--seed", "2", "--out", "run.h5"}), 60);
  EXPECT_EQ(second.exitCode, 2) << second.err;
  EXPECT_NE(second.err.find("is being written by another granlc run"), std::string::npos) << second.err;
  // Another --out but the first run's checkpoint: refused as well.
  const ProcessResult third =
      run(with(kLongDem, {"--seed", "3", "--out", "other.h5", "--checkpoint", "run.h5.checkpoint.h5"}), 60);
  EXPECT_EQ(third.exitCode, 2) << third.err;
  EXPECT_TRUE(fs::exists(path("run.h5.checkpoint.h5")));  // not deleted by the refused runs
  ASSERT_TRUE(first.sendSignal(SIGTERM));
  const ProcessResult stopped = first.wait();
  EXPECT_EQ(stopped.exitCode, 130) << stopped.err;
  EXPECT_TRUE(fs::exists(path("run.h5.checkpoint.h5")));
  // The lock ended with its holder: the same output is free again.
  const ProcessResult next = run(with(kSmallDem, {"--out", "run.h5"}));
  EXPECT_EQ(next.exitCode, 0) << next.err;
}

TEST_F(Faults, Case08EveryOutputPathIsCheckedBeforeTheRun) {
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--checkpoint", "nonexist/ck.h5"},
                                               std::vector<std::string>{"--dump", "nonexist/d.dump"}}) {
    const ProcessResult r = run(with(kLongDem, with(bad, {"--out", "run.h5"})), 30);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_NE(r.err.find("directory 'nonexist' does not exist"), std::string::npos) << r.err;
    EXPECT_LT(r.seconds, 10.0);  // before the run, not when the first checkpoint is due
  }
}

// ---------------------------------------------------------------- 9

TEST_F(Faults, Case09TinyValuesAndCostlyRunsAreRefusedBeforeTheRun) {
  for (const std::vector<std::string>& tiny :
       {std::vector<std::string>{"--dt", "1e-320"}, std::vector<std::string>{"--inertial-number", "1e-320"},
        std::vector<std::string>{"--shear-rate", "1e-320"}, std::vector<std::string>{"--inertial-number", "1e-300"},
        std::vector<std::string>{"--shear-rate", "1e-300"}, std::vector<std::string>{"--dt", "1e-300"}}) {
    const ProcessResult r = run(with(kSmallDem, with(tiny, {"--out", "x.h5"})), 30);
    EXPECT_EQ(r.exitCode, 2) << tiny[0] << " " << tiny[1] << ": " << r.describe() << " " << r.err;
    EXPECT_LT(r.seconds, 10.0);
  }
  const ProcessResult costly =
      run(with(kSmallDem, {"--strain-end", "1e6", "--sample-strain", "10", "--out", "x.h5"}), 30);
  // Many grains: refused before their (costly) insertion.
  const ProcessResult many = run(with(kSmallDem, {"--grains", "1000000", "--max-grain-steps", "1e6", "--out", "x.h5"}), 30);
  EXPECT_EQ(many.exitCode, 2) << many.err;
  EXPECT_LT(many.seconds, 10.0);
  EXPECT_EQ(costly.exitCode, 2) << costly.err;
  EXPECT_EQ(firstLine(costly.err).rfind("granlc dem: error: max-grain-steps: must be >=", 0), 0u) << costly.err;
}

TEST_F(Faults, Case09TheStepLimitStopsARunThatResumesBitwise) {
  ASSERT_EQ(run(with(kSmallDem, {"--out", "ref.h5"})).exitCode, 0);
  // The shear alone needs 100 x 2382 grain-steps (accepted); the compression before it takes
  // more than 18 steps.
  const ProcessResult limited = run(with(kSmallDem, {"--max-grain-steps", "240000", "--out", "run.h5"}));
  EXPECT_EQ(limited.exitCode, 3) << limited.err;
  EXPECT_NE(limited.err.find("reached max-grain-steps = 240000"), std::string::npos) << limited.err;
  EXPECT_FALSE(fs::exists(path("run.h5")));
  ASSERT_TRUE(fs::exists(path("run.h5.checkpoint.h5")));
  const ProcessResult resumed = run(with(kSmallDem, {"--resume", "run.h5.checkpoint.h5", "--out", "run.h5"}));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const granlc::io::H5Input a(path("run.h5")), b(path("ref.h5"));
  EXPECT_EQ(a.readDoubles("/timeseries/Pyy"), b.readDoubles("/timeseries/Pyy"));
  EXPECT_EQ(a.readDoubles("/snapshots/omega"), b.readDoubles("/snapshots/omega"));
}

// ---------------------------------------------------------------- 10

TEST_F(Faults, Case10DrawingCommandsCheckOutBeforeRendering) {
  ASSERT_EQ(run({"solve", "--alpha", "2", "--L", "8", "--quiet", "--out", "s.h5"}).exitCode, 0);
  fs::create_directory(path("ro"));
  fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
  std::vector<std::string> outs = {"nonexist/p.png", "fifo.png"};
  ASSERT_EQ(::mkfifo(path("fifo.png").c_str(), 0644), 0);
  ASSERT_EQ(::mkfifo(path("fifo.html").c_str(), 0644), 0);
  if (::geteuid() != 0) outs.push_back("ro/p.png");  // root writes anywhere
  for (const std::string& out : outs) {
    const ProcessResult plot = run({"plot", "s.h5", "--kind", "distribution", "--quiet", "--out", out}, 60);
    EXPECT_EQ(plot.exitCode, 2) << out << ": " << plot.err;
    EXPECT_EQ(granlc::testsupport::lines(plot.err).size(), 1u) << plot.err;  // no traceback
    EXPECT_LT(plot.seconds, 5.0);
    const ProcessResult report = run({"report", ".", "--quiet", "--out", out.substr(0, out.size() - 3) + "html"}, 60);
    EXPECT_EQ(report.exitCode, 2) << out << ": " << report.err;
    const ProcessResult cmp = run({"compare-experiment", "--hist", GRANLC_SOURCE_DIR "/data/missing.csv", "--alpha",
                                   "3", "--phi", "0.6", "--quiet", "--out", out}, 60);
    EXPECT_EQ(cmp.exitCode, 2) << out << ": " << cmp.err;
    EXPECT_NE(cmp.err.find("out: cannot write"), std::string::npos) << cmp.err;
  }
}

// ---------------------------------------------------------------- 11, 13, 14, 17

TEST_F(Faults, Case11SteepStrengthsAreRefusedNamingU) {
  for (const char* u : {"1e308", "1e20", "-1e20", "1,1e300"}) {
    const ProcessResult r = run({"equilibrium", "--u", u, "--quiet", "--out", "e.h5"});
    EXPECT_EQ(r.exitCode, 2) << u << ": " << r.err;
    EXPECT_EQ(firstLine(r.err).rfind("granlc equilibrium: error: u: must be", 0), 0u) << r.err;
  }
}

TEST_F(Faults, Case13HugeValuesAreRefusedNamingTheFlag) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"solve", "--alpha", "1e308"}, "granlc solve: error: alpha: must be"},
      {{"equilibrium", "--alpha", "1e308"}, "granlc equilibrium: error: alpha: must be"},
      {{"jeffery", "--alpha", "1e308"}, "granlc jeffery: error: alpha: must be"},
      {{"compare-experiment", "--alpha", "1e308", "--phi", "0.6", "--hist", "h.csv", "--out", "c.png"},
       "granlc compare-experiment: error: alpha: must be"},
      {with(kSmallDem, {"--inertial-number", "1e308"}), "granlc dem: error: inertial-number: must be"},
      {with(kSmallDem, {"--pressure", "1e308"}), "granlc dem: error: pressure: must be"},
      {with(kSmallDem, {"--kappa", "1e308"}), "granlc dem: error: kappa: must be"},
      {with(kSmallDem, {"--shear-rate", "1e308"}), "granlc dem: error: shear-rate: must be"},
  };
  for (const auto& [args, start] : cases) {
    const ProcessResult r = run(with(args, {"--quiet"}), 60);
    EXPECT_EQ(r.exitCode, 2) << args[0] << " " << args[2] << ": " << r.err;
    EXPECT_EQ(firstLine(r.err).rfind(start, 0), 0u) << r.err;
  }
}

TEST_F(Faults, Case14ADirectoryOrFifoIsNotAConfigFile) {
  fs::create_directory(path("cfg"));
  ASSERT_EQ(::mkfifo(path("fifo.toml").c_str(), 0644), 0);
  for (const char* cfg : {"cfg", "fifo.toml"}) {
    const ProcessResult r = run({"solve", "--config", cfg, "--quiet"}, 30);
    EXPECT_EQ(r.exitCode, 2) << cfg << ": " << r.describe() << " " << r.err;
    EXPECT_NE(r.err.find("cannot read config file"), std::string::npos) << r.err;
  }
}

TEST_F(Faults, Case17NumbersAreDecimal) {
  for (const char* v : {"0x10", "0X10", "0x1p4", "inf", "nan", "1e400", "1e-320", "1e-400", "16.0.0", "1 6", "e5", "."}) {
    const ProcessResult r = run({"solve", "--alpha", v, "--quiet", "--out", "s.h5"});
    EXPECT_EQ(r.exitCode, 2) << v << ": " << r.err;
    EXPECT_EQ(firstLine(r.err).rfind("granlc solve: error: alpha: must be", 0), 0u) << r.err;
  }
  for (const char* v : {"0x10", "1e400"}) {
    const ProcessResult r = run({"solve", "--L", v, "--quiet", "--out", "s.h5"});
    EXPECT_EQ(r.exitCode, 2) << v << ": " << r.err;
  }
  // An underflowing value is not silently 0 (which means "automatic" for dem's dt).
  const ProcessResult dt = run({"dem", "--dt", "1e-400", "--print-config"});
  EXPECT_EQ(dt.exitCode, 2) << dt.out;
  EXPECT_FALSE(fs::exists(path("s.h5")));
}

// ---------------------------------------------------------------- 15, 16

TEST_F(Faults, Case15TheCheckpointAResumedRunStartedFromIsRemoved) {
  const std::string ck = makeCheckpoint("run.h5");
  fs::rename(path(ck), path("saved.h5"));
  const ProcessResult r = run(with(kSmallDem, {"--resume", "saved.h5", "--out", "run.h5"}));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_FALSE(fs::exists(path("saved.h5")));
  EXPECT_FALSE(fs::exists(path("run.h5.checkpoint.h5")));
  // The default case: resumed from <out>.checkpoint.h5 itself.
  fs::remove(path("run.h5"));
  const std::string ck2 = makeCheckpoint("run.h5");
  ASSERT_EQ(run(with(kSmallDem, {"--resume", ck2, "--out", "run.h5"})).exitCode, 0);
  EXPECT_FALSE(fs::exists(path(ck2)));
}

TEST_F(Faults, Case16SigtermLeavesNoTemporaryAndStaleOnesAreCleared) {
  // The uncalibrated default solve takes seconds: stop it once its temporary exists.
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"solve", "--out", "s.h5"},
        std::vector<std::string>{"equilibrium", "--kernel", "gaussian-overlap", "--lmax", "400", "--out", "e.h5"}}) {
    ChildProcess child;
    RunOptions o;
    o.cwd = dir_;
    child.start(with({binary()}, cmd), o);
    const auto t0 = std::chrono::steady_clock::now();
    bool seen = false;
    while (!seen && child.running() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(30)) {
      seen = !entries(cmd.back() + ".tmp.").empty();
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!seen) {
      // The default solve takes seconds: its temporary must be seen.
      EXPECT_NE(cmd[0], "solve") << "solve finished before its temporary was seen";
      std::cout << cmd[0] << " finished before its temporary was seen; nothing to interrupt\n";
      continue;
    }
    child.sendSignal(SIGTERM);
    const ProcessResult r = child.wait();
    EXPECT_EQ(r.signal, SIGTERM) << r.describe() << " " << r.err;
    EXPECT_TRUE(entries(cmd.back() + ".tmp.").empty()) << cmd[0];
    EXPECT_TRUE(entries(cmd.back() + ".lock").empty()) << cmd[0];
  }
  // A temporary of a SIGKILLed run (a pid that no longer exists) is removed by the next run.
  const std::string stale = path("e2.h5.tmp.999999999");
  std::ofstream(stale) << "half a file";
  const std::string live = path("e2.h5.tmp." + std::to_string(::getpid()));  // alive: kept
  std::ofstream(live) << "another run's";
  ASSERT_EQ(run({"equilibrium", "--alpha", "2", "--quiet", "--out", "e2.h5"}).exitCode, 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

}  // namespace
