#include "map/MapFile.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>

#include "core/Error.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "map/MapConfig.hpp"
#include "map/RegimeMap.hpp"

namespace granlc::map {

namespace {
const std::string kRoot = "/map";

// Branch statuses as codes: the solver's statuses and "failed" (the one list, written as
// the attribute `statuses`).
const std::vector<std::string>& statusNames() {
  static const std::vector<std::string> s{"steady", "strain-reached", "tumbling", "wagging", "not-converged",
                                          "under-resolved", "failed"};
  return s;
}

std::int64_t codeOf(const std::vector<std::string>& names, const std::string& v) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == v) return static_cast<std::int64_t>(i);
  return static_cast<std::int64_t>(names.size()) - 1;  // the last: failed
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

// The scalar quantities of a branch, each with its one name in the file.
struct BranchField {
  const char* name;
  double MapBranch::*member;
};
const std::vector<BranchField>& branchFields() {
  static const std::vector<BranchField> f{
      {"S2", &MapBranch::S2},       {"S4", &MapBranch::S4},
      {"eta_deg", &MapBranch::eta_deg}, {"r", &MapBranch::r},
      {"omega_tilde_axis", &MapBranch::omega_axis}, {"dr", &MapBranch::dr},
      {"U2", &MapBranch::U2},       {"S2eq", &MapBranch::S2eq},
      {"Pi", &MapBranch::Pi},       {"Pi_axis", &MapBranch::Pi_axis},
      {"Pe", &MapBranch::Pe},       {"relative_deviation", &MapBranch::relative_deviation},
      {"sqrt_jsd", &MapBranch::sqrt_jsd}, {"seconds", &MapBranch::seconds}};
  return f;
}
// The settings a map's values depend on, as one text (/map@settings): a partial map is
// resumed only under the same ones.
std::string settingsText(const MapConfig& c) {
  return fmt::format("calibration={} shape={} sweep-down={} branch-tol={} tail-tol={} l-start={} l-max={} max-strain={} "
                     "bins={}",
                     c.calibration, c.shape, c.sweep_down ? "true" : "false", c.branch_tol, c.tail_tol, c.l_start,
                     c.l_max, c.max_strain, c.bins);
}

// The reasons of /map/failures ("alpha mu branch: reason" lines, as writeMap writes them)
// back onto their points.
void restoreFailures(const std::string& text, const RegimeMap& map, std::vector<MapPoint>& points) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::istringstream head(line);
    double a = NAN, m = NAN;
    std::string branch;
    if (!(head >> a >> m >> branch) || branch.empty() || branch.back() != ':') continue;
    branch.pop_back();
    std::string reason;
    std::getline(head, reason);
    if (!reason.empty() && reason.front() == ' ') reason.erase(0, 1);
    auto near = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(y)); };
    for (std::size_t i = 0; i < map.rows(); ++i)
      for (std::size_t j = 0; j < map.columns(); ++j)
        if (near(a, map.alphas()[i]) && near(m, map.mus()[j])) {
          MapPoint& p = points[i * map.columns() + j];
          (branch == "down" ? p.down : p.up).failure = reason;
        }
  }
}
}  // namespace

void writeMap(io::H5Output& out, const RegimeMap& map, const std::vector<MapPoint>& points,
              const std::vector<char>& rowDone) {
  const std::size_t na = map.rows(), nm = map.columns();
  const std::vector<std::size_t> dims{na, nm};
  out.write(kRoot + "/alpha", map.alphas());
  out.write(kRoot + "/mu", map.mus());
  out.attribute(kRoot, "settings", settingsText(map.config()));
  std::vector<std::int64_t> done(rowDone.begin(), rowDone.end());
  done.resize(na, 0);
  out.write(kRoot + "/row_done", done);
  auto perPoint = [&](const std::function<double(const MapPoint&)>& get) {
    std::vector<double> v(na * nm, NAN);
    for (std::size_t i = 0; i < na; ++i)
      if (done[i])
        for (std::size_t j = 0; j < nm; ++j) v[i * nm + j] = get(points[i * nm + j]);
    return v;
  };
  out.write(kRoot + "/phi", perPoint([](const MapPoint& p) { return p.phi; }), dims);
  out.write(kRoot + "/omega_tilde", perPoint([](const MapPoint& p) { return p.omega_grains; }), dims);
  std::vector<std::int64_t> state(na * nm, -1);
  std::string failures;
  for (std::size_t i = 0; i < na; ++i) {
    if (!done[i]) continue;
    for (std::size_t j = 0; j < nm; ++j) {
      const MapPoint& p = points[i * nm + j];
      state[i * nm + j] = codeOf(mapStates(), p.state);
      for (const auto& [b, name] : {std::pair{&p.up, "up"}, std::pair{&p.down, "down"}}) {
        if (!b->failure.empty()) failures += fmt::format("{} {} {}: {}\n", p.alpha, p.mu, name, b->failure);
      }
    }
  }
  out.write(kRoot + "/state", state, dims);
  out.attribute(kRoot + "/state", "states", joined(mapStates()));
  out.attribute(kRoot + "/state", "unfinished", std::string("-1"));
  out.writeString(kRoot + "/failures", failures);
  for (const auto& [branch, member] : {std::pair{"up", &MapPoint::up}, std::pair{"down", &MapPoint::down}}) {
    const std::string g = kRoot + "/" + branch;
    for (const auto& f : branchFields()) {
      out.write(g + "/" + f.name, perPoint([&](const MapPoint& p) {
                  const MapBranch& b = p.*member;
                  return b.solved ? b.*(f.member) : NAN;
                }), dims);
    }
    out.write(g + "/L", perPoint([&](const MapPoint& p) { return static_cast<double>((p.*member).L); }), dims);
    std::vector<std::int64_t> status(na * nm, -1);
    for (std::size_t i = 0; i < na; ++i)
      if (done[i])
        for (std::size_t j = 0; j < nm; ++j) {
          const MapBranch& b = points[i * nm + j].*member;
          status[i * nm + j] = b.status.empty() ? -1 : codeOf(statusNames(), b.status);
        }
    out.write(g + "/status", status, dims);
    out.attribute(g + "/status", "statuses", joined(statusNames()));
    out.attribute(g, "Pi", std::string("omega_tilde of the grains (the table's two-state law) / (2 D_r U2 S2eq); "
                                       "Pi_axis: the model's axis rotation instead"));
  }
}

