#!/usr/bin/python3
"""Compact analysis of a granlc dem run for the LIGGGHTS comparison (docs/liggghts.md).

    /usr/bin/python3 bench/liggghts/summarize_granlc.py GRANLC RUN.h5 [RUN.json] > SUMMARY.json

GRANLC is the granlc executable: `granlc analyze RUN.h5 --json` re-measures the run (the
current D_r estimator, docs/rotational-diffusion.md); the summary adds the window means of
the time series granlc's analysis does not average (sliding_fraction, coordination), the
run's configuration, its wall time and speed (from the run's `granlc dem --json` line RUN.json,
when given) and the time series
thinned to every 0.1 strain (strain, phi, S2, eta_deg, Pyy, mu_eff). No trajectories.
"""
import json
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    granlc, run = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run([granlc, "analyze", run, "--out", tmp + "/a.h5", "--json", "--quiet"],
                             capture_output=True, text=True, check=True).stdout
    analysis = json.loads(out)
    for dup in ("config", "config_toml"):  # the run's /config below holds them
        analysis.pop(dup, None)
    with h5py.File(run, "r") as f:
        cfg = {k: (v.decode() if isinstance(v, bytes) else v.item() if hasattr(v, "item") else v)
               for k, v in f["/config"].attrs.items()}
        ts = {k: f["timeseries"][k][:] for k in f["timeseries"].keys()}
        wall = None
    speed = None
    if len(sys.argv) > 3:
        with open(sys.argv[3]) as fh:
            dem = json.load(fh)
        wall, speed = dem.get("wall_seconds"), dem.get("steps_per_second")
    shear = ts["stage"] == 2
    window = shear & (ts["strain"] >= float(cfg["strain-stats"]) - 1e-9)
    means = {}
    for key in ("sliding_fraction", "coordination", "phi", "mu_eff", "Pyy"):
        x = ts[key][window]
        means[key] = float(np.mean(x))
        # naive error of the mean of 10 blocks (the samples are correlated)
        blocks = np.array_split(x, 10)
        means[key + "_err"] = float(np.std([b.mean() for b in blocks], ddof=1) / np.sqrt(len(blocks)))
    thin = shear & (np.abs(ts["strain"] / 0.1 - np.round(ts["strain"] / 0.1)) < 0.051)
    series = {k: [round(float(v), 6) for v in ts[k][thin]] for k in ("strain", "phi", "S2", "eta_deg", "Pyy", "mu_eff")}
    json.dump({"run": run, "config": cfg, "analysis": analysis, "window_means": means, "wall_seconds": wall, "steps_per_second": speed,
               "timeseries_every_0.1": series}, sys.stdout, indent=1, default=str)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
