// `granlc sweep`: a grid of DEM runs (alphas × mus) distributed over MPI ranks, restartable,
// followed by the calibration of the finished grid (docs/calibration.md).
//
// Design: every grid point is run by spawning this same executable (/proc/self/exe) as
// `granlc dem ... --out <dir>/alpha<a>_mu<m>.h5 --quiet` (a separate process per point: a
// crash or kill of one run cannot corrupt the sweep, and `granlc dem` writes its file
// atomically; its stderr goes to <file>.log, removed when empty). Under mpirun (OMPI_COMM_WORLD_SIZE / PMI_SIZE set) MPI is initialised and
// rank r runs the points i with i mod K = r; without it one process runs them all in turn.
// Before any run every point's configuration (the grid keys, then --dem-args, which may not
// set a grid key) is checked, and each existing file in --dir is judged
// (cli/sweep/PointConfig.hpp): a finished run of the same configuration is skipped, an
// unfinished point with a checkpoint of the same configuration resumes from it, and a run
// or checkpoint of another configuration is refused (exit 2, nothing run or replaced).
// SIGINT/SIGTERM are passed on to the running point, which writes its checkpoint; the sweep
// then stops with status 130, and the same command continues it.
// After a barrier rank 0 reads every run and, with calibrate = true and at least five μp
// values per α, writes the calibration table (calibration/CalibrationTable.hpp) into --out;
// otherwise --out holds the sweep record only (/sweep). Other ranks write no --out file
// (writesResultFile() is false there: the front end creates none) and finalise MPI normally.
// Progress (cli/driver/ProgressLine, terminal only, rank 0): points done/total of this
// rank, the current point, elapsed time and the time left from the mean time per point run.
// --slurm FILE writes a Slurm job-array script (one array task per point, then one
// calibration step) and the configuration next to it (FILE.toml) instead of running.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <mpi.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "calibration/Calibrator.hpp"
#include "calibration/SweepPlan.hpp"
#include "cli/Command.hpp"
#include "cli/driver/ProgressLine.hpp"
#include "cli/driver/StopSignals.hpp"
#include "cli/sweep/PointConfig.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"
#include "io/H5Output.hpp"
#include "io/OutputPath.hpp"
#include "solver/model/ModelNames.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct SweepConfig {
  std::vector<double> alphas{1.0};
  std::vector<double> mus{0.0, 0.01, 0.1, 0.4, 1.0};
  std::string shape = "sphere";
  int grains = 500;
  double strain_end = 30.0;
  double strain_stats = 20.0;
  int snapshots = 1000;
  std::string dem_args;       // extra arguments for every `granlc dem` run
  std::string dir = "sweep";  // run files
  bool calibrate = true;
  std::string kernel{granlc::solver::names::kAuto};
  int point = -1;             // run only this grid point (Slurm array task); -1: all
  std::string slurm;          // write a Slurm job-array script instead of running
  std::string slurm_time = "24:00:00";

  void describe(granlc::ParameterSet& ps) {
    ps.add("alphas", alphas, "1", "aspect ratios of the grid", granlc::Range::atLeast(1.0));
    ps.add("mus", mus, "1", "friction coefficients of the grid", granlc::Range::closed(0.0, 100.0));
    ps.add("shape", shape, "grain shape passed to granlc dem (alpha is passed for non-spheres)",
           {"sphere", "spheroid", "rod"});
    ps.add("grains", grains, "1", "grains per run", granlc::Range::atLeast(2));
    ps.add("strain-end", strain_end, "strain", "total shear strain per run", granlc::Range::positive());
    ps.add("strain-stats", strain_stats, "strain", "statistics from this strain on", granlc::Range::nonnegative());
    ps.add("snapshots", snapshots, "1", "snapshots per run", granlc::Range::atLeast(0));
    ps.add("dem-args", dem_args, "extra arguments for every granlc dem run (space-separated)");
    ps.add("dir", dir, "directory of the run files");
    ps.add("calibrate", calibrate, "calibrate from the finished grid (needs >= 5 mus per alpha)");
    ps.add("kernel", kernel, "excluded-volume kernel of the calibration",
           granlc::solver::choices(granlc::solver::kernelNames()));
    ps.add("point", point, "1", "run only this grid point (0-based; Slurm array task), -1: all",
           granlc::Range::atLeast(-1));
    ps.add("slurm", slurm, "write a Slurm job-array script to this file instead of running");
    ps.add("slurm-time", slurm_time, "Slurm --time of each array task");
  }
};

