#include "dem/io/TrajectoryImporter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "dem/Vec3.hpp"
#include "dem/io/LammpsDumpReader.hpp"
#include "dem/io/MercuryDataReader.hpp"
#include "dem/shape/Superellipsoid.hpp"
#include "io/H5Output.hpp"
#include "stats/NematicTensor.hpp"

namespace granlc::dem {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kUnitTolerance = 1e-6;  // |‖q‖ − 1| accepted (docs/import.md)

bool nearlyEqual(double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(a, b); }

// The body axis whose semi-axis differs from the two equal others (z for a sphere; the
// longest when no two are equal, which is then refused as not axisymmetric).
int symmetryAxis(const double s[3]) {
  for (int k : {2, 0, 1})
    if (nearlyEqual(s[(k + 1) % 3], s[(k + 2) % 3])) return k;
  return static_cast<int>(std::max_element(s, s + 3) - s);
}

std::string where(const TrajectoryFrame& f, std::size_t line) { return fmt::format("{}:{}", f.file, line); }

// MercuryDPM's Euler triple: R = Rz(yaw) Ry(pitch) Rx(roll).
Quat fromEuler(double roll, double pitch, double yaw) {
  return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(pitch, Vec3::UnitY())) *
         Quat(Eigen::AngleAxisd(roll, Vec3::UnitX()));
}

}  // namespace

struct TrajectoryImporter::Columns {
  int id = -1, radius = -1, mass = -1;
  int quat[4] = {-1, -1, -1, -1}, shape[3] = {-1, -1, -1}, block[2] = {-1, -1};
  int omega[3] = {-1, -1, -1}, angmom[3] = {-1, -1, -1}, euler[3] = {-1, -1, -1};
};

TrajectoryImporter::TrajectoryImporter(ImportConfig config) : cfg_(std::move(config)) {
  cfg_.validate();
  for (const std::string& q : importQuantities()) columns_[q] = cfg_.columnName(q);  // --columns parsed once
}

TrajectoryImporter::Columns TrajectoryImporter::resolve(const TrajectoryFrame& f) {
  Columns c;
  auto group = [&](std::initializer_list<const char*> names, int* out) {
    std::vector<std::string> missing, found;
    int k = 0;
    for (const char* q : names) {
      const std::string col = column(q);
      out[k++] = f.column(col);
      (out[k - 1] < 0 ? missing : found).push_back(col);
    }
    if (!found.empty() && !missing.empty())
      throw InputError(fmt::format("{}: the snapshot has the columns {} but not {} (--columns maps other names)",
                                   where(f, f.line), fmt::join(found, " "), fmt::join(missing, " ")));
    for (const char* q : names) run_.columnsUsed[q] = found.empty() ? std::string() : column(q);
  };
  auto single = [&](const char* q) {
    const int i = f.column(column(q));
    if (i >= 0) run_.columnsUsed[q] = column(q);
    return i;
  };
  c.id = single("id");
  c.radius = single("radius");
  c.mass = single("mass");
  group({"quatw", "quati", "quatj", "quatk"}, c.quat);
  group({"shapex", "shapey", "shapez"}, c.shape);
  group({"blockiness1", "blockiness2"}, c.block);
  group({"omegax", "omegay", "omegaz"}, c.omega);
  group({"angmomx", "angmomy", "angmomz"}, c.angmom);
  group({"roll", "pitch", "yaw"}, c.euler);
  if (c.id < 0 && cfg_.format != "mercurydpm")
    throw InputError(fmt::format("{}: the snapshot has no '{}' column (grain ids)", where(f, f.line), column("id")));
  return c;
}

// Every value the import reads is finite; ids are integers, masses positive, blockiness in [2, 100].
void TrajectoryImporter::checkValues(const TrajectoryFrame& f, const Columns& c) const {
  std::vector<int> cols = {c.id, c.radius, c.mass};
  for (const int* g : {c.quat, c.shape, c.omega, c.angmom, c.euler}) cols.insert(cols.end(), g, g + (g == c.quat ? 4 : 3));
  cols.insert(cols.end(), c.block, c.block + 2);
  for (std::size_t r = 0; r < f.atoms; ++r)
    for (const int col : cols) {
      if (col < 0) continue;
      const double v = f.at(r, col);
      const std::string& name = f.columns[static_cast<std::size_t>(col)];
      const bool block = col == c.block[0] || col == c.block[1];
      const char* bad = !std::isfinite(v)                    ? "is not a finite number"
                        : col == c.id && v != std::floor(v)  ? "is not an integer id"
                        : col == c.mass && !(v > 0)          ? "must be > 0"
                        : block && !(v >= 2.0 && v <= 100.0) ? "must be in [2, 100]"
                                                             : nullptr;
      if (bad) throw InputError(fmt::format("{}: {} = {} {}", where(f, f.firstAtomLine + r), name, v, bad));
    }
}

