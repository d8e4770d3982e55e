#pragma once
// Reader of MercuryDPM's 3D `.data` output (its "format 14", plain or gzip-compressed),
// one snapshot at a time (docs/import.md "MercuryDPM"). A snapshot is
//   N time xmin ymin zmin xmax ymax zmax
//   x y z vx vy vz radius roll pitch yaw omegax omegay omegaz species [more…]   (N rows)
// The orientation is MercuryDPM's Euler triple (roll, pitch, yaw): the rotation
// R = Rz(yaw) Ry(pitch) Rx(roll). The frame's columns are named
//   x y z vx vy vz radius roll pitch yaw omegax omegay omegaz species [extra1 …]
// step = the snapshot's index in the file. The box is the domain [min, max] (MercuryDPM
// writes no tilt). An incomplete last snapshot is left out and reported; anything else
// malformed (a 2D file, a row of the wrong length) is an InputError naming file:line.
#include <string>

#include "dem/io/LammpsDumpReader.hpp"

namespace granlc::dem {

class MercuryDataReader {
 public:
  static TrajectoryReadReport read(const std::string& path, const FrameSink& sink);
};

}  // namespace granlc::dem