std::string selfExe() {
  std::error_code ec;
  const auto p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw granlc::InputError("sweep: cannot locate the granlc executable (/proc/self/exe)");
  return p.string();
}

// Runs argv with its stderr in `log`, returns the exit status (or 128 + signal); a signal to
// the sweep is passed on.
int spawnAndWait(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW,
                                   0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw granlc::InputError("sweep: cannot start " + args[0]);
  int status = 0;
  bool forwarded = false;
  while (true) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR) throw std::runtime_error("sweep: waitpid failed");
    if (granlc::cli::StopSignals::received() != 0 && !forwarded) {
      ::kill(pid, granlc::cli::StopSignals::received());
      forwarded = true;
    }
    const timespec pause{0, 20'000'000};
    nanosleep(&pause, nullptr);
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// The first error line of a point's log ("granlc dem: error: ..."), or "".
std::string firstError(const std::string& log) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.find(" error: ") != std::string::npos || line.find("interrupted: ") != std::string::npos) return line;
  return {};
}

bool underMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr ||
         std::getenv("PMIX_RANK") != nullptr;
}

// The rank given by the MPI launcher (OpenMPI, PMIx, MPICH/PMI), 0 without one.
int launcherRank() {
  for (const char* v : {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"})
    if (const char* r = std::getenv(v)) return std::atoi(r);
  return 0;
}

class SweepCommand final : public granlc::cli::Command {
 public:
  std::string name() const override { return "sweep"; }
  std::string description() const override {
    return "grid of granlc dem runs over alphas x mus (MPI ranks or one process), restartable, then calibrate";
  }
  std::string defaultOutput() const override { return "granlc-sweep.h5"; }
  void describe(granlc::ParameterSet& ps) override {
    params_ = &ps;
    cfg_.describe(ps);
  }
  // Under mpirun only rank 0 writes --out (the rank is known from the launcher's
  // environment before MPI_Init; run() checks it against MPI_Comm_rank).
  bool writesResultFile() const override { return launcherRank() == 0; }
  std::vector<granlc::cli::OutputFile> outputs(const std::string& out) const override {
    if (launcherRank() != 0) return {};  // rank 0 writes (and holds) --out
    return {{"out", out}};
  }
  void run(granlc::cli::RunContext& ctx) override { sweep(ctx, &ctx.out); }
  void runWithoutResultFile(granlc::cli::CommandContext& ctx) override { sweep(ctx, nullptr); }

 private:
  void sweep(granlc::cli::CommandContext& ctx, granlc::io::H5Output* out);
  struct Task {
    granlc::calibration::SweepPoint point;
    granlc::cli::sweep::PointConfig config;
    enum class Action { Run, Resume, Skip } action;
    std::string checkpoint;  // <file>.checkpoint.h5
  };
  // This process among the MPI ranks (one rank of one without mpirun).
  struct MpiWorld {
    bool mpi = false;
    int rank = 0, size = 1;
  };
  // Points of this rank run, skipped (finished earlier), failed, refused by granlc dem (exit 2).
  struct Counts {
    long ran = 0, skipped = 0, failed = 0, refused = 0;
    std::string failures;  // "<file> (exit <status>: <first error>); " per failed point
  };
  // MPI initialised under mpirun; checks that exactly rank 0 writes --out.
  static MpiWorld joinMpi(const granlc::io::H5Output* out);
  // The tasks of this rank's points (`mine`); plan warnings reported now and in the summary.
  std::vector<Task> tasksOfRank(granlc::cli::CommandContext& ctx, const granlc::calibration::SweepPlan& plan,
                                const std::vector<granlc::cli::sweep::PointConfig>& configs,
                                const std::vector<granlc::calibration::SweepPoint>& mine, int rank) const;
  // Runs (or skips) every task in turn with the progress line; Interrupted on SIGINT/SIGTERM.
  Counts runTasks(granlc::cli::CommandContext& ctx, const std::vector<Task>& tasks, std::size_t points,
                  const MpiWorld& world) const;
  // One `granlc dem` run of a task, its stderr in <file>.log (removed when empty); its exit status.
  int runPoint(const Task& t) const;
  // The record of the whole grid: the summary, /sweep and the log line.
  static void writeSweepRecord(granlc::cli::CommandContext& ctx, granlc::io::H5Output& out,
                               const granlc::calibration::SweepPlan& plan, int ranks, const long totals[4]);
  // The calibration of the finished grid into --out (warnings into the summary).
  void calibrateGrid(granlc::cli::CommandContext& ctx, granlc::io::H5Output& out,
                     const granlc::calibration::SweepPlan& plan, nlohmann::json& warnings) const;
  granlc::cli::sweep::PointConfig pointConfig(const granlc::calibration::SweepPoint& p) const;
  // `configs[i]`: the configuration of grid point i (pointConfig).
  std::vector<Task> tasksOf(const std::vector<granlc::calibration::SweepPoint>& points,
                            const std::vector<granlc::cli::sweep::PointConfig>& configs,
                            std::vector<std::string>& warnings) const;
  std::vector<std::string> demCommand(const Task& t) const;
  void writeSlurm(granlc::cli::CommandContext& ctx, const granlc::calibration::SweepPlan& plan) const;
  SweepConfig cfg_;
  granlc::ParameterSet* params_ = nullptr;
};

granlc::cli::sweep::PointConfig SweepCommand::pointConfig(const granlc::calibration::SweepPoint& p) const {
  std::vector<std::string> a{"--shape", cfg_.shape};
  if (cfg_.shape != "sphere") {
    a.push_back("--alpha");
    a.push_back(fmt::format("{}", p.alpha));
  }
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"--mu", fmt::format("{}", p.mu)},
           {"--grains", std::to_string(cfg_.grains)},
           {"--strain-end", fmt::format("{}", cfg_.strain_end)},
           {"--strain-stats", fmt::format("{}", cfg_.strain_stats)},
           {"--snapshots", std::to_string(cfg_.snapshots)},
           {"--seed", std::to_string(1 + p.index)}}) {
    a.push_back(k);
    a.push_back(v);
  }
  return granlc::cli::sweep::PointConfig(std::move(a), cfg_.dem_args);
}