void TrajectoryImporter::checkOrder(const TrajectoryFrame& f) const {
  if (frames_.empty()) return;
  const FrameData& last = frames_.back();
  const bool timeBack = std::isfinite(f.time) && !(f.time > last.time);
  if (f.step <= last.step || timeBack)
    throw InputError(fmt::format("{}: the snapshot at {} {} is out of time order (it follows {} {} of {}:{})",
                                 where(f, f.line), timeBack ? "time" : "timestep",
                                 timeBack ? fmt::format("{}", f.time) : fmt::format("{}", f.step),
                                 timeBack ? "time" : "timestep",
                                 timeBack ? fmt::format("{}", last.time) : fmt::format("{}", last.step), last.file,
                                 last.line));
}

// Grain i (row r) of the first snapshot: its symmetry axis in the dump's body frame, its
// semi-axes a (transverse) and c, its blockiness.
TrajectoryImporter::GrainShape TrajectoryImporter::grainShape(const TrajectoryFrame& f, const Columns& c, std::size_t r,
                                                              std::size_t i) const {
  const std::size_t line = f.firstAtomLine + r;
  const double scale = cfg_.shapeColumns() == "diameters" ? 0.5 : 1.0;
  double s[3];
  for (int d = 0; d < 3; ++d)
    s[d] = !cfg_.semi_axes.empty() ? cfg_.semi_axes[static_cast<std::size_t>(d)]
           : c.shape[0] >= 0       ? scale * f.at(r, c.shape[d])
                                   : f.at(r, c.radius);
  if (!(s[0] > 0 && s[1] > 0 && s[2] > 0))
    throw InputError(fmt::format("{}: grain {} has semi-axes {} {} {}; they must be positive", where(f, line),
                                 run_.ids[i], s[0], s[1], s[2]));
  GrainShape g;
  g.axis = cfg_.long_axis == "auto" ? symmetryAxis(s) : cfg_.long_axis[0] - 'x';
  const double a1 = s[(g.axis + 1) % 3], a2 = s[(g.axis + 2) % 3];
  g.c = s[g.axis];
  g.a = 0.5 * (a1 + a2);
  if (!nearlyEqual(a1, a2))
    throw InputError(fmt::format("{}: grain {} is not axisymmetric about its {} axis (semi-axes {} {} {}); granlc models "
                                 "axisymmetric grains (--long-axis names the symmetry axis)",
                                 where(f, line), run_.ids[i], "xyz"[g.axis], s[0], s[1], s[2]));
  if (g.c < g.a * (1.0 - 1e-9))
    throw InputError(fmt::format("{}: grain {} is oblate about its {} axis (semi-axes {} {} {}); granlc models prolate grains",
                                 where(f, line), run_.ids[i], "xyz"[g.axis], s[0], s[1], s[2]));
  g.n1 = c.block[0] >= 0 ? f.at(r, c.block[0]) : 2.0;
  g.n2 = c.block[1] >= 0 ? f.at(r, c.block[1]) : 2.0;
  if ((g.n1 != 2.0 || g.n2 != 2.0) && g.axis != 2)
    throw InputError(fmt::format("{}: grain {} has blockiness but its long axis is body {}; blockiness1/2 refer to body z",
                                 where(f, line), run_.ids[i], "xyz"[g.axis]));
  return g;
}

