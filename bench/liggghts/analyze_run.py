#!/usr/bin/env python3
"""Compact analysis of one LIGGGHTS run of in.shear_superquadric (no numpy needed).

usage: analyze_run.py OUTDIR --mu MU [--strain-stats 6]

Reads OUTDIR/thermo.txt (fix ave/time rows: step strain phi Pxx Pyy Pzz Pxy Pxz Pyz
Ncontacts Z Lx Ly Lz xy), OUTDIR/contacts.sq (dump local of pair/gran/local: id_i id_j
periodic, force on i (3), history (10: superquadric surface 7, Mindlin spring 3), delta)
and OUTDIR/import.json (granlc import --json), and prints one JSON object:

* thermo means over strain >= strain-stats, with block standard errors (10 blocks):
  phi, Pyy, Pxy, sigma_xy = -Pxy (LAMMPS's sign: Pxy < 0 resists the shear),
  mu_eff = <sigma_xy>/<Pyy>, Z;
* contact statistics over the dumped frames: Z = 2 n/N, and the sliding fraction, the
  fraction of contacts with |F_t| >= (1 - 1e-6) mu |F_n|.  LIGGGHTS's tangential force is
  -k_t s (s the spring, tangential damping off), s in the tangent plane, so
  |F_t| = |F . s/|s||, |F_n| = sqrt(|F|^2 - |F_t|^2); the compute's own force_normal /
  force_tangential split uses the centre line, which is not the normal of a spheroid
  contact, so it is not used;
* the import's S2, S4, eta, phi, omega_tilde, dr, ... copied from import.json.
"""
import argparse
import json
import math
import os
import sys


def block_mean(xs, nblocks=10):
    n = len(xs)
    if n == 0:
        return float("nan"), float("nan")
    m = sum(xs) / n
    if n < 2 * nblocks:
        if n < 2:
            return m, float("nan")
        var = sum((x - m) ** 2 for x in xs) / (n - 1)
        return m, math.sqrt(var / n)
    size = n // nblocks
    bm = [sum(xs[i * size:(i + 1) * size]) / size for i in range(nblocks)]
    mb = sum(bm) / nblocks
    var = sum((b - mb) ** 2 for b in bm) / (nblocks - 1)
    return m, math.sqrt(var / nblocks)


def read_thermo(path):
    cols = None
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                words = line[1:].split()
                if words and words[0] == "TimeStep":
                    cols = words
                continue
            w = line.split()
            if w:
                rows.append([float(x) for x in w])
    return cols, rows


# |F_t| >= t mu |F_n| for these t as well: with 6-digit contact dumps (runs before the deck's
# 17-digit contacts format) the ratio is uncertain by ~1e-6/mu
THRESHOLDS = (1 - 1e-4, 1 - 1e-3, 0.99)


