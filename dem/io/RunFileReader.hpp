#pragma once
// Read the snapshots and the time series of a `granlc dem` run file back (docs/dem.md,
// "Output layout"), so that `granlc analyze RUN.h5` can re-measure with another window or
// other options (dem/measure/DemMeasurement.hpp).
//
//   /config              attribute "command" must be "dem" when present (else: not a DEM run)
//   /snapshots/strain    (n)
//   /snapshots/orientation, /snapshots/omega   (n, N, 3), any float type (stored float32)
//   /timeseries/*        every 1-D dataset of the group becomes a column (all the same length)
//
// Every failure is a granlc::InputError naming the file and what is wrong.
#include <string>

#include "dem/measure/SnapshotSeries.hpp"
#include "dem/measure/SteadyWindow.hpp"

namespace granlc::io {
class H5Input;
}

namespace granlc::dem {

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
  // InputError unless the file is a granlc dem run (/config command = "dem" when recorded,
  // and /snapshots present).
  static void requireDemRun(const io::H5Input& in);
};

}  // namespace granlc::dem
