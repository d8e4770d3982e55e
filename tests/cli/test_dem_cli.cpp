// End-to-end tests of `granlc dem` (the built executable, GRANLC_BINARY), each in a
// private temporary directory:
//   * a short run (N = 200, short strains) exits 0 and writes every dataset of the
//     documented layout (docs/dem.md "Output layout") plus /config with command = "dem";
//   * stop-after-steps (the same path as SIGINT/SIGTERM) exits 130 with a one-line message
//     naming the checkpoint, leaves no output file; --resume finishes the run, and the result
//     equals the uninterrupted run's bit for bit; SIGTERM to a running process does the same;
//   * bad input (an unreachable insertion φ, N < 2, negative μp, e outside (0, 1], κ < 2000
//     without force-kappa, unknown keys, an unreadable or foreign checkpoint, a checkpoint of
//     another configuration) exits 2 with one line naming the parameter and its range, and
//     leaves an earlier result file untouched and no other file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "tests/support/CliHarness.hpp"

using granlc::testsupport::CliRun;
using granlc::testsupport::slurp;
using granlc::testsupport::lines;
using granlc::testsupport::contains;

namespace fs = std::filesystem;

namespace {

const char* kSmall =
    "--grains 200 --strain-end 0.6 --strain-stats 0.3 --snapshots 30 --compress-tol 0.05 --sample-strain 0.01 ";

class DemCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl = (fs::temp_directory_path() / "granlc-dem-cli-XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
    std::string cap = (fs::temp_directory_path() / "granlc-dem-cap-XXXXXX").string();
    ASSERT_NE(::mkdtemp(cap.data()), nullptr);
    cap_ = cap;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
    fs::remove_all(cap_, ec);
  }

  std::string command(const std::string& args) const {
    return "cd '" + dir_.string() + "' && exec '" GRANLC_BINARY "' dem " + args + " >'" + (cap_ / "stdout").string() +
           "' 2>'" + (cap_ / "stderr").string() + "'";
  }
  CliRun collect(int status) const {
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(cap_ / "stdout");
    r.err = slurp(cap_ / "stderr");
    return r;
  }
  CliRun run(const std::string& args) { return collect(std::system(command(args).c_str())); }

  std::set<std::string> entries() const {
    std::set<std::string> v;
    for (const auto& e : fs::directory_iterator(dir_)) v.insert(e.path().filename().string());
    return v;
  }

  fs::path dir_, cap_;
};

}  // namespace

