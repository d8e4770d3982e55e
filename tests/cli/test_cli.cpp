// Tests of the command-line front end (cli/driver: runGranlc, ConfigBinder, registry)
// with a test-only command, and of the granlc executable itself.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "cli/Command.hpp"
#include "cli/driver/Driver.hpp"
#include "cli/driver/ProgressLine.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "core/Version.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"

namespace fs = std::filesystem;
using granlc::io::H5Input;

namespace {

// A command with one parameter of every kind; `fail` makes run() throw after it has
// written data, to check that no output file survives an error.
struct ProbeConfig {
  double phi = 0.6;
  int L = 8;
  bool warn = false;
  std::string method = "cvode";
  std::vector<double> alphas{2.0, 5.0};
  double shift = -0.5;
  std::string fail = "none";
};

class ProbeCommand : public granlc::cli::Command {
 public:
  std::string name() const override { return "probe"; }
  std::string description() const override { return "test-only command"; }
  std::string defaultOutput() const override { return "granlc-probe.h5"; }
  void describe(granlc::ParameterSet& ps) override {
    ps.add("phi", cfg_.phi, "1", "volume fraction", granlc::Range::open(0.0, 1.0));
    ps.add("L", cfg_.L, "1", "truncation degree", granlc::Range::atLeast(2)).even_only = true;
    ps.add("warn", cfg_.warn, "emit a warning");
    ps.add("method", cfg_.method, "steady-state method", {"cvode", "kinsol"});
    ps.add("alphas", cfg_.alphas, "1", "aspect ratios", granlc::Range::atLeast(1.0));
    ps.add("shift", cfg_.shift, "strain", "strain offset");
    ps.add("fail", cfg_.fail, "failure to simulate", {"none", "input", "numerical", "other"});
  }
  void positionals(CLI::App& sub) override {
    sub.add_option("input", input_, "optional input file");
  }
  void run(granlc::cli::RunContext& ctx) override {
    if (!input_.empty()) ctx.summary["input"] = input_;
    ctx.out.write("result/phi", cfg_.phi);
    ctx.out.write("result/alphas", cfg_.alphas);
    ctx.summary["phi"] = cfg_.phi;
    ctx.summary["L"] = cfg_.L;
    if (cfg_.warn) ctx.summary["warnings"] = {"probe warning"};
    ctx.log << "probe log line\n";
    if (cfg_.fail == "input") throw granlc::InputError("probe input failure");
    if (cfg_.fail == "numerical") throw granlc::NumericalError("probe did not converge");
    if (cfg_.fail == "other") throw std::runtime_error("probe internal failure");
  }

 private:
  ProbeConfig cfg_;
  std::string input_;
};

GRANLC_REGISTER_COMMAND(ProbeCommand);

// A command that breaks the front end's rules (declares a reserved option name).
class ReservedCommand : public granlc::cli::Command {
 public:
  std::string name() const override { return "reserved"; }
  std::string description() const override { return "declares --out"; }
  std::string defaultOutput() const override { return "x.h5"; }
  void describe(granlc::ParameterSet& ps) override { ps.add("out", x_, "1", "clashes"); }
  void run(granlc::cli::RunContext&) override {}

