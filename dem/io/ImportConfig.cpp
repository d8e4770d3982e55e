#include "dem/io/ImportConfig.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::dem {
namespace {

// LIGGGHTS's superquadric quaternion columns (quat1 = the scalar part, as LAMMPS's quatw).
const std::map<std::string, std::string>& formatColumns(const std::string& format) {
  static const std::map<std::string, std::string> lammps = {};
  static const std::map<std::string, std::string> liggghts = {
      {"quatw", "quat1"}, {"quati", "quat2"}, {"quatj", "quat3"}, {"quatk", "quat4"}};
  return format == "liggghts" ? liggghts : lammps;
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

void ImportConfig::describe(ParameterSet& ps) {
  ps.add("format", format, "the engine that wrote the files", {"lammps", "liggghts", "mercurydpm"});
  ps.add("columns", columns,
         "dump columns of quantities named otherwise, e.g. quatw=c_q[1],quati=c_q[2],quatj=c_q[3],quatk=c_q[4]");
  ps.add("quaternion-order", quaternion_order,
         "order of the four quaternion columns: wxyz (scalar first) or xyzw; auto: wxyz (LAMMPS, LIGGGHTS)",
         {"auto", "wxyz", "xyzw"});
  ps.add("shape-columns", shape_columns,
         "shapex shapey shapez hold diameters or semi-axes; auto: diameters (lammps), semi-axes (liggghts)",
         {"auto", "diameters", "semi-axes"});
  ps.add("long-axis", long_axis, "body axis of the grain's symmetry axis; auto: the one whose semi-axis differs from the other two",
         {"auto", "x", "y", "z"});
  ps.add("semi-axes", semi_axes, "length", "a,b,c of every grain when the files have no shape columns (empty: from the files)");
  ps.add("shape", shape, "grain shape; auto: sphere (equal axes), rod (blockiness != 2), else spheroid",
         {"auto", "sphere", "spheroid", "rod"});
  ps.add("mu", mu, "1", "interparticle friction of the run (-1: not stated; calibrate needs it)", Range::closed(-1.0, 100.0));
  ps.add("strain-from", strain_from,
         "strain of each snapshot from the box tilt xy (unwrapping flips) or from time x shear-rate; auto: time when shear-rate "
         "is given and the files have a time, else tilt",
         {"auto", "tilt", "time"});
  ps.add("shear-rate", shear_rate, "1/time", "shear rate (0: the slope of strain against time)", Range::nonnegative());
  ps.add("timestep", timestep, "time", "time = timestep x step for files without a time (0: none)", Range::nonnegative());
  ps.add("strain-offset", strain_offset, "strain", "strain of the first snapshot", Range::any());
  ps.add("strain-stats", strain_stats, "strain", "statistics from this strain on", Range::any());
  ps.add("pressure", pressure, "stress", "normal stress P_yy of the run, for the inertial number (0: not stated)", Range::nonnegative());
  ps.add("density", density, "mass/volume", "grain density: masses without a mass column, inertial number (0: not stated)",
         Range::nonnegative());
  ps.add("diameter-convention", diameter_convention,
         "diameter d of the inertial number: volume (volume-equivalent) or authors (2(2a + c)/3)", {"volume", "authors"});
  measurement.describe(ps, false);
}

void ImportConfig::validate() const {
  measurement.validate();
  if (!semi_axes.empty() &&
      (semi_axes.size() != 3 || std::any_of(semi_axes.begin(), semi_axes.end(), [](double v) { return !(v > 0); })))
    throw ParameterError("semi-axes", "empty or three positive lengths a,b,c", fmt::format("{}", fmt::join(semi_axes, ",")));
  (void)columnOverrides();
}

std::string ImportConfig::quaternionOrder() const { return quaternion_order == "auto" ? "wxyz" : quaternion_order; }

std::string ImportConfig::shapeColumns() const {
  if (shape_columns != "auto") return shape_columns;
  return format == "liggghts" ? "semi-axes" : "diameters";
}

std::map<std::string, std::string> ImportConfig::columnOverrides() const {
  std::map<std::string, std::string> out;
  std::size_t start = 0;
  while (start < columns.size()) {
    std::size_t end = columns.find(',', start);
    if (end == std::string::npos) end = columns.size();
    const std::string entry = trim(columns.substr(start, end - start));
    start = end + 1;
    if (entry.empty()) continue;
    const auto eq = entry.find('=');
    const std::string key = eq == std::string::npos ? entry : trim(entry.substr(0, eq));
    const std::string value = eq == std::string::npos ? std::string() : trim(entry.substr(eq + 1));
    const auto& q = importQuantities();
    if (std::find(q.begin(), q.end(), key) == q.end())
      throw ParameterError("columns", fmt::format("quantity=column with a quantity in {{{}}}", fmt::join(q, ", ")), entry);
    if (value.empty()) throw ParameterError("columns", "quantity=column with a column name", entry);
    out[key] = value;
  }
  return out;
}

std::string ImportConfig::columnName(const std::string& quantity) const {
  const auto over = columnOverrides();
  if (const auto it = over.find(quantity); it != over.end()) return it->second;
  const auto& f = formatColumns(format);
  if (const auto it = f.find(quantity); it != f.end()) return it->second;
  return quantity;
}

}  // namespace granlc::dem
