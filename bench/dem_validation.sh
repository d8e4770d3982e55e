#!/usr/bin/env bash
# Physics validation of `granlc dem` with spheroids and rods (docs/dem-shapes.md):
# the paper protocol at reduced size for spheroids alpha in {1.5, 3, 5, 7} x mu_p in
# {0.001, 0.1, 10} and rods (n1 = 5, n2 = 2) alpha in {2, 3.3, 5} at mu_p = 0.4, I = 0.1,
# then a table of phi, S2, eta, r, omega~, D~_r and S2 at strain 10, 20, 30 read from the
# run files (h5py through /usr/bin/python3). Not a CI test.
#
# usage: bench/dem_validation.sh [--out DIR] [--grains N] [--strain-end G] [--strain-stats G]
#                                [--snapshots S] [--threads T] [--only "LABEL ..."] [--table-only]
#   labels: s1.5-0.001 … s7-10 (spheroids), r2-0.4, r3.3-0.4, r5-0.4 (rods)
# N is raised where the box would be narrower than one neighbour cutoff (NeighborList;
# docs/dem-shapes.md "Limits": elongated grains need larger N); the N used is in the table.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
GRANLC="${GRANLC:-$here/build/granlc}"
OUT="$here/out/validation"; N=500; GEND=30; GSTATS=20; SNAP=500; THREADS=1; ONLY=""; TABLE_ONLY=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --out) OUT="$2"; shift 2;;
    --grains) N="$2"; shift 2;;
    --strain-end) GEND="$2"; shift 2;;
    --strain-stats) GSTATS="$2"; shift 2;;
    --snapshots) SNAP="$2"; shift 2;;
    --threads) THREADS="$2"; shift 2;;
    --only) ONLY="$2"; shift 2;;
    --table-only) TABLE_ONLY=1; shift;;
    *) echo "unknown option $1" >&2; exit 2;;
  esac
done
[[ -x "$GRANLC" ]] || { echo "granlc not found at $GRANLC (set GRANLC=...)" >&2; exit 2; }
mkdir -p "$OUT"

cases=()
for a in 1.5 3 5 7; do for m in 0.001 0.1 10; do cases+=("s$a-$m"); done; done
for a in 2 3.3 5; do cases+=("r$a-0.4"); done

# smallest N whose dense box (aspect 1 : 2√2 : 1, phi <= 0.65) is one cutoff wide in x and z
min_grains() {  # shape alpha
  /usr/bin/python3 - "$1" "$2" <<'PY'
import math, sys
shape, alpha = sys.argv[1], float(sys.argv[2])
poly = 0.2 if shape == "spheroid" else 0.0
if shape == "spheroid":
    a = 0.5 / alpha ** (1 / 3); rb = alpha * a
else:  # superellipsoid n1 = 5, n2 = 2: V = 2 a^2 c * 2 * pi * Gamma(1+1/5) Gamma... (bounding radius <= sqrt(a^2+c^2))
    g = math.gamma
    vol_unit = 2 * math.pi * g(1 + 1 / 5) * g(1 + 2 / 2) / g(1 + 1 / 5 + 2 / 2) * 1.0  # V/(a^2 c)
    a = (math.pi / 6 / (vol_unit * alpha)) ** (1 / 3); rb = math.hypot(a, alpha * a)
cut = 2 * (1 + poly) * rb + 0.3
L = cut * 1.05
print(math.ceil(0.65 * 2 * math.sqrt(2) * L ** 3 / (math.pi / 6)))
PY
}

