#pragma once
// LAMMPS-style text dump ("dump custom") of the grains, one frame appended per call, that
// OVITO (and any LAMMPS dump reader) opens as a trajectory. Documented in docs/lammps.md.
//
// Frame layout (exactly):
//   ITEM: TIME
//   <time>                                 simulation time, DEM units (docs/dem.md)
//   ITEM: TIMESTEP
//   <step>
//   ITEM: NUMBER OF ATOMS
//   <N>
//   ITEM: BOX BOUNDS xy xz yz pp pp pp
//   <xlo_bound> <xhi_bound> <xy>           LAMMPS triclinic convention:
//   <ylo_bound> <yhi_bound> 0                xlo_bound = min(0, xy), xhi_bound = Lx + max(0, xy),
//   <zlo_bound> <zhi_bound> 0                ylo = zlo = 0, yhi = Ly, zhi = Lz
//   ITEM: ATOMS id type x y z quatw quati quatj quatk shapex shapey shapez vx vy vz omegax omegay omegaz
//   <one line per grain, in id order>
//
// Box: the tilt xy is the Lees–Edwards offset (LeesEdwardsBox.hpp: the image above is
// displaced by +offset in x) reduced into [−Lx/2, Lx/2), the range LAMMPS keeps with
// `fix deform … flip yes` — an equivalent cell, since adding Lx to xy adds a lattice vector.
// Positions are mapped into that tilted cell (x ∈ [xy·y/Ly, xy·y/Ly + Lx) at height y; a
// pure periodic shift in x, no velocity change), so OVITO draws grains and periodic images
// consistently with the sheared cell.
//
// Columns: quatw quati quatj quatk = the body → lab quaternion q (scalar first, LAMMPS
// names; OVITO maps them to Orientation W, X, Y, Z); shapex shapey shapez = full
// DIAMETERS along the body axes, 2·semiAxes — the convention of LAMMPS's
// `compute property/atom shapex` since July 2020 and of OVITO's documentation example
// (OVITO's Aspherical Shape property holds semi-axes: versions that do not halve the
// column on import draw grains twice too large; see docs/lammps.md); vx vy vz = lab-frame
// (total) velocity; omegax omegay omegaz = lab-frame angular velocity. type = 1 for every
// grain unless types are given. `granlc import --format lammps` reads the file back
// (docs/import.md).
// Numbers are written with 17 significant digits (%.17g): every double reads back exactly,
// so an imported dump gives the run's own analysis (docs/import.md).
#include <cstdint>
#include <string>
#include <vector>

namespace granlc::dem {

struct Particles;
class LeesEdwardsBox;

class LammpsDumpWriter {
 public:
  // append = false truncates (creates) the file now; append = true keeps existing frames
  // (a resumed run). Throws InputError if the file cannot be written.
  explicit LammpsDumpWriter(std::string path, bool append = false);

  // Append one frame. Grains are written in id order. types: one per grain (same order
  // as p) or empty (all 1). The file is opened, appended and closed per frame, so an
  // interrupted run leaves only complete frames.
  void writeFrame(std::int64_t step, double time, const Particles& p, const LeesEdwardsBox& box,
                  const std::vector<int>& types = {});

  const std::string& path() const { return path_; }
  std::size_t framesWritten() const { return frames_; }

  // The tilt written for a box: offset reduced into [−Lx/2, Lx/2).
  static double tilt(const LeesEdwardsBox& box);

 private:
  std::string path_;
  std::size_t frames_ = 0;
  std::vector<std::size_t> order_;  // reused per frame
};

}  // namespace granlc::dem
