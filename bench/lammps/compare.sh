#!/usr/bin/env bash
# Peer benchmark: granlc's DEM engine against LAMMPS on the identical configuration of
# bench/lammps/in.shear_spheres (2048 polydisperse frictional Hertz–Mindlin
# spheres, E = 89443 (κ = 2000 at P = 1), ν = 0.3, e = 0.1, μp = 0.5, no tangential damping,
# dt = 5e-4, constant-volume shear at γ̇ = 0.1, 20 000 steps, one thread), both started
# from the initial.data LAMMPS writes. Prints steps/s of both, the ratio granlc/LAMMPS
# (target ≥ 1.5), mean coordination and P_yy of both, and granlc's two-thread speed-up.
# Documented in docs/lammps.md.
#
# Usage: bash bench/lammps/compare.sh [path/to/in.shear_spheres]
#   default input: bench/lammps/in.shear_spheres relative to the repository root.
# Environment:
#   GRANLC   granlc executable (default build/granlc, else build-*/granlc, newest first)
#   STEPS    number of steps (default 20000)
#   KEEP=1   keep the temporary directory (its path is printed)
#   SKIN     granlc's neighbour skin (default 0.2, as LAMMPS's `neighbor 0.2`)
#   OMP_WAIT_POLICY, GOMP_SPINCOUNT  for the granlc runs (default GOMP_SPINCOUNT=2000)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
input="${1:-${repo}/bench/lammps/in.shear_spheres}"
steps="${STEPS:-20000}"
py=/usr/bin/python3

[[ -f "${input}" ]] || { echo "compare.sh: error: input '${input}' not found (give the path of in.shear_spheres)" >&2; exit 2; }
input="$(cd "$(dirname "${input}")" && pwd)/$(basename "${input}")"

if ! command -v lmp > /dev/null 2>&1; then
  echo "compare.sh: lmp not found; installing the Debian package lammps" >&2
  if [[ $(id -u) -ne 0 ]]; then echo "compare.sh: error: need root to apt-get install lammps" >&2; exit 2; fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y lammps > /dev/null
fi

if [[ -z "${GRANLC:-}" ]]; then
  GRANLC=""
  for cand in "${repo}/build/granlc" $(ls -t "${repo}"/build-*/granlc 2> /dev/null); do
    [[ -x "${cand}" ]] && { GRANLC="${cand}"; break; }
  done
fi

tmp="$(mktemp -d /tmp/granlc-lammps-XXXXXX)"
if [[ "${KEEP:-0}" == 1 ]]; then echo "compare.sh: working directory ${tmp}" >&2; else trap 'rm -rf "${tmp}"' EXIT; fi
cd "${tmp}"
export OMP_NUM_THREADS=1

# ---- LAMMPS run 1: the unmodified input, timed ----------------------------------------
echo "compare.sh: LAMMPS $(lmp -h | sed -n 's/^Large-scale.* - \(.*\)$/\1/p' | head -1), ${steps} steps, 1 thread ..." >&2
lmp -in "${input}" -var steps "${steps}" -log none > lammps_timing.out 2>&1 ||
  { tail -20 lammps_timing.out >&2; echo "compare.sh: error: lmp failed" >&2; exit 3; }
[[ -f initial.data ]] || { echo "compare.sh: error: LAMMPS wrote no initial.data" >&2; exit 3; }

# ---- LAMMPS run 2: a copy written here with thermo every 500 steps, the mean coordination
# (compute contact/atom: touching pairs, r < r_i + r_j) and the pressure tensor with the
# streaming velocity removed from its kinetic part (compute temp/deform), for comparison
# with granlc's P_yy (docs/dem.md: kinetic part of the peculiar velocity).
mkdir -p measure && cd measure
sed -e 's/^thermo[[:space:]]\+[0-9]\+[[:space:]]*$/thermo 500/' \
    -e 's/^thermo_style.*$/compute cn all contact\/atom\ncompute zmean all reduce ave c_cn\ncompute tdef all temp\/deform\ncompute pdef all pressure tdef\nthermo_style custom step atoms pxx pyy pzz pxy ke c_zmean c_pdef[2] c_pdef[4]/' \
    "${input}" > in.measure
