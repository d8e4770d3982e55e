#pragma once
// Read the snapshots and the time series of a `granlc dem` run file back (docs/dem.md,
// "Output layout"), so that `granlc analyze RUN.h5` can re-measure with another window or
// other options (dem/measure/DemMeasurement.hpp).
//
//   /config              attribute "command" must be "dem" or "import" when present (else: not
//                        a DEM run); an imported run (docs/import.md) keeps its grains'
//                        shape, alpha, mu and diameter convention in /source
//   /snapshots/strain    (n)
//   /snapshots/orientation, /snapshots/omega   (n, N, 3), any float type (stored float32)
//   /timeseries/*        every 1-D dataset of the group becomes a column (all the same length)
//
// Every failure is a granlc::InputError naming the file and what is wrong.
#include <limits>
#include <string>

#include "dem/measure/SnapshotSeries.hpp"
#include "dem/measure/SteadyWindow.hpp"

namespace granlc::io {
class H5Input;
}

namespace granlc::dem {

// What a run says about its grains and protocol: from /config for a `granlc dem` run,
// from /source for an imported one (shape, alpha, mu, diameter_convention; its
// strain-stats is in /config as for dem; γ̇ and d of the inertial number from /run).
// mu < 0: not stated.
struct RunIdentity {
  std::string shape = "sphere";
  double alpha = 1.0, mu = 0.0, strainStats = 0.0;
  std::string diameterConvention = "volume";
  std::string configToml;
  double shearRate = std::numeric_limits<double>::quiet_NaN();  // /run/shear_rate when present
  double diameter = 1.0;                                         // /run/diameter when present
  bool imported = false;
};

struct RunFile {
  std::string path;
  SnapshotSeries snapshots;
  TimeSeriesColumns timeSeries;  // empty if the run has no /timeseries group
};

class RunFileReader {
 public:
  static RunFile read(const std::string& path);
  static SnapshotSeries readSnapshots(const io::H5Input& in);
  static TimeSeriesColumns readTimeSeries(const io::H5Input& in);
  // InputError unless the file is a granlc dem run (/config command = "dem" or "import"
  // when recorded, and /snapshots present).
  static void requireDemRun(const io::H5Input& in);
  static RunIdentity identity(const io::H5Input& in);
};

}  // namespace granlc::dem
