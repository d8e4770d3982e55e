// Modes and options of `granlc solve`, end to end (the built executable, GRANLC_BINARY), in a
// private temporary directory:
//   (a) mode = strain is restartable: strain 1, then strain 1 more from the output file
//       (--initial file), gives the coefficients of one run over strain 2 (to the CVODE
//       tolerance), on the nonlinear J̃ = 0 problem (α = 5, φ = 0.6, D̃_r = 0.1, L = 48)
//       from the perturbed isotropic start, while the order is still growing;
//   (b) a file start from a converged steady state is recognised as steady at once;
//   (c) KINSOL and CVODE give the same S2 on the J̃ = 0 problem (and the Maier–Saupe S2eq);
//   (d) --print-config output read back with --config reproduces /solution/coefficients
//       bit for bit (and prints the same configuration again);
//   (e) the JSON summary has Pi = null where the equilibrium theory is isotropic
//       (S2eq = 0: α = 2, φ = 0.6, the default drive), a finite Pi = Pe/(U2 S2eq) otherwise;
//   (f) --L 0 chooses L from tail-tol: the tail meets it, and L is the first attempt that
//       does; an l-max too small for tail-tol is a warning ("under-resolved"), not an error.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/H5Input.hpp"
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::slurp;
using granlc::testsupport::contains;

namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code = -1;
  std::string out, err;
  nlohmann::json json;  // the one-line summary (when --json was given and it parsed)
};

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

