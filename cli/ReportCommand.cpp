// `granlc report DIR --out report.html`: one self-contained HTML page (figures embedded as
// base64 PNG, no external resources) with the figures and tables of every granlc result file
// (*.h5, searched recursively, in sorted order) under DIR: configurations, measured values
// with their standard errors, diagnostics (scripts/plot/report.py).
//
// Runs of `solve` and `dem` feed the figures (every kind of `granlc plot` that their datasets
// support); other granlc files (equilibrium, jeffery, calibrations, ...) are listed with
// their scalar results; files that are not granlc results are listed as skipped. A directory
// without any granlc result file is an input error (exit 2). No HDF5 file is written
// (Command::writesResultFile() is false): --out is the page.
#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/Command.hpp"
#include "cli/plot/FigureSize.hpp"
#include "cli/plot/ImageOutput.hpp"
#include "cli/plot/PythonRunner.hpp"
#include "cli/plot/RunTheory.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "core/Version.hpp"
#include "io/H5Input.hpp"

namespace {

using namespace granlc::cli::plot;
namespace fs = std::filesystem;

class ReportCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "report"; }
  std::string description() const override {
    return "self-contained HTML report (figures and tables) of a directory of result files";
  }
  std::string defaultOutput() const override { return page_.path(); }
  void describe(granlc::ParameterSet& ps) override {
    ps.add("width", size_.width, "in", "width of each figure", granlc::Range::closed(1.0, 20.0));
    ps.add("dpi", size_.dpi, "1", "resolution of the embedded PNG figures", granlc::Range::closed(30.0, 600.0));
  }
  void positionals(CLI::App& sub) override {
    sub.add_option("dir", dir_, "directory of granlc result files (.h5)")->type_name("DIR");
    page_.bind(sub);
  }
  bool writesResultFile() const override { return false; }
  void run(granlc::cli::RunContext& ctx) override { runWithoutResultFile(ctx); }
  void runWithoutResultFile(granlc::cli::CommandContext& ctx) override;

 private:
  std::string dir_;
  FigureSize size_{3.4, 0.0, 150};
  ImageOutput page_{"granlc-report.html", {".html", ".htm"}};
};

void ReportCommand::runWithoutResultFile(granlc::cli::CommandContext& ctx) {
  if (dir_.empty()) throw granlc::InputError("no directory given: granlc report DIR --out report.html");
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) throw granlc::InputError(dir_ + ": not a directory");
    std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(dir_, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::path& p = it->path();
    if (!it->is_regular_file() || p.extension() != ".h5") continue;
    if (p.filename().string().find(".tmp.") != std::string::npos) continue;
    files.push_back(p);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw granlc::InputError(dir_ + ": no granlc result files (*.h5) in this directory");

  RunTheory theory;
  nlohmann::json runs = nlohmann::json::array(), others = nlohmann::json::array(), skipped = nlohmann::json::array();
  double alphaMax = 1.0;
  for (const auto& p : files) {
    std::string command;
    try {
      granlc::io::H5Input in(p.string());
      if (!in.isGroup("/config") || !in.hasAttribute("/config", "command")) {
        skipped.push_back({{"path", p.string()}, {"reason", "not a granlc result (no /config command attribute)"}});
        continue;
      }
      command = in.attributeString("/config", "command");
    } catch (const granlc::InputError& e) {
      skipped.push_back({{"path", p.string()}, {"reason", e.what()}});
      continue;
    }
    if (command == "solve" || command == "dem" || command == "import") {
      runs.push_back(theory.describe(p.string()));
      if (runs.back()["alpha"].is_number()) alphaMax = std::max(alphaMax, runs.back()["alpha"].get<double>());
    } else {
      others.push_back({{"path", p.string()}, {"command", command}});
    }
  }
  if (runs.empty() && others.empty())
    throw granlc::InputError(dir_ + ": no granlc result files (" + std::to_string(files.size()) +
                             " .h5 file(s), none with a granlc /config)");

  nlohmann::json job = {{"task", "report"},  {"dir", dir_},       {"out", page_.path()}, {"runs", runs},
                        {"others", others},  {"skipped", skipped}, {"version", granlc::kVersion}};
  size_.addTo(job);
  if (!runs.empty()) job["jeffery_curve"] = RunTheory::jefferyCurve(alphaMax * 1.1);
  const nlohmann::json result = PythonRunner::run(job);

  auto& s = ctx.summary;
  s["report"] = page_.path();
  s["output"] = page_.path();
  s["figures"] = result.value("figures", 0);
  s["runs"] = runs.size();
  s["others"] = others.size();
  s["skipped"] = skipped.size();
  if (result.contains("notes") && !result["notes"].empty()) s["notes"] = result["notes"];
  ctx.log << fmt::format("report: {} run(s), {} other file(s), {} skipped, {} figure(s): wrote {}\n", runs.size(),
                         others.size(), skipped.size(), result.value("figures", 0), page_.path());
}

}  // namespace

GRANLC_REGISTER_COMMAND(ReportCommand);
