#pragma once
// Read a LAMMPS data file of atom style sphere (the format `write_data` writes, e.g. the
// `initial.data` of bench/lammps/in.shear_spheres), so a granlc run can start
// from exactly the grains another code used. Documented in docs/lammps.md.
//
// Accepted layout (LAMMPS "read_data" format; '#' starts a comment; the first line is a
// title and is ignored):
//   header   "N atoms", "T atom types", "xlo xhi", "ylo yhi", "zlo zhi", optional
//            "xy xz yz"; zero counts of bonds/angles/dihedrals/impropers (and their
//            types) are accepted, anything else is refused;
//   Atoms    "Atoms # sphere" (a different style comment is refused), one line per atom:
//            id type diameter density x y z [ix iy iz]   (write_data adds the image flags)
//   Velocities  id vx vy vz wx wy wz                 (required unless Options says not)
//   "Pair Coeffs", "PairIJ Coeffs", "Masses", "Atom Type Labels" are skipped with a note;
//   topology or body sections (Bonds, Ellipsoids, …) are refused.
//
// Mapping onto dem::Particles (frames and units: docs/model.md §1, docs/dem.md):
//   id (sorted ascending), radius = semiAxes = diameter/2, mass = density·π d³/6,
//   inertia = (2/5) m r² on all three body axes, q = identity, x shifted so the box
//   origin (xlo, ylo, zlo) is 0 and reduced into the primary box [0, L) (a grain outside
//   in y moves by the box vector (xy, Ly, 0), as LAMMPS's periodic images do), v and ω as
//   given (lab frame; LAMMPS's are total velocities, like ours).
//   A non-zero xy tilt is a box deformed by `fix deform xy`: its image above (y + Ly) is
//   displaced by +xy in x, which is exactly the Lees–Edwards offset of
//   LeesEdwardsBox.hpp — so xy becomes the offset (reduced into [0, Lx)) and a note says
//   so. Non-zero xz or yz tilts have no Lees–Edwards equivalent and are refused.
//
// Every error is an InputError "<file>:<line>: <what>" (line 0: the file as a whole).
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "dem/Particles.hpp"
#include "dem/Vec3.hpp"

namespace granlc::dem {

struct LammpsData {
  Particles particles;             // sorted by id; force/torque zero
  std::vector<int> type;           // LAMMPS atom type of each grain (same order)
  Vec3 origin = Vec3::Zero();      // (xlo, ylo, zlo) of the file; positions are relative to it
  Vec3 lengths = Vec3::Zero();     // (Lx, Ly, Lz) = (xhi − xlo, yhi − ylo, zhi − zlo)
  double tiltXY = 0.0;             // the file's xy tilt, as given
  double offset = 0.0;             // Lees–Edwards offset = xy reduced into [0, Lx)
  int atomTypes = 0;               // the header's atom type count
  bool hasVelocities = false;
  std::string title;               // the first line of the file
  std::vector<std::string> notes;  // what the reader did beyond a plain copy (for the log)
};

class LammpsDataReader {
 public:
  struct Options {
    bool requireVelocities = true;  // a missing Velocities section is an error
  };

  // Read a file; InputError naming the file (and line) if it cannot be used.
  static LammpsData read(const std::string& path);
  static LammpsData read(const std::string& path, const Options& options);
  // Parse from a stream; `name` is used in the messages in place of the file name.
  static LammpsData parse(std::istream& in, const std::string& name, const Options& options);
};

}  // namespace granlc::dem