// The grains of the first snapshot (id order): shape, mass and inertia of each, the run's
// shape, alpha and diameter, and what the columns hold.
void TrajectoryImporter::firstFrame(const TrajectoryFrame& f, const Columns& c, const std::vector<std::size_t>& order) {
  const std::size_t n = order.size();
  if (cfg_.semi_axes.empty() && c.shape[0] < 0 && c.radius < 0)
    throw InputError(fmt::format("{}: no grain size: the snapshot has neither shape columns ({} {} {}) nor '{}'; give --semi-axes a,b,c",
                                 where(f, f.line), column("shapex"), column("shapey"),
                                 column("shapez"), column("radius")));
  run_.semiAxes.assign(3 * n, 0.0);
  run_.mass.assign(n, kNaN);
  longAxisOf_.assign(n, 2);
  inertia_.assign(3 * n, kNaN);
  double alphaMin = 1e300, alphaMax = 0.0, dSum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = order[i];
    const GrainShape g = grainShape(f, c, r, i);
    if (i == 0) {
      run_.n1 = g.n1;
      run_.n2 = g.n2;
    } else if (g.n1 != run_.n1 || g.n2 != run_.n2) {
      throw InputError(fmt::format("{}: grain {} has blockiness {} {}, the first grain {} {}; granlc imports one shape",
                                   where(f, f.firstAtomLine + r), run_.ids[i], g.n1, g.n2, run_.n1, run_.n2));
    }
    const Superellipsoid shape(g.a, g.c, g.n1, g.n2);
    longAxisOf_[i] = g.axis;
    run_.semiAxes[3 * i] = run_.semiAxes[3 * i + 1] = g.a;
    run_.semiAxes[3 * i + 2] = g.c;
    const double density = c.mass >= 0 ? f.at(r, c.mass) / shape.volume() : cfg_.density > 0 ? cfg_.density : kNaN;
    run_.mass[i] = density * shape.volume();
    const Vec3 moments = shape.principalMoments(density);  // transverse, transverse, axial
    for (int d = 0; d < 3; ++d) inertia_[3 * i + static_cast<std::size_t>(d)] = d == g.axis ? moments.z() : moments.x();
    solidVolume_ += shape.volume();
    alphaMin = std::min(alphaMin, g.c / g.a);
    alphaMax = std::max(alphaMax, g.c / g.a);
    dSum += cfg_.diameter_convention == "authors" ? 2.0 * (2.0 * g.a + g.c) / 3.0 : 2.0 * std::cbrt(g.a * g.a * g.c);
  }
  run_.diameter = dSum / static_cast<double>(n);
  classify(alphaMin, alphaMax);
  run_.longAxis = cfg_.long_axis == "auto" ? std::string(1, "xyz"[longAxisOf_[0]]) : cfg_.long_axis;
  hasOrientation_ = c.quat[0] >= 0 || c.euler[0] >= 0;
  haveOmega_ = c.omega[0] >= 0 || c.angmom[0] >= 0;
  if (!hasOrientation_ && run_.shape != "sphere")
    throw InputError(fmt::format("{}: the snapshot has no orientation columns ({} {} {} {}); --columns maps other names",
                                 where(f, f.line), column("quatw"), column("quati"),
                                 column("quatj"), column("quatk")));
  if (!haveOmega_)
    warn("the files have no angular velocities (omegax omegay omegaz or angmomx angmomy angmomz): omega_tilde, the "
         "rotation profile and Pi are not measured");
  if (!hasOrientation_)
    warn("the files have no orientations: every sphere's axis is taken as z, so S2, eta and D_r describe nothing");
}

// The run's shape (auto: from the grains; a stated one must be theirs) and alpha.
void TrajectoryImporter::classify(double alphaMin, double alphaMax) {
  run_.alpha = 0.5 * (alphaMin + alphaMax);
  if (alphaMax > alphaMin * (1.0 + 1e-6))
    warn(fmt::format("aspect ratios range from {:.6g} to {:.6g}; alpha = {:.6g} (their midpoint)", alphaMin, alphaMax, run_.alpha));
  const bool blocky = run_.n1 != 2.0 || run_.n2 != 2.0;
  const std::string detected = alphaMax <= 1.0 + 1e-9 && !blocky ? "sphere" : blocky ? "rod" : "spheroid";
  run_.shape = cfg_.shape == "auto" ? detected : cfg_.shape;
  if (run_.shape != detected)
    throw ParameterError("shape", fmt::format("{} (the files' grains: semi-axes {} {} {}, blockiness {} {})", detected,
                                              run_.semiAxes[0], run_.semiAxes[1], run_.semiAxes[2], run_.n1, run_.n2),
                         cfg_.shape);
  if (run_.shape == "sphere") run_.alpha = 1.0;
}