grep -q 'c_zmean' in.measure || { echo "compare.sh: error: could not add the coordination compute to the input" >&2; exit 3; }
lmp -in in.measure -var steps "${steps}" -log none > lammps_measure.out 2>&1 ||
  { tail -20 lammps_measure.out >&2; echo "compare.sh: error: lmp (measurement run) failed" >&2; exit 3; }
cd ..

# ---- the restitution LAMMPS's `damping tsuji` really gives -----------------------------
# Tsuji's polynomial α(e) inside η_n = α √(m* k_n a) makes a head-on Hertz collision (tensile
# force kept, as LAMMPS does) return e ≈ 0.235 when 0.1 is asked for (docs/lammps.md;
# tests/dem/test_dem_lammps_io.cpp checks it three ways). Measured here by a LAMMPS two-sphere
# collision with the benchmark's pair_coeff, so that granlc can be given the same damping
# (MATCH_DAMPING=1, default) or the nominal e = 0.1 (MATCH_DAMPING=0).
e_nominal=$(sed -n 's/^pair_coeff.*hertz\/material[[:space:]]\+[0-9.eE+-]\+[[:space:]]\+\([0-9.eE+-]\+\).*/\1/p' "${input}" | head -1)
[[ -n "${e_nominal}" ]] || { echo "compare.sh: error: no 'hertz/material E e nu' pair_coeff in ${input}" >&2; exit 3; }
mkdir -p two && cd two
cat > in.two << TWO
units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single -0.51 0 0
create_atoms 1 single 0.51 0 0
set group all diameter 1.0
set group all density 1.0
group a id 1
group b id 2
velocity a set 0.5 0 0
velocity b set -0.5 0 0
pair_style granular
pair_coeff * * hertz/material 89443 ${e_nominal} 0.3 tangential mindlin NULL 0.0 0.5 damping tsuji
neighbor 0.2 bin
fix 1 all nve/sphere
timestep 0.00001
variable dv equal vx[2]-vx[1]
thermo_style custom step v_dv
thermo_modify format float %.12g
thermo 60000
run 60000
TWO
lmp -in in.two -log none > two.out 2>&1 || { tail -5 two.out >&2; echo "compare.sh: error: two-sphere lmp run failed" >&2; exit 3; }
e_lammps=$(awk '$1 == 60000 { print $2 }' two.out)
cd ..
if [[ "${MATCH_DAMPING:-1}" == 1 ]]; then e_granlc="${e_lammps}"; else e_granlc="${e_nominal}"; fi
echo "compare.sh: LAMMPS damping tsuji with e = ${e_nominal} returns e = ${e_lammps} in a head-on collision; granlc runs with e = ${e_granlc}" >&2
echo "${e_nominal} ${e_lammps} ${e_granlc}" > restitution.txt

