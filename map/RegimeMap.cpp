#include "map/RegimeMap.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "calibration/Diagnostics.hpp"
#include "core/Error.hpp"
#include "map/MapAxis.hpp"
#include "solver/SmoluchowskiSolver.hpp"
#include "solver/observe/JensenShannon.hpp"

namespace granlc::map {

const std::vector<std::string>& mapStates() {
  static const std::vector<std::string> s{"steady", "isotropic", "tumbling", "wagging", "multistable", "failed"};
  return s;
}

namespace {
constexpr double kIsotropicS2 = 1e-3;  // a steady state with S2 below this is "isotropic"


std::vector<double> alphaAxis(const MapConfig& c, const calibration::CalibrationTable& t) {
  if (c.alpha == "table") {
    const double lo = t.alphaMin(), hi = t.alphaMax();
    return parseAxis(lo == hi ? fmt::format("{}", lo) : fmt::format("{}:{}:12", lo, hi), Spacing::Linear, "alpha");
  }
  auto a = parseAxis(c.alpha, Spacing::Linear, "alpha");
  const double tol = 1e-9 * std::max(1.0, t.alphaMax());
  for (double v : a) {
    if (!(v >= t.alphaMin() - tol && v <= t.alphaMax() + tol)) {
      throw ParameterError("alpha", fmt::format("in [{}, {}] (the calibration table's range)", t.alphaMin(), t.alphaMax()),
                           fmt::format("{} (in \"{}\")", v, c.alpha));
    }
  }
  return a;
}

std::vector<double> muAxis(const MapConfig& c) {
  auto m = parseAxis(c.mu, Spacing::Logarithmic, "mu");
  for (double v : m) {
    if (!(v >= 0.0 && v <= 100.0)) throw ParameterError("mu", "in [0, 100]", fmt::format("{} (in \"{}\")", v, c.mu));
  }
  return m;
}

}  // namespace

RegimeMap::RegimeMap(MapConfig config, calibration::CalibrationTable table)
    : config_(std::move(config)), table_(std::move(table)) {
  config_.validate();
  const std::string shape = table_.solverShape();
  if (config_.shape != "auto" && config_.shape != shape) {
    throw ParameterError("shape", "\"" + shape + "\" (the shape of the calibration table " + config_.calibration + ")",
                         "\"" + config_.shape + "\"");
  }
  alphas_ = alphaAxis(config_, table_);
  mus_ = muAxis(config_);
}

solver::SolveConfig RegimeMap::pointConfig(double alpha, double mu) const {
  solver::SolveConfig c;
  c.shape = table_.solverShape();
  c.alpha = alpha;
  c.mu = mu;
  c.calibration = config_.calibration;
  table_.apply(c, false, false);
  c.tail_tol = config_.tail_tol;
  c.l_start = config_.l_start;
  c.l_max = config_.l_max;
  c.max_strain = config_.max_strain;
  c.bins = config_.bins;
  return c;
}

MapBranch RegimeMap::solvePoint(const MapPoint& p, const MapBranch* from) const {
  const auto t0 = std::chrono::steady_clock::now();
  MapBranch b;
  try {
    solver::SolveConfig cfg = pointConfig(p.alpha, p.mu);
    const bool continued = from != nullptr && from->solved && from->status == "steady" && !from->coeffs.empty();
    if (continued) {
      // Continuation: the neighbour's state, from a little below its L (the tail decides).
      cfg.initial = "file";
      cfg.initial_file = "(the neighbouring map point)";
      cfg.l_start = std::clamp(from->L - 8, config_.l_start, config_.l_max);
      cfg.l_start += cfg.l_start % 2;
    }
    solver::SmoluchowskiSolver solver(cfg);
    if (continued) solver.setInitialCoefficients(from->degree, from->order, from->coeffs);
    const solver::SolveResult r = solver.solve();
    const solver::Observables& o = r.observables;
    b.solved = true;
    b.status = solver::toString(r.steady.status);
    b.L = r.L;
    b.S2 = o.order.S2;
    b.S4 = o.S4;
    b.eta_deg = o.order.eta_deg;
    b.r = o.order.r;
    b.omega_axis = o.omega_tilde;
    b.dr = o.dr;
    b.U2 = o.U2;
    b.S2eq = o.S2eq;
    b.Pi_axis = o.Pi.value_or(NAN);  // the solve's own Π: the model's axis rotation
    b.Pi = calibration::Diagnostics::ericksen(p.omega_grains, o.dr, o.U2, o.S2eq).value_or(NAN);
    b.Pe = calibration::Diagnostics::peclet(p.omega_grains, o.dr);
    b.relative_deviation = b.S2 > 0.0 ? std::abs(b.S2 - b.S2eq) / b.S2 : NAN;
    b.sqrt_jsd = NAN;
    if (o.f_tilde_equilibrium.size() == o.f_tilde.size() && !o.f_tilde.empty()) {
      const auto edges = solver::uniformPolarEdges(static_cast<int>(o.f_tilde.size()));
      const solver::PolarDistribution model{edges, o.f_tilde}, equilibrium{edges, o.f_tilde_equilibrium};
      b.sqrt_jsd = solver::compareDistributions(model, equilibrium).sqrt_jsd;
    }
    b.coeffs = r.coeffs;
    b.degree = r.degree;
    b.order = r.order;
  } catch (const std::exception& e) {
    b = MapBranch{};
    b.failure = e.what();
    b.status = "failed";
  }
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

void RegimeMap::classify(MapPoint& p) const {
  const MapBranch& u = p.up;
  if (!u.solved) {
    p.state = "failed";
  } else if (u.status == "tumbling" || u.status == "wagging") {
    p.state = p.down.solved && p.down.status == "steady" ? "multistable" : u.status;
  } else if (u.status != "steady") {
    p.state = "failed";
  } else if (p.down.solved && p.down.status != "steady" && p.down.status != "failed") {
    p.state = "multistable";  // steady going up, tumbling or wagging coming down
  } else if (p.down.solved && p.down.status == "steady" &&
             (std::abs(p.down.S2 - u.S2) > config_.branch_tol ||
              std::abs(std::remainder(p.down.eta_deg - u.eta_deg, 180.0)) > 100.0 * config_.branch_tol)) {
    // (η is a director angle: defined modulo 180°.)
    p.state = "multistable";
  } else {
    p.state = u.S2 < kIsotropicS2 ? "isotropic" : "steady";
  }
}

bool RegimeMap::solveRow(std::size_t row, std::vector<MapPoint>& points, const Stop& stop) const {
  const std::size_t n = columns();
  MapPoint* line = points.data() + row * n;
  const MapBranch* prev = nullptr;
  for (std::size_t j = 0; j < n; ++j) {
    if (stop && stop()) return false;
    MapPoint& p = line[j];
    p = MapPoint{};
    p.alpha = alphas_[row];
    p.mu = mus_[j];
    p.phi = table_.phiAt(p.alpha, p.mu);
    p.omega_grains = table_.grainRotationAt(p.alpha, p.mu);
    p.up = solvePoint(p, prev);
    prev = &p.up;
  }
  if (config_.sweep_down && n > 1) {
    line[n - 1].down = line[n - 1].up;
    const MapBranch* prevDown = &line[n - 1].down;
    for (std::size_t j = n - 1; j-- > 0;) {
      if (stop && stop()) return false;
      line[j].down = solvePoint(line[j], prevDown);
      prevDown = &line[j].down;
    }
  }
  for (std::size_t j = 0; j < n; ++j) {
    classify(line[j]);
    for (MapBranch* b : {&line[j].up, &line[j].down}) {  // only continuation needs them
      b->coeffs.clear();
      b->degree.clear();
      b->order.clear();
    }
  }
  return true;
}

bool RegimeMap::run(std::vector<char>& rowDone, std::vector<MapPoint>& points, const RowDone& onRow,
                    const Stop& stop) const {
  points.resize(rows() * columns());
  rowDone.resize(rows(), 0);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < rows(); ++i)
    if (!rowDone[i]) todo.push_back(i);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};  // a worker failed: the others stop between points too
  std::mutex mu;
  std::exception_ptr failure;
  const Stop stopOrAbort = [&] { return abort.load() || (stop && stop()); };
  auto worker = [&] {
    try {
      for (std::size_t k = next++; k < todo.size(); k = next++) {
        const std::size_t row = todo[k];
        if (!solveRow(row, points, stopOrAbort)) return;
        std::lock_guard<std::mutex> lock(mu);
        rowDone[row] = 1;
        if (onRow) onRow(row);
      }
    } catch (...) {
      abort = true;
      std::lock_guard<std::mutex> lock(mu);
      if (!failure) failure = std::current_exception();
    }
  };
  const int nThreads = std::max(1, std::min<int>(config_.threads, static_cast<int>(todo.size())));
  {
    std::vector<std::thread> pool;
    struct Joiner {  // joins the started workers however this block is left
      std::vector<std::thread>& threads;
      ~Joiner() {
        for (auto& t : threads)
          if (t.joinable()) t.join();
      }
    } joiner{pool};
    try {
      for (int t = 1; t < nThreads; ++t) pool.emplace_back(worker);
    } catch (...) {
      abort = true;
      throw;
    }
    worker();
  }
  if (failure) std::rethrow_exception(failure);
  return std::all_of(rowDone.begin(), rowDone.end(), [](char d) { return d != 0; });
}

}  // namespace granlc::map
