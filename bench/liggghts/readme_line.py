#!/usr/bin/env python3
"""One markdown table row of data/liggghts/README.md from a run's compact files.

usage: readme_line.py DIR   (DIR holds summary.json and setup.txt of run-authors.sh)
Columns: run | S2 | S4 | eta (deg) | phi | omega~ | mu_eff | D~r | sliding | Z | wall (s)
(S2, S4, eta, phi, omega~, D~r from granlc import; mu_eff, Z from the thermo table; sliding
fraction from the contact dumps.)"""
import json
import math
import os
import sys


def f(x, e=None, nd=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    s = f"{x:.{nd}g}"
    if e is not None and not (isinstance(e, float) and math.isnan(e)):
        s += f" ± {e:.2g}"
    return s


d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
imp = s.get("import") or {}
th = s.get("thermo", {})
co = s.get("contacts", {})
g = lambda k: (imp.get(k), imp.get(k + "_err"))
row = [os.path.basename(os.path.normpath(d)),
       f(*g("S2")), f(*g("S4")), f(*g("eta_deg")), f(*g("phi")), f(*g("omega_tilde")),
       f(th.get("mu_eff"), th.get("mu_eff_err")), f(*g("dr")),
       f(co.get("sliding_fraction"), co.get("sliding_fraction_err")),
       f(th.get("Z"), th.get("Z_err")), f(s.get("wall_seconds"), nd=5)]
print("| " + " | ".join(row) + " |")