void TrajectoryImporter::add(TrajectoryFrame&& f) {
  checkOrder(f);
  const Columns c = resolve(f);
  checkValues(f, c);
  std::vector<std::size_t> order(f.atoms);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto idOf = [&](std::size_t r) { return c.id >= 0 ? static_cast<std::int64_t>(std::llround(f.at(r, c.id))) : static_cast<std::int64_t>(r + 1); };
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return idOf(x) < idOf(y); });
  const bool first = frames_.empty();
  if (first) {
    if (f.atoms == 0) throw InputError(fmt::format("{}: the snapshot has no grains", where(f, f.line)));
    for (std::size_t r : order) run_.ids.push_back(idOf(r));
    if (std::adjacent_find(run_.ids.begin(), run_.ids.end()) != run_.ids.end())
      throw InputError(fmt::format("{}: the snapshot lists a grain id twice", where(f, f.line)));
    firstFrame(f, c, order);
    run_.snapshots.grains = f.atoms;
  } else {
    bool same = f.atoms == run_.ids.size();
    for (std::size_t i = 0; same && i < f.atoms; ++i) same = idOf(order[i]) == run_.ids[i];
    if (!same)
      throw InputError(fmt::format("{}: the snapshot holds other grains ({}) than the first ({} of {}:{})", where(f, f.line),
                                   f.atoms, run_.ids.size(), frames_.front().file, frames_.front().line));
    if ((c.quat[0] >= 0 || c.euler[0] >= 0) != hasOrientation_)
      throw InputError(fmt::format("{}: the snapshot {} orientation columns, the first one {}", where(f, f.line),
                                   hasOrientation_ ? "has no" : "has", hasOrientation_ ? "had" : "had none"));
  }
  if (haveOmega_ && c.omega[0] < 0 && c.angmom[0] < 0)
    throw InputError(fmt::format("{}: the snapshot has no angular velocities, the first one had", where(f, f.line)));
  const std::string order4 = cfg_.quaternionOrder();
  for (std::size_t i = 0; i < f.atoms; ++i) {
    const std::size_t r = order[i];
    Quat q = Quat::Identity();
    if (c.quat[0] >= 0) {
      const double v[4] = {f.at(r, c.quat[0]), f.at(r, c.quat[1]), f.at(r, c.quat[2]), f.at(r, c.quat[3])};
      q = order4 == "wxyz" ? Quat(v[0], v[1], v[2], v[3]) : Quat(v[3], v[0], v[1], v[2]);
      const double norm = q.norm();
      if (!(std::abs(norm - 1.0) <= kUnitTolerance))
        throw InputError(fmt::format("{}: the quaternion of grain {} has norm {:.9g}; it must be a unit quaternion "
                                     "(within {:g})",
                                     where(f, f.firstAtomLine + r), run_.ids[i], norm, kUnitTolerance));
      q.normalize();
    } else if (c.euler[0] >= 0) {
      q = fromEuler(f.at(r, c.euler[0]), f.at(r, c.euler[1]), f.at(r, c.euler[2]));
    }
    const int k = longAxisOf_[i];
    const Vec3 u = q * Vec3::Unit(k);
    Vec3 w = Vec3::Constant(kNaN);
    if (c.omega[0] >= 0) {
      w = Vec3(f.at(r, c.omega[0]), f.at(r, c.omega[1]), f.at(r, c.omega[2]));
    } else if (c.angmom[0] >= 0) {
      const Vec3 L(f.at(r, c.angmom[0]), f.at(r, c.angmom[1]), f.at(r, c.angmom[2]));
      const Vec3 I(inertia_[3 * i], inertia_[3 * i + 1], inertia_[3 * i + 2]);
      if (!std::isfinite(I.sum()))
        throw InputError(fmt::format("{}: angular momenta need the grains' masses: dump a '{}' column or give --density",
                                     where(f, f.line), column("mass")));
      w = q * (q.conjugate() * L).cwiseQuotient(I);
    }
    for (int d = 0; d < 3; ++d) {
      run_.snapshots.orientation.push_back(static_cast<float>(u[d]));
      omega_.push_back(w[d]);
    }
  }
  FrameData d;
  d.file = f.file;
  d.line = f.line;
  d.step = f.step;
  d.time = std::isfinite(f.time) ? f.time : cfg_.timestep > 0 ? cfg_.timestep * static_cast<double>(f.step) : kNaN;
  d.Lx = f.box.length(0);
  d.Ly = f.box.length(1);
  d.Lz = f.box.length(2);
  d.xy = f.box.xy;
  d.triclinic = f.box.triclinic;
  d.phi = solidVolume_ / f.box.volume();
  frames_.push_back(d);
}

