#include "calibration/CalibrationTable.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/Error.hpp"
#include "io/H5Input.hpp"
#include "io/H5Output.hpp"
#include "solver/SolveConfig.hpp"
#include "solver/model/ModelNames.hpp"
#include "solver/model/TwoStateSwitch.hpp"

namespace granlc::calibration {

namespace {
const std::string kRoot = "/calibration";

void writeEstimates(io::H5Output& out, const std::string& name, const std::vector<Estimate>& e) {
  std::vector<double> v, err, lo, hi;
  for (const auto& x : e) {
    v.push_back(x.value);
    err.push_back(x.error);
    lo.push_back(x.lo);
    hi.push_back(x.hi);
  }
  out.write(name, v);
  out.write(name + "_err", err);
  out.write(name + "_lo", lo);
  out.write(name + "_hi", hi);
}

std::vector<Estimate> readEstimates(const io::H5Input& in, const std::string& name) {
  const auto v = in.readDoubles(name), err = in.readDoubles(name + "_err"), lo = in.readDoubles(name + "_lo"),
             hi = in.readDoubles(name + "_hi");
  if (err.size() != v.size() || lo.size() != v.size() || hi.size() != v.size())
    throw InputError(in.path() + ": " + name + " and its _err/_lo/_hi differ in length");
  std::vector<Estimate> e(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) e[i] = {v[i], err[i], lo[i], hi[i]};
  return e;
}

double lerp(double a, double b, double t) { return a + (b - a) * t; }
}  // namespace

const std::vector<std::string>& CalibrationTable::coefficientNames() {
  static const std::vector<std::string> n{"c0", "c2", "s2", "cd", "nu"};
  return n;
}

void CalibrationTable::write(io::H5Output& out) const {
  out.attribute(kRoot, "format", std::string(kFormat));
  out.attribute(kRoot, "shape", shape);
  out.attribute(kRoot, "interpolation",
                std::string("alpha: linear between tabulated aspect ratios, refused outside the table; mu_p: two-state "
                            "switch S = 1/(1 + (mu/mu_t)^-k), q = (1 - S) q_low + S q_high; phi: linear in S(mu_p) "
                            "between runs, clamped, then linear in alpha"));
  std::vector<double> alpha;
  std::vector<Estimate> o0, oi, mt, kk;
  for (const auto& e : entries) {
    alpha.push_back(e.alpha);
    o0.push_back(e.omega0);
    oi.push_back(e.omegaInf);
    mt.push_back(e.muT);
    kk.push_back(e.k);
  }
  out.write(kRoot + "/alpha", alpha);
  writeEstimates(out, kRoot + "/two_state/omega_0", o0);
  writeEstimates(out, kRoot + "/two_state/omega_inf", oi);
  writeEstimates(out, kRoot + "/two_state/mu_t", mt);
  writeEstimates(out, kRoot + "/two_state/k", kk);
  for (const auto& c : coefficientNames()) {
    std::vector<Estimate> lo, hi;
    for (const auto& e : entries) {
      lo.push_back(e.low.at(c));
      hi.push_back(e.high.at(c));
    }
    writeEstimates(out, kRoot + "/closures/" + c + "_low", lo);
    writeEstimates(out, kRoot + "/closures/" + c + "_high", hi);
  }
  if (std::all_of(entries.begin(), entries.end(), [](const auto& e) { return e.driveCovariance.size() == 36; })) {
    std::vector<double> cov;
    for (const auto& e : entries) cov.insert(cov.end(), e.driveCovariance.begin(), e.driveCovariance.end());
    out.write(kRoot + "/closures/drive_covariance", cov, {entries.size(), 6, 6});
    out.attribute(kRoot + "/closures/drive_covariance", "order",
                  std::string("c0_low, c2_low, s2_low, c0_high, c2_high, s2_high"));
  }
  for (const auto& [name, t] : {std::pair{"low", &tubeLow}, std::pair{"high", &tubeHigh}}) {
    const std::string g = kRoot + "/tube/" + name;
    writeEstimates(out, g + "/cd", {t->cd});
    writeEstimates(out, g + "/nu", {t->nu});
    out.write(g + "/points", static_cast<std::int64_t>(t->points));
  }
  std::vector<double> pa, pm, pp, pe;
  for (const auto& p : phiTable) {
    pa.push_back(p.alpha);
    pm.push_back(p.mu);
    pp.push_back(p.phi);
    pe.push_back(p.phi_err);
  }
  out.write(kRoot + "/phi_table/alpha", pa);
  out.write(kRoot + "/phi_table/mu", pm);
  out.write(kRoot + "/phi_table/phi", pp);
  out.write(kRoot + "/phi_table/phi_err", pe);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string g = fmt::format("{}/runs/{:03d}", kRoot, i);
    out.writeString(g + "/path", runs[i].path);
    out.writeString(g + "/config_toml", runs[i].config_toml);
    if (runs[i].model_status) out.writeString(g + "/model_status", toString(*runs[i].model_status));
    for (const auto& [k, v] : runs[i].values) out.write(g + "/" + k, v);
    if (runs[i].values.count("Pi"))
      out.attribute(g, "Pi_defined", static_cast<std::int64_t>(std::isfinite(runs[i].values.at("Pi")) ? 1 : 0));
  }
}