// What to do with each point of this rank, decided before any run: skip a finished run of
// the same configuration, resume from a checkpoint of the same configuration, else run it.
// A finished run or a checkpoint of another configuration is refused (nothing is replaced).
std::vector<SweepCommand::Task> SweepCommand::tasksOf(const std::vector<granlc::calibration::SweepPoint>& points,
                                                   const std::vector<granlc::cli::sweep::PointConfig>& configs,
                                                   std::vector<std::string>& warnings) const {
  using granlc::cli::sweep::summarize;
  std::vector<Task> tasks;
  std::vector<std::string> conflicts;
  for (const auto& p : points) {
    Task t{p, configs.at(p.index), Task::Action::Run, p.file + ".checkpoint.h5"};
    std::error_code ec;
    if (granlc::calibration::SweepPlan::finished(p.file)) {
      const auto diff = t.config.differencesFromRun(p.file);
      if (diff.empty()) t.action = Task::Action::Skip;
      else conflicts.push_back(p.file + " (" + summarize(diff) + ")");
    } else if (fs::exists(t.checkpoint, ec)) {
      try {
        const auto diff = t.config.differencesFromCheckpoint(t.checkpoint);
        if (diff.empty()) t.action = Task::Action::Resume;
        else conflicts.push_back(t.checkpoint + " (" + summarize(diff) + ")");
      } catch (const granlc::InputError& e) {
        warnings.push_back(std::string("unusable checkpoint ignored, the point runs from its start: ") + e.what());
      }
    }
    tasks.push_back(std::move(t));
  }
  if (!conflicts.empty())
    throw granlc::InputError(fmt::format(
        "dir: {} file(s) in {} are of another configuration than this sweep asks for: {}; remove them or choose "
        "another --dir (nothing was run)",
        conflicts.size(), cfg_.dir, summarize(conflicts, 2)));
  return tasks;
}

std::vector<std::string> SweepCommand::demCommand(const Task& t) const {
  std::vector<std::string> a{selfExe(), "dem"};
  a.insert(a.end(), t.config.args().begin(), t.config.args().end());
  if (t.action == Task::Action::Resume) {
    a.push_back("--resume");
    a.push_back(t.checkpoint);
  }
  a.push_back("--out");
  a.push_back(t.point.file);
  a.push_back("--quiet");
  return a;
}

