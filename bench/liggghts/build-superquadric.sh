#!/usr/bin/env bash
# Build a serial LIGGGHTS-PUBLIC 3.8.0 executable with superquadric particles
# (SUPERQUADRIC_ACTIVE_FLAG + NONSPHERICAL_ACTIVE_FLAG), from the Debian source.
#
# usage: bench/liggghts/build-superquadric.sh SCRATCH_DIR [JOBS]
#   SCRATCH_DIR  where the source is unpacked and built (NOT in the repository)
#   JOBS         make -j value, default 1
# env: NO_MAKE=1 unpacks and patches only; LIGGGHTS_MODELS=minimal|default (see 3b)
# Result: SCRATCH_DIR/LIGGGHTS-PUBLIC-3.8.0/src/lmp_auto   (also symlinked as SCRATCH_DIR/lmp_sq)
#
# Idempotent: re-running reuses the unpacked tree and the object files.
#
# How superquadrics are switched on: src/MAKE/Makefile.auto adds
#   -DSUPERQUADRIC_ACTIVE_FLAG -DNONSPHERICAL_ACTIVE_FLAG
# when USE_SUPERQUADRICS = "ON" in src/MAKE/Makefile.user (it needs a beta
# function: std::beta of C++17 here, otherwise boost/math/special_functions/beta.hpp).
# We write that Makefile.user ourselves (serial: MPI stubs; VTK, JPG, GZIP off).
set -euo pipefail
SCRATCH=${1:?usage: $0 SCRATCH_DIR [JOBS]}
JOBS=${2:-1}
VER=3.8.0
TARBALL=liggghts_${VER}+repack1.orig.tar.xz
mkdir -p "$SCRATCH"
SCRATCH=$(cd "$SCRATCH" && pwd)
cd "$SCRATCH"

# 1. Debian build dependencies we actually need (g++, make, eigen, boost headers).
need=()
for p in g++ make libeigen3-dev libboost-dev; do
  dpkg -s "$p" >/dev/null 2>&1 || need+=("$p")
