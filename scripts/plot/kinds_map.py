"""Figures of `granlc map` files (docs/map.md): the regime map and the Π collapse.

A map file holds /map/{alpha, mu} and per-point arrays [n_alpha x n_mu] of both sweeps
(/map/up/*, /map/down/*); the attribute /map@calibration names the calibration table, whose
runs (/calibration/runs/NNN: alpha, mu, Pi, S2, S2eq) are the DEM points overlaid.
"""
import math
import os

import h5py
import matplotlib.colors as mcolors
import matplotlib.ticker as mticker
import numpy as np

from errors import InputError
from style import Plot


def _map_arrays(run):
    if "map/alpha" not in run.h5:
        raise InputError(f"{run.path}: not a granlc map file (no /map/alpha; needed for --kind {run.kind})")
    g = run.h5["map"]
    a = np.asarray(g["alpha"][()], dtype=float)
    m = np.asarray(g["mu"][()], dtype=float)
    up = {k: np.asarray(g["up"][k][()], dtype=float) for k in ("S2", "S2eq", "Pi", "Pe", "relative_deviation",
                                                               "sqrt_jsd")}
    state = np.asarray(g["state"][()])
    names = g["state"].attrs["states"]
    names = (names.decode() if isinstance(names, bytes) else str(names)).split(",")
    return a, m, up, state, names


def _table_runs(run):
    """(alpha, mu, Pi, relative deviation) of the DEM runs of the map's calibration table."""
    attr = run.h5["map"].attrs.get("calibration")
    if attr is None:
        return []
    path = attr.decode() if isinstance(attr, bytes) else str(attr)
    for cand in (path, os.path.join(os.path.dirname(os.path.abspath(run.path)), path)):
        if os.path.exists(cand):
            path = cand
            break
    else:
        run_note = f"calibration table {path} not found: no DEM points drawn"
        run.notes = getattr(run, "notes", []) + [run_note]
        return []
    out = []
    with h5py.File(path, "r") as t:
        for name in t["calibration/runs"]:
            r = t["calibration/runs"][name]
            get = lambda k: float(np.asarray(r[k][()]).ravel()[0]) if k in r else float("nan")
            s2, s2eq = get("S2"), get("S2eq")
            dev = abs(s2 - s2eq) / s2 if s2 > 0 else float("nan")
            out.append((get("alpha"), get("mu"), get("Pi"), dev))
    return out


def _edges(v, log):
    v = np.asarray(v, dtype=float)
    if v.size == 1:
        return np.array([v[0] * 0.9, v[0] * 1.1]) if log else np.array([v[0] - 0.5, v[0] + 0.5])
    x = np.log(v) if log else v
    mid = 0.5 * (x[1:] + x[:-1])
    e = np.concatenate([[x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]])
    return np.exp(e) if log else e


