"""Figure kinds over a set of runs (a sweep in α and μp): s2-alpha, phi-alpha (paper
Fig. 1b, c), omega-mu (Fig. 2a), pi-mu (Fig. 2c), deviation (Fig. 4), jsd-map (SI) and
biaxiality (SI). The Jeffery references come from solver/reference/JefferyReference (job file
"jeffery_curve"); Π and S2eq from the equilibrium theory of each run (runs.py)."""
import math
import warnings

import numpy as np

from errors import InputError
from style import (Plot, alpha_colour, mu_colour, mu_colourbar, mu_norm, set_mu_axis)


def _alphas(runs):
    return sorted({r.alpha for r in runs})


def _by_alpha(runs):
    groups = {}
    for r in runs:
        groups.setdefault(r.alpha, []).append(r)
    for a in groups:
        groups[a].sort(key=lambda r: r.mu)
    return sorted(groups.items())


def _jeffery(job, key):
    jc = job.get("jeffery_curve") or {}
    if not jc.get("alpha"):
        return None, None
    return np.asarray(jc["alpha"]), np.asarray(jc[key])


def _scatter_by_mu(p, i, runs, xs, ys, es, series_prefix=""):
    norm = mu_norm([r.mu for r in runs])
    ax = p.ax(i)
    for r, x, y, e in zip(runs, xs, ys, es):
        if x is None or y is None:
            continue
        ax.errorbar([x], [y], yerr=None if e is None or math.isnan(e) else [e], fmt="o", ms=3,
                    color=mu_colour(r.mu, norm), elinewidth=0.6, capsize=1)
        p.add(i, series_prefix + r.name, [x], [y], [e], z=r.mu)
    return norm


def s2_alpha(runs, width, height, dpi, job):
    p = Plot("s2-alpha", width, height or 2.6, dpi=dpi)
    xs = [r.alpha for r in runs]
    ys = [r.scalar("observables/S2") for r in runs]
    es = [r.err("observables/S2") for r in runs]
    norm = _scatter_by_mu(p, 0, runs, xs, ys, es)
    ja, js = _jeffery(job, "S2")
    if ja is not None:
        p.ax().plot(ja, js, "-", color="0.5", lw=1.2, label="Jeffery (isolated)")
        p.add(0, "Jeffery", ja, js)
        p.ax().legend(loc="lower right")
    p.label(0, r"aspect ratio $\alpha$", r"$S_2$")
    mu_colourbar(p, p.ax(), norm)
    return p


def phi_alpha(runs, width, height, dpi, job):
    p = Plot("phi-alpha", width, height or 2.6, dpi=dpi)
    xs = [r.alpha for r in runs]
    ph = [r.phi() for r in runs]
    norm = _scatter_by_mu(p, 0, runs, xs, [v for v, _ in ph], [e for _, e in ph])
    p.label(0, r"aspect ratio $\alpha$", r"packing fraction $\phi$")
    mu_colourbar(p, p.ax(), norm)
    return p


def two_state(mu, w0, winf, log_mut, k):
    """ω̃(μp) = ω0 + (ω∞ − ω0) S(μp), S = [1 + (μp/μt)^(−k)]^(−1), S(0) = 0 (docs/model.md §2.4)."""
    mu = np.asarray(mu, dtype=float)
    s = np.zeros_like(mu)
    pos = mu > 0
    s[pos] = 1.0 / (1.0 + (mu[pos] / 10.0 ** log_mut) ** (-k))
    return w0 + (winf - w0) * s


def fit_two_state(mus, ws, es):
    """Display fit (scipy curve_fit) of the two-state switch; None with fewer than five μp."""
    from scipy.optimize import curve_fit
    mus, ws = np.asarray(mus), np.asarray(ws)
    if len(set(mus.tolist())) < 5:
        return None
    pos = mus[mus > 0]
    p0 = [ws[np.argmin(mus)], ws[np.argmax(mus)], math.log10(np.median(pos)) if pos.size else -1.0, 1.75]
    sigma = np.asarray(es) if es is not None and np.all(np.isfinite(es)) and np.all(np.asarray(es) > 0) else None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            popt, _ = curve_fit(two_state, mus, ws, p0=p0, sigma=sigma, maxfev=20000,
                                bounds=([-np.inf, -np.inf, -6, 0.1], [np.inf, np.inf, 3, 20]))
    except (RuntimeError, ValueError):
        return None
    return popt


