#pragma once
// Reader of MercuryDPM's 3D `.data` output (its "format 14", plain or gzip-compressed),
// one snapshot at a time (docs/import.md "MercuryDPM"). A snapshot is
//   N time xmin ymin zmin xmax ymax zmax
//   x y z vx vy vz radius roll pitch yaw omegax omegay omegaz species [more…]   (N rows)
// The orientation is MercuryDPM's Euler triple (roll, pitch, yaw): the rotation
// R = Rz(yaw) Ry(pitch) Rx(roll). The frame's columns are named
//   x y z vx vy vz radius roll pitch yaw omegax omegay omegaz species [extra1 …]
// step = firstStep + the snapshot's index in the file (the files of one trajectory, e.g.
// MercuryDPM's one file per snapshot, continue the count). The box is the domain
// [min, max] (MercuryDPM writes no tilt). An incomplete last snapshot (the file ends inside
// it, or its last line has no end-of-line) is left out and reported; anything else
// malformed (a 2D file, a row of the wrong length, a count beyond 1e9) is an InputError
// naming file:line.
#include <cstdint>
#include <string>

#include "dem/io/LammpsDumpReader.hpp"

namespace granlc::dem {

class MercuryDataReader {
 public:
  static TrajectoryReadReport read(const std::string& path, const FrameSink& sink, std::int64_t firstStep = 0);
};

}  // namespace granlc::dem