CalibrationTable CalibrationTable::read(const std::string& path) {
  io::H5Input in(path);
  if (!in.isGroup(kRoot) || !in.hasAttribute(kRoot, "format") || in.attributeString(kRoot, "format") != kFormat)
    throw InputError(path + ": not a granlc calibration file (no /calibration group of format " +
                     std::string(kFormat) + "; write one with `granlc calibrate`)");
  CalibrationTable t;
  t.shape = in.attributeString(kRoot, "shape");
  const auto alpha = in.readDoubles(kRoot + "/alpha");
  const auto o0 = readEstimates(in, kRoot + "/two_state/omega_0"), oi = readEstimates(in, kRoot + "/two_state/omega_inf"),
             mt = readEstimates(in, kRoot + "/two_state/mu_t"), kk = readEstimates(in, kRoot + "/two_state/k");
  t.entries.resize(alpha.size());
  for (std::size_t i = 0; i < alpha.size(); ++i) {
    if (o0.size() != alpha.size() || oi.size() != alpha.size() || mt.size() != alpha.size() || kk.size() != alpha.size())
      throw InputError(path + ": /calibration/two_state arrays do not match /calibration/alpha");
    t.entries[i].alpha = alpha[i];
    t.entries[i].omega0 = o0[i];
    t.entries[i].omegaInf = oi[i];
    t.entries[i].muT = mt[i];
    t.entries[i].k = kk[i];
  }
  for (const auto& c : coefficientNames()) {
    const auto lo = readEstimates(in, kRoot + "/closures/" + c + "_low");
    const auto hi = readEstimates(in, kRoot + "/closures/" + c + "_high");
    if (lo.size() != alpha.size() || hi.size() != alpha.size())
      throw InputError(path + ": /calibration/closures/" + c + " does not match /calibration/alpha");
    for (std::size_t i = 0; i < alpha.size(); ++i) {
      t.entries[i].low[c] = lo[i];
      t.entries[i].high[c] = hi[i];
    }
  }
  if (in.exists(kRoot + "/closures/drive_covariance")) {
    const auto cov = in.readDoubles(kRoot + "/closures/drive_covariance");
    if (cov.size() != 36 * alpha.size())
      throw InputError(path + ": /calibration/closures/drive_covariance is not n_alpha x 6 x 6");
    for (std::size_t i = 0; i < alpha.size(); ++i)
      t.entries[i].driveCovariance.assign(cov.begin() + static_cast<std::ptrdiff_t>(36 * i),
                                          cov.begin() + static_cast<std::ptrdiff_t>(36 * (i + 1)));
  }
  for (const auto& [name, tp] : {std::pair{"low", &t.tubeLow}, std::pair{"high", &t.tubeHigh}}) {
    const std::string g = kRoot + "/tube/" + name;
    tp->cd = readEstimates(in, g + "/cd").at(0);
    tp->nu = readEstimates(in, g + "/nu").at(0);
    tp->points = static_cast<int>(in.readInt(g + "/points"));
  }
  const auto pa = in.readDoubles(kRoot + "/phi_table/alpha"), pm = in.readDoubles(kRoot + "/phi_table/mu"),
             pp = in.readDoubles(kRoot + "/phi_table/phi"), pe = in.readDoubles(kRoot + "/phi_table/phi_err");
  for (std::size_t i = 0; i < pa.size(); ++i) t.phiTable.push_back({pa[i], pm.at(i), pp.at(i), pe.at(i)});
  if (in.isGroup(kRoot + "/runs")) {
    for (const auto& r : in.children(kRoot + "/runs")) {
      const std::string g = kRoot + "/runs/" + r;
      RunRecord rec;
      rec.path = in.readString(g + "/path");
      rec.config_toml = in.readString(g + "/config_toml");
      if (in.exists(g + "/model_status")) rec.model_status = solver::steadyStatusFromString(in.readString(g + "/model_status"));
      for (const auto& k : in.children(g))
        if (k != "path" && k != "config_toml" && k != "model_status") rec.values[k] = in.readDouble(g + "/" + k);
      t.runs.push_back(std::move(rec));
    }
  }
  if (t.entries.empty()) throw InputError(path + ": the calibration table has no aspect ratios");
  for (std::size_t i = 1; i < t.entries.size(); ++i)
    if (!(t.entries[i].alpha > t.entries[i - 1].alpha))
      throw InputError(path + ": /calibration/alpha is not strictly increasing");
  return t;
}