def omega_mu(runs, width, height, dpi, job):
    p = Plot("omega-mu", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    for gi, (a, rs) in enumerate(_by_alpha(runs)):
        c = alpha_colour(gi)
        mus = np.array([r.mu for r in rs])
        ws = np.array([r.scalar("observables/omega_tilde") for r in rs])
        es = np.array([r.err("observables/omega_tilde") for r in rs])
        ax.errorbar(mus, ws, yerr=None if np.all(np.isnan(es)) else es, fmt="o", ms=3, color=c,
                    elinewidth=0.6, capsize=1, label=fr"$\alpha$={a:g}")
        p.add(0, f"alpha={a:g}", mus, ws, es)
        popt = fit_two_state(mus, ws, es)
        if popt is not None:
            grid = np.concatenate([[0.0], np.logspace(-4, math.log10(max(mus.max(), 1e-3) * 2), 200)])
            fit = two_state(grid, *popt)
            ax.plot(grid, fit, "-", color=c, lw=0.8)
            p.add(0, f"alpha={a:g} two-state fit (w0={popt[0]:.4g} winf={popt[1]:.4g} "
                     f"mu_t={10 ** popt[2]:.4g} k={popt[3]:.3g})", grid, fit)
        else:
            p.note(f"alpha={a:g}: fewer than five mu_p values, no two-state fit")
        wj = 2 * a / (a * a + 1)
        ax.axhline(wj, color=c, ls="--", lw=0.7)
        p.add(0, f"alpha={a:g} Jeffery 2a/(a^2+1)", [0.0], [wj])
    set_mu_axis(ax)
    ax.set_xlim(left=-3e-4)  # mu_p = 0 at the left edge, no negative decades
    p.label(0, r"friction $\mu_p$", r"$\tilde\omega$")
    p.note("lines: two-state fits (display, scipy curve_fit); dashed: isolated Jeffery 2 alpha/(alpha^2+1)")
    ax.legend(loc="best")
    return p


def _pis(runs):
    out = []
    for r in runs:
        v, e = r.pi()
        out.append((v, e))
    return out


def pi_mu(runs, width, height, dpi, job):
    p = Plot("pi-mu", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    undefined = []
    for gi, (a, rs) in enumerate(_by_alpha(runs)):
        c = alpha_colour(gi)
        pts = [(r.mu, *r.pi()) for r in rs]
        undefined += [r.name for r, (_, v, _) in zip(rs, pts) if v is None]
        pts = [t for t in pts if t[1] is not None]
        if not pts:
            continue
        mus, vs, es = (np.array(x, dtype=float) for x in zip(*pts))
        ax.errorbar(mus, vs, yerr=None if np.all(np.isnan(es)) else es, fmt="o-", ms=3, lw=0.8,
                    color=c, elinewidth=0.6, capsize=1, label=fr"$\alpha$={a:g}")
        p.add(0, f"alpha={a:g}", mus, vs, es)
    if undefined:
        p.note("Pi undefined (S2eq = 0, isotropic theory) for: " + ", ".join(undefined))
    if not p.rows:
        raise InputError("--kind pi-mu: Pi is undefined for every input (isotropic equilibrium theory)")
    ax.axhline(1.0, color="k", lw=0.7, ls="--")
    p.add(0, "Pi = 1", [0.0], [1.0])
    set_mu_axis(ax)
    ax.set_xlim(left=-3e-4)
    ax.set_yscale("log")
    p.label(0, r"friction $\mu_p$", r"$\Pi$")
    ax.legend(loc="best")
    return p


def deviation(runs, width, height, dpi, job):
    p = Plot("deviation", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    norm = mu_norm([r.mu for r in runs])
    markers = "osD^v<>ph*"
    alphas = _alphas(runs)
    skipped = []
    for r in runs:
        pi, _ = r.pi()
        s2 = r.scalar("observables/S2")
        s2eq = r.need_theory("S2eq")
        if pi is None or s2 == 0:
            skipped.append(r.name)
            continue
        d = abs(s2 - s2eq) / abs(s2)
        ax.plot([pi], [max(d, 1e-6)], markers[alphas.index(r.alpha) % len(markers)],
                color=mu_colour(r.mu, norm), ms=3.5)
        p.add(0, r.name, [pi], [d], z=r.mu)
    if skipped:
        p.note("skipped (Pi undefined): " + ", ".join(skipped))
    for a in alphas:
        ax.plot([], [], markers[alphas.index(a) % len(markers)], color="0.4", label=fr"$\alpha$={a:g}")
    ax.axvline(1.0, color="0.5", lw=0.6, ls="--")
    ax.set_xscale("log")
    ax.set_yscale("log")
    p.label(0, r"$\Pi$", r"$|S_2 - S_2^{eq}|/S_2$")
    ax.legend(loc="best")
    mu_colourbar(p, ax, norm)
    return p


def jsd_map(runs, width, height, dpi, job):
    p = Plot("jsd-map", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    xs, ys, zs = [], [], []
    for r in runs:
        v = r.need_theory("sqrt_jsd")
        xs.append(r.alpha)
        ys.append(r.mu)
        zs.append(v)
        p.add(0, r.name, [r.alpha], [r.mu], z=v)
    sc = ax.scatter(xs, ys, c=zs, cmap="magma_r", vmin=0.0, vmax=max(zs + [1e-3]), marker="s", s=40,
                    edgecolors="0.3", linewidths=0.3)
    set_mu_axis(ax, "y")
    ax.margins(0.1)
    cb = p.fig.colorbar(sc, ax=ax, pad=0.02, fraction=0.06)
    cb.set_label(r"$\sqrt{\mathrm{JSD}}$ vs equilibrium")
    p.label(0, r"aspect ratio $\alpha$", r"friction $\mu_p$")
    p.note("z = sqrt(JSD) between the run's f_tilde and the Maier-Saupe/Parsons-Lee f_tilde at its alpha, phi")
    return p


def biaxiality(runs, width, height, dpi, job):
    p = Plot("biaxiality", width, height or 2.2, ncols=2, dpi=dpi)
    rs_ = [r.scalar("observables/r") for r in runs]
    es = [r.err("observables/r") for r in runs]
    norm = _scatter_by_mu(p, 0, runs, [r.alpha for r in runs], rs_, es)
    ja, jr = _jeffery(job, "r")
    if ja is not None:
        p.ax(0).plot(ja, jr, "-", color="0.5", lw=1.0, label="Jeffery")
        p.add(0, "Jeffery", ja, jr)
        p.ax(0).legend(loc="upper right")
    pis = [r.pi()[0] for r in runs]
    _scatter_by_mu(p, 1, runs, pis, rs_, es)
    p.ax(1).set_xscale("log")
    p.label(0, r"$\alpha$", r"biaxiality $r$")
    p.label(1, r"$\Pi$", r"biaxiality $r$")
    mu_colourbar(p, p.ax(1), norm)
    return p