def read_contacts(path, mu, natoms):
    frames = []
    with open(path) as f:
        lines = iter(f)
        for line in lines:
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(next(lines))
            next(lines)  # ITEM: NUMBER OF ENTRIES
            n = int(next(lines))
            hdr = next(lines)
            while not hdr.startswith("ITEM: ENTRIES"):
                hdr = next(lines)
            nslide = 0
            ncont = 0
            ratios = []
            nthr = [0] * len(THRESHOLDS)
            for _ in range(n):
                w = [float(x) for x in next(lines).split()]
                fx, fy, fz = w[3:6]
                sx, sy, sz = w[13:16]
                delta = w[16]
                if delta <= 0:
                    continue
                ncont += 1
                f2 = fx * fx + fy * fy + fz * fz
                s = math.sqrt(sx * sx + sy * sy + sz * sz)
                ft = abs(fx * sx + fy * sy + fz * sz) / s if s > 0 else 0.0
                fn = math.sqrt(max(f2 - ft * ft, 0.0))
                if s > 0 and ft >= (1 - 1e-6) * mu * fn:
                    nslide += 1
                for k, t in enumerate(THRESHOLDS):
                    if s > 0 and ft >= t * mu * fn:
                        nthr[k] += 1
            frames.append((step, ncont, nslide, nthr))
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("outdir")
    ap.add_argument("--mu", type=float, required=True)
    ap.add_argument("--strain-stats", type=float, default=6.0)
    a = ap.parse_args()
    out = {}
    setup = {}
    logp = os.path.join(a.outdir, "log.liggghts")
    if os.path.exists(logp):
        with open(logp) as f:
            for line in f:
                w = line.split()
                if len(w) >= 3 and w[0] == "SETUP":
                    setup[w[1]] = " ".join(w[2:])
    out["setup"] = setup
    natoms = int(float(setup.get("grains", setup.get("N", "0")).split()[0]))

    cols, rows = read_thermo(os.path.join(a.outdir, "thermo.txt"))
    idx = {c: i for i, c in enumerate(cols)}
    win = [r for r in rows if r[idx["v_strain"]] >= a.strain_stats - 1e-9]
    th = {"rows_in_window": len(win),
          "strain_range": [win[0][idx["v_strain"]], win[-1][idx["v_strain"]]] if win else None}
    for key, name in (("v_phi", "phi"), ("v_Pyy", "Pyy"), ("v_Pxy", "Pxy"), ("v_Pxx", "Pxx"),
                      ("v_Pzz", "Pzz"), ("v_Z", "Z"), ("v_vLy", "Ly")):
        m, e = block_mean([r[idx[key]] for r in win])
        th[name] = m
        th[name + "_err"] = e
    th["sigma_xy"] = -th["Pxy"]
    th["sigma_xy_err"] = th["Pxy_err"]
    th["mu_eff"] = th["sigma_xy"] / th["Pyy"]
    th["mu_eff_err"] = abs(th["mu_eff"]) * math.hypot(th["Pxy_err"] / th["Pxy"], th["Pyy_err"] / th["Pyy"])
    out["thermo"] = th

    cpath = os.path.join(a.outdir, "contacts.sq")
    if os.path.exists(cpath):
        frames = read_contacts(cpath, a.mu, natoms)
        with open(cpath) as f:
            for line in f:
                if not line.startswith("ITEM") and len(line.split()) == 17:
                    digits = max(len(w.replace("-", "").replace(".", "").split("e")[0].lstrip("0")) for w in line.split()[3:])
                    break
        fr = [x for x in frames]
        if fr and natoms:
            z = [2.0 * nc / natoms for _, nc, _, _ in fr]
            sl = [ns / nc for _, nc, ns, _ in fr if nc > 0]
            thr = {}
            for k, t in enumerate(THRESHOLDS):
                m_, e_ = block_mean([nt[k] / nc for _, nc, _, nt in fr if nc > 0])
                thr[f"{t:.6g}"] = [m_, e_]
            zm, ze = block_mean(z)
            sm, se = block_mean(sl)
            out["contacts"] = {"frames": len(fr), "Z": zm, "Z_err": ze,
                               "sliding_fraction": sm, "sliding_fraction_err": se,
                               "criterion": "|F_t| >= (1-1e-6) mu |F_n|, F_t = F.s/|s| (s the Mindlin spring)",
                               "sliding_fraction_at_threshold": thr,
                               "digits": digits}
    ip = os.path.join(a.outdir, "import.json")
    if os.path.exists(ip):
        with open(ip) as f:
            txt = f.read().strip()
        try:
            out["import"] = json.loads(txt.splitlines()[-1]) if txt else None
        except json.JSONDecodeError:
            out["import"] = txt
    wp = os.path.join(a.outdir, "wall.txt")
    if os.path.exists(wp):
        out["wall_seconds"] = float(open(wp).read())
    json.dump(out, sys.stdout, indent=1, sort_keys=True)
    print()


if __name__ == "__main__":
    main()