# ---- granlc: the same grains from initial.data -----------------------------------------
# Adapt here to `granlc dem --help` (engineer B's DemConfig): constant volume, the data
# file's box, shear rate 0.1, dt 5e-4, E from κ = 2000 (E = κ^{3/2} P = 89443), ν = 0.3,
# e as LAMMPS really applies it (above) with tensile forces kept (as LAMMPS), μp = 0.5, no
# tangential damping. Neighbour skin 0.2 as LAMMPS's `neighbor 0.2 bin` (granlc's default is
# 0.3; 0.2 is ~5 % faster on this dense packing, docs/lammps.md). SKIN=... overrides it.
granlc_run() {  # $1 threads, $2 output file; writes granlc_$1.json and granlc_$1.err
  local threads="$1" out="$2"
  "${GRANLC}" dem --read-data initial.data --mode volume --shear-rate 0.1 --dt 5e-4 \
    --shear-steps "${steps}" --kappa 2000 --poisson 0.3 --restitution "${e_granlc}" --tensile keep --mu 0.5 \
    --skin "${SKIN:-0.2}" --threads "${threads}" --checkpoint-interval 0 --out "${out}" --json \
    > "granlc_${threads}.json" 2> "granlc_${threads}.err"
}
# libgomp's default spin-waiting at barriers makes a 2-thread run collapse when other
# processes share the 2 cores (measured: 0.08x of one thread, or no progress for minutes);
# passive waiting avoids that but costs ~60 µs per parallel region on this VM (0.47x on a
# quiet machine). A short spin, GOMP_SPINCOUNT=2000, keeps 1.54x quiet and ~0.5x under load
# (docs/lammps.md, "Performance"). Read by libgomp at program load, so it is set here, for
# the granlc runs only (LAMMPS runs without OpenMP threads); an OMP_WAIT_POLICY or
# GOMP_SPINCOUNT given by the caller is kept.
if [[ -z "${OMP_WAIT_POLICY:-}" && -z "${GOMP_SPINCOUNT:-}" ]]; then export GOMP_SPINCOUNT=2000; fi
have_granlc=0
if [[ -n "${GRANLC}" ]] && "${GRANLC}" --help 2> /dev/null | grep -qE '^ +dem( |$)'; then
  have_granlc=1
  for t in 1 2; do
    echo "compare.sh: granlc dem (${GRANLC}), ${steps} steps, ${t} thread(s) ..." >&2
    start=$(date +%s.%N)
    if ! OMP_NUM_THREADS="${t}" granlc_run "${t}" "granlc_${t}.h5"; then
      tail -5 "granlc_${t}.err" >&2
      echo "compare.sh: granlc dem failed (see above); the table shows LAMMPS only" >&2
      have_granlc=0
      break
    fi
    end=$(date +%s.%N)
    echo "${start} ${end}" > "granlc_${t}.wall"
  done
else
  echo "compare.sh: no granlc with a 'dem' command found (set GRANLC=...); the table shows LAMMPS only" >&2
fi

# ---- parse and print ---------------------------------------------------------------------
"${py}" - "${steps}" "${have_granlc}" << 'EOF'
import json, math, os, re, sys

steps = int(sys.argv[1]); have_granlc = sys.argv[2] == "1"

def lammps(path):
    text = open(path).read()
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text)
    perf = re.search(r"([0-9.eE+-]+) timesteps/s", text)
    if not loop or not perf:
        sys.exit(f"compare.sh: error: no 'Loop time'/'timesteps/s' in {path}")
    rows, header, names = [], None, []
    for line in text.splitlines():
        t = line.split()
        if t[:2] == ["Step", "Atoms"]:
            header = names = t; continue
        if header and len(t) == len(header):
            try: rows.append([float(x) for x in t])
            except ValueError: header = None
        elif header and t[:2] == ["Loop", "time"]:
            header = None
    cols = {name: [r[i] for r in rows] for i, name in enumerate(names)}
    return dict(loop=float(loop.group(1)), steps=int(loop.group(3)), rate=float(perf.group(1)), cols=cols)

def mean_second_half(step, values):
    v = [x for s, x in zip(step, values) if s > steps / 2]
    if not v: return float("nan"), float("nan")
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / max(len(v) - 1, 1))
    return m, sd / math.sqrt(len(v))  # naive standard error (correlated samples: a lower bound)

run1 = lammps("lammps_timing.out")
run2 = lammps("measure/lammps_measure.out")
c = run2["cols"]
L = dict(rate=run1["rate"], loop=run1["loop"],
         pyy=mean_second_half(c["Step"], c["Pyy"]), pxy=mean_second_half(c["Step"], c["Pxy"]),
         pyy_pec=mean_second_half(c["Step"], c["c_pdef[2]"]), pxy_pec=mean_second_half(c["Step"], c["c_pdef[4]"]),
         z=mean_second_half(c["Step"], c["c_zmean"]), rate2=run2["rate"])