double maxAbs(const std::vector<double>& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

// The J̃ = 0 equilibrium problem of docs/model.md §2.1 (α = 5, φ = 0.6 spheroids).
const std::string kEquilibrium = "--drive none --diffusivity constant --dr 0.1 --L 48";

class SolveModesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "granlc-solve-modes-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // granlc solve <args> --json, in the run directory.
  CliRun solve(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && '" GRANLC_BINARY "' solve " + args + " --json >'" +
                            (dir_ / "stdout.txt").string() + "' 2>'" + (dir_ / "stderr.txt").string() + "'";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout.txt");
    r.err = slurp(dir_ / "stderr.txt");
    if (r.code == 0 && !r.out.empty()) r.json = nlohmann::json::parse(r.out, nullptr, false);
    return r;
  }
  // granlc solve <args> --print-config (stdout only).
  std::string printConfig(const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && '" GRANLC_BINARY "' solve " + args + " --print-config >'" +
                            (dir_ / "stdout.txt").string() + "' 2>/dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return slurp(dir_ / "stdout.txt");
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<double> coefficients(const std::string& file) const {
    return granlc::io::H5Input(path(file)).readDoubles("/solution/coefficients");
  }

  fs::path dir_;
};

// (a) strain 1 + strain 1 from the file = strain 2.
TEST_F(SolveModesTest, StrainRunRestartedFromFileEqualsOneRun) {
  const std::string base = kEquilibrium + " --initial perturbed --rtol 1e-10 --atol 1e-14 --mode strain";
  const CliRun r1 = solve(base + " --strain 1 --out s1.h5");
  ASSERT_EQ(r1.code, 0) << r1.err;
  const CliRun r12 = solve(base + " --strain 1 --initial file --initial-file s1.h5 --out s12.h5");
  ASSERT_EQ(r12.code, 0) << r12.err;
  const CliRun r2 = solve(base + " --strain 2 --out s2.h5");
  ASSERT_EQ(r2.code, 0) << r2.err;
  for (const CliRun* r : {&r1, &r12, &r2}) EXPECT_EQ(r->json.at("status"), "strain-reached");

  const auto c1 = coefficients("s1.h5"), c12 = coefficients("s12.h5"), c2 = coefficients("s2.h5");
  ASSERT_EQ(c12.size(), c2.size());
  ASSERT_EQ(c1.size(), c2.size());
  {
    granlc::io::H5Input a(path("s12.h5")), b(path("s2.h5"));
    EXPECT_EQ(a.readInts("/solution/degree"), b.readInts("/solution/degree"));
    EXPECT_EQ(a.readInts("/solution/order"), b.readInts("/solution/order"));
    EXPECT_EQ(a.attributeString("/config", "initial"), "file");
  }
  const double scale = maxAbs(c2);
  const double restart = maxAbsDiff(c12, c2) / scale;
  const double moved = maxAbsDiff(c1, c2) / scale;  // what the second unit of strain changed
  const double s2a = r1.json.at("S2").get<double>(), s2b = r12.json.at("S2").get<double>(),
               s2c = r2.json.at("S2").get<double>();
  std::printf("[ modes ] strain 1: S2 %.10f; 1 + 1 from file: S2 %.12f; 2 at once: S2 %.12f; max |dc|/max|c| %.2e "
              "(the second strain unit moved them by %.2e)\n",
              s2a, s2b, s2c, restart, moved);
  EXPECT_GT(s2c, 2.0 * s2a);  // the order is still growing, nonlinearly: a real test of the restart
  EXPECT_GT(moved, 1e-2);
  EXPECT_LE(restart, 1e-7);
  EXPECT_NEAR(s2b, s2c, 1e-7 * s2c);
}

// (b) A converged steady state read back as the initial state is steady at once.
TEST_F(SolveModesTest, FileStartFromSteadyStateConvergesImmediately) {
  const CliRun first = solve(kEquilibrium + " --method cvode --rtol 1e-10 --atol 1e-14 --steady-tol 1e-10 --out st.h5");
  ASSERT_EQ(first.code, 0) << first.err;
  ASSERT_EQ(first.json.at("status"), "steady");
  const long firstSteps = first.json.at("steps").get<long>();
  const auto c0 = coefficients("st.h5");
  for (const std::string method : {"cvode", "kinsol"}) {
    SCOPED_TRACE(method);
    const CliRun r = solve(kEquilibrium + " --method " + method + " --initial file --initial-file st.h5 --out again.h5");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.json.at("status"), "steady");
    const long steps = r.json.at("steps").get<long>(), rhs = r.json.at("rhs_evals").get<long>();
    granlc::io::H5Input in(path("again.h5"));
    const double strain = in.attributeDouble("/solution", "strain");
    const double d = maxAbsDiff(coefficients("again.h5"), c0) / c0[0];
    std::printf("[ modes ] steady start (%s): %ld steps, %ld rhs, strain %.3g, max |dc|/f00 %.2e (first solve: %ld steps, %ld rhs)\n",
                method.c_str(), steps, rhs, strain, d, firstSteps, first.json.at("rhs_evals").get<long>());
    // One step (CVODE's first step is sized from the tiny rate, so its strain is arbitrary)
    // or no step at all (KINSOL: the residual is already below tolerance).
    EXPECT_LE(steps, 2);
    EXPECT_LE(rhs, 50);
    EXPECT_LE(d, 1e-9);
    EXPECT_EQ(in.attributeString("/solution", "method"), method);
  }
}

// (c) KINSOL and CVODE on the J̃ = 0 problem: the same S2 (and the Maier–Saupe value).
TEST_F(SolveModesTest, KinsolAndCvodeAgreeOnEquilibrium) {
  const CliRun k = solve(kEquilibrium + " --method kinsol --out k.h5");
  ASSERT_EQ(k.code, 0) << k.err;
  const CliRun c = solve(kEquilibrium + " --method cvode --out c.h5");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(k.json.at("status"), "steady");
  EXPECT_EQ(c.json.at("status"), "steady");
  EXPECT_EQ(granlc::io::H5Input(path("k.h5")).attributeString("/solution", "method"), "kinsol");
  EXPECT_EQ(granlc::io::H5Input(path("c.h5")).attributeString("/solution", "method"), "cvode");
  const double sk = k.json.at("S2").get<double>(), sc = c.json.at("S2").get<double>();
  const double eq = k.json.at("S2eq").get<double>();
  std::printf("[ modes ] J = 0: S2 kinsol %.15f (%ld rhs), cvode %.15f (%ld steps), S2eq %.15f\n", sk,
              k.json.at("rhs_evals").get<long>(), sc, c.json.at("steps").get<long>(), eq);
  EXPECT_NEAR(sk, sc, 1e-9);
  EXPECT_NEAR(sk, eq, 1e-9);
  EXPECT_NEAR(k.json.at("S4").get<double>(), c.json.at("S4").get<double>(), 1e-9);
  EXPECT_NEAR(k.json.at("eta_deg").get<double>(), 0.0, 1e-9);  // the director is pinned at the start
}