TEST_F(DemCliTest, ShortRunWritesTheDocumentedLayout) {
  const CliRun r = run(std::string(kSmall) + "--json --out run.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 1u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(out[0]);
  std::printf("summary: steps %s, strain %s, phi %s, S2 %s, Pyy %s, steps/s %s\n", j.at("steps").dump().c_str(),
              j.at("strain").dump().c_str(), j.at("phi_final").dump().c_str(), j.value("S2", nlohmann::json()).dump().c_str(),
              j.value("Pyy", nlohmann::json()).dump().c_str(), j.at("steps_per_second").dump().c_str());
  EXPECT_EQ(entries(), std::set<std::string>{"run.h5"});  // the checkpoint is removed at the end
  granlc::io::H5Input in((dir_ / "run.h5").string());
  EXPECT_EQ(in.attributeString("/config", "command"), "dem");
  EXPECT_EQ(in.attributeInt("/config", "grains"), 200);
  EXPECT_EQ(in.attributeString("/config", "diameter-convention"), "volume");
  const std::vector<std::string> datasets = {
      "grains/id", "grains/semi_axes", "grains/mass", "snapshots/strain", "snapshots/orientation", "snapshots/omega",
      "distribution/theta_deg", "distribution/f_tilde", "distribution/f_bar", "profile/theta_deg",
      "profile/omega_tilde", "profile/omega_tilde_err", "profile/count", "autocorrelation/dgamma",
      "autocorrelation/C", "autocorrelation/C_fit", "transients/strain", "transients/S2", "transients/eta_deg",
      "transients/r"};
  for (const auto& d : datasets) EXPECT_TRUE(in.isDataset(d)) << d;
  for (const char* c : {"strain", "time", "stage", "phi", "Lx", "Ly", "Lz", "Pyy", "Pxx", "Pzz", "sigma_xy", "mu_eff",
                        "coordination", "contacts", "sliding_fraction", "ke_trans", "ke_rot", "max_overlap",
                        "neighbor_builds", "newton_failures", "S2", "eta_deg", "r"})
    EXPECT_TRUE(in.isDataset(std::string("timeseries/") + c)) << c;
  for (const char* o : {"S2", "S4", "eta_deg", "r", "phi", "mu_eff", "Pyy", "inertial_number", "coordination",
                        "omega_tilde", "omega_tilde_axis", "dr", "dr_exp", "A_inf", "gamma_r"}) {
    EXPECT_TRUE(in.isDataset(std::string("observables/") + o)) << o;
    EXPECT_TRUE(in.isDataset(std::string("observables/") + o + "_err")) << o;
  }
  EXPECT_EQ(in.dims("snapshots/orientation"), (std::vector<std::size_t>{30, 200, 3}));
  EXPECT_EQ(in.dims("grains/semi_axes"), (std::vector<std::size_t>{200, 3}));
  // Spheres rotate with the flow: ω̃ = −2⟨ω_z⟩/γ̇ is near 1; the packing is dense.
  const double wt = in.readDouble("observables/omega_tilde"), phi = in.readDouble("observables/phi");
  std::printf("omega_tilde %.3f, phi %.4f, mu_eff %.3f\n", wt, phi, in.readDouble("observables/mu_eff"));
  EXPECT_GT(wt, 0.5);
  EXPECT_LT(wt, 1.5);
  EXPECT_GT(phi, 0.5);
  EXPECT_LT(phi, 0.66);
}

TEST_F(DemCliTest, StopAndResumeEqualsTheUninterruptedRun) {
  ASSERT_EQ(run(std::string(kSmall) + "--quiet --out full.h5").code, 0);
  const CliRun stop = run(std::string(kSmall) + "--stop-after-steps 12000 --out part.h5");
  EXPECT_EQ(stop.code, 130) << stop.err;
  const auto errLines = lines(stop.err);
  ASSERT_EQ(errLines.size(), 1u) << stop.err;
  std::printf("%s\n", errLines[0].c_str());
  EXPECT_TRUE(contains(errLines[0], "--resume part.h5.checkpoint.h5")) << errLines[0];
  EXPECT_EQ(entries(), (std::set<std::string>{"full.h5", "part.h5.checkpoint.h5"}));  // no output, no temporary
  const CliRun resumed = run(std::string(kSmall) + "--quiet --resume part.h5.checkpoint.h5 --out part.h5");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  granlc::io::H5Input a((dir_ / "full.h5").string()), b((dir_ / "part.h5").string());
  for (const char* d : {"timeseries/Pyy", "timeseries/Ly", "timeseries/strain", "snapshots/orientation",
                        "snapshots/omega", "observables/S2", "observables/omega_tilde", "observables/Pyy"})
    EXPECT_EQ(a.readDoubles(d), b.readDoubles(d)) << d;
  EXPECT_EQ(a.readInt("run/steps"), b.readInt("run/steps"));
}

TEST_F(DemCliTest, SigtermWritesACheckpointAndExits130) {
  const std::string cmd = command("--grains 300 --strain-end 50 --out sig.h5");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until the set-up line is printed (the handlers are installed before it), then a bit.
  for (int k = 0; k < 600 && !contains(slurp(cap_ / "stdout"), "grains, box"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const CliRun r = collect(status);
  std::printf("%s", r.err.c_str());
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_TRUE(contains(r.err, "stopped by signal")) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "sig.h5"));
  EXPECT_TRUE(fs::exists(dir_ / "sig.h5.checkpoint.h5"));
  granlc::io::H5Input ck((dir_ / "sig.h5.checkpoint.h5").string());
  EXPECT_EQ(ck.attributeString("/checkpoint", "format"), "granlc-dem-checkpoint");
}

TEST_F(DemCliTest, BadInputIsOneLineExit2AndNothingOverwritten) {
  {  // an earlier result that must survive every failed run
    std::ofstream f(dir_ / "keep.h5");
    f << "earlier result";
  }
  {  // a foreign HDF5 file and a text file
    granlc::io::H5Output h((dir_ / "foreign.h5").string());
    h.write("x", 1.0);
    h.commit();
    std::ofstream t(dir_ / "text.h5");
    t << "not hdf5";
    std::ofstream c(dir_ / "bad.toml");
    c << "grains = 200\nno-such-key = 3\n";
  }
  const auto before = entries();
  struct Case {
    std::string args, mustContain;
  };
  const std::vector<Case> cases = {
      {"--insertion sequential --phi-insert 0.5", "phi-insert"},
      {"--phi-insert 0.7", "phi-insert"},
      {"--grains 1", "grains"},
      {"--mode volume --compression none", "compression"},
      {"--radius-cap-basis pair-volume-equivalent", "radius-cap-basis"},  // spheres: R* is their radius
      // the compressed box below one neighbour cutoff (docs/dem.md "Small boxes"): the number that would do
      {"--shape spheroid --alpha 5 --grains 60", "grains: must be >= "},
      {"--mu -0.1", "mu"},
      {"--mu 101", "mu"},
      {"--restitution 0", "restitution"},
      {"--restitution 1.5", "restitution"},
      {"--kappa 1500", "kappa"},
      {"--config bad.toml", "no-such-key"},
      {"--resume missing.h5", "missing.h5"},
      {"--resume text.h5", "text.h5"},
      {"--resume foreign.h5", "not a granlc dem checkpoint"},
  };
  for (const Case& c : cases) {
    const CliRun q = run(c.args + " --out keep.h5");
    const auto errLines = lines(q.err);
    std::printf("%-45s -> %d: %s\n", c.args.c_str(), q.code, errLines.empty() ? "" : errLines[0].c_str());
    EXPECT_EQ(q.code, 2) << c.args << ": " << q.err;
    EXPECT_EQ(errLines.size(), 1u) << c.args << ": " << q.err;
    EXPECT_TRUE(contains(q.err, c.mustContain)) << c.args << ": " << q.err;
    EXPECT_EQ(slurp(dir_ / "keep.h5"), "earlier result") << c.args;
    EXPECT_EQ(entries(), before) << c.args;
  }
  // An unknown flag: CLI11's usage error (exit 2, the flag named; CLI11 adds a second line
  // "Run with --help for more information.").
  const CliRun flag = run("--no-such-key 3 --out keep.h5");
  EXPECT_EQ(flag.code, 2);
  EXPECT_TRUE(contains(flag.err, "--no-such-key")) << flag.err;
  EXPECT_EQ(slurp(dir_ / "keep.h5"), "earlier result");
  // Range messages name the allowed range.
  EXPECT_TRUE(contains(run("--mu -1 --out keep.h5").err, "[0, 100]"));
  EXPECT_TRUE(contains(run("--restitution 2 --out keep.h5").err, "(0, 1]"));
  EXPECT_TRUE(contains(run("--kappa 1000 --out keep.h5").err, ">= 2000"));
  // force-kappa accepts κ < 2000 (it is only checked here, not run to the end).
  const CliRun forced = run("--kappa 1500 --force-kappa true --print-config");
  EXPECT_EQ(forced.code, 0) << forced.err;
}

TEST_F(DemCliTest, ResumeWithAnotherConfigurationIsRefused) {
  const CliRun stop = run(std::string(kSmall) + "--stop-after-steps 200 --out a.h5");
  ASSERT_EQ(stop.code, 130) << stop.err;
  const CliRun other = run(std::string(kSmall) + "--mu 0.2 --resume a.h5.checkpoint.h5 --out a.h5");
  EXPECT_EQ(other.code, 2);
  std::printf("%s", other.err.c_str());
  EXPECT_EQ(lines(other.err).size(), 1u);
  EXPECT_TRUE(contains(other.err, "mu = 0.5")) << other.err;
  EXPECT_FALSE(fs::exists(dir_ / "a.h5"));
}

namespace {

// A box the barostat compresses below one neighbour cutoff during the run (soft grains,
// docs/dem.md "Small boxes"): the run stops with exit 3, one line naming the box and the
// cutoff, and writes no result.
TEST_F(DemCliTest, BoxCompressedBelowTheCutoffStopsWithExit3) {
  const CliRun r = run("--grains 14 --kappa 10 --force-kappa true --strain-end 2 --strain-stats 1 --snapshots 5 "
                       "--threads 1 --out tiny.h5");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "smaller than the neighbour cutoff")) << r.err;
  EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "tiny.h5"));
}