std::vector<double> TrajectoryImporter::strains() {
  const bool tilt = std::all_of(frames_.begin(), frames_.end(), [](const FrameData& d) { return d.triclinic; });
  const bool times = std::all_of(frames_.begin(), frames_.end(), [](const FrameData& d) { return std::isfinite(d.time); });
  std::string from = cfg_.strain_from;
  if (from == "auto") {
    if (cfg_.shear_rate > 0 && times) from = "time";
    else if (tilt) from = "tilt";
    else
      throw InputError(fmt::format("{}: no strain history: the box has no tilt; give {}", frames_.front().file,
                                   cfg_.shear_rate > 0 ? "--timestep (the files have no time)"
                                   : times             ? "--shear-rate"
                                                       : "--shear-rate and --timestep (the files have no time)"));
  }
  if (from == "tilt" && !tilt)
    throw ParameterError("strain-from", "time (the box of the files has no xy tilt)", "tilt");
  if (from == "time" && !(cfg_.shear_rate > 0)) throw ParameterError("shear-rate", "> 0 with strain-from time", "0");
  if (from == "time" && !times) throw ParameterError("timestep", "> 0 (the files have no time)", "0");
  std::vector<double> g(frames_.size(), cfg_.strain_offset);
  for (std::size_t k = 1; k < frames_.size(); ++k) {
    const FrameData &a = frames_[k - 1], &b = frames_[k];
    double dg = 0.0;
    if (from == "time") {
      dg = cfg_.shear_rate * (b.time - a.time);
    } else {
      double dxy = b.xy - a.xy;
      dxy -= b.Lx * std::floor(dxy / b.Lx + 0.5);  // a box flip changes xy by a multiple of Lx
      dg = dxy / (0.5 * (a.Ly + b.Ly));
    }
    if (!(dg > 0))
      throw InputError(fmt::format("{}:{}: the strain does not increase from the snapshot before ({}:{}, step {}) to this one "
                                   "(step {}): Δγ = {:.6g} (from the {}); snapshots more than half a box flip apart or a "
                                   "reversed shear cannot be imported",
                                   b.file, b.line, a.file, a.line, a.step, b.step, dg, from));
    g[k] = g[k - 1] + dg;
  }
  run_.strainFrom = from;
  return g;
}

double TrajectoryImporter::shearRate(const std::vector<double>& strain) const {
  if (cfg_.shear_rate > 0) return cfg_.shear_rate;
  const std::size_t n = frames_.size();
  if (n < 2 || !std::isfinite(frames_.front().time) || !std::isfinite(frames_.back().time)) return kNaN;
  double tm = 0, gm = 0;
  for (std::size_t k = 0; k < n; ++k) tm += frames_[k].time, gm += strain[k];
  tm /= static_cast<double>(n);
  gm /= static_cast<double>(n);
  double stg = 0, stt = 0;
  for (std::size_t k = 0; k < n; ++k) {
    stg += (frames_[k].time - tm) * (strain[k] - gm);
    stt += (frames_[k].time - tm) * (frames_[k].time - tm);
  }
  return stt > 0 ? stg / stt : kNaN;
}

