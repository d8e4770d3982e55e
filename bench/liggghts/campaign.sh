#!/usr/bin/env bash
# The LIGGGHTS side of issue 17's comparison: alpha 3 x mu {0.01, 10} x seeds {1, 2, 3}, N = 500,
# strain 12, statistics from 6, one run at a time (nice, serial), each committed to
# data/liggghts/ as soon as it is done (compact analysis only; full data in RUNS).
#
# usage: bench/liggghts/campaign.sh [RUNS_DIR]   (default /tmp/lruns)
# env:   DEADLINE  epoch seconds after which no run may still be going (a run is started only
#                  if now + EST_SECONDS < DEADLINE); EST_SECONDS (default 1500)
#        ORDER     the runs as "mu:seed mu:seed ..." (default: both frictions per seed)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
RUNS=${1:-/tmp/lruns}
EST=${EST_SECONDS:-1500}
ORDER=${ORDER:-"0.01:1 10:1 0.01:2 10:2 0.01:3 10:3"}
ALPHA=3
mkdir -p "$RUNS" "$REPO/data/liggghts"
for item in $ORDER; do
  mu=${item%%:*}; seed=${item##*:}
  name=a${ALPHA}_mu${mu}_s${seed}
  if [ -n "${DEADLINE:-}" ] && [ $(( $(date +%s) + EST )) -gt "$DEADLINE" ]; then
    echo "campaign: $name not started (would end after the deadline)"; continue
  fi
  if [ -f "$REPO/data/liggghts/$name/summary.json" ]; then echo "campaign: $name done already"; continue; fi
  echo "campaign: $name started $(date -u +%FT%TZ)"
  if COMPACT="$REPO/data/liggghts/$name" "$HERE/run-authors.sh" "$ALPHA" "$mu" "$seed" "$RUNS/$name" > "$RUNS/$name.out" 2>&1; then
    wall=$(cat "$RUNS/$name/wall.txt")
    echo "campaign: $name finished $(date -u +%FT%TZ), wall $wall s"
    python3 "$HERE/readme_line.py" "$REPO/data/liggghts/$name" >> "$REPO/data/liggghts/README.md"
    ( cd "$REPO" && git add "data/liggghts/$name" data/liggghts/README.md &&
      git commit -q -m "data/liggghts/$name: LIGGGHTS superquadric run (alpha $ALPHA, mu $mu, seed $seed, N 500, strain 12, stats from 6), wall $wall s; compact analysis only" )
  else
    echo "campaign: $name FAILED, see $RUNS/$name.out"
  fi
done