 private:
  double x_ = 0;
};

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

Result runWith(std::vector<std::string> args,
               const std::vector<granlc::cli::CommandFactory>* commands = nullptr) {
  args.insert(args.begin(), "granlc");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::ostringstream out, err;
  Result r;
  const int argc = static_cast<int>(args.size());
  r.code = commands ? granlc::cli::runGranlc(argc, argv.data(), out, err, *commands)
                    : granlc::cli::runGranlc(argc, argv.data(), out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

std::size_t lineCount(const std::string& s) {
  std::size_t n = 0;
  for (const char c : s) n += c == '\n';
  return n;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("granlc-test-cli-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    out_ = (dir_ / "probe.h5").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string writeFile(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  // Nothing but `keep` in the test directory: no result and no *.tmp.* file.
  void expectNoOutput(const std::vector<std::string>& keep = {}) const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename();
      EXPECT_FALSE(contains(name, ".tmp.")) << "temporary file left: " << name;
      EXPECT_NE(std::find(keep.begin(), keep.end(), name), keep.end()) << "unexpected " << name;
    }
  }

  // The run must fail with status `code`, one line "granlc probe: <kind>: ...", no output.
  void expectFailure(const Result& r, int code, const std::vector<std::string>& keep = {}) const {
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(lineCount(r.err), 1u) << r.err;
    EXPECT_EQ(r.err.rfind("granlc probe: ", 0), 0u) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    expectNoOutput(keep);
  }

  fs::path dir_;
  std::string out_;
};

}  // namespace

TEST_F(CliTest, DefaultsWhenNothingIsGiven) {
  const Result r = runWith({"probe", "--out", out_});
  ASSERT_EQ(r.code, 0) << r.err;
  const ProbeConfig d;
  H5Input in(out_);
  EXPECT_EQ(in.attributeDouble("/config", "phi"), d.phi);
  EXPECT_EQ(in.attributeInt("/config", "L"), d.L);
  EXPECT_EQ(in.attributeInt("/config", "warn"), d.warn ? 1 : 0);
  EXPECT_EQ(in.attributeString("/config", "method"), d.method);
  EXPECT_EQ(in.attributeDoubles("/config", "alphas"), d.alphas);
  EXPECT_EQ(in.attributeDouble("/config", "shift"), d.shift);
  EXPECT_EQ(in.attributeString("/config", "command"), "probe");
  EXPECT_EQ(in.attributeString("/config", "granlc_version"), granlc::kVersion);
  EXPECT_FALSE(in.attributeString("/config", "config_toml").empty());
  EXPECT_FALSE(in.attributeString("/config", "created_utc").empty());
  EXPECT_EQ(in.readDouble("result/phi"), d.phi);
  // Without --json the log goes to stdout and nothing to stderr.
  EXPECT_TRUE(contains(r.out, "probe log line")) << r.out;
  EXPECT_TRUE(r.err.empty()) << r.err;
  expectNoOutput({"probe.h5"});
}

TEST_F(CliTest, FlagsSetValues) {
  const Result r = runWith({"probe", "--out", out_, "--phi", "0.3", "--L", "12", "--warn", "yes",
                            "--method", "kinsol", "--alphas", "1.5,3", "--shift", "-2.5"});
  ASSERT_EQ(r.code, 0) << r.err;
  H5Input in(out_);
  EXPECT_EQ(in.attributeDouble("/config", "phi"), 0.3);
  EXPECT_EQ(in.attributeInt("/config", "L"), 12);
  EXPECT_EQ(in.attributeInt("/config", "warn"), 1);
  EXPECT_EQ(in.attributeString("/config", "method"), "kinsol");
  EXPECT_EQ(in.attributeDoubles("/config", "alphas"), (std::vector<double>{1.5, 3.0}));
  EXPECT_EQ(in.attributeDouble("/config", "shift"), -2.5);
  EXPECT_EQ(in.readDoubles("result/alphas"), (std::vector<double>{1.5, 3.0}));
}

TEST_F(CliTest, EqualsSyntaxAndRepeatedFlag) {
  const Result r = runWith({"probe", "--out=" + out_, "--phi=0.2", "--phi", "0.4"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(H5Input(out_).attributeDouble("/config", "phi"), 0.4) << "last occurrence wins";
}

TEST_F(CliTest, TomlSetsValues) {
  const std::string cfg = writeFile("c.toml",
                                    "# comment\n"
                                    "phi = 0.25\n"
                                    "L = 4\n"
                                    "warn = true\n"
                                    "method = \"kinsol\"\n"
                                    "alphas = [2.0, 3, 4.5]\n"
                                    "shift = 3  # an integer for a float parameter\n");
  const Result r = runWith({"probe", "--config", cfg, "--out", out_});
  ASSERT_EQ(r.code, 0) << r.err;
  H5Input in(out_);
  EXPECT_EQ(in.attributeDouble("/config", "phi"), 0.25);
  EXPECT_EQ(in.attributeInt("/config", "L"), 4);
  EXPECT_EQ(in.attributeInt("/config", "warn"), 1);
  EXPECT_EQ(in.attributeString("/config", "method"), "kinsol");
  EXPECT_EQ(in.attributeDoubles("/config", "alphas"), (std::vector<double>{2.0, 3.0, 4.5}));
  EXPECT_EQ(in.attributeDouble("/config", "shift"), 3.0);
}

TEST_F(CliTest, FlagsOverrideToml) {
  const std::string cfg = writeFile("c.toml", "phi = 0.25\nL = 4\n");
  // Flag before and after --config: the flag wins either way.
  for (const bool flagFirst : {true, false}) {
    std::vector<std::string> args{"probe", "--out", out_};
    const std::vector<std::string> flag{"--phi", "0.7"};
    const std::vector<std::string> config{"--config", cfg};
    for (const auto& a : flagFirst ? flag : config) args.push_back(a);
    for (const auto& a : flagFirst ? config : flag) args.push_back(a);
    const Result r = runWith(args);
    ASSERT_EQ(r.code, 0) << r.err;
    H5Input in(out_);
    EXPECT_EQ(in.attributeDouble("/config", "phi"), 0.7);
    EXPECT_EQ(in.attributeInt("/config", "L"), 4) << "TOML value kept where no flag is given";
    EXPECT_EQ(in.attributeString("/config", "method"), ProbeConfig{}.method);
  }
}

TEST_F(CliTest, UnknownTomlKey) {
  const std::string cfg = writeFile("c.toml", "phi = 0.3\nphii = 0.3\n");
  const Result r = runWith({"probe", "--config", cfg, "--out", out_});
  expectFailure(r, 2, {"c.toml"});
  EXPECT_TRUE(contains(r.err, "error: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "'phii'")) << r.err;
  EXPECT_TRUE(contains(r.err, cfg + ":2")) << r.err;
  EXPECT_TRUE(contains(r.err, "did you mean 'phi'")) << r.err;
}

TEST_F(CliTest, MalformedToml) {
  const std::string cfg = writeFile("c.toml", "phi = 0.3\nL = = 4\n");
  const Result r = runWith({"probe", "--config", cfg, "--out", out_});
  expectFailure(r, 2, {"c.toml"});
  EXPECT_TRUE(contains(r.err, cfg + ":2")) << r.err;
}

TEST_F(CliTest, TomlTablesAndWrongTypesAreRejected) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[solver]\nphi = 0.3\n", "solver"},
      {"probe.phi = 0.3\n", "probe"},
      {"phi = \"0.3\"\n", "phi"},
      {"L = 4.5\n", "L"},
      {"warn = 1\n", "warn"},
      {"method = 3\n", "method"},
      {"alphas = [1.0, \"x\"]\n", "alphas"},
      {"phi = 0.3\nphi = 0.4\n", "phi"},  // duplicate key: malformed TOML
  };
  for (const auto& [text, name] : cases) {
    const std::string cfg = writeFile("c.toml", text);
    const Result r = runWith({"probe", "--config", cfg, "--out", out_});
    expectFailure(r, 2, {"c.toml"});
    EXPECT_TRUE(contains(r.err, name)) << text << " -> " << r.err;
    EXPECT_TRUE(contains(r.err, cfg)) << text << " -> " << r.err;
  }
}

TEST_F(CliTest, MissingConfigFile) {
  const std::string cfg = (dir_ / "absent.toml").string();
  const Result r = runWith({"probe", "--config", cfg, "--out", out_});
  expectFailure(r, 2);
  EXPECT_TRUE(contains(r.err, cfg)) << r.err;
}

TEST_F(CliTest, ValueOutOfRange) {
  const Result r = runWith({"probe", "--out", out_, "--phi", "1.5"});
  expectFailure(r, 2);
  EXPECT_EQ(r.err.rfind("granlc probe: error: phi", 0), 0u) << r.err;
  EXPECT_TRUE(contains(r.err, granlc::Range::open(0.0, 1.0).describe())) << r.err;
  EXPECT_TRUE(contains(r.err, "1.5")) << r.err;

  const Result odd = runWith({"probe", "--out", out_, "--L", "7"});
  expectFailure(odd, 2);
  EXPECT_TRUE(contains(odd.err, "L: must be an even integer")) << odd.err;

  const Result choice = runWith({"probe", "--out", out_, "--method", "euler"});
  expectFailure(choice, 2);
  EXPECT_TRUE(contains(choice.err, "cvode")) << choice.err;
  EXPECT_TRUE(contains(choice.err, "kinsol")) << choice.err;

  const std::string cfg = writeFile("c.toml", "phi = 1.5\n");
  const Result toml = runWith({"probe", "--config", cfg, "--out", out_});
  expectFailure(toml, 2, {"c.toml"});
  EXPECT_TRUE(contains(toml.err, cfg + ":1")) << toml.err;
  EXPECT_TRUE(contains(toml.err, "phi")) << toml.err;
}

TEST_F(CliTest, ParseErrorsExitTwo) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"probe", "--out", out_, "--no-such-flag", "1"},
        std::vector<std::string>{"probe", "--out", out_, "--phi"},
        std::vector<std::string>{"no-such-command"}, std::vector<std::string>{}}) {
    const Result r = runWith(args);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_FALSE(r.err.empty());
    expectNoOutput();
  }
}

