#pragma once
// MapFile: a regime map in HDF5 (docs/map.md "Output"), the finished map and the resumable
// partial one alike. Arrays are [n_alpha × n_mu], row-major (α rows):
//   /map/alpha, /map/mu                       the axes
//   /map/phi, /map/omega_tilde                per point: φ and the grains' ω̃ (table)
//   /map/state                                codes into the attribute `states` (mapStates())
//   /map/row_done                             [n_alpha] 1 where the row is finished
//   /map/{up,down}/<quantity>                 per branch: S2 S4 eta_deg r omega_tilde_axis dr
//                                             U2 S2eq Pi Pi_axis Pe relative_deviation
//                                             sqrt_jsd L seconds, and status (codes into the
//                                             attribute `statuses`); attribute `Pi` says
//                                             which ω̃ it uses
//   /map/failures                             text: one line "alpha mu branch: reason" each
// Points of unfinished rows hold NaN.
#include <string>
#include <vector>

#include "map/MapPoint.hpp"

namespace granlc::io {
class H5Output;
}

namespace granlc::map {

class RegimeMap;

void writeMap(io::H5Output& out, const RegimeMap& map, const std::vector<MapPoint>& points,
              const std::vector<char>& rowDone);

struct PartialMap {
  std::vector<MapPoint> points;
  std::vector<char> rowDone;
};

// The finished rows of a partial map file made for the same grid (axes equal to 1e-12);
// InputError naming the file otherwise.
PartialMap readPartialMap(const std::string& path, const RegimeMap& map);

}  // namespace granlc::map