ImportedRun TrajectoryImporter::finish() {
  if (frames_.empty())
    throw InputError(fmt::format("{}: no complete snapshot{}", run_.files.empty() ? std::string("import") : run_.files.front(),
                                 run_.warnings.empty() ? std::string() : " (" + run_.warnings.back() + ")"));
  const std::vector<double> g = strains();
  run_.shearRate = shearRate(g);
  if (haveOmega_ && !(std::isfinite(run_.shearRate) && run_.shearRate > 0))
    throw ParameterError("shear-rate",
                         "> 0 (omega / shear rate needs it, and the files have no time to measure it from: give "
                         "--shear-rate, or --timestep)",
                         fmt::format("{}", cfg_.shear_rate));
  run_.snapshots.strain = g;
  run_.snapshots.omega.resize(omega_.size());
  const double inv = 1.0 / run_.shearRate;  // as granlc dem stores ω/γ̇
  for (std::size_t i = 0; i < omega_.size(); ++i) run_.snapshots.omega[i] = static_cast<float>(omega_[i] * inv);
  auto column = [&](auto get) {
    std::vector<double> v;
    for (const FrameData& d : frames_) v.push_back(get(d));
    return v;
  };
  TimeSeriesColumns& ts = run_.timeSeries;
  ts["strain"] = g;
  if (std::all_of(frames_.begin(), frames_.end(), [](const FrameData& d) { return std::isfinite(d.time); }))
    ts["time"] = column([](const FrameData& d) { return d.time; });
  ts["stage"] = std::vector<double>(frames_.size(), 2.0);
  ts["phi"] = column([](const FrameData& d) { return d.phi; });
  ts["Lx"] = column([](const FrameData& d) { return d.Lx; });
  ts["Ly"] = column([](const FrameData& d) { return d.Ly; });
  ts["Lz"] = column([](const FrameData& d) { return d.Lz; });
  const std::size_t n = run_.snapshots.grains;
  std::vector<double> S2, eta, r;
  std::vector<Eigen::Vector3d> u(n);
  for (std::size_t k = 0; k < frames_.size(); ++k) {  // the order of each snapshot, as dem samples it
    for (std::size_t i = 0; i < n; ++i) {
      const float* v = run_.snapshots.u(k, i);
      u[i] = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    const stats::NematicOrder o = stats::nematicOrder(u);
    S2.push_back(o.S2);
    eta.push_back(o.eta_deg);
    r.push_back(o.r);
  }
  ts["S2"] = S2;
  ts["eta_deg"] = eta;
  ts["r"] = r;
  if (cfg_.pressure > 0) {
    if (!(cfg_.density > 0)) throw ParameterError("density", "> 0 with pressure (the inertial number needs it)", "0");
    const double I = run_.shearRate * run_.diameter * std::sqrt(cfg_.density / cfg_.pressure);
    ts["inertial_number"] = std::vector<double>(frames_.size(), I);
  }
  return std::move(run_);
}

ImportedRun importTrajectory(const std::vector<std::string>& files, const ImportConfig& config) {
  if (files.empty()) throw InputError("import: no files given");
  TrajectoryImporter importer(config);
  std::size_t snapshots = 0;
  for (const std::string& path : files) {
    importer.addFile(path);
    const FrameSink sink = [&](TrajectoryFrame&& f) { importer.add(std::move(f)); };
    const TrajectoryReadReport rep = config.format == "mercurydpm"
                                         ? MercuryDataReader::read(path, sink, static_cast<std::int64_t>(snapshots))
                                         : LammpsDumpReader::read(path, sink);
    snapshots += rep.frames;
    if (!rep.truncated.empty()) importer.warn(rep.truncated);
  }
  return importer.finish();
}

void writeImportedRun(io::H5Output& out, const ImportedRun& run, const ImportConfig& config) {
  const std::size_t n = run.ids.size();
  out.write("grains/id", run.ids);
  out.write("grains/semi_axes", run.semiAxes, {n, 3});
  out.write("grains/mass", run.mass);
  for (const auto& [name, v] : run.timeSeries) out.write("timeseries/" + name, v);
  out.write("snapshots/strain", run.snapshots.strain);
  out.write("snapshots/orientation", run.snapshots.orientation, {run.snapshots.frames(), n, 3});
  out.write("snapshots/omega", run.snapshots.omega, {run.snapshots.frames(), n, 3});
  out.write("run/shear_rate", run.shearRate);
  out.write("run/diameter", run.diameter);
  out.write("run/strain", run.snapshots.strain.back());
  out.attribute("/run", "diameter_convention", config.diameter_convention);
  const std::string s = "/source";
  out.attribute(s, "format", config.format);
  out.attribute(s, "files", fmt::format("{}", fmt::join(run.files, "\n")));
  out.attribute(s, "snapshots", static_cast<std::int64_t>(run.snapshots.frames()));
  out.attribute(s, "shape", run.shape);
  out.attribute(s, "alpha", run.alpha);
  out.attribute(s, "n1", run.n1);
  out.attribute(s, "n2", run.n2);
  out.attribute(s, "mu", config.mu);
  out.attribute(s, "diameter_convention", config.diameter_convention);
  out.attribute(s, "long_axis", run.longAxis);
  out.attribute(s, "quaternion_order", config.quaternionOrder());
  out.attribute(s, "shape_columns", config.shapeColumns());
  out.attribute(s, "strain_from", run.strainFrom);
  std::vector<std::string> used;
  for (const auto& [q, col] : run.columnsUsed)
    if (!col.empty()) used.push_back(q + "=" + col);
  out.attribute(s, "columns", fmt::format("{}", fmt::join(used, ",")));
  out.attribute(s, "warnings", fmt::format("{}", fmt::join(run.warnings, "\n")));
}

}  // namespace granlc::dem