TEST_F(CliTest, HelpAndVersion) {
  const Result top = runWith({"--help"});
  EXPECT_EQ(top.code, 0);
  EXPECT_TRUE(contains(top.out, "probe")) << top.out;
  EXPECT_TRUE(contains(top.out, "test-only command")) << top.out;

  const Result sub = runWith({"probe", "--help"});
  EXPECT_EQ(sub.code, 0);
  // Help, unit, default and range of each parameter (format from the design brief).
  EXPECT_TRUE(contains(sub.out, "volume fraction [1] (default 0.6, in (0, 1))")) << sub.out;
  for (const char* opt : {"--phi", "--L", "--alphas", "--config", "--out", "--json", "--quiet",
                          "--print-config", "granlc-probe.h5", "kinsol"})
    EXPECT_TRUE(contains(sub.out, opt)) << opt << "\n" << sub.out;
  expectNoOutput();

  const Result v = runWith({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_TRUE(contains(v.out, granlc::kVersion)) << v.out;
}

TEST_F(CliTest, RunFailuresLeaveNoFile) {
  const std::vector<std::pair<std::string, int>> cases{
      {"input", 2}, {"numerical", 3}, {"other", 4}};
  for (const auto& [kind, code] : cases) {
    const Result r = runWith({"probe", "--out", out_, "--fail", kind, "--quiet"});
    expectFailure(r, code);
    const std::string label = code == 2 ? "error" : code == 3 ? "numerical error" : "internal error";
    EXPECT_EQ(r.err.rfind("granlc probe: " + label + ": ", 0), 0u) << r.err;
  }
}

TEST_F(CliTest, FailedRunKeepsPreviousResult) {
  ASSERT_EQ(runWith({"probe", "--out", out_, "--phi", "0.3", "--quiet"}).code, 0);
  const Result r = runWith({"probe", "--out", out_, "--phi", "0.4", "--fail", "input", "--quiet"});
  expectFailure(r, 2, {"probe.h5"});
  EXPECT_EQ(H5Input(out_).attributeDouble("/config", "phi"), 0.3);
}

TEST_F(CliTest, UnwritableOutput) {
  const std::string bad = (dir_ / "missing-dir" / "x.h5").string();
  const Result r = runWith({"probe", "--out", bad});
  expectFailure(r, 2);
  EXPECT_TRUE(contains(r.err, bad)) << r.err;
}

TEST_F(CliTest, JsonSummary) {
  const Result r = runWith({"probe", "--out", out_, "--phi", "0.35", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(lineCount(r.out), 1u) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("command"), "probe");
  EXPECT_EQ(j.at("output"), out_);
  EXPECT_EQ(j.at("granlc_version"), granlc::kVersion);
  EXPECT_EQ(j.at("phi"), 0.35) << "the command's own summary entries";
  EXPECT_EQ(j.at("config").at("phi"), 0.35);
  EXPECT_EQ(j.at("config").at("alphas"), nlohmann::json(ProbeConfig{}.alphas));
  EXPECT_EQ(j.at("config").at("warn"), false);
  // The human log moved to stderr.
  EXPECT_TRUE(contains(r.err, "probe log line")) << r.err;
  EXPECT_FALSE(contains(r.out, "probe log line"));
  EXPECT_TRUE(fs::exists(out_));
}

TEST_F(CliTest, Positionals) {
  const Result r = runWith({"probe", "earlier.h5", "--out", out_, "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("input"), "earlier.h5");
  const Result extra = runWith({"probe", "a.h5", "b.h5", "--out", out_});
  EXPECT_EQ(extra.code, 2);
}

TEST_F(CliTest, QuietAndWarnings) {
  const Result quiet = runWith({"probe", "--out", out_, "--quiet"});
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_TRUE(quiet.out.empty()) << quiet.out;
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;

  const Result warn = runWith({"probe", "--out", out_, "--quiet", "--warn", "true", "--json"});
  ASSERT_EQ(warn.code, 0) << warn.err;
  EXPECT_EQ(warn.err, "granlc probe: warning: probe warning\n");
  EXPECT_EQ(nlohmann::json::parse(warn.out).at("warnings"), nlohmann::json({"probe warning"}));
}

TEST_F(CliTest, PrintConfigRoundTrips) {
  const Result first = runWith({"probe", "--out", out_, "--phi", "0.35", "--L", "6", "--method",
                                "kinsol", "--alphas", "1,4.5", "--shift", "0.1", "--print-config"});
  ASSERT_EQ(first.code, 0) << first.err;
  expectNoOutput();  // --print-config does not run
  EXPECT_NO_THROW(toml::parse(std::string_view(first.out)));

  const std::string cfg = writeFile("printed.toml", first.out);
  const Result second = runWith({"probe", "--config", cfg, "--print-config"});
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_EQ(second.out, first.out);

  ASSERT_EQ(runWith({"probe", "--config", cfg, "--out", out_, "--quiet"}).code, 0);
  H5Input in(out_);
  EXPECT_EQ(in.attributeDouble("/config", "phi"), 0.35);
  EXPECT_EQ(in.attributeInt("/config", "L"), 6);
  EXPECT_EQ(in.attributeString("/config", "method"), "kinsol");
  EXPECT_EQ(in.attributeDoubles("/config", "alphas"), (std::vector<double>{1.0, 4.5}));
  EXPECT_EQ(in.attributeDouble("/config", "shift"), 0.1);
  // The file's config_toml is the same document.
  EXPECT_EQ(in.attributeString("/config", "config_toml"), first.out);
}

TEST_F(CliTest, DefaultOutputName) {
  // Run in the test directory so the default name lands there.
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_);
  const Result r = runWith({"probe", "--quiet"});
  fs::current_path(cwd);
  ASSERT_EQ(r.code, 0) << r.err;
  expectNoOutput({ProbeCommand().defaultOutput()});
  EXPECT_TRUE(fs::exists(dir_ / ProbeCommand().defaultOutput()));
}

TEST_F(CliTest, BrokenCommandDefinitionsAreInternalErrors) {
  const std::vector<granlc::cli::CommandFactory> reserved{
      [] { return std::unique_ptr<granlc::cli::Command>(new ReservedCommand()); }};
  const Result r = runWith({"reserved"}, &reserved);
  EXPECT_EQ(r.code, 4);
  EXPECT_TRUE(contains(r.err, "out")) << r.err;

  const std::vector<granlc::cli::CommandFactory> twice{
      [] { return std::unique_ptr<granlc::cli::Command>(new ProbeCommand()); },
      [] { return std::unique_ptr<granlc::cli::Command>(new ProbeCommand()); }};
  EXPECT_EQ(runWith({"probe"}, &twice).code, 4);
  expectNoOutput();
}

TEST_F(CliTest, UnknownOptionIsOneLineNamingTheFlag) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"probe", "--out", out_, "--foo"},
        std::vector<std::string>{"probe", "--foo", "1", "--out", out_}}) {
    const Result r = runWith(args);
    expectFailure(r, 2);
    EXPECT_EQ(r.err, "granlc probe: error: unknown option --foo (see granlc probe --help)\n");
  }
  // Other usage errors: one line too, with the same pointer to --help.
  const Result missing = runWith({"probe", "--out", out_, "--phi"});
  expectFailure(missing, 2);
  EXPECT_TRUE(contains(missing.err, "--phi")) << missing.err;
  EXPECT_TRUE(contains(missing.err, "(see granlc probe --help)")) << missing.err;
  EXPECT_FALSE(contains(missing.err, "Run with")) << missing.err;
  const Result extra = runWith({"probe", "a.h5", "b.h5", "--out", out_});
  expectFailure(extra, 2);
  EXPECT_EQ(extra.err, "granlc probe: error: unexpected argument b.h5 (see granlc probe --help)\n");
}

