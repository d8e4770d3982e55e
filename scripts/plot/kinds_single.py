"""Figure kinds drawn per run: distribution (paper Fig. 3a), omega-profile (Fig. 2b),
autocorrelation (SI OACF) and transients (SI S2, eta, r against strain)."""
import numpy as np

from style import Plot, mu_colour, mu_norm, mu_colourbar


def _mu_colours(runs):
    norm = mu_norm([r.mu for r in runs])
    return norm, [mu_colour(r.mu, norm) for r in runs]


def distribution(runs, width, height, dpi):
    """f̄(θ) per solid angle on a log scale, with the Maier–Saupe / Parsons–Lee f̄_eq at each
    run's α, φ (computed by the granlc command with solver/equilibrium/EquilibriumSolver)."""
    p = Plot("distribution", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    norm, cols = _mu_colours(runs)
    done = set()
    for r, c in zip(runs, cols):
        th = r.array("distribution/theta_deg")
        fb = r.array("distribution/f_bar")
        ok = fb > 0
        ax.plot(th[ok], fb[ok], "o", ms=2, color=c, label=r.label_alpha_mu() if len(runs) <= 6 else None)
        p.add(0, r.name, th, fb)
        t = r.need_theory("fbar_theta_deg")
        key = (r.shape, round(r.alpha, 9), round(r.theory.get("phi", 0.0), 9))
        if key in done:
            continue
        done.add(key)
        feq = np.asarray(r.need_theory("fbar"))
        ax.plot(t, feq, "-", color="C3", lw=1.0,
                label=fr"MS/PL $\alpha$={r.alpha:g}, $\phi$={r.theory.get('phi', 0):.3g}")
        p.add(0, f"equilibrium alpha={r.alpha:g} phi={r.theory.get('phi', 0):.6g}", t, feq)
    ax.set_yscale("log")
    ax.set_xlim(0, 90)
    p.label(0, r"$\theta$ (deg)", r"$\bar f(\theta)$ (sr$^{-1}$)")
    ax.legend(loc="upper right")
    if len(runs) > 6:
        mu_colourbar(p, ax, norm)
    return p


def omega_profile(runs, width, height, dpi):
    """ω̃(ϑ) with the director angle η of each run marked by a dashed line."""
    p = Plot("omega-profile", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    norm, cols = _mu_colours(runs)
    for r, c in zip(runs, cols):
        th = r.array("profile/theta_deg")
        w = r.array("profile/omega_tilde")
        e = r.array("profile/omega_tilde_err") if r.has("profile/omega_tilde_err") else None
        ax.errorbar(th, w, yerr=e, fmt="o-", ms=2, lw=0.8, color=c, elinewidth=0.5,
                    label=r.label_alpha_mu() if len(runs) <= 6 else None)
        p.add(0, r.name, th, w, e)
        eta = r.scalar("observables/eta_deg")
        ax.axvline(eta, color=c, ls="--", lw=0.7)
        p.add(0, r.name + " director eta_deg", [eta], [0.0])
    ax.axhline(0.0, color="0.5", lw=0.5)
    ax.set_xlim(-90, 90)
    p.label(0, r"$\vartheta$ (deg)", r"$\tilde\omega(\vartheta)$")
    p.note("dashed vertical lines: director angle eta of each run")
    if len(runs) <= 6:
        ax.legend(loc="best")
    else:
        mu_colourbar(p, ax, norm)
    return p


def autocorrelation(runs, width, height, dpi):
    """C(Δγ) = ⟨(u(γ0+Δγ)·u(γ0))²⟩ with the fit A∞ + (1 − A∞) e^{−Δγ/γ_r} (docs/model.md §3) and the
    initial-rate window of D̃_r (docs/rotational-diffusion.md)."""
    p = Plot("autocorrelation", width, height or 2.6, dpi=dpi)
    ax = p.ax()
    norm, cols = _mu_colours(runs)
    for r, c in zip(runs, cols):
        dg = r.array("autocorrelation/dgamma")
        C = r.array("autocorrelation/C")
        fit = r.array("autocorrelation/C_fit")
        lab = r.label_alpha_mu()
        if r.has("observables/dr"):
            lab += fr", $\tilde D_r$={r.scalar('observables/dr'):.2g}"
        ax.plot(dg, C, "o", ms=2, color=c, label=lab if len(runs) <= 6 else None)
        ax.plot(dg, fit, "-", color=c, lw=0.8)
        p.add(0, r.name + " C", dg, C)
        p.add(0, r.name + " C_fit", dg, fit)
        # The initial-rate window of D_r and its local model (docs/rotational-diffusion.md).
        # Drawn from lag 0 to the window's end: dashed before the window (the extrapolation
        # to the start of the decay), solid over it.
        ir = "autocorrelation/initial_rate"
        if r.has(ir) and int(r.h5[ir].attrs.get("measured", 0)) == 1:
            a = r.h5[ir].attrs
            c0, s, k = float(a["intercept"]), float(a["slope"]), float(a["kappa"])
            lo, hi = float(a["window_start"]), float(a["window_end"])
            x = np.linspace(0.0, hi, 60)
            e = x if abs(k) < 1e-12 else -np.expm1(-k * x) / k
            m = c0 - s * e
            ax.plot(x[x <= lo], m[x <= lo], "--", color="k", lw=0.8)
            ax.plot(x[x >= lo], m[x >= lo], "-", color="k", lw=1.6)
            p.add(0, r.name + " C_local", x, m)
    ax.axhline(1.0 / 3.0, color="0.5", lw=0.5, ls=":")
    p.label(0, r"$\Delta\gamma$", r"$C(\Delta\gamma)$")
    p.note("markers: measured; thin lines: fits A_inf + (1 - A_inf) exp(-dgamma/gamma_r); black: the local model "
           "of D_r's initial-rate window, dashed where extrapolated to lag 0 (docs/rotational-diffusion.md); dotted: 1/3 (isotropic)")
    if len(runs) <= 6:
        ax.legend(loc="upper right")
    else:
        mu_colourbar(p, ax, norm)
    return p


def transients(runs, width, height, dpi):
    """S2(γ), η(γ), r(γ): /transients (dem) or /history (solve, which has no r)."""
    p = Plot("transients", width, height or 4.2, nrows=3, sharex=True, dpi=dpi)
    norm, cols = _mu_colours(runs)
    anyr = False
    for r, c in zip(runs, cols):
        grp = "transients" if r.has("transients/strain") else ("history" if r.has("history/strain") else None)
        if grp is None:
            r.first("transients/strain", "history/strain")
        g = r.array(grp + "/strain")
        for i, name in enumerate(("S2", "eta_deg", "r")):
            ds = f"{grp}/{name}"
            if name == "r" and not r.has(ds):
                continue
            y = r.array(ds)
            p.ax(i).plot(g, y, "-", color=c, lw=0.8, label=r.label_alpha_mu() if (i == 0 and len(runs) <= 6) else None)
            p.add(i, r.name, g, y)
            anyr = anyr or name == "r"
    p.label(0, "", r"$S_2$")
    p.label(1, "", r"$\eta$ (deg)")
    p.label(2, r"strain $\gamma$", r"$r$")
    # shared x: the label is on the bottom panel; record it for the upper ones as well
    for i in (0, 1):
        p.panels[i]["xlabel"] = r"strain $\gamma$"
    if not anyr:
        p.ax(2).text(0.5, 0.5, "no r(γ) in these files", transform=p.ax(2).transAxes, ha="center")
    if len(runs) <= 6:
        p.ax(0).legend(loc="lower right")
    else:
        mu_colourbar(p, p.axes, norm)
    return p
