// `granlc plot FILE... --kind K --out fig.png|fig.pdf`: the paper's figures from granlc result
// files (`granlc solve`, `granlc dem`), drawn with matplotlib (scripts/plot/, embedded; run by
// cli/plot/PythonRunner with /usr/bin/python3). docs/plots.md lists the kinds.
//
// Outputs: the image at --out and its data as CSV beside it (same basename, .csv; comment
// lines name each panel's axis labels). No HDF5 file (Command::writesResultFile() is false);
// the theory numbers per input (S2eq, sqrt_jsd) are in the JSON summary ("theory").
// The theory lines are computed here with the solver's code (cli/plot/RunTheory.hpp).
// Bad input (a file that is missing, not HDF5, or lacks a dataset the kind needs) exits 2
// with a message naming the file and the dataset; no image or CSV is left behind.
#include <algorithm>
#include <cmath>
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
#include "io/H5Input.hpp"
#include "io/JsonSummary.hpp"

namespace {

using namespace granlc::cli::plot;

const std::vector<std::string> kKinds = {"distribution", "s2-alpha",  "phi-alpha",       "omega-mu",
                                         "omega-profile", "pi-mu",     "deviation",       "jsd-map",
                                         "autocorrelation", "transients", "biaxiality", "map",
                                         "pi-collapse"};
// Kinds drawn from `granlc map` files (no per-run theory: the map holds its diagnostics).
bool isMapKind(const std::string& kind) { return kind == "map" || kind == "pi-collapse"; }

class PlotCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "plot"; }
  std::string description() const override {
    return "figures of the paper from result files (PNG/PDF, with the data as CSV)";
  }
  std::string defaultOutput() const override { return image_.path(); }
  void describe(granlc::ParameterSet& ps) override {
    ps.add("kind", kind_, "figure kind (see docs/plots.md)", kKinds);
    size_.describe(ps);
  }
  void positionals(CLI::App& sub) override {
    sub.add_option("files", files_, "granlc result files (.h5) to draw from")->type_name("FILE");
    image_.bind(sub);
  }
  bool writesResultFile() const override { return false; }
  std::vector<granlc::cli::OutputFile> outputs(const std::string& out) const override {
    return {{"out", out}, {"out", ImageOutput::csvPath(out)}};
  }
  std::vector<std::string> inputs() const override { return files_; }
  void run(granlc::cli::RunContext& ctx) override { runWithoutResultFile(ctx); }
  void runWithoutResultFile(granlc::cli::CommandContext& ctx) override;

 private:
  std::string kind_ = "distribution";
  FigureSize size_;
  std::vector<std::string> files_;
  ImageOutput image_{"granlc-plot.png", {".png", ".pdf"}};
};

void PlotCommand::runWithoutResultFile(granlc::cli::CommandContext& ctx) {
  if (files_.empty()) throw granlc::InputError("no input files: granlc plot FILE... --kind " + kind_);
  RunTheory theory;
  nlohmann::json runs = nlohmann::json::array();
  double alphaMax = 1.0;
  for (const auto& f : files_) {
    if (isMapKind(kind_)) {
      granlc::io::H5Input in(f);
      if (!in.isDataset("/map/alpha")) throw granlc::InputError(f + ": not a granlc map file (no /map/alpha; needed for --kind " + kind_ + ")");
      runs.push_back({{"path", f}, {"command", "map"}});
      continue;
    }
    runs.push_back(theory.describe(f));
    const auto& a = runs.back()["alpha"];
    if (a.is_number()) alphaMax = std::max(alphaMax, a.get<double>());
  }
  nlohmann::json job = {{"task", "plot"}, {"kind", kind_}, {"runs", runs}, {"out", image_.path()}};
  size_.addTo(job);
  if (kind_ == "s2-alpha" || kind_ == "biaxiality") job["jeffery_curve"] = RunTheory::jefferyCurve(alphaMax * 1.1);
  const nlohmann::json result = PythonRunner::run(job);

  std::vector<double> sqrtJsd, s2eq;
  for (const auto& r : runs) {
    static const nlohmann::json none = nlohmann::json::object();  // map files carry no per-run theory
    const auto& t = r.contains("theory") ? r["theory"] : none;
    sqrtJsd.push_back(t.contains("sqrt_jsd") ? t["sqrt_jsd"].get<double>() : std::nan(""));
    s2eq.push_back(t.contains("S2eq") ? t["S2eq"].get<double>() : std::nan(""));
  }

  auto& s = ctx.summary;
  s["kind"] = kind_;
  s["image"] = image_.path();
  s["output"] = image_.path();
  nlohmann::json theoryJson = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size(); ++i)
    theoryJson.push_back({{"file", files_[i]}, {"S2eq", granlc::io::jsonNumber(s2eq[i])},
                          {"sqrt_jsd", granlc::io::jsonNumber(sqrtJsd[i])}});
  s["theory"] = theoryJson;
  s["csv"] = result.value("csv", "");
  s["pixels"] = result.value("pixels", nlohmann::json::array());
  s["panels"] = result.value("panels", nlohmann::json::array());
  s["inputs"] = files_;
  nlohmann::json warnings = nlohmann::json::array();
  for (const auto& n : result.value("notes", nlohmann::json::array())) warnings.push_back(n);
  if (!warnings.empty()) s["notes"] = warnings;
  // A run whose window was too short for D_r (docs/rotational-diffusion.md) has dr = NaN: it is drawn
  // without the fit (autocorrelation) or left out (Π, Pe), and said so here.
  if (kind_ == "autocorrelation" || kind_ == "pi-mu" || kind_ == "deviation") {
    nlohmann::json missing = nlohmann::json::array();
    for (const auto& f : files_) {
      granlc::io::H5Input in(f);
      if (in.isDataset("/observables/dr") && !std::isfinite(in.readDouble("/observables/dr")))
        missing.push_back(f + ": D_r not measured (statistics window too short for the initial decay rate): " +
                          (kind_ == "autocorrelation" ? "no fit drawn" : "left out"));
    }
    if (!missing.empty()) s["warnings"] = missing;
  }
  const auto px = s["pixels"];
  ctx.log << fmt::format("plot: {} from {} file(s): wrote {} ({} x {} px) and {}\n", kind_, files_.size(),
                         image_.path(), px.size() == 2 ? px[0].get<int>() : 0, px.size() == 2 ? px[1].get<int>() : 0,
                         result.value("csv", ""));
}

}  // namespace

GRANLC_REGISTER_COMMAND(PlotCommand);
