#!/usr/bin/env bash
# Quick start: install the dependencies, build (Release, build/) and run the main job, a
# continuum steady state with calibrated closures. Writes granlc-solve.h5 in the repository
# root and prints a summary.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/build.sh
build="${BUILD_DIR:-build}"
help="$("${build}/granlc" --help)"
if ! grep -qE '^ +solve( |$)' <<<"${help}"; then
  echo "run-default: this build of granlc has no 'solve' command yet" >&2
  exit 1
fi
# The main job: a calibrated steady state (closures fitted to this project's own DEM runs,
# data/README.md) for alpha = 3 spheroids at mu_p = 0.01, phi from the table. With
# arguments, they are passed to `granlc solve` instead (e.g. --print-config, or
# --calibration data/calibration-spheroids.h5 --alpha 2 --mu 0.4).
if [ "$#" -eq 0 ] && [ -f data/calibration-spheroids.h5 ]; then
  exec "${build}/granlc" solve --calibration data/calibration-spheroids.h5 --alpha 3 --mu 0.01
fi
"${build}/granlc" solve "$@"