double CalibrationTable::alphaMin() const { return entries.empty() ? NAN : entries.front().alpha; }
double CalibrationTable::alphaMax() const { return entries.empty() ? NAN : entries.back().alpha; }

namespace {
// Index i and weight t with α = (1 − t) α_i + t α_{i+1}; refused outside the table.
std::pair<std::size_t, double> bracket(const std::vector<AspectRatioCalibration>& e, double alpha) {
  if (e.empty()) throw InputError("calibration table: no aspect ratios");
  const double lo = e.front().alpha, hi = e.back().alpha;
  const double tol = 1e-9 * std::max(1.0, hi);
  if (!(alpha >= lo - tol && alpha <= hi + tol)) {
    throw ParameterError("alpha",
                         e.size() == 1 ? fmt::format("{} (the only aspect ratio of the calibration table)", lo)
                                       : fmt::format("in [{}, {}] (the calibration table's range)", lo, hi),
                         fmt::format("{}", alpha));
  }
  if (e.size() == 1) return {0, 0.0};
  std::size_t i = 0;
  while (i + 2 < e.size() && alpha > e[i + 1].alpha) ++i;
  const double t = std::clamp((alpha - e[i].alpha) / (e[i + 1].alpha - e[i].alpha), 0.0, 1.0);
  return {i, t};
}

// A per-run quantity q(μ) of one aspect ratio: piecewise linear in S(μ) between the runs'
// (μ, q) points at that α, clamped at the ends; NaN without points.
struct RunPoint {
  double alpha, mu, value;
};
double switchInterpolate(const std::vector<RunPoint>& points, double alpha, const solver::TwoStateSwitch& sw,
                         double mu) {
  std::vector<std::pair<double, double>> pts;
  for (const auto& p : points)
    if (std::abs(p.alpha - alpha) <= 1e-9 * std::max(1.0, alpha) && std::isfinite(p.value))
      pts.emplace_back(sw.weight(p.mu), p.value);
  if (pts.empty()) return NAN;
  std::sort(pts.begin(), pts.end());
  const double s = sw.weight(mu);
  if (s <= pts.front().first) return pts.front().second;
  if (s >= pts.back().first) return pts.back().second;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    if (s <= pts[i + 1].first) {
      const double w = pts[i + 1].first - pts[i].first;
      return w > 0 ? lerp(pts[i].second, pts[i + 1].second, (s - pts[i].first) / w) : pts[i].second;
    }
  }
  return pts.back().second;
}

// The same, interpolated linearly in α between the two bracketing tabulated aspect ratios.
double tableInterpolate(const std::vector<AspectRatioCalibration>& entries, const std::vector<RunPoint>& points,
                        double alpha, double mu) {
  const auto [i, t] = bracket(entries, alpha);
  const auto& a = entries[i];
  const auto& b = entries.size() > 1 ? entries[i + 1] : entries[i];
  const double qa = switchInterpolate(points, a.alpha, solver::TwoStateSwitch{a.muT.value, a.k.value}, mu);
  const double qb = switchInterpolate(points, b.alpha, solver::TwoStateSwitch{b.muT.value, b.k.value}, mu);
  return lerp(qa, qb, t);
}
}  // namespace