void SweepCommand::writeSlurm(granlc::cli::CommandContext& ctx, const granlc::calibration::SweepPlan& plan) const {
  const std::string toml = cfg_.slurm + ".toml";
  {
    std::ofstream t(toml);
    if (!t) throw granlc::InputError("slurm: cannot write " + toml);
    // The same sweep without the Slurm keys (each task selects its point with --point).
    std::string text = params_->toToml();
    std::string filtered;
    std::size_t pos = 0;
    while (pos < text.size()) {
      const auto end = text.find('\n', pos);
      const std::string line = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos + 1);
      if (line.rfind("slurm", 0) != 0 && line.rfind("point", 0) != 0) filtered += line;
      pos = end == std::string::npos ? text.size() : end + 1;
    }
    t << filtered;
  }
  std::ofstream s(cfg_.slurm);
  if (!s) throw granlc::InputError("slurm: cannot write " + cfg_.slurm);
  const std::string exe = selfExe();
  s << "#!/bin/bash\n"
    << "# granlc sweep as a Slurm job array: one task per grid point (" << plan.points().size() << " points).\n"
    << "# Submit: sbatch " << cfg_.slurm << "\n"
    << "# Finished points are skipped when a task is resubmitted. When the array is done, calibrate with\n"
    << "#   " << exe << " sweep --config " << toml << " --out " << ctx.outPath << "\n"
    << "#SBATCH --job-name=granlc-sweep\n"
    << "#SBATCH --array=0-" << plan.points().size() - 1 << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --time=" << cfg_.slurm_time << "\n"
    << "#SBATCH --output=" << cfg_.dir << "/slurm-%A_%a.log\n"
    << "mkdir -p '" << cfg_.dir << "'\n"
    << "exec '" << exe << "' sweep --config '" << toml << "' --point \"${SLURM_ARRAY_TASK_ID}\" --calibrate false "
    << "--out '" << cfg_.dir << "/sweep-task-${SLURM_ARRAY_TASK_ID}.h5'\n";
  ctx.summary["slurm_script"] = cfg_.slurm;
  ctx.summary["slurm_config"] = toml;
  ctx.summary["points"] = plan.points().size();
  ctx.log << fmt::format("sweep: wrote Slurm job-array script {} ({} tasks) and {}\n", cfg_.slurm,
                         plan.points().size(), toml);
}

SweepCommand::MpiWorld SweepCommand::joinMpi(const granlc::io::H5Output* out) {
  MpiWorld w;
  w.mpi = underMpirun();
  if (w.mpi) {
    int inited = 0;
    MPI_Initialized(&inited);
    if (!inited) MPI_Init(nullptr, nullptr);
    MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  }
  if ((out != nullptr) != (w.rank == 0)) {
    if (w.mpi) MPI_Abort(MPI_COMM_WORLD, 4);
    throw std::logic_error(fmt::format("sweep: MPI rank {} differs from the launcher's rank {}", w.rank, launcherRank()));
  }
  return w;
}

std::vector<SweepCommand::Task> SweepCommand::tasksOfRank(
    granlc::cli::CommandContext& ctx, const granlc::calibration::SweepPlan& plan,
    const std::vector<granlc::cli::sweep::PointConfig>& configs,
    const std::vector<granlc::calibration::SweepPoint>& mine, int rank) const {
  // Every rank judges every point, so that a conflict stops all ranks alike (no rank left
  // waiting for another at the reduction); each then runs its own points.
  std::vector<std::string> planWarnings;
  std::vector<Task> tasks;
  for (Task& t : tasksOf(plan.points(), configs, planWarnings))
    for (const granlc::calibration::SweepPoint& m : mine)
      if (m.index == t.point.index) tasks.push_back(std::move(t));
  for (const std::string& w : planWarnings)  // now, not only in a summary at the end
    if (rank == 0 && ctx.progressStream != nullptr) *ctx.progressStream << "granlc sweep: warning: " << w << std::endl;
  ctx.summary["plan_warnings"] = planWarnings;
  return tasks;
}

int SweepCommand::runPoint(const Task& t) const {
  const std::string log = t.point.file + ".log";  // the point's stderr (warnings, errors)
  granlc::io::checkOutput(log, "dir");
  const int st = spawnAndWait(demCommand(t), log);
  std::error_code logEc;
  if (fs::is_regular_file(log, logEc) && fs::file_size(log, logEc) == 0) fs::remove(log, logEc);
  return st;
}

