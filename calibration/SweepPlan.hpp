#pragma once
// SweepPlan: the grid of DEM runs of `granlc sweep` (α list × μp list; docs/calibration.md).
//
// Point i of the grid (α-major: i = iα · nμ + iμ) has the run file
//   <dir>/alpha<α>_mu<μ>.h5     (numbers printed with %g)
// and belongs to MPI rank i mod K of K ranks. A point is *finished* when its run file
// exists and is a complete granlc dem result (readable, /config command = "dem",
// /observables/S2 present): `granlc dem` writes its output atomically (a temporary file
// renamed at the end), so a killed run never leaves a file that looks finished, and a
// restarted sweep skips exactly the finished points.
#include <string>
#include <vector>

namespace granlc::calibration {

struct SweepPoint {
  std::size_t index = 0;
  double alpha = 1.0, mu = 0.0;
  std::string file;
};

class SweepPlan {
 public:
  SweepPlan(std::vector<double> alphas, std::vector<double> mus, std::string dir);
  const std::vector<SweepPoint>& points() const { return points_; }
  // The points of rank `rank` of `size`.
  std::vector<SweepPoint> pointsOfRank(int rank, int size) const;
  static bool finished(const std::string& file);

 private:
  std::vector<SweepPoint> points_;
};

}  // namespace granlc::calibration