done
if ((${#need[@]})); then
  echo "installing: ${need[*]}"
  if [ "$(id -u)" = 0 ]; then apt-get install -y "${need[@]}"; else sudo apt-get install -y "${need[@]}"; fi
fi

# 2. Source: existing tarball in SCRATCH, else /tmp/lsrc, else apt-get source.
if [ ! -d LIGGGHTS-PUBLIC-$VER/src ]; then
  if [ ! -f "$TARBALL" ]; then
    if [ -f /tmp/lsrc/$TARBALL ]; then cp /tmp/lsrc/$TARBALL .;
    else apt-get source --download-only liggghts || true; fi
  fi
  [ -f "$TARBALL" ] || { echo "no $TARBALL (apt-get source liggghts failed?)" >&2; exit 1; }
  tar xf "$TARBALL"
fi
cd LIGGGHTS-PUBLIC-$VER/src
test -f atom_vec_superquadric.cpp

# 3a. GNU make >= 4.3 keeps the backslash of '\#' inside $(shell ...), so every
#     compile probe of Makefile.auto fails ("stray '\' in program"); and its
#     ECHO (bash's echo) does not expand '\n'.  Patch both (idempotent).
sed -i -e 's/\\#/#/g' -e 's/^ECHO := echo$/ECHO := echo -e/' MAKE/Makefile.auto

# 3a'. utils.h: int_to_string static_casts an ostringstream rvalue, an error in C++11+
#      (g++ 12 -std=c++17): use a named stream (idempotent).
sed -i 's|return static_cast< std::ostringstream & >(( std::ostringstream() << std::dec << a ) ).str();|std::ostringstream ss; ss << std::dec << a; return ss.str();|' utils.h

# 3a-finish. finish.cpp compares a pointer with 0 by '>', an error in g++ 12.
sed -i 's|if (neighbor->lists\[m\]->numneigh > 0) {|if (neighbor->lists[m]->numneigh != NULL) {|' finish.cpp

# 3a-lamda. domain.cpp initialises prd_lamda = 0 and prd_half_lamda = 0 (LAMMPS: 1 and 0.5),
#    so in a triclinic box Domain::pbc() never wraps (lamda coordinates) and every grain that
#    crosses a boundary is deleted by Comm::exchange ("Lost atoms"). Found with this deck.
sed -i -e 's|prd_lamda\[0\] = prd_lamda\[1\] = prd_lamda\[2\] = 0.0;|prd_lamda[0] = prd_lamda[1] = prd_lamda[2] = 1.0;|' \
       -e 's|prd_half_lamda\[0\] = prd_half_lamda\[1\] = prd_half_lamda\[2\] = 0.0;|prd_half_lamda[0] = prd_half_lamda[1] = prd_half_lamda[2] = 0.5;|' domain.cpp

# 3a-virial. pair_gran_base.h tallies the pair virial with sidata.delta, which the
#    superquadric surface model overwrites with the OVERLAP vector (contact point B - A,
#    length delta) instead of the centre-to-centre vector x_i - x_j: compute pressure then
#    gives ~1e-3 of the stress for superquadrics (spheres are unaffected).  Tally with the
#    centre difference delx, dely, delz computed for the neighbour check.  Found with this deck
#    (P_yy stayed ~0.01 at phi 0.64, Z 6.5).
sed -i 's|i_forces.delta_F\[2\],sidata.delta\[0\],sidata.delta\[1\],sidata.delta\[2\]);|i_forces.delta_F[2],delx,dely,delz);|' pair_gran_base.h

# 3a''. dump_mesh_vtk.{cpp,h} include VTK headers without the LAMMPS_VTK guard the other
#       VTK dumps have; with VTK off, move them out of src (Make.sh style then drops
#       the mesh/vtk dump style from style_dump.h).
mkdir -p ../src-disabled-vtk
for f in dump_mesh_vtk.cpp dump_mesh_vtk.h; do
  if [ -f "$f" ]; then mv "$f" ../src-disabled-vtk/; fi
done
rm -f Obj_auto/dump_mesh_vtk.d Obj_auto/dump_mesh_vtk.o
# dependency files of an earlier build that still name the moved header
for d in $(grep -l 'dump_mesh_vtk' Obj_auto/*.d 2>/dev/null || true); do rm -f "$d" "${d%.d}.o"; done

# 3b. Contact-model whitelist.  Make.sh generates all combinations only below
#     1200; above it (3240 here) it keeps a filtered list WITHOUT any
#     hertz + superquadric model.  LIGGGHTS_MODELS=minimal (default) compiles
#     only the models below (much faster pair_gran/fix_wall_gran);
#     LIGGGHTS_MODELS=default keeps the generated list and adds these.
MODELS='GRAN_MODEL(HERTZ, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_SUPERQUADRIC)
GRAN_MODEL(HERTZ, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_EPSD2, SURFACE_SUPERQUADRIC)
GRAN_MODEL(HERTZ, TANGENTIAL_NO_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_SUPERQUADRIC)
GRAN_MODEL(HERTZ, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT)
GRAN_MODEL(HOOKE, TANGENTIAL_HISTORY, COHESION_OFF, ROLLING_OFF, SURFACE_DEFAULT)'
printf '%s\n' "$MODELS" > style_contact_model_user.whitelist
if [ "${LIGGGHTS_MODELS:-minimal}" = minimal ]; then
  printf '%s\n' "$MODELS" > style_contact_model.whitelist
fi

# 3. Makefile.user for Makefile.auto.
cat > MAKE/Makefile.user.new <<'MK'
USE_MPI = "OFF"
USE_CATALYST = "OFF"
USE_VTK = "OFF"
USE_SUPERQUADRICS = "ON"
USE_JPG = "OFF"
USE_FPIC = "OFF"
USE_DEBUG = "OFF"
USE_PROFILE = "OFF"
USE_CONVEX = "OFF"
USE_GZIP = "OFF"
USE_XDR = "OFF"
USE_MFEM = "OFF"
BUILD_LIBRARIES = "NONE"
CXX_USR = g++
CCFLAGS_USR = -funroll-loops -fstrict-aliasing -Wno-unused-result -Wno-register -Wno-deprecated-declarations
LDFLAGS_USR =
MAKEFILE_USER_VERSION = "1.4"
MK
if ! cmp -s MAKE/Makefile.user.new MAKE/Makefile.user 2>/dev/null; then
  mv MAKE/Makefile.user.new MAKE/Makefile.user
  make clean-auto >/dev/null 2>&1 || true
else
  rm MAKE/Makefile.user.new
fi

if [ -n "${NO_MAKE:-}" ]; then echo "patched $PWD (NO_MAKE: not compiled)"; exit 0; fi

# 4. MPI stubs, then LIGGGHTS itself (niced; one job unless asked).
[ -f STUBS/libmpi_stubs.a ] || (cd STUBS && nice -n 10 make)
nice -n 10 make -j"$JOBS" auto
test -x lmp_auto
ln -sf "$PWD/lmp_auto" "$SCRATCH/lmp_sq"
echo "built $PWD/lmp_auto"
