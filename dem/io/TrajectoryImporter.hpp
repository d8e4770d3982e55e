#pragma once
// TrajectoryImporter: snapshots of a foreign DEM trajectory (dem/io/TrajectoryFrame.hpp)
// into the data of a granlc run file (docs/import.md "From files to a run"):
//   grains     id order; semi-axes (a, a, c) with the symmetry axis as body z, as granlc's
//              own grains (dem/Particles.hpp); the long axis from the shape columns
//   snapshots  u = R(q)·e_long (unit), ω/γ̇ in the lab frame, strain per snapshot
//   timeseries one sample per snapshot: strain, time (when known), stage = 2, phi (Σ grain
//              volumes / box volume), Lx, Ly, Lz, the snapshot's S2, eta_deg, r, and a
//              constant inertial_number when pressure and density are stated
// Strain: from the tilt, γ_k = γ_0 + Σ Δxy/⟨Ly⟩ with each Δxy unwrapped by the multiple
// of Lx that brings it into [−Lx/2, Lx/2) (LAMMPS's box flips; snapshots must be less than
// half a flip apart), or from the time, γ_k = γ_0 + γ̇ (t_k − t_0); γ_0 = strain-offset.
// strain-from auto takes the time when --shear-rate is given and the files have a time
// (exact at a constant shear rate; the tilt integral is only second-order accurate while
// L_y changes under a barostat), else the tilt. γ̇ is --shear-rate, else the
// least-squares slope of strain against time.
//
// Every refusal is an InputError naming file:line and the quantity: a missing column, a
// value that is not finite (or an id that is not an integer, a mass ≤ 0, a blockiness
// outside [2, 100]), a non-unit quaternion (|‖q‖ − 1| > 1e-6), a snapshot out of time order or with other
// grains, a non-axisymmetric or oblate grain, a strain that does not increase.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dem/io/ImportConfig.hpp"
#include "dem/io/TrajectoryFrame.hpp"
#include "dem/measure/SnapshotSeries.hpp"
#include "dem/measure/SteadyWindow.hpp"

namespace granlc::io {
class H5Output;
}

namespace granlc::dem {

struct ImportedRun {
  SnapshotSeries snapshots;
  TimeSeriesColumns timeSeries;
  std::vector<std::int64_t> ids;
  std::vector<double> semiAxes;  // grains × 3: a, a, c
  std::vector<double> mass;      // NaN when neither a mass column nor a density is given
  std::string shape;             // sphere | spheroid | rod
  double alpha = 1.0, n1 = 2.0, n2 = 2.0;
  double shearRate = 0.0, diameter = 0.0;
  std::string strainFrom, longAxis;
  std::vector<std::string> files;
  std::map<std::string, std::string> columnsUsed;  // quantity -> dump column
  std::vector<std::string> warnings;
};

class TrajectoryImporter {
 public:
  explicit TrajectoryImporter(ImportConfig config);
  void add(TrajectoryFrame&& frame);
  void warn(std::string message) { run_.warnings.push_back(std::move(message)); }
  void addFile(const std::string& path) { run_.files.push_back(path); }
  ImportedRun finish();

 private:
  struct FrameData {
    std::string file;
    std::size_t line = 0;
    std::int64_t step = 0;
    double time = 0.0, Lx = 0.0, Ly = 0.0, Lz = 0.0, xy = 0.0, phi = 0.0;
    bool triclinic = false;
  };
  struct Columns;  // the resolved column indices of one frame
  struct GrainShape {
    int axis = 2;  // the symmetry axis in the dump's body frame
    double a = 0.0, c = 0.0, n1 = 2.0, n2 = 2.0;
  };
  GrainShape grainShape(const TrajectoryFrame& f, const Columns& c, std::size_t row, std::size_t grain) const;
  void classify(double alphaMin, double alphaMax);
  Columns resolve(const TrajectoryFrame& f);
  void firstFrame(const TrajectoryFrame& f, const Columns& c, const std::vector<std::size_t>& order);
  void checkOrder(const TrajectoryFrame& f) const;
  void checkValues(const TrajectoryFrame& f, const Columns& c) const;
  std::vector<double> strains();  // sets run_.strainFrom
  double shearRate(const std::vector<double>& strain) const;

  // The dump column of a quantity (importQuantities()), resolved once from the config.
  const std::string& column(const std::string& quantity) const { return columns_.at(quantity); }

  ImportConfig cfg_;
  std::map<std::string, std::string> columns_;
  ImportedRun run_;
  std::vector<FrameData> frames_;
  std::vector<double> omega_;  // lab ω, frames × grains × 3 (divided by γ̇ in finish())
  std::vector<int> longAxisOf_;   // per grain: the dump body axis of the symmetry axis
  std::vector<double> inertia_;   // per grain: dump-body-frame principal moments (3)
  double solidVolume_ = 0.0;
  bool haveOmega_ = false, hasOrientation_ = false;
};

// Reads the files in order with the format's reader and converts them; warnings for a
// truncated last snapshot. InputError when no complete snapshot is found.
ImportedRun importTrajectory(const std::vector<std::string>& files, const ImportConfig& config);

// The run file layout of docs/dem.md "Output layout" (/grains, /timeseries, /snapshots,
// /run) and /source: where the run came from (docs/import.md).
void writeImportedRun(io::H5Output& out, const ImportedRun& run, const ImportConfig& config);

}  // namespace granlc::dem