def regime_map(runs, width, height, dpi, job):
    run = runs[0]
    a, m, up, state, names = _map_arrays(run)
    positive = m[m > 0]
    if positive.size == 0:
        raise InputError(f"{run.path}: every mu_p of the map is 0; the map needs a logarithmic mu_p axis")
    mu_plot = np.where(m > 0, m, positive.min() / 10.0)
    ae, me = _edges(a, False), _edges(mu_plot, True)
    p = Plot("map", width, height or 2.6, ncols=3, dpi=dpi)
    dem = _table_runs(run)
    # Panel 0: the paper's Pi (log colour) with its Pi = 1 contour; Pe where Pi is undefined.
    ax = p.ax(0)
    pi = up["Pi"]
    defined = np.isfinite(pi) & (pi > 0)
    pe = np.where(defined, np.nan, up["Pe"])
    if np.any(np.isfinite(pe) & (pe > 0)):
        ax.pcolormesh(ae, me, pe.T, cmap="Greys", norm=mcolors.LogNorm(), shading="flat", alpha=0.45)
    if np.any(defined):
        mesh = ax.pcolormesh(ae, me, np.where(defined, pi, np.nan).T, cmap="viridis", norm=mcolors.LogNorm(),
                             shading="flat")
        cb = p.fig.colorbar(mesh, ax=ax, pad=0.02, fraction=0.07)
        cb.ax.yaxis.set_minor_formatter(mticker.LogFormatter(labelOnlyBase=False, minor_thresholds=(2, 0.4)))
        cb.set_label(r"$\Pi$ (grey: Pe where $S_2^{eq}=0$)")
        if np.nanmin(pi) < 1.0 < np.nanmax(pi) and a.size > 1 and m.size > 1:
            ax.contour(a, mu_plot, np.where(defined, pi, np.nan).T, levels=[1.0], colors="w", linewidths=1.2)
    # Panels 1, 2: |S2 - S2eq|/S2 and sqrt JSD.
    for i, (key, label, cmap) in enumerate((("relative_deviation", r"$|S_2-S_2^{eq}|/S_2$", "magma"),
                                            ("sqrt_jsd", r"$\sqrt{\mathrm{JSD}}$ vs equilibrium", "magma"))):
        axi = p.ax(i + 1)
        mesh = axi.pcolormesh(ae, me, up[key].T, cmap=cmap, shading="flat", vmin=0.0)
        cb = p.fig.colorbar(mesh, ax=axi, pad=0.02, fraction=0.07)
        cb.set_label(label)
    multistable = names.index("multistable") if "multistable" in names else -1
    for i in range(3):
        axi = p.ax(i)
        axi.set_yscale("log")
        if dem:
            axi.scatter([d[0] for d in dem], [d[1] if d[1] > 0 else positive.min() / 10.0 for d in dem], s=14,
                        marker="o", facecolors="none", edgecolors="r", linewidths=0.8, label="DEM runs")
        ii, jj = np.nonzero(state == multistable)
        if ii.size:
            axi.scatter(a[ii], mu_plot[jj], marker="x", s=10, c="c", label="multistable")
        p.label(i, r"aspect ratio $\alpha$", r"friction $\mu_p$" if i == 0 else "")
        p.panels[i]["ylabel"] = r"friction $\mu_p$"
    if dem or multistable >= 0:
        p.ax(0).legend(loc="lower left", fontsize="x-small")
    for i, key in enumerate(("Pi", "relative_deviation", "sqrt_jsd")):
        for ia, av in enumerate(a):
            p.add(i, f"alpha={av:g}", [av] * m.size, list(m), z=list(up[key][ia]))
    for d in dem:
        p.add(0, "DEM", [d[0]], [d[1]], z=[d[2]])
    p.note("model: the up sweep of the map; Pi uses the grains' rotation (table's two-state law)")
    if getattr(run, "notes", None):
        for n in run.notes:
            p.note(n)
    return p


def pi_collapse(runs, width, height, dpi, job):
    p = Plot("pi-collapse", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    markers = {"spheroid": "o", "rod": "s"}
    for run in runs:
        a, m, up, state, names = _map_arrays(run)
        shape = run.h5["config"].attrs.get("shape", b"auto")
        shape = shape.decode() if isinstance(shape, bytes) else str(shape)
        for ia, av in enumerate(a):
            pi, dev = up["Pi"][ia], up["relative_deviation"][ia]
            ok = np.isfinite(pi) & np.isfinite(dev) & (pi > 0)
            if np.count_nonzero(ok) >= 2:
                ax.plot(pi[ok], dev[ok], "-", lw=0.8, alpha=0.7, label=f"model α={av:g}" if a.size <= 8 else None)
                p.add(0, f"model alpha={av:g}", list(pi[ok]), list(dev[ok]))
        dem = [d for d in _table_runs(run) if math.isfinite(d[2]) and d[2] > 0 and math.isfinite(d[3])]
        if dem:
            ax.scatter([d[2] for d in dem], [d[3] for d in dem], marker=markers.get(shape, "o"), s=16,
                       facecolors="none", edgecolors="k", linewidths=0.8, label=f"DEM ({os.path.basename(run.path)})")
            p.add(0, "DEM", [d[2] for d in dem], [d[3] for d in dem])
    ax.set_xscale("log")
    ax.axvline(1.0, color="0.6", lw=0.8, ls="--")
    ax.legend(loc="upper left", fontsize="x-small")
    p.label(0, r"$\Pi$", r"$|S_2-S_2^{eq}|/S_2$")
    p.note("lines: the model along each alpha row of the map (up sweep); markers: the table's DEM runs")
    return p
