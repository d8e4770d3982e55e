#pragma once
// Reader of LAMMPS / LIGGGHTS text dumps (`dump custom`, plain or gzip-compressed), one
// snapshot at a time (docs/import.md "LAMMPS and LIGGGHTS dumps"). A snapshot is
//   ITEM: TIMESTEP / <step>                      required
//   ITEM: TIME / <time>                          optional (dump_modify time yes)
//   ITEM: UNITS / <name>                         optional, ignored
//   ITEM: NUMBER OF ATOMS / <N>                  required
//   ITEM: BOX BOUNDS [xy xz yz] <bc> <bc> <bc>   three lines "lo hi [tilt]"
//   ITEM: ATOMS <col> <col> …                    then N rows of numbers
// in any order before ATOMS. A triclinic box's bounds are LAMMPS's bounding box
// (xlo_bound = xlo + min(0, xy, xz, xy + xz), …); the frame holds the cell's own bounds.
//
// A snapshot cut short by the end of the file (a run still writing, a killed job: the file
// ends inside it, or its last line has no end-of-line) is left out and reported
// (TrajectoryReadReport::truncated); anything else malformed — a complete row of the wrong
// length or with a non-number, a count of atoms beyond 1e9 — is an InputError naming
// file:line. Rows are stored as they are read (a corrupt count allocates nothing).
#include <functional>
#include <string>

#include "dem/io/TrajectoryFrame.hpp"

namespace granlc::dem {

using FrameSink = std::function<void(TrajectoryFrame&&)>;

class LammpsDumpReader {
 public:
  static TrajectoryReadReport read(const std::string& path, const FrameSink& sink);
};

}  // namespace granlc::dem