// A box between one and two cutoffs (explicit images) runs, stops and resumes bit for bit.
TEST_F(DemCliTest, SmallBoxStopAndResumeEqualsTheUninterruptedRun) {
  const std::string args = "--grains 40 --strain-end 0.4 --strain-stats 0.2 --snapshots 10 --compress-tol 0.05 "
                           "--sample-strain 0.01 --threads 1 --mu 0.5 ";
  ASSERT_EQ(run(args + "--out whole.h5").code, 0);
  ASSERT_EQ(run(args + "--out part.h5 --stop-after-steps 9000").code, 130);
  ASSERT_EQ(run(args + "--out part.h5 --resume part.h5.checkpoint.h5").code, 0);
  granlc::io::H5Input a((dir_ / "whole.h5").string()), b((dir_ / "part.h5").string());
  EXPECT_EQ(a.readDoubles("snapshots/orientation"), b.readDoubles("snapshots/orientation"));
  EXPECT_EQ(a.readDoubles("timeseries/Pyy"), b.readDoubles("timeseries/Pyy"));
  EXPECT_EQ(a.readDoubles("observables/S2"), b.readDoubles("observables/S2"));
}

// The authors' protocol as options (docs/dem.md "Protocol"): overlapping insertion at the true
// packing fraction, relax-steps without deformation, no isotropic compression (the shear
// starts at once, the P_yy barostat compacts), the barostat moving L_y alone; recorded in /config.
TEST_F(DemCliTest, AuthorsProtocolRelaxesThenShearsWithoutCompression) {
  const CliRun r = run("--shape spheroid --alpha 2 --grains 150 --insertion overlapping --relax-steps 400 "
                       "--compression none --barostat-remap none --diameter-convention authors --strain-end 0.2 "
                       "--strain-stats 0.1 --snapshots 4 --sample-strain 0.01 --threads 1 --out a.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  granlc::io::H5Input in((dir_ / "a.h5").string());
  EXPECT_EQ(in.attributeString("/config", "insertion"), "overlapping");
  EXPECT_EQ(in.attributeString("/config", "compression"), "none");
  EXPECT_EQ(in.attributeString("/config", "barostat-remap"), "none");
  EXPECT_EQ(in.attributeInt("/config", "relax-steps"), 400);
  const std::vector<double> stage = in.readDoubles("timeseries/stage"), phi = in.readDoubles("timeseries/phi"),
                            ly = in.readDoubles("timeseries/Ly");
  ASSERT_GT(stage.size(), 3u);
  EXPECT_EQ(stage.front(), 0.0);  // relax
  EXPECT_NEAR(phi.front(), 0.4, 1e-9);  // the true packing fraction of the insertion
  std::size_t relaxRows = 0, compressRows = 0;
  for (double s : stage) {
    relaxRows += s == 0.0 ? 1u : 0u;
    compressRows += s == 1.0 ? 1u : 0u;
  }
  EXPECT_GE(relaxRows, 2u);
  EXPECT_EQ(compressRows, 0u);
  EXPECT_EQ(stage.back(), 2.0);  // the shear
  EXPECT_LT(ly.back(), ly.front());  // the barostat compacts while shearing
}

}  // namespace
