#!/usr/bin/python3
"""The side-by-side table of docs/liggghts.md from compact run summaries.

    /usr/bin/python3 bench/liggghts/table.py data/granlc-authors/*.json

Groups the summaries (bench/liggghts/summarize_granlc.py) by (alpha, mu, coulomb-normal,
dt-fraction) and
prints, per group, the mean over seeds and its error σ/√n from the seed scatter (n the number
of seeds; a single seed prints the run's own block-averaged error in brackets). Of several
summaries of one seed (a rerun) the last one named on the command line counts.
"""
import json
import math
import sys
from collections import defaultdict

KEYS = [("S2", "S2"), ("S4", "S4"), ("eta_deg", "η [°]"), ("r", "r"), ("phi", "φ"), ("omega_tilde", "ω̃"),
        ("mu_eff", "μ_eff"), ("dr", "D̃_r"), ("sliding_fraction", "sliding")]


def value(d, key):
    if key == "sliding_fraction":
        # runs of an engine without coulomb-normal counted every contact at its Coulomb limit
        # (tensile ones included): not the statistic |F_t| >= (1 - 1e-6) mu |F_n| of the table
        if "coulomb-normal" not in d["config"]:
            return None, None
        return d["window_means"][key], d["window_means"][key + "_err"]
    a = d["analysis"]
    return a[key], a.get(key + "_err", float("nan"))


def main():
    bySeed = {}
    for path in sys.argv[1:]:
        with open(path) as fh:
            d = json.load(fh)
        c = d["config"]
        variant = c.get("coulomb-normal", "positive")
        if float(c["dt-fraction"]) != 0.12:
            variant += f", dt-fraction {float(c['dt-fraction']):g}"
        bySeed[(float(c["alpha"]), float(c["mu"]), variant, int(c["seed"]))] = d
    groups = defaultdict(list)
    for (alpha, mu, variant, _), d in bySeed.items():
        groups[(alpha, mu, variant)].append(d)
    print("| α, μp, variant | seeds | " + " | ".join(label for _, label in KEYS) + " |")
    print("|---" * (len(KEYS) + 2) + "|")
    for (alpha, mu, variant), runs in sorted(groups.items()):
        cells = []
        for key, _ in KEYS:
            with_value = [r for r in runs if value(r, key)[0] is not None]
            xs = [value(r, key)[0] for r in with_value]
            n = len(xs)
            if n == 0:
                cells.append("—")
                continue
            m = sum(xs) / n
            if n > 1:
                sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
                cells.append(f"{m:.4g} ± {sd / math.sqrt(n):.2g}")
            else:
                cells.append(f"{m:.4g} ({value(with_value[0], key)[1]:.2g})" + ("" if n == len(runs) else f" [{n} seed]"))
        print(f"| {alpha:g}, {mu:g}, {variant} | {len(runs)} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