PartialMap readPartialMap(const std::string& path, const RegimeMap& map) {
  io::H5Input in(path);
  const auto alpha = in.readDoubles(kRoot + "/alpha");
  const auto mu = in.readDoubles(kRoot + "/mu");
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (std::abs(a[i] - b[i]) > 1e-12 * std::max(1.0, std::abs(b[i]))) return false;
    return true;
  };
  if (!same(alpha, map.alphas()) || !same(mu, map.mus())) {
    throw InputError(path + ": a partial map of another grid (remove it to start afresh)");
  }
  const std::string settings = in.hasAttribute(kRoot, "settings") ? in.attributeString(kRoot, "settings") : "";
  if (settings != settingsText(map.config())) {
    throw InputError(path + ": a partial map made with other settings (" + settings + "; now " +
                     settingsText(map.config()) + "): remove it to start afresh");
  }
  const std::size_t na = map.rows(), nm = map.columns();
  // Every array must have its grid's size (a damaged or foreign file is refused, never read
  // out of bounds).
  auto sized = [&](const std::string& name, std::size_t n) {
    if (in.dims(name) != std::vector<std::size_t>{n} && in.dims(name) != std::vector<std::size_t>{na, nm}) {
      throw InputError(path + ": " + name + " does not have the grid's " + std::to_string(n) + " values");
    }
  };
  sized(kRoot + "/row_done", na);
  for (const char* d : {"/phi", "/omega_tilde", "/state"}) sized(kRoot + d, na * nm);
  for (const char* b : {"/up/", "/down/"}) {
    for (const auto& f : branchFields()) sized(kRoot + b + f.name, na * nm);
    sized(kRoot + b + "L", na * nm);
    sized(kRoot + b + "status", na * nm);
  }
  PartialMap pm;
  pm.points.resize(na * nm);
  const auto done = in.readInts(kRoot + "/row_done");
  pm.rowDone.assign(na, 0);
  const auto phi = in.readDoubles(kRoot + "/phi");
  const auto om = in.readDoubles(kRoot + "/omega_tilde");
  const auto state = in.readInts(kRoot + "/state");
  for (std::size_t k = 0; k < na * nm; ++k) {
    MapPoint& p = pm.points[k];
    p.alpha = alpha[k / nm];
    p.mu = mu[k % nm];
    p.phi = phi[k];
    p.omega_grains = om[k];
    if (state[k] >= 0 && static_cast<std::size_t>(state[k]) < mapStates().size()) p.state = mapStates()[static_cast<std::size_t>(state[k])];
  }
  for (const auto& [branch, member] : {std::pair{"up", &MapPoint::up}, std::pair{"down", &MapPoint::down}}) {
    const std::string g = kRoot + "/" + branch;
    for (const auto& f : branchFields()) {
      const auto v = in.readDoubles(g + "/" + f.name);
      for (std::size_t k = 0; k < na * nm; ++k) (pm.points[k].*member).*(f.member) = v[k];
    }
    const auto L = in.readDoubles(g + "/L");
    const auto status = in.readInts(g + "/status");
    for (std::size_t k = 0; k < na * nm; ++k) {
      MapBranch& b = pm.points[k].*member;
      b.L = std::isfinite(L[k]) ? static_cast<int>(L[k]) : 0;
      if (status[k] >= 0 && static_cast<std::size_t>(status[k]) < statusNames().size()) b.status = statusNames()[static_cast<std::size_t>(status[k])];
      b.solved = !b.status.empty() && b.status != "failed";
    }
  }
  for (std::size_t i = 0; i < na && i < done.size(); ++i) pm.rowDone[i] = done[i] != 0 ? 1 : 0;
  restoreFailures(in.readString(kRoot + "/failures"), map, pm.points);
  return pm;
}

}  // namespace granlc::map
