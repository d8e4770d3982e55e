#!/usr/bin/env bash
# Regenerate data/calibration-spheroids.h5 from this project's own DEM runs
# (data/README.md says what was run and how long it takes).
#
#   scripts/make-calibration.sh [WORKDIR]        (default ./calibration-runs)
#
# Environment: GRANLC (default build/granlc), OUT (default data/calibration-spheroids.h5),
# GRAINS_SMALL / GRAINS_A3 / GRAINS_A5 / GRAINS_A5_LONG (default 500 / 720 / 1800 / 2000:
# reduced size), STRAIN_END / STRAIN_STATS (default 16 / 8), FAST_STRAIN_END /
# FAST_STRAIN_STATS (default 10 / 5: the alpha = 3, mu_p >= 1 points, which reach their
# steady state quickly), LONG_STRAIN_END / LONG_STRAIN_STATS (default 30 / 20: three of the
# alpha = 5 points), MPI_RANKS (default 1; > 1 runs each sweep under mpirun -n MPI_RANKS).
# For the paper's size: GRAINS_SMALL=2000 GRAINS_A3=2000 GRAINS_A5=2000 STRAIN_END=30
# STRAIN_STATS=20 FAST_STRAIN_END=30 FAST_STRAIN_STATS=20 (and add alpha 7 to the lists
# below; it needs N >= 3358).
#
# Steps: the DEM sweeps (restartable: rerunning skips finished points), `granlc analyze`
# of every run with the autocorrelation fit over half the window (--acf-max-lag-fraction
# 0.5; the run's own default 0.25 leaves D_r unmeasured for some runs), `granlc calibrate`
# of all analyses, and the closing check (bench/closing_check.py).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-calibration-runs}
granlc=${GRANLC:-$here/build/granlc}
out=${OUT:-$here/data/calibration-spheroids.h5}
mus=0.001,0.01,0.1,0.4,1,10
[ -x "$granlc" ] || { echo "make-calibration: $granlc not found (build first: scripts/build.sh)" >&2; exit 2; }
mkdir -p "$work"
run_sweep() {
  if [ "${MPI_RANKS:-1}" -gt 1 ]; then
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -n "$MPI_RANKS" "$granlc" sweep "$@"
  else
    "$granlc" sweep "$@"
  fi
}
common=(--shape spheroid --calibrate false --snapshots 320)
run_sweep --alphas 1.5,2 --mus "$mus" --grains "${GRAINS_SMALL:-500}" --strain-end "${STRAIN_END:-16}" \
  --strain-stats "${STRAIN_STATS:-8}" --dir "$work/a15-2" --out "$work/sweep-a15-2.h5" "${common[@]}"
run_sweep --alphas 3 --mus 0.001,0.01,0.1,0.4 --grains "${GRAINS_A3:-720}" --strain-end "${STRAIN_END:-16}" \
  --strain-stats "${STRAIN_STATS:-8}" --dir "$work/a3" --out "$work/sweep-a3.h5" "${common[@]}"
run_sweep --alphas 3 --mus 1,10 --grains "${GRAINS_A3:-720}" --strain-end "${FAST_STRAIN_END:-10}" \
  --strain-stats "${FAST_STRAIN_STATS:-5}" --dir "$work/a3b" --out "$work/sweep-a3b.h5" --shape spheroid \
  --calibrate false --snapshots 200
# alpha = 5 (N >= 1797 for the neighbour list at phi 0.69): three points at the reduced
# protocol and three at the validation protocol of bench/dem_validation.sh (gamma 30 / 20,
# 1000 snapshots), as data/README.md lists
run_sweep --alphas 5 --mus 0.01,0.4,1 --grains "${GRAINS_A5:-1800}" --strain-end "${STRAIN_END:-16}" \
  --strain-stats "${STRAIN_STATS:-8}" --dir "$work/a5" --out "$work/sweep-a5.h5" "${common[@]}"
run_sweep --alphas 5 --mus 0.001,0.1,10 --grains "${GRAINS_A5_LONG:-2000}" --strain-end "${LONG_STRAIN_END:-30}" \
  --strain-stats "${LONG_STRAIN_STATS:-20}" --dir "$work/a5b" --out "$work/sweep-a5b.h5" --shape spheroid \
  --calibrate false --snapshots 1000
mkdir -p "$work/analysis"
analyses=()
for run in "$work"/a15-2/alpha*_mu*.h5 "$work"/a3/alpha*_mu*.h5 "$work"/a3b/alpha*_mu*.h5 \
           "$work"/a5/alpha*_mu*.h5 "$work"/a5b/alpha*_mu*.h5; do
  case "$run" in *.checkpoint.h5|*.tmp.*) continue ;; esac
  a="$work/analysis/$(basename "$run")"
  [ -f "$a" ] || "$granlc" analyze "$run" --acf-max-lag-fraction 0.5 --out "$a" --quiet
  analyses+=("$a")
done
"$granlc" calibrate "${analyses[@]}" --out "$out"
/usr/bin/python3 "$here/bench/closing_check.py" "$out"