// (d) --print-config → --config reproduces the run exactly.
TEST_F(SolveModesTest, PrintedConfigReproducesCoefficients) {
  // Values that do not round-trip through a short decimal representation.
  const std::string args =
      "--drive none --diffusivity constant --dr 0.1234567890123457 --alpha 4.567890123456789 "
      "--phi 0.5876543210987654 --initial-angle 7.300000000000001 --L 24 --method cvode --steady-tol 1e-9";
  const std::string toml = printConfig(args);
  ASSERT_TRUE(contains(toml, "alpha")) << toml;
  const fs::path cfg = dir_ / "cfg.toml";
  std::ofstream(cfg) << toml;
  EXPECT_EQ(printConfig("--config '" + cfg.string() + "'"), toml);  // re-printed identically

  const CliRun a = solve(args + " --out a.h5");
  ASSERT_EQ(a.code, 0) << a.err;
  const CliRun b = solve("--config '" + cfg.string() + "' --out b.h5");
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ca = coefficients("a.h5"), cb = coefficients("b.h5");
  ASSERT_EQ(ca.size(), cb.size());
  EXPECT_TRUE(ca == cb) << "max |dc| " << maxAbsDiff(ca, cb);
  granlc::io::H5Input in(path("b.h5"));
  EXPECT_EQ(in.attributeDouble("/config", "alpha"), 4.567890123456789);
  EXPECT_EQ(in.attributeDouble("/config", "dr"), 0.1234567890123457);
  EXPECT_EQ(in.attributeDouble("/config", "phi"), 0.5876543210987654);
  EXPECT_EQ(a.json.at("config"), b.json.at("config"));
  std::printf("[ modes ] print-config round trip: %zu coefficients identical, eta %.12f deg\n", ca.size(),
              b.json.at("eta_deg").get<double>());
}

// (e) Pi is null (JSON) / NaN with Pi_defined = 0 (file) where S2eq = 0, finite otherwise.
TEST_F(SolveModesTest, PiIsNullWhereEquilibriumIsIsotropic) {
  const CliRun iso = solve("--alpha 2 --out iso.h5");  // default drive, tube diffusivity, automatic L
  ASSERT_EQ(iso.code, 0) << iso.err;
  const auto& j = iso.json;
  std::printf("[ modes ] alpha 2: status %s, L %d, S2 %.6f, S2eq %g, Pi %s, Pe %.6g (%.2f s)\n",
              j.at("status").get<std::string>().c_str(), j.at("L").get<int>(), j.at("S2").get<double>(),
              j.at("S2eq").get<double>(), j.at("Pi").dump().c_str(), j.at("Pe").get<double>(),
              j.at("wall_seconds").get<double>());
  EXPECT_EQ(j.at("S2eq").get<double>(), 0.0);
  ASSERT_TRUE(j.contains("Pi"));
  EXPECT_TRUE(j.at("Pi").is_null()) << j.at("Pi");
  EXPECT_TRUE(j.at("Pe").is_number());
  EXPECT_TRUE(std::isfinite(j.at("Pe").get<double>()));
  EXPECT_GT(j.at("Pe").get<double>(), 0.0);
  {
    granlc::io::H5Input in(path("iso.h5"));
    EXPECT_TRUE(std::isnan(in.readDouble("/observables/Pi")));
    EXPECT_EQ(in.attributeInt("/observables", "Pi_defined"), 0);
  }
  // A nematic equilibrium (α = 5) with the default (screened-Jeffery) drive: a finite Pi,
  // Pi = Pe/(U2 S2eq).
  const CliRun nem = solve("--diffusivity constant --dr 0.1 --L 40 --method cvode --rtol 1e-9 --atol 1e-14 --out nem.h5");
  ASSERT_EQ(nem.code, 0) << nem.err;
  const auto& n = nem.json;
  ASSERT_TRUE(n.at("Pi").is_number()) << n.at("Pi");
  const double pi = n.at("Pi").get<double>(), pe = n.at("Pe").get<double>();
  const double u2 = n.at("U2").get<double>(), s2eq = n.at("S2eq").get<double>();
  std::printf("[ modes ] alpha 5, screened Jeffery, Dr 0.1: Pi %.6e, Pe %.6e, U2 %.6f, S2eq %.6f\n", pi, pe, u2, s2eq);
  EXPECT_TRUE(std::isfinite(pi));
  EXPECT_GT(pi, 0.0);
  EXPECT_GT(s2eq, 0.9);
  EXPECT_NEAR(pi, pe / (u2 * s2eq), 1e-12 * pi);
  granlc::io::H5Input in(path("nem.h5"));
  EXPECT_EQ(in.attributeInt("/observables", "Pi_defined"), 1);
  EXPECT_DOUBLE_EQ(in.readDouble("/observables/Pi"), pi);
}

