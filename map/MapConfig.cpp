#include "map/MapConfig.hpp"

#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

namespace granlc::map {

void MapConfig::describe(ParameterSet& ps) {
  ps.add("calibration", calibration, "a granlc calibrate table (.h5): closures, phi and the DEM runs");
  ps.add("shape", shape, "grain shape; auto: the calibration table's", {"auto", "spheroid", "rod"});
  ps.add("alpha", alpha,
         "aspect ratios: \"lo:hi:n\" (n equally spaced), a list \"v1,v2,...\", or \"table\" (the table's range, 12 points)");
  ps.add("mu", mu, "frictions mu_p: \"lo:hi:n\" (n log-spaced, lo > 0) or a list \"v1,v2,...\" in [0, 100]");
  ps.add("threads", threads, "1", "worker threads (each solves whole alpha rows)", Range::closed(1, 256));
  ps.add("sweep-down", sweep_down, "also continue back down in mu_p from the last point (finds a second branch: multistable)");
  ps.add("branch-tol", branch_tol, "1", "up and down branches differ when |dS2| > branch-tol or |d eta| > 100 branch-tol deg",
         Range::open(0.0, 1.0));
  ps.add("tail-tol", tail_tol, "1", "per point: max |f_LM| / f_00 accepted at l = L", Range::open(0.0, 1.0));
  ps.add("l-start", l_start, "1", "per point: first L of the automatic search at a row's first point", Range::closed(4, 512))
      .even_only = true;
  ps.add("l-max", l_max, "1", "per point: largest L", Range::closed(4, 512)).even_only = true;
  ps.add("max-strain", max_strain, "strain", "per point: largest strain of time integration", Range::positive());
  ps.add("bins", bins, "1", "polar-angle bins of f~(theta) for sqrt(JSD)", Range::closed(2, 10000));
}

void MapConfig::validate() const {
  if (calibration.empty()) throw ParameterError("calibration", "a calibration table (.h5)", "none");
  if (l_start > l_max) throw ParameterError("l-start", "<= l-max = " + std::to_string(l_max), std::to_string(l_start));
}

}  // namespace granlc::map