run_case() {  # label
  local label="$1" kind="${1:0:1}" rest="${1:1}"
  local alpha="${rest%-*}" mu="${rest#*-}" shape=spheroid
  [[ "$kind" == r ]] && shape=rod
  local nmin; nmin=$(min_grains "$shape" "$alpha")
  local n=$(( N > nmin ? N : nmin ))
  local f="$OUT/$label.h5" ck="$OUT/$label.checkpoint.h5" resume=()
  if [[ -f "$f" ]]; then echo "$label: $f exists, skipped"; return; fi
  # a killed run continues from its checkpoint (written every 5 min of wall time)
  if [[ -f "$ck" ]]; then resume=(--resume "$ck"); echo "$label: resuming from $ck"; fi
  echo "$label: shape $shape alpha $alpha mu $mu N $n ($(date +%T))"
  "$GRANLC" dem --shape "$shape" --alpha "$alpha" --mu "$mu" --grains "$n" --inertial-number 0.1 \
    --strain-end "$GEND" --strain-stats "$GSTATS" --snapshots "$SNAP" --threads "$THREADS" \
    --checkpoint "$ck" --checkpoint-interval 300 "${resume[@]}" --out "$f" --quiet >> "$OUT/$label.log" 2>&1 \
    || echo "$label: FAILED (exit $?, see $OUT/$label.log)"
}

if [[ $TABLE_ONLY -eq 0 ]]; then
  for c in "${cases[@]}"; do
    if [[ -z "$ONLY" || " $ONLY " == *" $c "* ]]; then run_case "$c"; fi
  done
fi

/usr/bin/python3 - "$OUT" "$GRANLC" "${cases[@]}" <<'PY'
import os, subprocess, sys
import h5py, numpy as np
out, granlc, cases = sys.argv[1], sys.argv[2], sys.argv[3:]
def dr_longer_lags(p):
    # D~_r not measured (fast decorrelation at high friction: the default largest lag, a
    # quarter of the window, does not resolve the decay): re-measured by `granlc analyze`
    # with lags up to half the window (cached next to the run, marked * in the table)
    a = p[:-3] + ".acf50.h5"
    if not os.path.exists(a):
        subprocess.run([granlc, "analyze", p, "--acf-max-lag-fraction", "0.5", "--out", a, "--quiet"], check=False)
    if not os.path.exists(a): return float("nan"), float("nan")
    with h5py.File(a, "r") as g:
        return obs(g, "dr")
def obs(f, k):
    g = f["observables"]
    if k not in g: return float("nan"), float("nan")
    e = g[k + "_err"][()] if k + "_err" in g else float("nan")
    return float(g[k][()]), float(e)
def s2_at(f, gam):
    t = f["timeseries"]; st = t["stage"][()]; gs = t["strain"][()][st == 2]; s2 = t["S2"][()][st == 2]
    if len(gs) == 0 or gs[-1] < gam - 0.5: return float("nan")
    i = np.argmin(abs(gs - gam)); return float(np.mean(s2[max(0, i - 5):i + 6]))
hdr = f"{'case':12s} {'N':>5s} {'phi':>14s} {'S2':>14s} {'eta_deg':>14s} {'r':>14s} {'omega~':>14s} {'Dr~':>14s} {'S2(10)':>7s} {'S2(20)':>7s} {'S2(30)':>7s} {'fail':>5s}"
print(hdr)
print("(* D~_r from `granlc analyze --acf-max-lag-fraction 0.5`: the default lags did not resolve the decay)")
for c in cases:
    p = os.path.join(out, c + ".h5")
    if not os.path.exists(p): continue
    with h5py.File(p, "r") as f:
        n = f["grains/id"].shape[0]
        cols = []
        for k in ("phi", "S2", "eta_deg", "r", "omega_tilde", "dr"):
            v, e = obs(f, k); mark = " "
            if k == "dr" and not np.isfinite(v):
                v, e = dr_longer_lags(p); mark = "*"
            cols.append(f"{v:7.4f}±{e:6.4f}{mark}")
        fails = int(f["timeseries/newton_failures"][()][-1]) if "newton_failures" in f["timeseries"] else -1
        print(f"{c:12s} {n:5d} " + " ".join(cols) + f" {s2_at(f,10):7.4f} {s2_at(f,20):7.4f} {s2_at(f,30):7.4f} {fails:5d}")
PY