namespace {

// A command that writes its own file at --out and no HDF5 result; it reports the progress
// flag it was given and draws a progress line through cli/driver/ProgressLine.
class ImageProbeCommand : public granlc::cli::Command {
 public:
  std::string name() const override { return "image-probe"; }
  std::string description() const override { return "test-only command without a result file"; }
  std::string defaultOutput() const override { return "probe.txt"; }
  void describe(granlc::ParameterSet& ps) override { ps.add("steps", steps_, "1", "progress steps", granlc::Range::atLeast(0)); }
  bool writesResultFile() const override { return false; }
  void run(granlc::cli::RunContext&) override { throw std::logic_error("run() called"); }
  void runWithoutResultFile(granlc::cli::CommandContext& ctx) override {
    granlc::cli::ProgressLine progress(ctx);
    for (int i = 0; i < steps_; ++i) progress.update("step", static_cast<std::size_t>(i + 1), static_cast<std::size_t>(steps_), "");
    progress.finish();
    std::ofstream(ctx.outPath) << "own output\n";
    ctx.summary["progress"] = ctx.progress;
    ctx.summary["out_path"] = ctx.outPath;
  }

 private:
  int steps_ = 3;
};

}  // namespace

TEST_F(CliTest, CommandWithoutResultFileGetsItsOutPathAndNoHdf5) {
  const std::vector<granlc::cli::CommandFactory> cmds{
      [] { return std::unique_ptr<granlc::cli::Command>(new ImageProbeCommand()); }};
  const std::string txt = (dir_ / "own.txt").string();
  const Result r = runWith({"image-probe", "--out", txt, "--json"}, &cmds);
  ASSERT_EQ(r.code, 0) << r.err;
  expectNoOutput({"own.txt"});  // no .h5, no temporary file
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("out_path"), txt);
  EXPECT_EQ(j.at("output"), txt);
  EXPECT_EQ(j.at("command"), "image-probe");
  // Not a terminal (a string stream): no progress line, no '\r' anywhere.
  EXPECT_EQ(j.at("progress"), false);
  EXPECT_FALSE(contains(r.err, "\r")) << r.err;
  EXPECT_FALSE(contains(r.err, "granlc image-probe: wrote")) << r.err;
}