// (f) Automatic L.
TEST_F(SolveModesTest, AutomaticTruncationMeetsTailTolerance) {
  const std::string base = "--drive none --diffusivity constant --dr 0.1 --alpha 3";
  const CliRun r = solve(base + " --L 0 --out auto.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto& j = r.json;
  const double tol = j.at("config").at("tail-tol").get<double>();
  const int L = j.at("L").get<int>();
  granlc::io::H5Input in(path("auto.h5"));
  const auto attemptL = in.readDoubles("/solver/attempt_L");
  const auto attemptTail = in.readDoubles("/solver/attempt_tail");
  std::string seq;
  for (double a : attemptL) {
    seq += ' ';
    seq += std::to_string(static_cast<int>(a));
  }
  std::printf("[ modes ] automatic L (alpha 3, tail-tol %g): L = %d, tail %.2e, attempts:%s; S2 %.10f\n", tol, L,
              j.at("tail").get<double>(), seq.c_str(), j.at("S2").get<double>());
  EXPECT_EQ(j.at("status"), "steady");
  EXPECT_LE(j.at("tail").get<double>(), tol);
  EXPECT_EQ(L % 2, 0);
  EXPECT_LE(L, j.at("config").at("l-max").get<int>());
  ASSERT_FALSE(attemptL.empty());
  ASSERT_EQ(attemptL.size(), attemptTail.size());
  EXPECT_EQ(static_cast<int>(attemptL.back()), L);
  EXPECT_EQ(static_cast<int>(attemptL.front()), j.at("config").at("l-start").get<int>());
  // L is the first attempt that meets the tolerance; attempts grow.
  for (std::size_t i = 0; i + 1 < attemptL.size(); ++i) {
    EXPECT_GT(attemptTail[i], tol) << "attempt L = " << attemptL[i];
    EXPECT_GT(attemptL[i + 1], attemptL[i]);
  }
  EXPECT_LE(attemptTail.back(), tol);
  for (const auto& w : j.at("warnings")) EXPECT_FALSE(contains(w.get<std::string>(), "under-resolved")) << w;

  // l-max below what tail-tol needs: a warning, the run still succeeds at L = l-max.
  const CliRun small = solve(base + " --L 0 --l-max 24 --out small.h5");
  ASSERT_EQ(small.code, 0) << small.err;
  const auto& s = small.json;
  EXPECT_EQ(s.at("L").get<int>(), 24);
  EXPECT_GT(s.at("tail").get<double>(), tol);
  bool warned = false;
  for (const auto& w : s.at("warnings")) warned = warned || contains(w.get<std::string>(), "under-resolved");
  EXPECT_TRUE(warned) << s.at("warnings");
  EXPECT_TRUE(contains(small.err, "under-resolved")) << small.err;
  // The under-resolved answer is still close: S2 converges faster than the tail.
  EXPECT_NEAR(s.at("S2").get<double>(), j.at("S2").get<double>(), 1e-4);
  std::printf("[ modes ] l-max 24: L = %d, tail %.2e, S2 %.10f, warnings %s\n", s.at("L").get<int>(),
              s.at("tail").get<double>(), s.at("S2").get<double>(), s.at("warnings").dump().c_str());
}

}  // namespace
