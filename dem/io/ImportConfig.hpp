#pragma once
// ImportConfig: every parameter of `granlc import` (docs/import.md), the conventions of
// each engine's trajectory files and the one list of the quantities the import reads.
//
// A foreign trajectory cannot say everything a granlc run records: the friction (mu),
// the pressure, the diameter convention, and — when its box has no tilt history — the
// shear rate. They are flags; what a diagnostic needs and the flags do not give is an
// InputError naming the flag (dem/io/TrajectoryImporter.hpp).
#include <map>
#include <string>
#include <vector>

#include "dem/measure/DemMeasurement.hpp"

namespace granlc {
class ParameterSet;
}

namespace granlc::dem {

// The quantities the import reads, each from one dump column (canonical names; a
// format's default column names and --columns map them, columnName()).
inline const std::vector<std::string>& importQuantities() {
  static const std::vector<std::string> q = {
      "id",      "x",       "y",       "z",      "quatw",   "quati",       "quatj",      "quatk",
      "shapex",  "shapey",  "shapez",  "radius", "blockiness1", "blockiness2", "omegax",  "omegay",
      "omegaz",  "angmomx", "angmomy", "angmomz", "mass",   "roll",        "pitch",      "yaw"};
  return q;
}

struct ImportConfig {
  std::string format = "lammps";           // lammps | liggghts | mercurydpm
  std::string columns;                     // "quatw=c_q[1],quati=c_q[2],…": column names
  std::string quaternion_order = "auto";   // auto | wxyz | xyzw (the four quaternion columns)
  std::string shape_columns = "auto";      // auto | diameters | semi-axes
  std::string long_axis = "auto";          // auto (the axis unlike the other two) | x | y | z
  std::vector<double> semi_axes;           // a, b, c for files without shape columns
  std::string shape = "auto";              // auto | sphere | spheroid | rod
  double mu = -1.0;                        // μp of the run (−1: not stated)
  std::string strain_from = "auto";        // auto | tilt | time
  double shear_rate = 0.0;                 // γ̇ (0: the slope of strain against time)
  double timestep = 0.0;                   // time = timestep × step when the file has no time
  double strain_offset = 0.0;              // strain of the first snapshot
  double strain_stats = 0.0;               // statistics from this strain on
  double pressure = 0.0;                   // P_yy of the run (0: not stated)
  double density = 0.0;                    // grain density (0: not stated)
  std::string diameter_convention = "volume";  // volume | authors (d = 2(2a + c)/3)
  MeasurementConfig measurement;

  void describe(ParameterSet& ps);
  // ParameterError for inconsistent values (a bad --columns entry, semi-axes not 3 positive).
  void validate() const;

  // The format's defaults resolved: "wxyz" or "xyzw"; "diameters" or "semi-axes".
  std::string quaternionOrder() const;
  std::string shapeColumns() const;
  // The dump column that holds a quantity (importQuantities()): --columns, else the format's name.
  std::string columnName(const std::string& quantity) const;
  std::map<std::string, std::string> columnOverrides() const;  // parsed --columns
};

}  // namespace granlc::dem
