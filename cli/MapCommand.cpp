// `granlc map`: the calibrated continuum model over an α × μp grid — the paper's regime map
// (docs/map.md). Rows of α are solved by continuation in μp over --threads workers; each
// finished row is saved to <out>.partial.h5, so that Ctrl-C (exit 130) loses no finished row
// and the same command continues from it; --out appears only when the map is complete.
#include <chrono>
#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "calibration/CalibrationTable.hpp"
#include "cli/Command.hpp"
#include "cli/driver/ProgressLine.hpp"
#include "cli/driver/StopSignals.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"
#include "map/MapFile.hpp"
#include "map/RegimeMap.hpp"

namespace {

class MapCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "map"; }
  std::string description() const override {
    return "regime map of the calibrated model over alpha x mu_p (Pi, |S2 - S2eq|/S2, sqrt JSD, states)";
  }
  std::string defaultOutput() const override { return "granlc-map.h5"; }
  void describe(granlc::ParameterSet& params) override { config_.describe(params); }
  std::vector<granlc::cli::OutputFile> outputs(const std::string& out) const override {
    return {{"out", out}, {"partial", partialPath(out), true}};
  }
  std::vector<std::string> inputs() const override { return {config_.calibration}; }
  void run(granlc::cli::RunContext& ctx) override;
  void afterCommit() override {
    std::error_code ec;
    if (!finishedPartial_.empty()) std::filesystem::remove(finishedPartial_, ec);
  }

 private:
  static std::string partialPath(const std::string& out) { return out + ".partial.h5"; }
  void summarise(granlc::cli::RunContext& ctx, const std::vector<granlc::map::MapPoint>& points, double seconds) const;
  granlc::map::MapConfig config_;
  std::string finishedPartial_;
};

void MapCommand::run(granlc::cli::RunContext& ctx) {
  using namespace granlc::map;
  config_.validate();
  // Every check of the input (grid, table range, shape) happens here, before any solve.
  const RegimeMap map(config_, granlc::calibration::CalibrationTable::read(config_.calibration));
  const std::string partial = partialPath(ctx.out.path());
  std::vector<MapPoint> points;
  std::vector<char> rowDone;
  if (std::filesystem::exists(partial)) {
    PartialMap pm = readPartialMap(partial, map);
    points = std::move(pm.points);
    rowDone = std::move(pm.rowDone);
    std::size_t k = 0;
    for (char d : rowDone) k += d != 0;
    if (!ctx.quiet) ctx.log << fmt::format("map: resuming from {} ({} of {} rows done)\n", partial, k, map.rows());
  }
  if (!ctx.quiet) {
    ctx.log << fmt::format("map: {} alpha x {} mu_p points ({} to {}, {} to {}) from {}, {} thread(s)\n", map.rows(),
                           map.columns(), map.alphas().front(), map.alphas().back(), map.mus().front(),
                           map.mus().back(), config_.calibration, config_.threads);
  }
  const auto t0 = std::chrono::steady_clock::now();
  granlc::cli::ProgressLine progress(ctx);
  const granlc::cli::StopSignals signals;
  std::size_t finished = 0;
  for (char d : rowDone) finished += d != 0;
  const std::size_t before = finished;
  auto onRow = [&](std::size_t row) {
    ++finished;
    {
      granlc::io::H5Output out(partial, "partial");
      writeMap(out, map, points, rowDone);
      out.commit();
    }
    const std::string text = fmt::format("(alpha = {:.4g} done)", map.alphas()[row]);
    // The time left from the rows solved in this run (resumed rows cost nothing).
    const double left = progress.elapsedSeconds() / static_cast<double>(finished - before) *
                        static_cast<double>(map.rows() - finished);
    if (progress.enabled()) progress.update("map: rows", finished, map.rows(), text, left);
    else if (!ctx.quiet) ctx.log << fmt::format("  map: row {}/{} {}\n", finished, map.rows(), text);
  };
  const bool complete = map.run(rowDone, points, onRow, [] { return granlc::cli::StopSignals::received() != 0; });
  progress.finish();
  if (!complete) {
    if (finished == 0) {
      throw granlc::cli::Interrupted(fmt::format("stopped by signal before the first of {} rows was finished; nothing "
                                                 "was saved",
                                                 map.rows()));
    }
    throw granlc::cli::Interrupted(fmt::format(
        "stopped by signal after {} of {} rows ({} in this run); finished rows are in {}; rerun the same command to continue",
        finished, map.rows(), finished - before, partial));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  writeMap(ctx.out, map, points, rowDone);
  ctx.out.attribute("/map", "calibration", config_.calibration);
  ctx.out.attribute("/map", "seconds", seconds);
  summarise(ctx, points, seconds);
  if (std::filesystem::exists(partial)) finishedPartial_ = partial;
}

void MapCommand::summarise(granlc::cli::RunContext& ctx, const std::vector<granlc::map::MapPoint>& points,
                           double seconds) const {
  std::map<std::string, int> states;
  int geared = 0, definedPi = 0;
  double slowest = 0.0;
  for (const auto& p : points) {
    ++states[p.state];
    if (p.up.solved && p.up.Pi == p.up.Pi) {
      ++definedPi;
      if (p.up.Pi > 1.0) ++geared;
    }
    slowest = std::max(slowest, p.up.seconds + p.down.seconds);
  }
  nlohmann::json s;
  for (const auto& [k, v] : states) s[k] = v;
  ctx.summary["points"] = points.size();
  ctx.summary["states"] = s;
  ctx.summary["pi_above_1"] = geared;
  ctx.summary["seconds"] = seconds;
  if (ctx.quiet) return;
  std::string line;
  for (const auto& [k, v] : states) line += fmt::format(" {} {}", k, v);
  ctx.log << fmt::format("map: {} points in {:.1f} s (slowest point {:.2f} s);{}\n", points.size(), seconds, slowest, line);
  ctx.log << fmt::format("  Pi > 1 (gearing) at {} of {} points where Pi is defined\n", geared, definedPi);
}

}  // namespace

GRANLC_REGISTER_COMMAND(MapCommand);