G = {}
if have_granlc:
    import h5py
    for t in (1, 2):
        summary = {}
        try:
            summary = json.loads(open(f"granlc_{t}.json").read().strip().splitlines()[-1])
        except Exception:
            pass
        start, end = map(float, open(f"granlc_{t}.wall").read().split())
        rate = None
        for key in ("steps_per_second", "steps_per_s", "shear_steps_per_second"):
            if isinstance(summary.get(key), (int, float)): rate = float(summary[key]); break
        if rate is None: rate = steps / (end - start)  # wall time of the whole command (an underestimate)
        g = dict(rate=rate, wall=end - start)
        with h5py.File(f"granlc_{t}.h5", "r") as f:
            ts = f["timeseries"]
            shear = ts["stage"][:] == 2 if "stage" in ts else slice(None)
            strain = ts["strain"][:][shear]
            strain = strain - strain[0]
            half = strain > 0.5 * strain[-1]
            def second_half(values):
                v = list(values[shear][half])
                m = sum(v) / len(v)
                sd = math.sqrt(sum((x - m) ** 2 for x in v) / max(len(v) - 1, 1))
                return m, sd / math.sqrt(len(v))
            g["pyy"] = second_half(ts["Pyy"][:])
            g["z"] = second_half(ts["coordination"][:])
            # docs/dem.md: sigma_xy = -P_xy, so P_xy = -sigma_xy (LAMMPS's pxy sign)
            g["pxy"] = second_half(-ts["sigma_xy"][:])
        G[t] = g

def fmt(mse):
    m, se = mse
    return f"{m:10.4f} ± {se:6.4f}" if not math.isnan(m) else "       n/a"

e_nom, e_lmp, e_gr = open("restitution.txt").read().split()
print()
print(f"LAMMPS peer benchmark: {steps} steps, 2048 spheres, constant volume, shear rate 0.1, dt 5e-4")
print("averages over the second half of the run (LAMMPS: thermo every 500 steps of a second run with")
print("contact/atom and temp/deform added; ± is the naive standard error of correlated samples)")
print()
print(f"{'':34s}{'LAMMPS':>20s}{'granlc (1 thread)':>22s}")
gr = G.get(1, {})
print(f"{'steps/s (1 thread)':34s}{L['rate']:20.1f}{gr.get('rate', float('nan')):22.1f}")
print(f"{'mean coordination Z':34s}{fmt(L['z']):>20s}{fmt(gr.get('z', (math.nan, math.nan))):>22s}")
print(f"{'P_yy (LAMMPS thermo pyy)':34s}{fmt(L['pyy']):>20s}{fmt(gr.get('pyy', (math.nan, math.nan))):>22s}")
print(f"{'P_yy, peculiar kinetic part':34s}{fmt(L['pyy_pec']):>20s}{'(same as above)':>22s}")
print(f"{'P_xy (= -sigma_xy)':34s}{fmt(L['pxy']):>20s}{fmt(gr.get('pxy', (math.nan, math.nan))):>22s}")
print(f"{'P_xy, peculiar kinetic part':34s}{fmt(L['pxy_pec']):>20s}")
print()
print(f"restitution: LAMMPS asked e = {e_nom} (damping tsuji), which returns e = {e_lmp} head-on; granlc e = {e_gr}")
print(f"LAMMPS loop time {L['loop']:.3f} s; the measurement run (extra computes) did {L['rate2']:.1f} steps/s")
if have_granlc:
    ratio = G[1]["rate"] / L["rate"]
    print(f"ratio granlc/LAMMPS (1 thread): {ratio:.3f}   (target >= 1.5: {'met' if ratio >= 1.5 else 'MISSED'})")
    print(f"granlc 2 threads: {G[2]['rate']:.1f} steps/s, speed-up over 1 thread {G[2]['rate'] / G[1]['rate']:.3f}")
    print(f"granlc wall time of the whole command: {G[1]['wall']:.2f} s (1 thread), {G[2]['wall']:.2f} s (2 threads)")
else:
    print("granlc: not run (no 'granlc dem' available)")
print()
print("Sign conventions: LAMMPS's pressure tensor is P_ab = [sum m v_a v_b + sum r_ij,a F_ij,b]/V with")
print("r_ij = x_i - x_j and F_ij the force on i, compressive positive: the same tensor as docs/dem.md")
print("(d = x_j - x_i with the force on j), so P_xy(granlc) is compared with pxy directly and both are")
print("negative when the packing resists the shear (sigma_xy = -P_xy > 0). LAMMPS's thermo pyy/pxy use")
print("total velocities (streaming included) in the kinetic part, granlc peculiar ones; v_y has no")
print("streaming part, so P_yy agrees either way; the temp/deform rows are the like-for-like P_xy.")
EOF