TEST(ProgressLine, DrawsOnlyWhenEnabledAndEndsTheLine) {
  std::ostringstream on, off;
  {
    granlc::cli::ProgressLine p(&on, true);
    p.update("sweep: point", 1, 4, "(alpha 2)");
    p.update("sweep: point", 2, 4, "");
    p.finish();
    granlc::cli::ProgressLine q(&off, false);
    q.update("sweep: point", 1, 4, "(alpha 2)");
    q.update("text");
  }
  EXPECT_TRUE(off.str().empty()) << off.str();
  const std::string s = on.str();
  EXPECT_EQ(s.front(), '\r');
  EXPECT_EQ(s.back(), '\n');
  EXPECT_TRUE(contains(s, "sweep: point 1/4 (alpha 2)  elapsed 0s  left ")) << s;
  EXPECT_TRUE(contains(s, "sweep: point 2/4")) << s;
  EXPECT_EQ(lineCount(s), 1u);
  EXPECT_EQ(granlc::cli::ProgressLine::duration(65.0), "1m05s");
  EXPECT_EQ(granlc::cli::ProgressLine::duration(3725.0), "1h02m");
  EXPECT_EQ(granlc::cli::ProgressLine::duration(-1.0), "?");
}

// The real executable: the same front end with the commands compiled into it.
TEST(GranlcBinary, VersionAndUsage) {
  std::string text;
  FILE* p = ::popen(GRANLC_BINARY " --version 2>&1", "r");
  ASSERT_NE(p, nullptr);
  char buf[256];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  const int status = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(contains(text, granlc::kVersion)) << text;

  const int noCommand = std::system(GRANLC_BINARY " >/dev/null 2>&1");
  EXPECT_TRUE(WIFEXITED(noCommand));
  EXPECT_EQ(WEXITSTATUS(noCommand), 2);
}

// Progress of the real executable: `granlc solve` (automatic-L continuation) under a pseudo-
// terminal (util-linux `script`) draws "\rsolve: L = ..." lines; with --quiet, or with
// stderr redirected to a file, it draws none.
TEST(GranlcBinary, SolveProgressOnlyOnATerminalAndNotQuiet) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "no `script` (util-linux)";
  const fs::path dir = fs::temp_directory_path() / ("granlc-test-progress-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto run = [&](const std::string& cmd) {
    std::string text;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (p == nullptr) return text;
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) text.append(buf, n);
    ::pclose(p);
    return text;
  };
  const std::string solve = std::string(GRANLC_BINARY) + " solve --out " + (dir / "s.h5").string();
  const std::string tty = run("script -qec '" + solve + "' /dev/null");
  EXPECT_TRUE(contains(tty, "\rsolve: L = ")) << tty;
  const std::string quiet = run("script -qec '" + solve + " --quiet' /dev/null");
  EXPECT_FALSE(contains(quiet, "solve: L = ")) << quiet;
  const std::string redirected = run(solve + " 2>&1 >/dev/null");
  EXPECT_FALSE(contains(redirected, "\r")) << redirected;
  fs::remove_all(dir);
}