// The sweep stops on request: the progress line ended, the other ranks aborted.
[[noreturn]] void stopSweep(granlc::cli::ProgressLine& progress, bool mpi, const std::string& message) {
  progress.finish();
  if (mpi) MPI_Abort(MPI_COMM_WORLD, 130);
  throw granlc::cli::Interrupted(message);
}

SweepCommand::Counts SweepCommand::runTasks(granlc::cli::CommandContext& ctx, const std::vector<Task>& tasks,
                                            std::size_t points, const MpiWorld& world) const {
  using granlc::calibration::SweepPoint;
  Counts n;
  // On a terminal the progress line replaces the per-point log lines (rank 0 only).
  granlc::cli::ProgressLine progress(ctx.progressStream, ctx.progress && world.rank == 0);
  const bool logPoints = !ctx.quiet && !progress.enabled();
  double runSeconds = 0.0;
  std::size_t handled = 0;
  // SIGINT/SIGTERM during the runs: passed on to the running point (spawnAndWait), which
  // writes its checkpoint; then the sweep stops (Interrupted). Released after the loop.
  auto signals = std::make_unique<granlc::cli::StopSignals>();
  for (const Task& t : tasks) {
    const SweepPoint& p = t.point;
    if (granlc::cli::StopSignals::received() != 0)
      stopSweep(progress, world.mpi,
                fmt::format("sweep stopped before point {} ({}); run the same sweep command again to continue",
                            p.index, p.file));
    if (t.action == Task::Action::Skip) {
      ++n.skipped;
      ++handled;
      if (logPoints) ctx.log << fmt::format("[rank {}] point {}: {} finished, skipped\n", world.rank, p.index, p.file);
      continue;
    }
    if (logPoints)
      ctx.log << fmt::format("[rank {}] point {}: alpha {:g}, mu {:g} -> {}{}\n", world.rank, p.index, p.alpha, p.mu,
                             p.file, t.action == Task::Action::Resume ? " (resumed from " + t.checkpoint + ")" : "")
              << std::flush;
    const double perPoint = n.ran + n.failed > 0 ? runSeconds / static_cast<double>(n.ran + n.failed) : -1.0;
    progress.update("sweep: point", handled, points, fmt::format("(now alpha {:g}, mu {:g})", p.alpha, p.mu),
                    perPoint >= 0.0 ? perPoint * static_cast<double>(points - handled) : -1.0);
    const double t0 = progress.elapsedSeconds();
    const int st = runPoint(t);
    runSeconds += progress.elapsedSeconds() - t0;
    ++handled;
    if (granlc::cli::StopSignals::received() != 0 || st == 130)
      stopSweep(progress, world.mpi,
                fmt::format("sweep stopped at point {} ({}); its checkpoint {} is kept; run the same sweep command "
                            "again to continue (finished points are skipped, this one resumes)",
                            p.index, p.file, t.checkpoint));
    if (st == 0 && granlc::calibration::SweepPlan::finished(p.file)) {
      ++n.ran;
    } else {
      ++n.failed;
      if (st == 2) ++n.refused;
      const std::string why = firstError(p.file + ".log");
      n.failures += fmt::format("{} (exit {}{}); ", p.file, st, why.empty() ? std::string() : ": " + why);
    }
  }
  signals.reset();  // a signal from here on (reduction, calibration) ends the process as usual
  if (progress.enabled()) {
    progress.update("sweep: point", handled, points, "done", 0.0);
    progress.finish();
  }
  return n;
}

void SweepCommand::writeSweepRecord(granlc::cli::CommandContext& ctx, granlc::io::H5Output& out,
                                    const granlc::calibration::SweepPlan& plan, int ranks, const long totals[4]) {
  ctx.summary["points"] = plan.points().size();
  ctx.summary["ranks"] = ranks;
  ctx.summary["ran"] = totals[0];
  ctx.summary["skipped"] = totals[1];
  ctx.summary["failed"] = totals[2];
  out.attribute("/sweep", "points", static_cast<std::int64_t>(plan.points().size()));
  out.attribute("/sweep", "ranks", static_cast<std::int64_t>(ranks));
  out.attribute("/sweep", "ran", static_cast<std::int64_t>(totals[0]));
  out.attribute("/sweep", "skipped", static_cast<std::int64_t>(totals[1]));
  std::vector<double> pa, pm, done;
  std::string files;
  for (const auto& p : plan.points()) {
    pa.push_back(p.alpha);
    pm.push_back(p.mu);
    done.push_back(granlc::calibration::SweepPlan::finished(p.file) ? 1.0 : 0.0);
    files += p.file + "\n";
  }
  out.write("/sweep/alpha", pa);
  out.write("/sweep/mu", pm);
  out.write("/sweep/finished", done);
  out.attribute("/sweep", "files", files);
  ctx.log << fmt::format("sweep: {} points on {} rank(s): {} run, {} skipped (finished earlier), {} failed\n",
                         plan.points().size(), ranks, totals[0], totals[1], totals[2]);
}