Closures CalibrationTable::closuresAt(double alpha, double mu) const {
  if (!(mu >= 0.0) || !std::isfinite(mu)) throw ParameterError("mu", ">= 0", fmt::format("{}", mu));
  const auto [i, t] = bracket(entries, alpha);
  const auto& a = entries[i];
  const auto& b = entries.size() > 1 ? entries[i + 1] : entries[i];
  Closures c;
  c.mu_t = lerp(a.muT.value, b.muT.value, t);
  c.k = lerp(a.k.value, b.k.value, t);
  auto lowOf = [&](const std::string& n) { return lerp(a.low.at(n).value, b.low.at(n).value, t); };
  auto highOf = [&](const std::string& n) { return lerp(a.high.at(n).value, b.high.at(n).value, t); };
  c.c0_low = lowOf("c0"); c.c0_high = highOf("c0");
  c.c2_low = lowOf("c2"); c.c2_high = highOf("c2");
  c.s2_low = lowOf("s2"); c.s2_high = highOf("s2");
  c.cd_low = lowOf("cd"); c.cd_high = highOf("cd");
  c.nu_low = lowOf("nu"); c.nu_high = highOf("nu");
  const solver::TwoStateSwitch sw{c.mu_t, c.k};
  c.c0 = sw.interpolate(c.c0_low, c.c0_high, mu);
  c.c2 = sw.interpolate(c.c2_low, c.c2_high, mu);
  c.s2 = sw.interpolate(c.s2_low, c.s2_high, mu);
  c.cd = sw.interpolate(c.cd_low, c.cd_high, mu);
  c.nu = sw.interpolate(c.nu_low, c.nu_high, mu);
  c.phi = phiAt(alpha, mu);
  return c;
}

double CalibrationTable::phiAt(double alpha, double mu) const {
  std::vector<RunPoint> pts;
  for (const auto& p : phiTable) pts.push_back({p.alpha, p.mu, p.phi});
  return tableInterpolate(entries, pts, alpha, mu);
}

double CalibrationTable::grainRotationAt(double alpha, double mu) const {
  if (!(mu >= 0.0) || !std::isfinite(mu)) throw ParameterError("mu", ">= 0", fmt::format("{}", mu));
  const auto [i, t] = bracket(entries, alpha);
  const auto& a = entries[i];
  const auto& b = entries.size() > 1 ? entries[i + 1] : entries[i];
  const solver::TwoStateSwitch sw{lerp(a.muT.value, b.muT.value, t), lerp(a.k.value, b.k.value, t)};  // as closuresAt
  return sw.interpolate(lerp(a.omega0.value, b.omega0.value, t), lerp(a.omegaInf.value, b.omegaInf.value, t), mu);
}

double CalibrationTable::directorAt(double alpha, double mu) const {
  std::vector<RunPoint> pts;
  for (const auto& r : runs) {
    const auto a = r.values.find("alpha"), m = r.values.find("mu"), e = r.values.find("eta_deg");
    if (a != r.values.end() && m != r.values.end() && e != r.values.end()) pts.push_back({a->second, m->second, e->second});
  }
  return tableInterpolate(entries, pts, alpha, mu);
}

void CalibrationTable::apply(solver::SolveConfig& cfg, bool phiGiven, bool angleGiven) const {
  if (!shape.empty() && shape != cfg.shape && !(shape == "sphere" && cfg.shape == "spheroid")) {
    throw ParameterError("shape", "\"" + shape + "\" (the shape of the calibration table)", cfg.shape);
  }
  const Closures c = closuresAt(cfg.alpha, cfg.mu);
  cfg.friction_switch = true;
  cfg.drive = solver::names::kEmpirical;
  cfg.diffusivity = solver::names::kTube;
  cfg.mu_t = c.mu_t;
  cfg.k = c.k;
  cfg.c0_low = c.c0_low; cfg.c0_high = c.c0_high;
  cfg.c2_low = c.c2_low; cfg.c2_high = c.c2_high;
  cfg.s2_low = c.s2_low; cfg.s2_high = c.s2_high;
  cfg.cd_low = c.cd_low; cfg.cd_high = c.cd_high;
  cfg.nu_low = c.nu_low; cfg.nu_high = c.nu_high;
  cfg.c0 = c.c0; cfg.c2 = c.c2; cfg.s2 = c.s2; cfg.cd = c.cd; cfg.nu = c.nu;
  if (!phiGiven) {
    if (!(c.phi > 0.0 && c.phi < 1.0))
      throw InputError(fmt::format("calibration table: no packing fraction phi tabulated at alpha = {}", cfg.alpha));
    cfg.phi = c.phi;
  }
  if (!angleGiven && cfg.initial == "nematic") {
    const double eta = directorAt(cfg.alpha, cfg.mu);
    if (std::isfinite(eta)) cfg.initial_angle = eta;
  }
}

}  // namespace granlc::calibration
