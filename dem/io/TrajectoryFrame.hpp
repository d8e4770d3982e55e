#pragma once
// One snapshot of a foreign DEM trajectory as its file holds it (docs/import.md): the
// box, the named per-grain columns and where the snapshot starts in its file. Filled by
// dem/io/LammpsDumpReader.hpp and dem/io/MercuryDataReader.hpp, converted into a granlc
// run by dem/io/TrajectoryImport.hpp.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace granlc::dem {

// The periodic cell: lo/hi are the cell's own bounds (for a triclinic LAMMPS box, the
// "bound" values of the dump with the tilt extent removed); xy, xz, yz the tilts.
struct TrajectoryBox {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  double xy = 0.0, xz = 0.0, yz = 0.0;
  bool triclinic = false;
  double length(int c) const { return hi[c] - lo[c]; }
  double volume() const { return length(0) * length(1) * length(2); }
};

struct TrajectoryFrame {
  std::string file;                 // the file the snapshot was read from
  std::size_t line = 0;             // its first line in that file
  std::size_t firstAtomLine = 0;    // the line of its first grain row
  std::int64_t step = 0;
  double time = std::numeric_limits<double>::quiet_NaN();  // NaN: the file has no time
  TrajectoryBox box;
  std::vector<std::string> columns;
  std::size_t atoms = 0;
  std::vector<double> values;       // atoms × columns, row-major, in file order

  // Index of a column, or -1.
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    return -1;
  }
  double at(std::size_t atom, int col) const { return values[atom * columns.size() + static_cast<std::size_t>(col)]; }
};

// What a reader reports besides its frames.
struct TrajectoryReadReport {
  std::size_t frames = 0;
  std::string truncated;  // non-empty: the last snapshot was incomplete and is left out (says which)
};

}  // namespace granlc::dem
