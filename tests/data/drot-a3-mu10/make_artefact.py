#!/usr/bin/env python3
"""The compact artefact of the high-friction run in this folder (README.md) from its run file.

Usage: /usr/bin/python3 make_artefact.py RUN.h5 [OUTDIR]
Writes strain.txt, oacf_per_origin.txt (all grains) and orientation_subset.i16 (every 4th grain).
"""
import sys
import h5py
import numpy as np

run = sys.argv[1]
out = sys.argv[2] if len(sys.argv) > 2 else "."
with h5py.File(run, "r") as f:
    strain = f["/snapshots/strain"][()]
    u = f["/snapshots/orientation"][()]  # (frames, grains, 3) float32, grains in id order
frames, grains, _ = u.shape
ud = u.astype(np.float64)
ud /= np.linalg.norm(ud, axis=2)[..., None]
np.savetxt(f"{out}/strain.txt", strain, fmt="%.9f",
           header=f"snapshot strains of {run.split('/')[-1]}: {frames} frames")
# (1/N) sum_i (u_i(o) . u_i(o + l))^2 for every lag l = 1 .. floor((frames - 1) / 2) and origin o = 0 .. frames - 1 - l.
L = (frames - 1) // 2
with open(f"{out}/oacf_per_origin.txt", "w") as t:
    t.write(f"# per-origin orientational autocorrelation of all {grains} grains: each line is a lag l (frames),\n"
            f"# then (1/N) sum_i (u_i(o).u_i(o+l))^2 for origins o = 0 .. {frames - 1} - l; {frames} frames\n")
    for l in range(1, L + 1):
        vals = [np.mean(np.sum(ud[o] * ud[o + l], axis=1) ** 2) for o in range(frames - l)]
        t.write(f"{l} " + " ".join(f"{v:.7f}" for v in vals) + "\n")
# Every 4th grain, u quantised to int16 (u * 32767, rounded), little-endian, (frames, grains/4, 3).
sub = u[:, ::4, :].astype(np.float64)
sub /= np.linalg.norm(sub, axis=2)[..., None]
np.round(sub * 32767).astype("<i2").tofile(f"{out}/orientation_subset.i16")
print(f"{frames} frames, {grains} grains ({sub.shape[1]} in the subset), lags 1..{L}")
