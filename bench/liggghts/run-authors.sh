#!/usr/bin/env bash
# One LIGGGHTS run of the authors' protocol (bench/liggghts/in.shear_superquadric) and its
# compact analysis.
#
# usage: bench/liggghts/run-authors.sh ALPHA MU SEED OUTDIR [extra -var pairs for the deck...]
#   e.g. bench/liggghts/run-authors.sh 3 0.01 1 /tmp/lruns/a3_mu0.01_s1
# env: LMP      LIGGGHTS executable with superquadrics (default /tmp/lsrc/lmp_sq,
#               bench/liggghts/build-superquadric.sh /tmp/lsrc)
#      GRANLC   granlc binary for the import (default /tmp/granlc-main)
#      COMPACT  directory that receives the compact analysis (default: none)
#      STRAIN_END, STRAIN_STATS (default 12, 6), N (default 500)
# Writes into OUTDIR: log.liggghts, thermo.txt, dump.sq, contacts.sq (full data),
#   import.h5 + import.json (granlc import --json), summary.json (analyze_run.py), wall.txt.
# With COMPACT set, copies thermo.txt, import.json, summary.json, setup.txt (the SETUP lines
# of the log, the command and the wall time) there: no trajectories.
set -euo pipefail
ALPHA=${1:?alpha}; MU=${2:?mu}; SEED=${3:?seed}; OUT=${4:?outdir}; shift 4
HERE=$(cd "$(dirname "$0")" && pwd)
LMP=${LMP:-/tmp/lsrc/lmp_sq}
GRANLC=${GRANLC:-/tmp/granlc-main}
STRAIN_END=${STRAIN_END:-12}
STRAIN_STATS=${STRAIN_STATS:-6}
N=${N:-500}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)

cmd=(nice -n 10 "$LMP" -in "$HERE/in.shear_superquadric" -log "$OUT/log.liggghts"
     -var alpha "$ALPHA" -var mu "$MU" -var seed "$SEED" -var N "$N"
     -var strain_end "$STRAIN_END" -var strain_stats "$STRAIN_STATS" -var outdir "$OUT" "$@")
rm -f "$OUT/dump.sq" "$OUT/contacts.sq" "$OUT/thermo.txt"
t0=$(date +%s.%N)
# (-screen none segfaults in LIGGGHTS 3.8: the screen output goes to screen.txt)
( cd "$OUT" && OMP_NUM_THREADS=1 "${cmd[@]}" > "$OUT/screen.txt" 2>&1 )
t1=$(date +%s.%N)
wall=$(python3 -c "print(f'{$t1-$t0:.1f}')")
echo "$wall" > "$OUT/wall.txt"

setup() { awk -v k="$1" '$1=="SETUP" && $2==k {print $3; exit}' "$OUT/log.liggghts"; }
DT=$(setup dt); GDOT=$(setup shear_rate); G0=$(setup strain_first_dump)

imp=("$GRANLC" import "$OUT/dump.sq" --format liggghts --mu "$MU"
     --shear-rate "$GDOT" --timestep "$DT" --strain-from time --strain-offset "$G0"
     --strain-stats "$STRAIN_STATS" --pressure 1 --density 1 --diameter-convention authors
     --out "$OUT/import.h5" --json)
nice -n 10 "${imp[@]}" > "$OUT/import.json" 2> "$OUT/import.log" || { cat "$OUT/import.log" >&2; exit 1; }

python3 "$HERE/analyze_run.py" "$OUT" --mu "$MU" --strain-stats "$STRAIN_STATS" > "$OUT/summary.json"

{
  grep '^SETUP' "$OUT/log.liggghts"
  echo "COMMAND ${cmd[*]}"
  echo "IMPORT ${imp[*]}"
  echo "WALL_SECONDS $wall"
  grep -E '^Loop time' "$OUT/log.liggghts" || true
} > "$OUT/setup.txt"

if [ -n "${COMPACT:-}" ]; then
  mkdir -p "$COMPACT"
  cp "$OUT/thermo.txt" "$OUT/import.json" "$OUT/summary.json" "$OUT/setup.txt" "$COMPACT/"
fi
cat "$OUT/summary.json"