void SweepCommand::calibrateGrid(granlc::cli::CommandContext& ctx, granlc::io::H5Output& out,
                                 const granlc::calibration::SweepPlan& plan, nlohmann::json& warnings) const {
  using namespace granlc::calibration;
  std::vector<RunSummary> runs;
  for (const auto& p : plan.points()) runs.push_back(RunSummary::read(p.file));
  try {
    Calibrator::check(runs);
  } catch (const granlc::InputError& e) {
    warnings.push_back(std::string("not calibrated: ") + e.what());
    return;
  }
  CalibratorOptions o;
  o.kernel = cfg_.kernel;
  Calibrator cal(o, [&](const std::string& s) {
    if (!ctx.quiet) ctx.log << "  " << s << std::endl;
  });
  const CalibrationTable t = cal.calibrate(runs);
  t.write(out);
  ctx.summary["calibrated"] = true;
  for (const auto& w : cal.warnings) warnings.push_back(w);
}

void SweepCommand::sweep(granlc::cli::CommandContext& ctx, granlc::io::H5Output* out) {
  using namespace granlc::calibration;
  const SweepPlan plan(cfg_.alphas, cfg_.mus, cfg_.dir);
  if (cfg_.point >= static_cast<int>(plan.points().size()))
    throw granlc::ParameterError("point", fmt::format("in [-1, {}]", plan.points().size() - 1),
                                 std::to_string(cfg_.point));
  std::vector<granlc::cli::sweep::PointConfig> configs;  // dem-args and every point valid before anything runs
  for (const auto& p : plan.points()) configs.push_back(pointConfig(p));
  if (!cfg_.slurm.empty()) {
    writeSlurm(ctx, plan);
    return;
  }
  std::error_code ec;
  fs::create_directories(cfg_.dir, ec);
  if (ec) throw granlc::InputError("dir: cannot create " + cfg_.dir + ": " + ec.message());

  const MpiWorld world = joinMpi(out);
  std::vector<SweepPoint> mine;
  if (cfg_.point >= 0) mine = {plan.points()[static_cast<std::size_t>(cfg_.point)]};
  else mine = plan.pointsOfRank(world.rank, world.size);
  const std::vector<Task> tasks = tasksOfRank(ctx, plan, configs, mine, world.rank);
  const Counts n = runTasks(ctx, tasks, mine.size(), world);
  long totals[4] = {n.ran, n.skipped, n.failed, n.refused};
  if (world.mpi) {
    long local[4] = {n.ran, n.skipped, n.failed, n.refused};
    MPI_Allreduce(local, totals, 4, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    if (world.rank != 0) {
      // Only rank 0 writes --out; this rank reports its own points and finishes.
      MPI_Finalize();
      ctx.summary["rank"] = world.rank;
      ctx.summary["ran"] = n.ran;
      ctx.summary["skipped"] = n.skipped;
      ctx.summary["failed"] = n.failed;
      if (n.failed > 0)
        throw granlc::NumericalError(fmt::format("sweep (rank {}): {} point(s) failed: {}", world.rank, n.failed,
                                                 n.failures));
      return;
    }
  }
  writeSweepRecord(ctx, *out, plan, world.size, totals);
  nlohmann::json warnings = nlohmann::json::array();
  if (world.mpi) MPI_Finalize();
  if (totals[2] > 0) {
    // A point refused by granlc dem (exit 2) is an input error of the sweep; any other
    // failure a numerical one.
    const std::string what = fmt::format("sweep: {} point(s) failed{}", totals[2],
                                         n.failures.empty() ? std::string() : ": " + n.failures);
    if (totals[3] == totals[2]) throw granlc::InputError(what);
    throw granlc::NumericalError(what);
  }
  if (cfg_.calibrate && cfg_.point < 0) calibrateGrid(ctx, *out, plan, warnings);
  ctx.summary["warnings"] = warnings;
}

}  // namespace

GRANLC_REGISTER_COMMAND(SweepCommand);
